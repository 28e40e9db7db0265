/// <reference lib="webworker" />
// The solver Web Worker: loads the WASM module once and answers typed requests (protocol.ts) through SolverService.
import createGlissoirModule from '../wasm-build/glissoir.js';
import { GlissoirApi } from './glissoir-api';
import type { RequestMessage, WorkerMessage } from './protocol';
import { SolverService } from './solver-service';

const scope = self as unknown as DedicatedWorkerGlobalScope;
const post = (message: WorkerMessage, transfer: Transferable[] = []) => scope.postMessage(message, transfer);

const ready: Promise<SolverService> = createGlissoirModule({ printErr: (t) => console.warn(`[solver] ${t}`) }).then(
  (raw) => new SolverService(new GlissoirApi(raw)),
);
ready.catch((error: unknown) => post({ kind: 'fatal', message: `could not load the WASM solver: ${String(error)}` }));

scope.onmessage = async (event: MessageEvent<RequestMessage>) => {
  const message = event.data;
  let service: SolverService;
  try {
    service = await ready;
  } catch (error) {
    post({ kind: 'error', id: message.id, message: `solver not loaded: ${String(error)}` });
    return;
  }
  try {
    const payload = service.handle(message.type, message.payload as never);
    post({ kind: 'response', id: message.id, type: message.type, payload });
  } catch (error) {
    post({ kind: 'error', id: message.id, message: error instanceof Error ? error.message : String(error) });
  }
};
