// The typed request/response protocol between the app and the solver worker. Each request carries an id; the
// worker answers with a response of the matching type (or an error), and may send progress events meanwhile.
// A long request (solve) is done in chunks: between chunks the worker reads its messages, so a `cancel` with the
// request's id stops it (the response then says cancelled: true and holds the frames solved so far).
// Typed arrays in payloads are transferred, not copied (see transferablesOf).
import type { RigSpace } from '../domain/rig-space';
import type { LiveBeginResult, LiveIdentitySample, LivePoints } from './live-solve';
import type { CorrectionMode, IdentityReport, StreamFrameResult, NeutralInfo, NeutralMethod, SolveSettings, SolveSummary, TeachMode, TeachReport } from './glissoir-api';

export interface SolverInfo {
  version: string;
  build: string;
}

/** The frames a correction key reaches (activation >= threshold), as [first, last] runs: the blend's own RBF. */
export interface KeyInfluence {
  frame: number;
  runs: [number, number][];
}

/** Curves after a solve or a correction edit, with the blend mask and each key's reach. */
export interface CurvesPayload {
  /** The curves with the corrections blended in, frame-major: frame t, slider j at [t * N + j] (the timeline's order). */
  curves: Float64Array;
  /** Correction blend mask per frame (all 0 without corrections). */
  mask: Float64Array;
  corrections: number;
  /** Per key, in frame order, the frames it reaches. */
  influence: KeyInfluence[];
  /** Milliseconds in the worker: the edit, the incremental re-blend of §3.4 and copying the curves out. */
  blendMilliseconds: number;
  /** When the worker began the request and finished its answer, in ms since the epoch (performance.timeOrigin +
   * performance.now(), comparable across threads): the page tells the way there and the way back from the blend. */
  workerWindow?: { startedAt: number; sentAt: number };
}

/** After keys taught the solve (core/teach.h) and the take was re-solved: the new automatic solve and its blend. */
export interface TeachResponse extends CurvesPayload {
  automatic: Float64Array;
  head: Float64Array;
  /** Per frame, the fit residual of the blended curves (rig units, NaN under 3 points): the error strip. */
  residuals: Float64Array;
  /** Per frame, the points the re-solve's robust weights rejected (core/fast_solver.h): marked on the error strip. */
  rejected: Int32Array;
  report: TeachReport;
  summary: SolveSummary;
  /** Teach and re-solve, in the worker. */
  seconds: number;
  /** Where those went, milliseconds: the keys' offset, the re-solve of the take, the corrected curves and the
   *  residual strip computed for the answer. */
  phases: { teachMs: number; resolveMs: number; blendMs: number; residualsMs: number };
  /** The helper worker re-solved part of the take beside the worker (otherwise the worker did all of it). */
  helperUsed: boolean;
  /** A newer edit cancelled it: nothing to show (the arrays are empty; the worker turned to that edit). */
  cancelled: boolean;
}

/** The helper worker's part of a re-solve after keys taught (solver-service.ts ResolveHelper). */
export interface TeachPartResponse {
  /** The solve it taught from and its keys (solver-service.ts teachFingerprint): the worker takes the part only when
   *  they are its own. */
  fingerprint: number[];
  /** false: the keys restored the base solve, nothing to re-solve. */
  resolved: boolean;
  cancelled: boolean;
  /** The part's frames, SolverSession.frameState. */
  state: Float64Array;
  iterations: number;
}

export interface SolveResponse extends CurvesPayload {
  /** The automatic solve before corrections, frame-major like `curves`. */
  automatic: Float64Array;
  /** Per frame the actor's head rotation relative to the neutral (quaternion x, y, z, w in rig space, 4 per frame). */
  head: Float64Array;
  energies: { fixed: Float64Array; realigned: Float64Array };
  /** Per frame, the fit residual of the blended curves (rig units, NaN under 3 points): the error strip. */
  residuals: Float64Array;
  /** Per frame, the points the solve's robust weights rejected (core/fast_solver.h): marked on the error strip. */
  rejected: Int32Array;
  summary: SolveSummary;
  settings: SolveSettings;
  /** The temporal smoothness solved with (settings.smooth, or what 'auto' chose from the tracking noise). */
  smoothness: number;
  seconds: number;
  cancelled: boolean;
  /** After neutral refinement or the identity estimation: the neutral the curves were solved against. */
  neutral?: NeutralInfo;
  /** With the 'actor' neutral: what the identity estimation did (core/identity.h). */
  identity: IdentityReport | null;
  /** Where the worker's time went (ms): the identity estimate, the passes (solve, smoother, sweeps), reading the
   * curves, head, energies, residuals and visibility out; and how many progress reports it posted. */
  phases?: { identityMs: number; passesMs: number; readoutMs: number; progressReports: number };
  /** Sliders this map barely sees (regularised toward rest; core/observability.h), as slider indices. */
  unseen: number[];
}

/** Requests, keyed by type, with their payloads and the payload of their successful response. */
export interface SolverRequests {
  hello: { request: Record<string, never>; response: SolverInfo };
  fitSimilarity: {
    request: { src: Float64Array; dst: Float64Array; allowScale: boolean };
    response: { rotation: Float64Array; scale: number; translation: [number, number, number] } | null;
  };
  /** Opens a rig space (resets the performance and the solve). */
  openRigSpace: { request: { space: RigSpace }; response: { sliders: number; points: number } };
  /** Points in the rig space's order (retarget-input.ts), zones, and optional zone weights. */
  loadPerformance: {
    request: { pointCount: number; frameCount: number; positions: Float32Array; pointZone: Int32Array; zoneNames: string[]; zoneWeights?: Float64Array; camera?: boolean };
    response: { frames: number; warnings: string[] };
  };
  estimateNeutral: { request: { method: NeutralMethod }; response: NeutralInfo };
  /** Solves the whole take; reference: `referenceFrames` limits it to the first frames. */
  solve: {
    /** refineNeutral: fast only, rounds of neutral refinement, each followed by a new solve (solve-take.ts). */
    request: { settings: Partial<SolveSettings>; chunkFrames?: number; referenceFrames?: number; refineNeutral?: number };
    response: SolveResponse;
  };
  setCorrection: { request: { frame: number; values: Float64Array }; response: CurvesPayload };
  removeCorrection: { request: { frame: number }; response: CurvesPayload };
  clearCorrections: { request: Record<string, never>; response: CurvesPayload };
  /** Keys teach the solve (after a fast solve): the actor's offset from the keys, then the take re-solved. */
  teach: { request: { mode: TeachMode; chunkFrames?: number }; response: TeachResponse };
  /** Whether the worker has its helper (resolve-helper.ts) and uses it, and whether the helper is still busy with a
   *  solve. `enabled` switches its use (the benchmark spec times a re-solve with it and without it, in one run). */
  helperStatus: { request: { enabled?: boolean }; response: { helper: boolean; enabled: boolean; behind: boolean } };
  /** To the helper worker: teach with the same keys, then re-solve only `part` (solver-service.ts ResolveHelper). */
  teachPart: { request: { mode: TeachMode; part: { first: number; count: number }; chunkFrames: number }; response: TeachPartResponse };
  setCorrectionOptions: { request: { mode: CorrectionMode; threshold: number; widthFrames: number; radiusScale: number }; response: CurvesPayload };
  /** Live (live-solve.ts): a session of its own, apart from the take's, set up on the capture, then streamed. */
  liveBegin: { request: { space: RigSpace; points: LivePoints; neutral: boolean }; response: LiveBeginResult };
  /** One camera frame's points (3K, solver order): its sliders, head rotation and the solve's time in the worker. */
  liveFrame: { request: { positions: Float32Array }; response: StreamFrameResult & { solveMilliseconds: number } };
  liveEnd: { request: Record<string, never>; response: { frames: number } };
  /** The live helper's (solver.worker.ts): the rolling identity's estimate on a stream's requested sample, on its own
   * session begun (liveBegin) on the same capture as the stream's (live-solve.ts LiveStream). */
  liveEstimate: { request: { sample: LiveIdentitySample }; response: { estimate: Float64Array; milliseconds: number } };
}

export type SolverRequestType = keyof SolverRequests;

export type RequestMessage = {
  [T in SolverRequestType]: { kind: 'request'; id: number; type: T; payload: SolverRequests[T]['request'] };
}[SolverRequestType];

/** Messages to the worker: requests, and cancel of a running request by its id. */
export type ToWorkerMessage = RequestMessage | { kind: 'cancel'; id: number };

export type WorkerMessage =
  | { kind: 'response'; id: number; type: SolverRequestType; payload: unknown }
  | { kind: 'error'; id: number; message: string }
  | { kind: 'progress'; id: number; done: number; total: number; framesPerSecond: number }
  | { kind: 'fatal'; message: string };

/** The buffers of every typed array found in a payload (one level deep, and in nested plain objects). */
export function transferablesOf(value: unknown, out: Set<ArrayBuffer> = new Set(), depth = 0): ArrayBuffer[] {
  if (ArrayBuffer.isView(value)) {
    if (value.buffer instanceof ArrayBuffer) out.add(value.buffer);
  } else if (value && typeof value === 'object' && depth < 3) {
    for (const v of Object.values(value)) transferablesOf(v, out, depth + 1);
  }
  return [...out];
}
