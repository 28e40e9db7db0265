// The app's side of the worker protocol: one promise per request, progress callbacks, and a clear error when the
// worker fails to start or crashes.
import type { SolverRequests, SolverRequestType, ToWorkerMessage, WorkerMessage } from './protocol';

interface Pending {
  resolve: (value: unknown) => void;
  reject: (error: Error) => void;
  onProgress?: (done: number, total: number, framesPerSecond: number) => void;
}

export class SolverClient {
  private readonly worker: Worker;
  private readonly pending = new Map<number, Pending>();
  private nextId = 1;
  private fatal: string | null = null;

  /** worker: the solver worker (app-controller.ts starts it), or the helper worker the solver worker starts
   * (resolve-helper.ts); not started here, or the solver worker's bundle would hold a worker starting itself. */
  constructor(private readonly onFatal: (message: string) => void, worker: Worker) {
    this.worker = worker;
    this.worker.onmessage = (event: MessageEvent<WorkerMessage>) => this.receive(event.data);
    this.worker.onerror = (event: ErrorEvent) => {
      // A module worker that fails to load reports no message: say so instead of showing nothing.
      this.fail(event.message ? `solver worker error: ${event.message}` : 'solver worker failed to load');
    };
  }

  request<T extends SolverRequestType>(
    type: T,
    payload: SolverRequests[T]['request'],
    transfer: Transferable[] = [],
    onProgress?: Pending['onProgress'],
    signal?: AbortSignal,
  ): Promise<SolverRequests[T]['response']> {
    if (this.fatal) return Promise.reject(new Error(this.fatal));
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve: resolve as (v: unknown) => void, reject, onProgress });
      const message: ToWorkerMessage = { kind: 'request', id, type, payload } as ToWorkerMessage;
      this.worker.postMessage(message, transfer);
      // Cancel is its own message: the worker stops the request between chunks and answers with what it has. A signal
      // aborted before the request (Cancel pressed while an earlier step ran) cancels it at once: 'abort' has fired.
      const cancel = () => this.worker.postMessage({ kind: 'cancel', id } satisfies ToWorkerMessage);
      if (signal?.aborted) cancel();
      else signal?.addEventListener('abort', cancel, { once: true });
    });
  }

  dispose(): void {
    this.worker.terminate();
    this.fail('solver stopped');
  }

  private receive(message: WorkerMessage): void {
    if (message.kind === 'fatal') {
      this.fail(message.message);
      return;
    }
    const pending = this.pending.get(message.id);
    if (!pending) return;
    if (message.kind === 'progress') {
      pending.onProgress?.(message.done, message.total, message.framesPerSecond);
      return;
    }
    this.pending.delete(message.id);
    if (message.kind === 'response') pending.resolve(message.payload);
    else pending.reject(new Error(message.message));
  }

  private fail(message: string): void {
    if (!this.fatal) {
      this.fatal = message;
      this.onFatal(message);
    }
    for (const pending of this.pending.values()) pending.reject(new Error(message));
    this.pending.clear();
  }
}
