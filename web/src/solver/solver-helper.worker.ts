/// <reference lib="webworker" />
// The solver worker's helper (resolve-helper.ts): the same WASM solver and message loop, its requests coming from
// the solver worker, not the app.
import createGlissoirModule from '../wasm-build/glissoir.js';
import { GlissoirApi } from './glissoir-api';
import { SolverService } from './solver-service';
import { runWorkerLoop } from './worker-loop';

const ready: Promise<SolverService> = createGlissoirModule({ printErr: (t) => console.warn(`[solver helper] ${t}`) }).then(
  (raw) => new SolverService(new GlissoirApi(raw)),
);

runWorkerLoop(self as unknown as DedicatedWorkerGlobalScope, ready);
