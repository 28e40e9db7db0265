// The message loop of a solver worker (solver.worker.ts, and its helper solver-helper.worker.ts): typed requests
// (protocol.ts) answered one at a time, in order, through a SolverService; a cancel message marks the running one,
// which checks it between chunks.
import { transferablesOf, type RequestMessage, type ToWorkerMessage, type WorkerMessage } from './protocol';
import type { SolverService } from './solver-service';

export interface WorkerLoopHooks {
  /** Just before a request is handled (the worker mirrors it to its helper here, in handling order). */
  beforeRequest?: (message: RequestMessage) => void;
  /** A cancel arrived for request `id`. */
  onCancel?: (id: number) => void;
}

export function runWorkerLoop(scope: DedicatedWorkerGlobalScope, ready: Promise<SolverService>, hooks: WorkerLoopHooks = {}): void {
  const post = (message: WorkerMessage, transfer: Transferable[] = []) => scope.postMessage(message, transfer);
  ready.catch((error: unknown) => post({ kind: 'fatal', message: `could not load the WASM solver: ${String(error)}` }));

  const cancelled = new Set<number>();
  let queue: Promise<void> = Promise.resolve();

  // Between chunks the worker lets the messages that came meanwhile (a cancel) run. A MessageChannel task, not
  // setTimeout(0): nested timers are clamped to 4 ms, which over the 21 chunks of a 5,220-frame re-solve cost
  // about 150 ms (measured with TeachResponse.phases).
  const yieldChannel = new MessageChannel();
  const yieldQueue: (() => void)[] = [];
  yieldChannel.port1.onmessage = () => yieldQueue.shift()?.();
  const yieldToMessages = () =>
    new Promise<void>((resolve) => {
      yieldQueue.push(resolve);
      yieldChannel.port2.postMessage(null);
    });

  async function run(message: RequestMessage): Promise<void> {
    let service: SolverService;
    try {
      service = await ready;
    } catch (error) {
      post({ kind: 'error', id: message.id, message: `solver not loaded: ${String(error)}` });
      return;
    }
    try {
      hooks.beforeRequest?.(message);
      const payload = await service.handle(message.type, message.payload as never, {
        onProgress: (done, total, framesPerSecond) => post({ kind: 'progress', id: message.id, done, total, framesPerSecond }),
        isCancelled: () => cancelled.has(message.id),
        yieldToMessages,
      });
      post({ kind: 'response', id: message.id, type: message.type, payload }, transferablesOf(payload));
    } catch (error) {
      // A C++ exception out of the WASM (emscripten throws its pointer, a number: std::bad_alloc when the heap cannot
      // grow past the module's 2 GB) or an abort leaves the module's state unknown: the worker says it is dead, and
      // the supervisor starts a new one with the project intact (app/solver-supervisor.ts). Shown as
      // "solve: 5279152" before (issue 31 item 15).
      const dead = typeof error === 'number' || (error instanceof Error && /Aborted\(|Cannot enlarge memory|out of memory/i.test(error.message));
      if (dead) {
        post({ kind: 'fatal', message: `the solver ran out of memory during ${message.type} (its WebAssembly memory is limited to 2 GB)` });
        return;
      }
      post({ kind: 'error', id: message.id, message: error instanceof Error ? error.message : String(error) });
    } finally {
      cancelled.delete(message.id);
    }
  }

  scope.onmessage = (event: MessageEvent<ToWorkerMessage>) => {
    const message = event.data;
    if (message.kind === 'cancel') {
      cancelled.add(message.id);
      hooks.onCancel?.(message.id);
      return;
    }
    // Test hook (e2e/project.spec.ts): an uncaught error from a timer, as a crash in the WASM glue would raise.
    if ((message as { kind: string }).kind === 'crash-for-test') {
      setTimeout(() => {
        throw new Error('worker crash requested by the test hook');
      });
      return;
    }
    queue = queue.then(() => run(message));
  };
}
