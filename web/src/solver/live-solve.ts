// The live solve (issue 29, docs/tracking.md "Live"): one camera frame in, sliders out, causally, with the offline
// solve's defaults (SOLVE_DEFAULTS: the actor neutral, identity 'auto', robust points, the directional temporal
// model, here as its forward filter: core/temporal.h T10-T11). The session is set up on the frames the actor gave
// first (the capture): their identity is the one the stream starts with, re-estimated on the stream's own frames as
// they come (the rolling identity), and "Capture neutral" marks them as the actor's neutral, as "Neutral here" marks
// frames offline (then that identity is kept). Platform-free: the worker, the benchmark and the tests
// run the same steps.
import type { RigSpace } from '../domain/rig-space';
import { DEFAULT_NEUTRAL, SOLVE_DEFAULTS, type IdentityReport, type SolverSession, type StreamFrameResult } from './glissoir-api';
import { prepareIdentity, setUpSession } from './solve-take';

/** The points the live solve takes: the map's bound points in solver order (retarget-input.ts) and their zones. */
export interface LivePoints {
  pointCount: number;
  /** The capture, frame-major 3K x P (NaN = missing), in the performance's space (metres, a camera's). */
  positions: Float32Array;
  frameCount: number;
  pointZone: Int32Array;
  zoneNames: string[];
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

/**
 * Sets the session up on the capture and starts the stream. neutral: the actor held a neutral face over the whole
 * capture (its frames are the identity's "Neutral here").
 */
export function beginLiveSolve(session: SolverSession, space: RigSpace, points: LivePoints, neutral: boolean, identityMode: LiveIdentity = DEFAULT_LIVE_IDENTITY): LiveBeginResult {
  if (points.frameCount < LIVE_MIN_CAPTURE_FRAMES)
    throw new Error(`live: the capture has ${points.frameCount} frame(s) with a face; it needs at least ${LIVE_MIN_CAPTURE_FRAMES}`);
  const names = Array.from({ length: points.pointCount }, (_, i) => `p${i}`);
  const zoneWeights = Object.fromEntries(points.zoneNames.map((z, i) => [z, points.zoneWeights?.[i] ?? 1]));
  setUpSession(session, space, { names, vertices: [], positions: points.positions, frameCount: points.frameCount, camera: points.camera ?? true, pointZone: points.pointZone, zoneNames: points.zoneNames, notes: [] }, zoneWeights);
  session.estimateNeutral(DEFAULT_NEUTRAL);
  const settings = session.setSolveSettings({ ...SOLVE_DEFAULTS, neutralFrames: neutral ? [0, points.frameCount - 1] : null });
  const identity = prepareIdentity(session, DEFAULT_NEUTRAL, settings);
  session.streamBegin(identityMode === 'rolling');
  return { identity, smoothness: session.smoothness(), robustScale: session.robustScale(), unseen: session.sliderVisibility().unseen, neutral };
}

/** One frame through the stream. */
export function liveFrame(session: SolverSession, positions: Float32Array): StreamFrameResult {
  return session.streamFrame(positions);
}
