// The whole retargeting pipeline on one take, through a SolverSession: rig space, zones, performance, neutral
// (§3.3.1), solve (fast in chunks, or the thesis' reference), corrections. Platform-free: the CLI, the benchmark
// and the tests call it with a GlissoirApi they loaded; the worker runs the same steps chunk by chunk.
import { memoryRefusal } from './memory-estimate';
import type { RigSpace } from '../domain/rig-space';
import { DEFAULT_CORRECTION_MODE, DEFAULT_TEACH_MODE, type CorrectionMode, type TeachMode, type TeachReport, type GlissoirApi, type IdentityReport, type NeutralInfo, type NeutralMethod, type SolveSettings, type SolveSummary, type SolverSession, type TemporalModelSummary } from './glissoir-api';
import { fastSolveSteps, resolveTake, runFastSolveStep } from './fast-solve-steps';
import { solveZoneWeights, type RetargetPoints } from './retarget-input';

export interface SolveTakeOptions {
  neutral: NeutralMethod;
  settings: Partial<SolveSettings>;
  /** Energy weight per zone name (default 1), e.g. { jaw: 2 }. */
  zoneWeights?: Record<string, number>;
  /** Fast method: frames per solve_range / smooth_sweep call (progress granularity). */
  chunkFrames?: number;
  /** Reference method: solve only the first N frames (it is slow); default all. */
  referenceFrames?: number;
  corrections?: { frame: number; values: Float64Array }[];
  /** How the corrections reach similar frames (default DEFAULT_CORRECTION_MODE, as the app and the CLI). */
  correctionMode?: CorrectionMode;
  /** The blend's reach (the app's correction settings, e.g. from a bundle's project); default the core's own. */
  correctionOptions?: { threshold: number; widthFrames: number; radiusScale: number };
  /** Fast method: whether and how the keys teach the solve, which is then re-solved (default DEFAULT_TEACH_MODE). */
  teach?: TeachMode;
  /** Fast method: rounds of neutral refinement, each followed by a new solve (beyond the thesis; default 0). */
  refineNeutral?: number;
  onProgress?: (done: number, total: number) => void;
}

export interface SolveTakeResult {
  /** Slider-major curves (slider j, frame t at [j * P + t]), corrections blended in when there are any. */
  curves: Float64Array;
  automatic: Float64Array;
  /** Per frame the actor's head rotation relative to the neutral, quaternion x, y, z, w in rig space (4 per frame). */
  head: Float64Array;
  frameCount: number;
  neutral: NeutralInfo;
  summary: SolveSummary;
  settings: SolveSettings;
  /** The temporal smoothness solved with (settings.smooth, or what 'auto' chose). */
  smoothness: number;
  /** Seconds spent in the solve itself (not the neutral). */
  solveSeconds: number;
  neutralSeconds: number;
  warnings: string[];
  /** With the 'actor' neutral: what the identity estimation did. */
  identity: IdentityReport | null;
  /** Sliders the map barely sees (regularised toward rest), by name. */
  unseenSliders: string[];
  /** The take's points are a camera's: their depth was weighed by settings.depthWeight. */
  camera: boolean;
  /** With keys on a fast solve: what they taught (null when they did not teach). `automatic` is then the taught solve. */
  teach: TeachReport | null;
  /** Seconds the teaching and the re-solve took. */
  teachSeconds: number;
  /** Robust points (core/fast_solver.h): the residual norm per point beyond which a point was down-weighted (rig
   * units; 0: off), and per frame the points rejected (robust weight under 0.5). */
  robustScale: number;
  rejectedPoints: Int32Array;
  /** The directional temporal model the solve fitted (core/temporal.h; applied false with the global one). */
  temporalModel: TemporalModelSummary;
}

/**
 * With the 'actor' neutral, the actor's identity offset is estimated after the solve settings and before the solve
 * (core/identity.h); the thesis' neutrals carry the actor's face in their Neutral_track and need nothing more.
 * Shared by solveTake and the worker, so the app and the CLI run the same steps.
 */
export function prepareIdentity(session: SolverSession, neutral: NeutralMethod, settings: SolveSettings): IdentityReport | null {
  if (neutral !== 'actor') return null;
  return session.estimateIdentity(settings.identity, settings.neutralFrames);
}

export function unseenSliderNames(session: SolverSession, space: RigSpace): string[] {
  return session.sliderVisibility().unseen.map((j) => space.sliderNames[j]);
}

/** zoneWeights: the solve settings' (overriding the map's, solveZoneWeights). */
export function setUpSession(session: SolverSession, space: RigSpace, points: RetargetPoints, zoneWeights: Record<string, number> = {}): void {
  session.setRigSpace(space);
  session.setZones(points.pointZone, points.zoneNames, solveZoneWeights(points, zoneWeights));
  session.setPerformance(points.names.length, points.frameCount, points.positions, points.camera);
}

export function solveTake(api: GlissoirApi, space: RigSpace, points: RetargetPoints, options: SolveTakeOptions): SolveTakeResult {
  // The app's check before it sends a take (solve-controller solveReadiness), for the same module under Node.
  const tooLarge = memoryRefusal(points.frameCount, points.names.length, space.sliderNames.length);
  if (tooLarge) throw new Error(tooLarge);
  const session = api.createSession();
  try {
    setUpSession(session, space, points, options.zoneWeights);
    const t0 = performance.now();
    const neutral = session.estimateNeutral(options.neutral);
    const settings = session.setSolveSettings(options.settings);
    const identity = prepareIdentity(session, options.neutral, settings);
    const t1b = performance.now();
    const frames = points.frameCount;
    if (settings.method === 'fast') {
      const steps = fastSolveSteps(frames, options.chunkFrames ?? 500, session.smoothness(), settings.smoothSweeps);
      const rounds = Math.max(0, Math.floor(options.refineNeutral ?? 0));
      // Progress in frames solved over every pass and round, as the worker reports it.
      const total = (rounds + 1) * steps.reduce((sum, step) => sum + step.count, 0);
      let done = 0;
      for (let round = 0; round <= rounds; round++) {
        if (round > 0) session.refineNeutral();
        for (const step of steps) {
          runFastSolveStep(session, step);
          done += step.count;
          options.onProgress?.(done, total);
        }
      }
    } else {
      const count = Math.min(frames, options.referenceFrames ?? frames);
      session.referenceBegin(0, count);
      let iterations = 0;
      while (!session.referenceIterate(10)) {
        iterations += 10;
        options.onProgress?.(iterations, settings.referenceMaxIterations);
      }
    }
    const t2 = performance.now();
    // The shared default (the app's and the CLI's), never the core's own.
    session.setCorrectionMode(options.correctionMode ?? DEFAULT_CORRECTION_MODE);
    const o = options.correctionOptions;
    if (o) session.setCorrectionOptions(o.threshold, o.widthFrames, o.radiusScale);
    for (const c of options.corrections ?? []) session.setCorrection(c.frame, c.values);
    // Keys that teach (core/teach.h): the actor's offset from the keys, then the take re-solved with it.
    const teachMode = options.teach ?? DEFAULT_TEACH_MODE;
    let teach: TeachReport | null = null;
    const t3 = performance.now();
    if (settings.method === 'fast' && teachMode !== 'off' && session.correctionCount() > 0) {
      teach = session.teach(teachMode);
      if (teach.resolve) resolveTake(session, options.chunkFrames ?? 500, settings.smoothSweeps);
    }
    const teachSeconds = (performance.now() - t3) / 1000;
    const automatic = session.curves();
    const curves = session.correctionCount() > 0 ? session.blendedCurves().values : automatic;
    return {
      curves,
      automatic,
      head: session.headRotations(),
      frameCount: frames,
      neutral: identity ? session.neutral(options.neutral) : neutral,
      summary: session.summary(),
      settings,
      smoothness: session.smoothness(),
      solveSeconds: (t2 - t1b) / 1000,
      neutralSeconds: (t1b - t0) / 1000,
      warnings: session.warnings(),
      identity,
      unseenSliders: unseenSliderNames(session, space),
      camera: points.camera,
      teach,
      teachSeconds,
      robustScale: session.robustScale(),
      rejectedPoints: session.rejectedPoints(),
      temporalModel: session.temporalModel(),
    };
  } finally {
    session.dispose();
  }
}
