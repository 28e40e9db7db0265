// Typed wrapper over the raw WASM module (C ABI in wasm/src/api/glissoir_api.h). Platform-free: the caller passes
// in a module it created (solver.worker.ts in the browser, wasm-node.ts under Node).
// Heap views are re-taken after every call that may grow memory, and results are copied out before freeing.
import type { RigSpace } from '../domain/rig-space';
import type { GlissoirRawModule } from '../wasm-build/glissoir.js';
import { reachRuns } from './reach-runs';

/** The four neutral estimations of the thesis (§3.3.1), then 'actor' (the rig's own neutral plus the actor's
 * estimated identity offset, wasm/src/core/identity.h), in the C ABI's order. */
export const NEUTRAL_METHODS = ['mean', 'mean-zones', 'rbf', 'rbf-zones', 'actor'] as const;
/** The modes an identity estimate reports it ran, in the C ABI's order (core/identity.h IdentityMode): 'auto'
 * resolved, 'neutral-frames' for 'auto' with neutral frames marked (their shape taken as it is; an asked mode refines
 * it by residual rounds), 'rest' (each zone's rest frames found in the take). */
export const REPORTED_IDENTITY_MODES = ['none', 'residual', 'envelope', 'smooth', 'auto', 'neutral-frames', 'rest'] as const;
export type ReportedIdentityMode = (typeof REPORTED_IDENTITY_MODES)[number];
/** How the actor's identity offset is estimated with the 'actor' neutral (core/identity.h): every reported mode but
 * 'neutral-frames', which marked frames give. The C ABI's code is the mode's index in REPORTED_IDENTITY_MODES. */
export const IDENTITY_MODES = ['none', 'residual', 'envelope', 'smooth', 'auto', 'rest'] as const;
export type IdentityMode = (typeof IDENTITY_MODES)[number];
/** The default neutral, the same in the app, the worker and the CLI (docs/solver.md says why). */
export const DEFAULT_NEUTRAL: NeutralMethod = 'actor';
export type NeutralMethod = (typeof NEUTRAL_METHODS)[number];
export const SOLVE_METHODS = ['fast', 'reference'] as const;
export const REALIGN_MODES = ['global', 'zones', 'global+zones'] as const;
export type RealignMode = (typeof REALIGN_MODES)[number];
export type SolveMethod = (typeof SOLVE_METHODS)[number];
/** How a curves array is laid out: all of one slider's frames together, or all of one frame's sliders together. */
/**
 * How correction keys reach similar frames (core/corrections.h): 'blend', the thesis' §3.4, gives them the keys'
 * slider values; 'offset' adds the keys' corrections (key values minus the solve at the key) to each frame's own
 * solve. The order is the C ABI's code (gl_session_set_correction_mode).
 */
export const CORRECTION_MODES = ['blend', 'offset'] as const;
export type CorrectionMode = (typeof CORRECTION_MODES)[number];
/** The app's and the CLI's default, the better measured (web/src/solver/correction-modes.test.ts, docs/corrections.md). */
export const DEFAULT_CORRECTION_MODE: CorrectionMode = 'offset';
export type CurveOrder = 'slider-major' | 'frame-major';
/**
 * Keys that teach (core/teach.h): 'off'; 'points', the keys' offset per tracked point at every frame (one frame's
 * residual, shrunk by the noise); 'sliders', only its part along the sliders' directions (what the take alone cannot
 * tell from an expression); 'reach', the key frame's and its neighbours' residuals, split into the actor's face (at
 * every frame) and the edited expression's part (only at the frames that look like the key where the edit moved
 * points: a blink key closes shut eyes and leaves open eyes open); 'split', reach with the key's edit split first
 * into the actor's face (the sliders the key frame holds at the take's rest: a bias every frame shares, taught at
 * every frame) and the expression (the sliders it expresses: taught where the frames look like the key). The order is
 * the C ABI's code (gl_session_teach).
 */
export const TEACH_MODES = ['off', 'points', 'sliders', 'reach', 'split'] as const;
export type TeachMode = (typeof TEACH_MODES)[number];
/** The app's and the CLI's default, the better measured (web/src/solver/teach.test.ts, docs/corrections.md). */
export const DEFAULT_TEACH_MODE: TeachMode = 'points';

/** What the keys taught (gl_session_teach). */
export interface TeachReport {
  keys: number;
  /** RMS change of the actor's offset over the points, rig units. */
  offsetChange: number;
  /** RMS fit per coordinate at the key frames (rig units), the model at the keys' values: before and after. */
  keyFitBefore: number;
  keyFitAfter: number;
  /** The take must be re-solved (resolveRange and the sweeps); false: the untaught solve was restored exactly. */
  resolve: boolean;
}

/** Solve settings (gl_session_set_solve_options), with SOLVE_DEFAULTS. */
export interface SolveSettings {
  method: SolveMethod;
  /** Realign every N iterations (0 = never). */
  realign: number;
  /** Dimensionless weights of the fast method's temporal smoothness and L1 sparsity terms. Smoothness 'auto': from
   * the tracking noise the actor's identity estimation measures (none on a clean take; core/identity.h), 0 with the
   * thesis' neutrals. */
  smooth: number | 'auto';
  /** With smoothing, sweeps re-solving each frame against both its neighbours after the causal first pass (backward,
   * then forward, alternating; fast-solve-steps.ts). 0 keeps the causal pass alone, which lags fast motion. */
  smoothSweeps: number;
  sparsity: number;
  /** Realignment: the whole face per frame, per zone (the thesis), or the whole face then per zone. */
  realignMode: RealignMode;
  /** Per-zone realignment bounds: scale within [1/x, x], rotation in degrees, centroid shift x face radius. */
  zoneMaxScale: number;
  zoneMaxDegrees: number;
  zoneMaxShift: number;
  /** Fast method: iterations (bounded solves) per frame at most. */
  maxIterations: number;
  /** Reference method: Algorithm 1's epsilon, Algorithm 2's gamma (<= 0: 10 / Z), an iteration cap. */
  epsilon: number;
  gamma: number;
  referenceMaxIterations: number;
  /** Reference: skip a step Algorithm 1 could not make lower the energy (not in the thesis, which never stops on
   * facecap without it; see reference_solver.h). Default true; false runs Algorithm 2 exactly as printed. */
  referenceMonotone: boolean;
  /** With the 'actor' neutral: how the actor's identity offset is estimated (core/identity.h). */
  identity: IdentityMode;
  /** Frames [first, last] the user marked as the actor's neutral pose (identity from their shape), or null. */
  neutralFrames: [number, number] | null;
  /** Sliders the map barely sees (visibility under this fraction of the face's radius) get a prior toward rest;
   * 0 turns it off (core/observability.h). */
  minVisibility: number;
  /** A take seen by one camera (a face video's): the weight of each residual's component along the camera's viewing
   * direction, against 1 across the picture (core/fast_solver.h); 1 weighs depth as the picture. Takes without a
   * camera ignore it. */
  depthWeight: number;
  /** Robust points (core/fast_solver.h): with the actor neutral, a point far off its fit beyond the take's measured
   * tracking noise is down-weighted (a glitch does not move the sliders); false: least squares on every point. */
  robust: boolean;
  /** How the smoothness weighs the change between frames (core/temporal.h): 'global', one weight for every slider
   * (`smooth`); 'directional', per direction of the sliders, measured from the take (each frame's estimate weighed
   * by what it measures, a Kalman / Rauch-Tung-Striebel smoother, then the sweeps in that metric; the default); 'coupled', the
   * same with one full process covariance of the sliders fitted to the take by EM (core/temporal.h T12). */
  temporal: TemporalModelName;
}

export const TEMPORAL_MODELS = ['global', 'directional', 'coupled'] as const;
export type TemporalModelName = (typeof TEMPORAL_MODELS)[number];

/** The directional model a solve fitted (gl_session_temporal_model): its directions' smoothing reach in frames. */
export interface TemporalModelSummary {
  applied: boolean;
  directions: number;
  reachMin: number;
  reachMedian: number;
  reachMax: number;
}

export const SOLVE_DEFAULTS: SolveSettings = {
  method: 'fast',
  realign: 1,
  smooth: 'auto',
  smoothSweeps: 4,
  sparsity: 0,
  realignMode: 'global',
  zoneMaxScale: 1.02,
  zoneMaxDegrees: 3,
  zoneMaxShift: 0.01,
  maxIterations: 20,
  epsilon: 0.005,
  gamma: 0,
  referenceMaxIterations: 2000,
  referenceMonotone: true,
  identity: 'auto',
  neutralFrames: null,
  minVisibility: 0.002,
  depthWeight: 1,
  robust: true,
  // 'directional': 'coupled' gains 0.002 on the noisy known-truth cases (0.0397 -> 0.0378) but its stronger coupling
  // made the re-solve after a key 4.5x slower (the demo take played to 1,044 frames: 1.74-2.04 s against 0.38-0.42 s,
  // 16,702 Gauss-Newton iterations against 7,506) and the noisy solve 35% slower: the artist's loop comes first.
  temporal: 'directional',
};

/** What the identity estimation did (gl_session_estimate_identity). */
export interface IdentityReport {
  mode: ReportedIdentityMode;
  sampleFrames: number;
  rounds: number;
  /** RMS of the identity offset over the points, rig units. */
  offsetRms: number;
  /** The sample's realigned energy on the rig's own neutral, and with the offset. */
  energyStart: number;
  energyEnd: number;
  /** RMS residual per coordinate after the estimate (rig units): the tracking noise the solve sees. */
  noise: number;
  /** Share of the observability prior the solve applies (0 on a clean take of the rig's own face, up to 1). */
  priorScale: number;
  /** The tracking noise per coordinate (rig units): the residual's frame-to-frame change, which the identity the
   * model misses does not have. */
  jitter: number;
  /** The smoothness an 'auto' solve uses after this estimate (from the jitter). */
  smoothness: number;
  /** What the model misses of the actor per coordinate (rig units): the residual less its white part, the jitter. */
  mismatch: number;
  /** The visibility threshold the solve applies after this estimate: the setting, raised to the mismatch as a
   * fraction of the face's RMS radius (core/identity.h kVisibilityPerMismatch); 0 with the prior off. */
  minVisibility: number;
  /** Identity mode rest: where each zone took its rest (the first and last frame of the run, in the take's frame
   * numbers), in the zones' order; empty in the other modes. */
  restFrames: RestFrames[];
}

/** One zone's rest frames: the run of the take the rest identity took as the actor's face there. */
export interface RestFrames {
  zone: string;
  first: number;
  last: number;
}

/**
 * What a solve's summary and record say of the identity estimate, the same in the app, the worker and the CLI
 * (the solve panel's note, the curves file's solve record, `glissoir solve`'s report): the mode that ran, the
 * offset's RMS and what the model still misses of the actor (rig units), and the visibility threshold applied.
 */
export function identitySummary(r: IdentityReport): { mode: ReportedIdentityMode; offsetRms: number; mismatch: number; minVisibility: number; restFrames?: RestFrames[] } {
  const round = (v: number) => Number(v.toPrecision(9));
  return {
    mode: r.mode,
    offsetRms: round(r.offsetRms),
    mismatch: round(r.mismatch),
    minVisibility: round(r.minVisibility),
    ...(r.restFrames.length ? { restFrames: r.restFrames.map((f) => ({ ...f })) } : {}),
  };
}

/** Per slider, how well the map sees it (core/observability.h). */
export interface SliderVisibility {
  /** Fraction of the face's RMS radius, per slider (rig space order). */
  visibility: Float64Array;
  /** Per slider, the largest point displacement of a full-range move, fraction of the face's RMS radius. */
  peak: Float64Array;
  threshold: number;
  /** Indices of the sliders the prior holds toward rest (core/observability.h: along the slider's own axis the
   * prior outweighs the points). */
  unseen: number[];
}

export interface NeutralInfo {
  method: NeutralMethod;
  iterations: number;
  /** Final mean RMS distance of the neutral frames to Neutral_rig, in rig units. */
  distance: number;
  /** RBF width (track units) of the first zone, 0 for the mean methods. */
  rbfWidth: number;
  /** Actor's neutral, 3K in track space. */
  trackNeutral: Float64Array;
  /** Per zone: R (column-major 9), s, t (3). */
  transforms: Float64Array;
}

export interface SolveSummary {
  energyFixed: number;
  energyRealigned: number;
  framesSolved: number;
  heldFrames: number;
  iterations: number;
  energyEvaluations: number;
}

/** One frame of a streaming solve (SolverSession.streamFrame, gl_session_stream_frame). */
export interface StreamFrameResult {
  /** The frame's sliders, rig space order. */
  sliders: Float64Array;
  /** The actor's head rotation relative to the neutral, x, y, z, w (as headRotations gives a take's). */
  head: Float64Array;
  /** No tracked point: the sliders held from the frame before. */
  held: boolean;
  /** Solved with the directional model's forward filter (core/temporal.h T10); false before its first fit. */
  filtered: boolean;
  energy: number;
  rejectedPoints: number;
  iterations: number;
  /** The directional model's fits on the stream so far (T11). */
  modelFits: number;
  /** The rolling identity's re-estimates on the stream's frames so far (core/session.h stream_begin): off the frame
   * path, the ones applied. */
  identityUpdates: number;
  /** Off the frame path ('offPath'): this frame requested a re-estimate; its sample is streamIdentityRequest()'s. */
  identityRequested: boolean;
}

/** How a stream keeps the actor's identity (core/session.h stream_begin, StreamOptions): the capture's throughout,
 * re-estimated inside the frame that triggers it ('inline', which stalls that frame), or re-estimated off the frame
 * path ('offPath': the frame requests it, the caller estimates and applies it). */
export type StreamIdentity = 'capture' | 'inline' | 'offPath';
const STREAM_IDENTITY_CODE: Record<StreamIdentity, number> = { capture: 0, inline: 1, offPath: 2 };

/** A data error reported by the solver; the message names the input (frame, point, slider, zone). */
export class SolverError extends Error {
  constructor(
    readonly code: number,
    message: string,
  ) {
    super(message);
  }
}

export interface SimilarityFit {
  /** 3x3 rotation, column-major. */
  rotation: Float64Array;
  scale: number;
  translation: [number, number, number];
}

export class GlissoirApi {
  constructor(readonly raw: GlissoirRawModule) {}

  version(): string {
    return this.raw.UTF8ToString(this.raw._gl_version());
  }

  buildInfo(): string {
    return this.raw.UTF8ToString(this.raw._gl_build_info());
  }

  /** Copies doubles into a fresh heap block; the caller frees it. */
  allocF64(values: ArrayLike<number>): number {
    const ptr = this.raw._malloc(values.length * 8);
    this.raw.HEAPF64.set(values, ptr / 8);
    return ptr;
  }

  readF64(ptr: number, count: number): Float64Array {
    return this.raw.HEAPF64.slice(ptr / 8, ptr / 8 + count);
  }

  /** Similarity Procrustes of src onto dst (K points as xyz triples). Null when the fit is undefined. */
  fitSimilarity(src: ArrayLike<number>, dst: ArrayLike<number>, allowScale = true): SimilarityFit | null {
    const k = src.length / 3;
    const srcPtr = this.allocF64(src);
    const dstPtr = this.allocF64(dst);
    const outPtr = this.raw._malloc(13 * 8);
    try {
      const status = this.raw._gl_fit_similarity(srcPtr, dstPtr, 0, k, allowScale ? 1 : 0, outPtr);
      if (status !== 0) return null;
      const out = this.readF64(outPtr, 13);
      return { rotation: out.slice(0, 9), scale: out[9], translation: [out[10], out[11], out[12]] };
    } finally {
      this.raw._free(srcPtr);
      this.raw._free(dstPtr);
      this.raw._free(outPtr);
    }
  }

  /** A new solver session (gl_session_create); dispose() it when done. */
  createSession(): SolverSession {
    return new SolverSession(this);
  }
}

/**
 * One solver session in the WASM heap: rig space, zones, performance, neutral, solve and corrections
 * (wasm/src/api/glissoir_api.h). Every failing call throws a SolverError with the session's message.
 */
export class SolverSession {
  private ptr: number;
  private sliders = 0;
  private points = 0;
  private frames = 0;
  private camera = false;
  /** The zones' names as set (setZones), in the core's order: what the identity's rest frames are reported against. */
  private zoneNames: string[] = [];

  constructor(readonly api: GlissoirApi) {
    this.ptr = api.raw._gl_session_create();
    if (!this.ptr) throw new Error('solver: could not create a session (out of memory)');
  }

  get sliderCount(): number {
    return this.sliders;
  }
  get pointCount(): number {
    return this.points;
  }
  get frameCount(): number {
    return this.frames;
  }

  dispose(): void {
    if (this.stream) {
      this.api.raw._free(this.stream.positions);
      this.api.raw._free(this.stream.out);
      this.stream = null;
    }
    if (this.ptr) this.api.raw._gl_session_destroy(this.ptr);
    this.ptr = 0;
  }

  /** The heap blocks a stream's frames go through, allocated once by streamBegin (a frame allocates nothing). */
  private stream: { positions: number; out: number } | null = null;

  /**
   * Starts a streaming solve (core/session.h stream_begin) after the neutral, the identity and the solve settings were
   * set on the performance (the actor's neutral capture): streamFrame then solves one frame at a time, causally.
   * identity: the actor's identity re-estimated on the stream's own frames as they come, inside a frame or off the
   * frame path, or the capture's throughout (StreamIdentity). A captured neutral is kept either way.
   */
  streamBegin(identity: StreamIdentity = 'inline'): void {
    this.check(this.api.raw._gl_session_stream_begin(this.ptr, STREAM_IDENTITY_CODE[identity]));
    if (!this.stream) {
      const raw = this.api.raw;
      this.stream = { positions: raw._malloc(Math.max(4, 12 * this.points)), out: raw._malloc(8 * (this.sliders + 12)) };
    }
  }

  /** The re-estimate a frame requested (identityRequested): its sample, frame-major 3K x frames, NaN = missing; null
   * when none is pending. */
  streamIdentityRequest(): { positions: Float64Array; frameCount: number } | null {
    const frames = this.api.raw._gl_session_stream_identity_request_frames(this.ptr);
    if (frames <= 0) return null;
    return { positions: this.readDoubles(3 * this.points * frames, (p) => this.api.raw._gl_session_stream_identity_request(this.ptr, p)), frameCount: frames };
  }

  /** The identity estimate on a requested sample, on this session (begun on the same capture as the stream's: the
   * helper's): the offset (3K) then each neutral transform's scale. Does not change this session's stream. */
  streamEstimateIdentity(sample: { positions: Float64Array; frameCount: number }): Float64Array {
    const size = this.api.raw._gl_session_stream_identity_estimate_size(this.ptr);
    return this.withHeap([sample.positions], ([p]) => this.readDoubles(size, (out) => this.api.raw._gl_session_stream_estimate_identity(this.ptr, p, sample.frameCount, out)));
  }

  /** Hands an estimate back to the stream: blended in from its next frame on. */
  streamApplyIdentity(estimate: Float64Array): void {
    this.withHeap([estimate], ([p]) => this.check(this.api.raw._gl_session_stream_apply_identity(this.ptr, p)));
  }

  /** One new frame (3K positions in the performance's space, NaN = missing): its sliders and head rotation. */
  streamFrame(positions: Float32Array): StreamFrameResult {
    const raw = this.api.raw;
    if (!this.stream) throw new SolverError(4, 'stream: call streamBegin first');
    if (positions.length !== 3 * this.points) throw new SolverError(5, `stream: ${positions.length / 3} points in the frame, the rig space has ${this.points}`);
    raw.HEAPF32.set(positions, this.stream.positions / 4);
    this.check(raw._gl_session_stream_frame(this.ptr, this.stream.positions, this.stream.out));
    const n = this.sliders;
    const out = raw.HEAPF64.subarray(this.stream.out / 8, this.stream.out / 8 + n + 12);
    return {
      sliders: out.slice(0, n),
      head: out.slice(n, n + 4),
      held: out[n + 4] === 1,
      filtered: out[n + 5] === 1,
      energy: out[n + 6],
      rejectedPoints: out[n + 7],
      iterations: out[n + 8],
      modelFits: out[n + 9],
      identityUpdates: out[n + 10],
      identityRequested: out[n + 11] === 1,
    };
  }

  private check(code: number): void {
    if (code !== 0) throw new SolverError(code, this.api.raw.UTF8ToString(this.api.raw._gl_session_error(this.ptr)) || `solver: error ${code}`);
  }

  /** Runs fn with heap copies of the given arrays (pointers in the same order), freeing them afterwards. */
  private withHeap<R>(arrays: (Float64Array | Float32Array | Int32Array | Uint8Array | null)[], fn: (ptrs: number[]) => R): R {
    const raw = this.api.raw;
    const ptrs = arrays.map((a) => (a && a.byteLength > 0 ? raw._malloc(a.byteLength) : 0));
    try {
      // Views are taken after every malloc (memory may have grown).
      arrays.forEach((a, i) => {
        if (!a || !ptrs[i]) return;
        new Uint8Array(raw.HEAPU8.buffer, ptrs[i], a.byteLength).set(new Uint8Array(a.buffer, a.byteOffset, a.byteLength));
      });
      return fn(ptrs);
    } finally {
      ptrs.forEach((p) => p && raw._free(p));
    }
  }

  /** Calls fn with an output block of `count` doubles and returns a copy of it. */
  private readDoubles(count: number, fn: (ptr: number) => number): Float64Array {
    const raw = this.api.raw;
    const ptr = raw._malloc(Math.max(8, count * 8));
    try {
      this.check(fn(ptr));
      return raw.HEAPF64.slice(ptr / 8, ptr / 8 + count);
    } finally {
      raw._free(ptr);
    }
  }

  setRigSpace(space: RigSpace): void {
    const n = space.sliderNames.length;
    this.withHeap([space.stateOffsets, space.stateValues, space.statePositions, space.neutral, space.restValues], (p) =>
      this.check(this.api.raw._gl_session_set_rig_space(this.ptr, space.pointCount, n, p[0], p[1], p[2], p[3], p[4])),
    );
    this.sliders = n;
    // The core keeps zones set for as many points, else makes one zone, "all" (core/session.cpp set_rig_space).
    if (!this.zoneNames.length || space.pointCount !== this.points) this.zoneNames = ['all'];
    this.points = space.pointCount;
    this.frames = 0;
  }

  /** pointZone: K zone indices; names: one per zone; weights: one per zone (default 1). */
  setZones(pointZone: Int32Array, names: string[], weights?: Float64Array): void {
    const raw = this.api.raw;
    const text = names.join('\n');
    const bytes = raw.lengthBytesUTF8(text) + 1;
    const namePtr = raw._malloc(bytes);
    try {
      raw.stringToUTF8(text, namePtr, bytes);
      this.withHeap([pointZone, weights ?? null], (p) =>
        this.check(raw._gl_session_set_zones(this.ptr, names.length, p[0], namePtr, p[1])),
      );
      this.zoneNames = [...names];
    } finally {
      raw._free(namePtr);
    }
  }

  /** positions: frame-major 3K x P (Performance.positions, in the rig space's point order), NaN = missing. camera:
   * the points are in one camera's frame at the origin (RetargetPoints.camera). */
  setPerformance(pointCount: number, frameCount: number, positions: Float32Array, camera = false): void {
    this.withHeap([positions], (p) => this.check(this.api.raw._gl_session_set_performance(this.ptr, pointCount, frameCount, p[0])));
    this.frames = frameCount;
    this.camera = camera;
    this.check(this.api.raw._gl_session_set_camera(this.ptr, camera ? 1 : 0, SOLVE_DEFAULTS.depthWeight));
  }

  estimateNeutral(method: NeutralMethod): NeutralInfo {
    const index = NEUTRAL_METHODS.indexOf(method);
    if (index < 0) throw new SolverError(5, `neutral: unknown method "${method}" (expected ${NEUTRAL_METHODS.join(', ')})`);
    this.check(this.api.raw._gl_session_estimate_neutral(this.ptr, index));
    return this.neutral(method);
  }

  /** The session's neutral now (as estimated, or moved by refineNeutral); `method` is the one it was estimated by. */
  neutral(method: NeutralMethod): NeutralInfo {
    const raw = this.api.raw;
    const info = this.readDoubles(4, (ptr) => raw._gl_session_neutral(this.ptr, 0, 0, ptr));
    const trackNeutral = this.readDoubles(3 * this.points, (ptr) => raw._gl_session_neutral(this.ptr, ptr, 0, 0));
    const transforms = this.readDoubles(13 * info[3], (ptr) => raw._gl_session_neutral(this.ptr, 0, ptr, 0));
    return { method, iterations: info[0], distance: info[1], rbfWidth: info[2], trackNeutral, transforms };
  }

  setSolveSettings(settings: Partial<SolveSettings>): SolveSettings {
    const s = { ...SOLVE_DEFAULTS, ...settings };
    const method = SOLVE_METHODS.indexOf(s.method);
    if (method < 0) throw new SolverError(5, `solve: unknown method "${s.method}" (expected fast or reference)`);
    const mode = REALIGN_MODES.indexOf(s.realignMode);
    if (mode < 0) throw new SolverError(5, `solve: unknown realign mode "${s.realignMode}" (expected ${REALIGN_MODES.join(', ')})`);
    if (s.smooth !== 'auto' && !(typeof s.smooth === 'number' && s.smooth >= 0 && Number.isFinite(s.smooth)))
      throw new SolverError(5, `solve: smooth must be 'auto' or a number >= 0 (got ${s.smooth})`);
    if (!Number.isInteger(s.smoothSweeps) || s.smoothSweeps < 0) throw new SolverError(5, `solve: smoothSweeps must be a whole number >= 0 (got ${s.smoothSweeps})`);
    const raw = this.api.raw;
    this.check(
      raw._gl_session_set_solve_options(this.ptr, method, s.realign, s.smooth === 'auto' ? -1 : s.smooth, s.sparsity, mode, s.zoneMaxScale, s.zoneMaxDegrees, s.zoneMaxShift, s.maxIterations),
    );
    this.check(raw._gl_session_set_reference_options(this.ptr, s.epsilon, s.gamma, s.referenceMaxIterations, s.referenceMonotone ? 1 : 0));
    this.check(raw._gl_session_set_prior_options(this.ptr, s.minVisibility));
    if (!(s.depthWeight > 0 && s.depthWeight <= 1)) throw new SolverError(5, `solve: depthWeight must be in (0, 1] (got ${s.depthWeight})`);
    if (this.frames > 0) this.check(raw._gl_session_set_camera(this.ptr, this.camera ? 1 : 0, s.depthWeight));
    if (typeof s.robust !== 'boolean') throw new SolverError(5, `solve: robust must be true or false (got ${String(s.robust)})`);
    this.check(raw._gl_session_set_robust(this.ptr, s.robust ? 1 : 0));
    const temporal = TEMPORAL_MODELS.indexOf(s.temporal);
    if (temporal < 0) throw new SolverError(5, `solve: unknown temporal model "${s.temporal}" (expected ${TEMPORAL_MODELS.join(' or ')})`);
    this.check(raw._gl_session_set_temporal(this.ptr, temporal));
    return s;
  }

  /**
   * The actor's identity offset (after estimateNeutral('actor') and setSolveSettings): solves a sample of the take in
   * rounds; solve the take afterwards. neutralFrames: [first, last] frames the user marked neutral, or null. The
   * tuning values left out keep the core's defaults (wasm/src/core/identity.h).
   */
  estimateIdentity(mode: IdentityMode, neutralFrames: [number, number] | null = null, tuning: { rounds?: number; sampleFrames?: number; quantile?: number; smoothWidth?: number } = {}): IdentityReport {
    const index = IDENTITY_MODES.includes(mode) ? REPORTED_IDENTITY_MODES.indexOf(mode) : -1;
    if (index < 0) throw new SolverError(5, `identity: unknown mode "${mode}" (expected ${IDENTITY_MODES.join(', ')})`);
    const [first, last] = neutralFrames ?? [-1, -1];
    const out = this.readDoubles(12, (ptr) =>
      this.api.raw._gl_session_estimate_identity(this.ptr, index, tuning.rounds ?? -1, tuning.sampleFrames ?? -1, tuning.quantile ?? -1, tuning.smoothWidth ?? -1, first, last, ptr),
    );
    const runs = this.readDoubles(2 * this.zoneNames.length, (ptr) => this.api.raw._gl_session_identity_rest_frames(this.ptr, this.zoneNames.length, ptr));
    const restFrames = this.zoneNames.map((zone, z) => ({ zone, first: runs[2 * z], last: runs[2 * z + 1] })).filter((f) => f.first >= 0);
    return { mode: REPORTED_IDENTITY_MODES[out[0]], sampleFrames: out[1], rounds: out[2], offsetRms: out[3], energyStart: out[4], energyEnd: out[5], noise: out[6], priorScale: out[7], smoothness: out[8], jitter: out[9], mismatch: out[10], minVisibility: out[11], restFrames };
  }

  /** The smoothness the fast solve uses now: the setting, or with 'auto' the one the identity estimate chose. */
  smoothness(): number {
    return this.api.raw._gl_session_smoothness(this.ptr);
  }

  /**
   * A re-solve of a frame from its own solution (the smoothing sweeps, the live stream's anchored solve) starts from
   * that solution's pose and robust weights: true, the default. false: the path before (the frame before's pose,
   * weights 1), which `glissoir bench` measures beside it (core/session.h SolveOptions::warm_resolve). Kept over
   * setSolveSettings.
   */
  setWarmResolve(on: boolean): void {
    this.check(this.api.raw._gl_session_set_warm_resolve(this.ptr, on ? 1 : 0));
  }

  /** The residual norm per point beyond which the fast solve down-weights a point now (rig units; 0: off). */
  robustScale(): number {
    return this.api.raw._gl_session_robust_scale(this.ptr);
  }

  /** Per frame, the points the fast solve rejected (robust weight under 0.5; 0 where unsolved). */
  rejectedPoints(): Int32Array {
    const raw = this.api.raw;
    const ptr = raw._malloc(Math.max(4, 4 * this.frames));
    try {
      this.check(raw._gl_session_rejected_points(this.ptr, ptr));
      return raw.HEAP32.slice(ptr / 4, ptr / 4 + this.frames);
    } finally {
      raw._free(ptr);
    }
  }

  /** The identity offset now, 3K in rig units (zeros before any estimate). */
  identityOffset(): Float64Array {
    return this.readDoubles(3 * this.points, (ptr) => this.api.raw._gl_session_identity_offset(this.ptr, ptr));
  }

  /** Per slider, how well the map sees it, with the threshold under which a slider is regularised toward rest. */
  sliderVisibility(): SliderVisibility {
    const n = this.sliders;
    const out = this.readDoubles(3 * n + 1, (ptr) => this.api.raw._gl_session_slider_visibility(this.ptr, ptr));
    const visibility = out.slice(0, n);
    const peak = out.slice(n + 1, 2 * n + 1);
    const threshold = out[n];
    const unseen: number[] = [];
    for (let j = 0; j < n; j++) if (out[2 * n + 1 + j] === 1) unseen.push(j);
    return { visibility, peak, threshold, unseen };
  }

  /** Fast method on frames [first, first + count). */
  solveRange(first: number, count: number): void {
    this.check(this.api.raw._gl_session_solve_range(this.ptr, first, count));
  }

  /** Two-sided smoothing of frames [first, first + count) after they are solved (no-op without smoothing);
   * `relaxation` over-relaxes each frame's move (1 = plain Gauss-Seidel; core/session.h). */
  smoothSweep(first: number, count: number, backward: boolean, relaxation = 1): void {
    this.check(this.api.raw._gl_session_smooth_sweep(this.ptr, first, count, backward ? 1 : 0, relaxation));
  }

  /** The directional model's step after the whole take's first pass, before the sweeps (no-op otherwise). */
  smoothTake(): void {
    this.check(this.api.raw._gl_session_smooth_take(this.ptr));
  }

  /** The directional model the last solve fitted. */
  temporalModel(): TemporalModelSummary {
    const out = this.readDoubles(5, (ptr) => this.api.raw._gl_session_temporal_model(this.ptr, ptr));
    return { applied: out[0] === 1, directions: out[1], reachMin: out[2], reachMedian: out[3], reachMax: out[4] };
  }

  /** Neutral refinement after a fast solve of every frame (beyond the thesis); solve again afterwards. Returns the
   * RMS move of the neutral in rig units. */
  refineNeutral(): number {
    return this.readDoubles(1, (ptr) => this.api.raw._gl_session_refine_neutral(this.ptr, ptr))[0];
  }

  referenceBegin(first: number, count: number): void {
    this.check(this.api.raw._gl_session_reference_begin(this.ptr, first, count));
  }

  /** Up to n iterations of Algorithm 2; true once it has stopped. */
  referenceIterate(n: number): boolean {
    const raw = this.api.raw;
    const done = this.readDoubles(1, (ptr) => {
      const code = raw._gl_session_reference_iterate(this.ptr, n, ptr);
      // The flag is an int: widen it into the double slot we read back.
      raw.HEAPF64[ptr / 8] = raw.HEAP32[ptr / 4];
      return code;
    });
    return done[0] !== 0;
  }

  /**
   * Automatic curves, slider-major (slider j, frame t at [j * P + t]) or, with order 'frame-major', frame t, slider j
   * at [t * N + j]: the timeline's order, copied without a transposition.
   */
  curves(order: CurveOrder = 'slider-major'): Float64Array {
    return this.readDoubles(this.sliders * this.frames, (ptr) => this.api.raw._gl_session_curves(this.ptr, ptr, order === 'frame-major' ? 1 : 0));
  }

  /**
   * Per frame, the actor's head rotation relative to the neutral as a unit quaternion x, y, z, w in rig space (the
   * inverse of the whole-face alignment the fast solve found): 4 values per frame, frame-major. Identity where a
   * frame has no pose (held, or solved without whole-face realignment).
   */
  headRotations(): Float64Array {
    return this.readDoubles(4 * this.frames, (ptr) => this.api.raw._gl_session_head_rotations(this.ptr, ptr));
  }

  /** Curves with the corrections blended in (in `order`, as curves()) and the blend mask (P). */
  blendedCurves(order: CurveOrder = 'slider-major'): { values: Float64Array; mask: Float64Array } {
    const raw = this.api.raw;
    const n = this.sliders * this.frames;
    const ptr = raw._malloc((n + this.frames) * 8);
    try {
      this.check(raw._gl_session_blended_curves(this.ptr, ptr, ptr + n * 8, order === 'frame-major' ? 1 : 0));
      return { values: raw.HEAPF64.slice(ptr / 8, ptr / 8 + n), mask: raw.HEAPF64.slice(ptr / 8 + n, ptr / 8 + n + this.frames) };
    } finally {
      raw._free(ptr);
    }
  }

  /** Per-frame energies: fixed target, realigned target. */
  frameEnergies(): { fixed: Float64Array; realigned: Float64Array } {
    const e = this.readDoubles(2 * this.frames, (ptr) => this.api.raw._gl_session_frame_energies(this.ptr, ptr));
    return { fixed: e.slice(0, this.frames), realigned: e.slice(this.frames) };
  }

  summary(): SolveSummary {
    const s = this.readDoubles(6, (ptr) => this.api.raw._gl_session_summary(this.ptr, ptr));
    return { energyFixed: s[0], energyRealigned: s[1], framesSolved: s[2], heldFrames: s[3], iterations: s[4], energyEvaluations: s[5] };
  }

  /** Target points of a frame (eq. 3.17), 3K, NaN where missing. */
  targets(frame: number): Float64Array {
    return this.readDoubles(3 * this.points, (ptr) => this.api.raw._gl_session_targets(this.ptr, frame, ptr));
  }

  /** f(S) of eq. 3.5: the linearised rig's points for slider values. */
  evaluate(sliders: Float64Array): Float64Array {
    return this.withHeap([sliders], (p) => this.readDoubles(3 * this.points, (ptr) => this.api.raw._gl_session_evaluate(this.ptr, p[0], ptr)));
  }

  warnings(): string[] {
    return this.api.raw
      .UTF8ToString(this.api.raw._gl_session_warnings(this.ptr))
      .split('\n')
      .filter((l) => l.length > 0);
  }

  setCorrectionOptions(threshold: number, widthFrames: number, radiusScale: number): void {
    this.check(this.api.raw._gl_session_set_correction_options(this.ptr, threshold, widthFrames, radiusScale));
  }

  setCorrectionMode(mode: CorrectionMode): void {
    const code = CORRECTION_MODES.indexOf(mode);
    if (code < 0) throw new SolverError(5, `corrections: mode must be ${CORRECTION_MODES.join(' or ')}, got ${String(mode)}`);
    this.check(this.api.raw._gl_session_set_correction_mode(this.ptr, code));
  }

  setCorrection(frame: number, values: Float64Array): void {
    if (values.length !== this.sliders) throw new SolverError(5, `corrections: frame ${frame}: ${values.length} values for ${this.sliders} sliders`);
    this.withHeap([values], (p) => this.check(this.api.raw._gl_session_set_correction(this.ptr, frame, p[0])));
  }

  removeCorrection(frame: number): void {
    this.check(this.api.raw._gl_session_remove_correction(this.ptr, frame));
  }

  clearCorrections(): void {
    this.check(this.api.raw._gl_session_clear_corrections(this.ptr));
  }

  /** Per key, in the order set, its frame and the frames it reaches as blended (phi_k >= threshold), as runs. */
  correctionInfluence(): { frame: number; runs: [number, number][] }[] {
    const raw = this.api.raw;
    const ptr = raw._malloc(8 + this.frames);
    try {
      return Array.from({ length: this.correctionCount() }, (_, index) => {
        this.check(raw._gl_session_correction_reach(this.ptr, index, ptr, ptr + 8));
        return { frame: raw.HEAP32[ptr / 4], runs: reachRuns(raw.HEAPU8.subarray(ptr + 8, ptr + 8 + this.frames)) };
      });
    } finally {
      raw._free(ptr);
    }
  }

  correctionCount(): number {
    return this.api.raw._gl_session_correction_count(this.ptr);
  }

  /** A checksum of the keys' frames and values (core/corrections.h): equal for equal keys, in any order set. */
  correctionChecksum(): number {
    return this.api.raw._gl_session_correction_checksum(this.ptr);
  }

  /** Keys that teach, after a fast solve of the whole take (core/session.h teach); priorWeight < 0: the core's. */
  teach(mode: TeachMode, priorWeight = -1): TeachReport {
    const code = TEACH_MODES.indexOf(mode);
    if (code < 0) throw new SolverError(5, `teach: mode must be ${TEACH_MODES.join(', ')}, got ${String(mode)}`);
    const out = this.readDoubles(5, (ptr) => this.api.raw._gl_session_teach(this.ptr, code, priorWeight, ptr));
    return { keys: out[0], offsetChange: out[1], keyFitBefore: out[2], keyFitAfter: out[3], resolve: out[4] === 1 };
  }

  /** The reach method's settings for the teach calls after (core/teach.h): frames either side of a key whose
   * residuals it averages, and the share of the edit by which the actor's expression may differ from the rig's. */
  setTeachReach(neighbours: number, expressionShare: number): void {
    this.check(this.api.raw._gl_session_set_teach_reach(this.ptr, neighbours, expressionShare));
  }

  /** Per frame the RMS distance per point between the rigidly aligned target and the model at the automatic or the
   * blended curves (rig units; NaN under 3 points): what the error strip shows. */
  fitResiduals(blended: boolean): Float64Array {
    return this.readDoubles(this.frames, (ptr) => this.api.raw._gl_session_fit_residuals(this.ptr, blended ? 1 : 0, ptr));
  }

  /** After teach: frames [first, first + count) solved again, each from its own current sliders. */
  resolveRange(first: number, count: number): void {
    this.check(this.api.raw._gl_session_resolve_range(this.ptr, first, count));
  }

  /**
   * The part of the take the next re-solve steps work on (core/session.h set_resolve_part): parts re-solved by
   * separate sessions give, bit for bit, what one session gives part by part. count 0: no part.
   */
  setResolvePart(first: number, count: number): void {
    this.check(this.api.raw._gl_session_set_resolve_part(this.ptr, first, count));
  }

  /** Doubles per frame of frameState: the sliders, 12 pose values, 2 energies, the rejected points. */
  get frameStateSize(): number {
    return this.api.raw._gl_session_frame_state_size(this.ptr);
  }

  /** Frames [first, first + count): sliders, whole-face pose and energies, frameStateSize doubles per frame. */
  frameState(first: number, count: number): Float64Array {
    return this.readDoubles(count * this.frameStateSize, (ptr) => this.api.raw._gl_session_frame_state(this.ptr, first, count, ptr));
  }

  /** After teach: a part another session re-solved, from its frameState, and the iterations it spent. */
  setFrameState(first: number, count: number, state: Float64Array, iterations: number): void {
    if (state.length !== count * this.frameStateSize)
      throw new SolverError(5, `frame state: ${state.length} values for ${count} frames (expected ${count * this.frameStateSize})`);
    this.withHeap([state], (p) => this.check(this.api.raw._gl_session_set_frame_state(this.ptr, first, count, p[0], iterations)));
  }
}
