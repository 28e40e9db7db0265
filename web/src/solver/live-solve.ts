// The live solve (issue 29, docs/tracking.md "Live"): one camera frame in, sliders out, causally, with the offline
// solve's defaults (SOLVE_DEFAULTS: the actor neutral, identity 'auto', robust points, the directional temporal
// model, here as its forward filter: core/temporal.h T10-T11). The session is set up on the frames the actor gave
// first (the capture): their identity is the one the stream starts with, re-estimated on the stream's own frames as
// they come (the rolling identity), and "Capture neutral" marks them as the actor's neutral, as "Neutral here" marks
// frames offline (then that identity is kept). Each re-estimate of the rolling identity runs off the frame path
// (LiveStream): the frame that triggers it only requests it, an estimator (a second session begun on the same
// capture, in another thread: the worker's live helper, solver.worker.ts, or a Node worker thread,
// live-estimator-node.ts) estimates it, and the stream blends it in from the first frame after it came back, so no
// frame waits for it. Platform-free: the worker, the benchmark and the tests run the same steps.
import type { RigSpace } from '../domain/rig-space';
import { DEFAULT_NEUTRAL, SOLVE_DEFAULTS, type IdentityReport, type SolverSession, type StreamFrameResult, type StreamIdentity } from './glissoir-api';
import { prepareIdentity, setUpSession } from './solve-take';
import { solveZoneWeights } from './retarget-input';

/** The points the live solve takes: the map's bound points in solver order (retarget-input.ts) and their zones. */
export interface LivePoints {
  pointCount: number;
  /** The capture, frame-major 3K x P (NaN = missing), in the performance's space (metres, a camera's). */
  positions: Float32Array;
  frameCount: number;
  pointZone: Int32Array;
  zoneNames: string[];
  /** Each zone's weight: the map's (RetargetPoints.zoneWeights; live mode solves with the defaults and the map's
   *  weights, as an offline solve with the default settings does); absent: 1. */
  zoneWeights?: Float64Array;
  /** The points are a camera's (a face tracker's: the depth weighed, RetargetPoints.camera); default true. */
  camera?: boolean;
}

export interface LiveBeginResult {
  identity: IdentityReport | null;
  /** The automatic smoothness and the robust scale the stream solves with (from the capture's tracking noise). */
  smoothness: number;
  robustScale: number;
  /** Sliders the map barely sees (held near rest), by index. */
  unseen: number[];
  /** Whether the capture was taken as the actor's neutral. */
  neutral: boolean;
}

/** Frames the capture needs at least: the identity's noise is a frame-to-frame change (core/identity.h). */
export const LIVE_MIN_CAPTURE_FRAMES = 5;

/** How the live identity is kept (core/session.h stream_begin): re-estimated on the stream's own frames as they come
 * ('rolling', the default), or the capture's throughout ('capture', the first frames' identity). A captured neutral
 * is the identity either way. */
export type LiveIdentity = 'rolling' | 'capture';
export const DEFAULT_LIVE_IDENTITY: LiveIdentity = 'rolling';

/** Where the rolling identity's re-estimates run: off the frame path (the default: requested by the frame, estimated
 * by a LiveIdentityEstimator and handed back) or inside the frame that triggers it (the method before: that frame
 * waits for the estimate, 2-3 s for 468 points on this loaded machine). */
export type LiveReestimate = 'offPath' | 'inline';
export const DEFAULT_LIVE_REESTIMATE: LiveReestimate = 'offPath';

/** A re-estimate's sample (core/session.h stream_identity_request): frame-major 3K x frames, NaN = missing. */
export interface LiveIdentitySample {
  positions: Float64Array;
  frameCount: number;
}

/** Runs a re-estimate off the frame path: on a session of its own begun on the same capture (beginLiveSolve with the
 * same points and neutral, so its estimate is the stream's own, core/session.h stream_estimate_identity), in
 * another thread. The estimate: the offset (3K), then each neutral transform's scale. */
export interface LiveIdentityEstimator {
  estimate(sample: LiveIdentitySample): Promise<Float64Array>;
  /** The stream ended: the estimator's session may go. */
  end?(): void;
}

/** A re-estimate from its request to its hand-back, for the figures and the tests. */
export interface LiveReestimateRecord {
  /** The stream's frame (counted from the first after the capture) that requested it, and the frame before which it
   * was applied (null: still pending). */
  requestedAt: number;
  appliedAt: number | null;
  /** Milliseconds from the request to the estimate's return. */
  milliseconds: number | null;
}

/**
 * The stream off the frame path: each frame solved at once (Session::stream_frame), a re-estimate it requests sent
 * to the estimator, and the estimate applied before the first frame after it returned (blended in from there, as an
 * estimate made inside a frame is from the next). With no estimator, the estimate runs here between frames
 * (estimatePending): after the frame that requested it was answered, so that frame does not wait, the next does.
 */
export class LiveStream {
  private frames = 0;
  private ready: Float64Array | null = null;
  private inFlight: Promise<void> | null = null;
  private local: LiveIdentitySample | null = null;
  readonly reestimates: LiveReestimateRecord[] = [];

  constructor(
    readonly session: SolverSession,
    private readonly estimator: LiveIdentityEstimator | null,
  ) {}

  /** A re-estimate requested and not yet applied. */
  get pending(): boolean {
    return this.inFlight !== null || this.ready !== null || this.local !== null;
  }

  /** Resolves when the re-estimate in flight (if any) has come back (it is applied at the next frame). */
  async settled(): Promise<void> {
    await this.inFlight;
  }

  frame(positions: Float32Array): StreamFrameResult {
    if (this.ready) {
      this.session.streamApplyIdentity(this.ready);
      this.ready = null;
      this.reestimates[this.reestimates.length - 1].appliedAt = this.frames;
    }
    const result = this.session.streamFrame(positions);
    if (result.identityRequested) {
      const sample = this.session.streamIdentityRequest();
      if (sample) this.request(sample);
    }
    this.frames++;
    return result;
  }

  /** The stream ended (its session is the caller's to dispose). */
  end(): void {
    this.estimator?.end?.();
  }

  /** With no estimator: the pending re-estimate run on the stream's own session, between frames (the caller runs it
   * once the frame was answered); false when none is pending. */
  estimatePending(): boolean {
    const sample = this.local;
    if (!sample) return false;
    this.local = null;
    const since = performance.now();
    this.ready = this.session.streamEstimateIdentity(sample);
    this.reestimates[this.reestimates.length - 1].milliseconds = performance.now() - since;
    return true;
  }

  private request(sample: LiveIdentitySample): void {
    const record: LiveReestimateRecord = { requestedAt: this.frames, appliedAt: null, milliseconds: null };
    this.reestimates.push(record);
    if (!this.estimator) {
      this.local = sample;
      return;
    }
    const since = performance.now();
    this.inFlight = this.estimator.estimate(sample).then(
      (estimate) => {
        record.milliseconds = performance.now() - since;
        this.ready = estimate;
        this.inFlight = null;
      },
      (error: unknown) => {
        // The estimator failed (its worker could not start): estimated here between frames instead.
        console.warn(`live: the identity estimator failed (${String(error)}); estimating between frames`);
        this.inFlight = null;
        this.local = sample;
      },
    );
  }
}

/**
 * Sets the session up on the capture and starts the stream. neutral: the actor held a neutral face over the whole
 * capture (its frames are the identity's "Neutral here").
 */
export function beginLiveSolve(
  session: SolverSession,
  space: RigSpace,
  points: LivePoints,
  neutral: boolean,
  identityMode: LiveIdentity = DEFAULT_LIVE_IDENTITY,
  reestimate: LiveReestimate = DEFAULT_LIVE_REESTIMATE,
): LiveBeginResult {
  if (points.frameCount < LIVE_MIN_CAPTURE_FRAMES)
    throw new Error(`live: the capture has ${points.frameCount} frame(s) with a face; it needs at least ${LIVE_MIN_CAPTURE_FRAMES}`);
  const names = Array.from({ length: points.pointCount }, (_, i) => `p${i}`);
  const zoneWeights = solveZoneWeights(points);
  setUpSession(session, space, { names, vertices: [], positions: points.positions, frameCount: points.frameCount, camera: points.camera ?? true, pointZone: points.pointZone, zoneNames: points.zoneNames, zoneWeights, notes: [] });
  session.estimateNeutral(DEFAULT_NEUTRAL);
  const settings = session.setSolveSettings({ ...SOLVE_DEFAULTS, neutralFrames: neutral ? [0, points.frameCount - 1] : null });
  const identity = prepareIdentity(session, DEFAULT_NEUTRAL, settings);
  const stream: StreamIdentity = identityMode === 'capture' ? 'capture' : reestimate === 'inline' ? 'inline' : 'offPath';
  session.streamBegin(stream);
  return { identity, smoothness: session.smoothness(), robustScale: session.robustScale(), unseen: session.sliderVisibility().unseen, neutral };
}

/** One frame through a stream begun with the capture's identity or re-estimating inline (no request to hand off). */
export function liveFrame(session: SolverSession, positions: Float32Array): StreamFrameResult {
  return session.streamFrame(positions);
}

/** An estimator on a session in this thread (tests: the hand-back's identity against the inline estimate's): each
 * estimate resolves at once, so it is applied at the next frame as an inline one is. */
export function sameThreadEstimator(estimatorSession: SolverSession): LiveIdentityEstimator {
  return { estimate: (sample) => Promise.resolve(estimatorSession.streamEstimateIdentity(sample)) };
}
