// What the solver worker does, as plain logic over a GlissoirApi: importable and tested in Node, while
// solver.worker.ts is only the message shell around it.
import type { GlissoirApi } from './glissoir-api';
import type { SolverRequests, SolverRequestType } from './protocol';

type Handlers = {
  [T in SolverRequestType]: (payload: SolverRequests[T]['request']) => SolverRequests[T]['response'];
};

export class SolverService {
  constructor(private readonly api: GlissoirApi) {}

  private readonly handlers: Handlers = {
    hello: () => ({ version: this.api.version(), build: this.api.buildInfo() }),
    fitSimilarity: ({ src, dst, allowScale }) => this.api.fitSimilarity(src, dst, allowScale),
  };

  handle<T extends SolverRequestType>(type: T, payload: SolverRequests[T]['request']): SolverRequests[T]['response'] {
    const handler = this.handlers[type] as ((p: SolverRequests[T]['request']) => SolverRequests[T]['response']) | undefined;
    if (!handler) throw new Error(`solver: unknown request type "${String(type)}"`);
    return handler(payload);
  }
}
