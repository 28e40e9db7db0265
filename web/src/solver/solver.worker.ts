/// <reference lib="webworker" />
// The solver Web Worker: loads the WASM module once and answers typed requests (protocol.ts) through SolverService
// (worker-loop.ts). At the first key it starts a helper worker (solver-helper.worker.ts, resolve-helper.ts) that gets
// every request changing the session and re-solves half of the take after keys taught, beside this one.
import createGlissoirModule from '../wasm-build/glissoir.js';
import { GlissoirApi } from './glissoir-api';
import { MirroredHelper, type HelperTransport } from './resolve-helper';
import { SolverClient } from './solver-client';
import { SolverService } from './solver-service';
import { runWorkerLoop } from './worker-loop';

const scope = self as unknown as DedicatedWorkerGlobalScope;

/** The helper worker, started at the first key (resolve-helper.ts); if it cannot start, the worker re-solves alone. */
function startHelper(): HelperTransport {
  try {
    const worker = new Worker(new URL('./solver-helper.worker.ts', import.meta.url), { type: 'module', name: 'glissoir-solver-helper' });
    const client = new SolverClient((message) => console.warn(`[solver] the helper stopped: ${message}`), worker);
    return { request: (type, payload, transfer, signal) => client.request(type, payload, transfer, undefined, signal) };
  } catch (error) {
    console.warn(`[solver] no helper worker: ${String(error)}`);
    return { request: () => Promise.reject(new Error('no helper worker')) };
  }
}

const helper = new MirroredHelper(startHelper);
const ready: Promise<SolverService> = createGlissoirModule({ printErr: (t) => console.warn(`[solver] ${t}`) }).then((raw) => {
  const service = new SolverService(new GlissoirApi(raw));
  service.attachHelper(helper);
  return service;
});

runWorkerLoop(scope, ready, {
  beforeRequest: (message) => helper?.mirror(message.id, message.type, message.payload),
  onCancel: (id) => helper?.cancel(id),
});
