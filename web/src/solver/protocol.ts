// The typed request/response protocol between the app and the solver worker. Each request carries an id; the
// worker answers with a response of the matching type (or an error), and may send progress events meanwhile.

export interface SolverInfo {
  version: string;
  build: string;
}

/** Requests, keyed by type, with their payloads and the payload of their successful response. */
export interface SolverRequests {
  hello: { request: Record<string, never>; response: SolverInfo };
  fitSimilarity: {
    request: { src: Float64Array; dst: Float64Array; allowScale: boolean };
    response: { rotation: Float64Array; scale: number; translation: [number, number, number] } | null;
  };
}

export type SolverRequestType = keyof SolverRequests;

export type RequestMessage = {
  [T in SolverRequestType]: { kind: 'request'; id: number; type: T; payload: SolverRequests[T]['request'] };
}[SolverRequestType];

export type WorkerMessage =
  | { kind: 'response'; id: number; type: SolverRequestType; payload: unknown }
  | { kind: 'error'; id: number; message: string }
  | { kind: 'progress'; id: number; done: number; total: number; framesPerSecond: number }
  | { kind: 'fatal'; message: string };
