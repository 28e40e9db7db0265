// What the solver worker does, as plain logic over a GlissoirApi: importable and tested in Node, while
// solver.worker.ts is only the message shell around it. One session per service.
import { SOLVE_DEFAULTS, type GlissoirApi, type NeutralInfo, type NeutralMethod, type SolveSettings, type SolverSession } from './glissoir-api';
import { prepareIdentity } from './solve-take';
import { beginLiveSolve, LiveStream, type LiveIdentityEstimator, type LivePoints } from './live-solve';
import type { RigSpace } from '../domain/rig-space';
import { fastSolveSteps, resolveParts, resolveSteps, runFastSolveStep, type FramePart } from './fast-solve-steps';
import type { CurvesPayload, SolverRequests, SolverRequestType, TeachPartResponse, TeachResponse } from './protocol';

/** What a running request may use: progress reports, a cancel flag, and a pause that lets messages in. */
export interface RequestContext {
  onProgress: (done: number, total: number, framesPerSecond: number) => void;
  isCancelled: () => boolean;
  /** Resolves after pending messages (cancel) have been delivered. */
  yieldToMessages: () => Promise<void>;
}

type Handlers = {
  [T in SolverRequestType]: (
    payload: SolverRequests[T]['request'],
    context: RequestContext,
  ) => SolverRequests[T]['response'] | Promise<SolverRequests[T]['response']>;
};

const NO_CONTEXT: RequestContext = { onProgress: () => {}, isCancelled: () => false, yieldToMessages: async () => {} };

/**
 * A second session that has been given every request this one has (resolve-helper.ts: the helper worker) and so
 * holds the same solve: it re-solves one part of the take after keys taught while this session re-solves the other.
 * null when it cannot answer (not started, behind, failed): the part is then re-solved here, with the same result.
 */
export interface ResolveHelper {
  teachPart(request: SolverRequests['teachPart']['request']): Promise<TeachPartResponse> | null;
  /** Still busy with a long request (a solve) the worker has finished, or not started: not asked for a part. */
  readonly behind: boolean;
  /** Started (at the first key, or by start()). */
  readonly started: boolean;
  start(): void;
  /** A newer edit cancelled the teach: the helper drops its part too. */
  cancelTeachPart(): void;
}

/** What says two sessions teach from the same solve: the base's energies (teach restores them) and the keys, their
 * frames and values. */
function teachFingerprint(s: SolverSession): number[] {
  const summary = s.summary();
  return [summary.energyFixed, summary.energyRealigned, summary.framesSolved, s.correctionCount(), s.correctionChecksum()];
}

/** The fewest milliseconds between two progress reports of a solve (the last is always sent). */
export const PROGRESS_INTERVAL_MS = 1000;

export class SolverService {
  private session: SolverSession | null = null;
  /** The method of the session's last neutral estimate (refineNeutral moves that neutral). */
  private neutralMethod: NeutralMethod | null = null;
  /** The settings of the session's last solve (teach re-solves with them). */
  private applied: SolveSettings | null = null;

  private helper: ResolveHelper | null = null;
  private helperEnabled = true;
  /** The live solve's own session (liveBegin), apart from the take's: live mode never touches the take's solve. */
  private live: { session: SolverSession; stream: LiveStream; frames: number } | null = null;
  /** Starts the live stream's identity estimator (the worker's live helper, solver.worker.ts): given the capture the
   * stream begins on; null (none, or in a helper itself) estimates between frames in this session. */
  private liveEstimator: ((space: RigSpace, points: LivePoints, neutral: boolean) => LiveIdentityEstimator | null) | null = null;

  /** progressIntervalMs: the fewest ms between two progress reports (PROGRESS_INTERVAL_MS; 0 in tests: every chunk). */
  constructor(
    private readonly api: GlissoirApi,
    private readonly progressIntervalMs = PROGRESS_INTERVAL_MS,
  ) {}

  /** The worker gives its helper here (solver.worker.ts); without one, every part is re-solved in this session. */
  attachHelper(helper: ResolveHelper | null): void {
    this.helper = helper;
  }

  /** The worker gives the live stream's estimator here (solver.worker.ts). */
  attachLiveEstimator(start: ((space: RigSpace, points: LivePoints, neutral: boolean) => LiveIdentityEstimator | null) | null): void {
    this.liveEstimator = start;
  }

  /**
   * Re-solves one part after teach, chunk by chunk with a pause for messages between chunks; false when a newer
   * edit cancelled it.
   */
  private async resolvePart(s: SolverSession, part: FramePart, chunkFrames: number, smoothSweeps: number, context: RequestContext): Promise<boolean> {
    s.setResolvePart(part.first, part.count);
    try {
      for (const step of resolveSteps(part, chunkFrames, s.smoothness(), smoothSweeps)) {
        runFastSolveStep(s, step);
        await context.yieldToMessages();
        if (context.isCancelled()) return false;
      }
      return true;
    } finally {
      s.setResolvePart(0, 0);
    }
  }

  private need(): SolverSession {
    if (!this.session) throw new Error('solver: open a rig space first');
    return this.session;
  }

  /** The blended curves; `since` is when the edit began, so blendMilliseconds covers the re-blend and the copy-out. */
  private curvesPayload(since = performance.now()): CurvesPayload {
    const s = this.need();
    const { values, mask } = s.blendedCurves('frame-major');
    const influence = s.correctionInfluence();
    const end = performance.now();
    return {
      curves: values,
      mask,
      corrections: s.correctionCount(),
      influence,
      blendMilliseconds: end - since,
      workerWindow: { startedAt: performance.timeOrigin + since, sentAt: performance.timeOrigin + end },
    };
  }

  private readonly handlers: Handlers = {
    hello: () => ({ version: this.api.version(), build: this.api.buildInfo() }),
    helperStatus: ({ enabled }) => {
      if (enabled !== undefined) this.helperEnabled = enabled;
      if (enabled) this.helper?.start();
      return { helper: this.helper?.started ?? false, enabled: this.helperEnabled, behind: this.helper?.behind ?? false };
    },
    fitSimilarity: ({ src, dst, allowScale }) => this.api.fitSimilarity(src, dst, allowScale),
    openRigSpace: ({ space }) => {
      this.session?.dispose();
      this.session = this.api.createSession();
      this.neutralMethod = null;
      this.applied = null;
      this.session.setRigSpace(space);
      return { sliders: this.session.sliderCount, points: this.session.pointCount };
    },
    loadPerformance: ({ pointCount, frameCount, positions, pointZone, zoneNames, zoneWeights, camera }) => {
      const s = this.need();
      s.setZones(pointZone, zoneNames, zoneWeights);
      s.setPerformance(pointCount, frameCount, positions, camera ?? false);
      return { frames: frameCount, warnings: s.warnings() };
    },
    estimateNeutral: ({ method }) => {
      this.neutralMethod = method;
      return this.need().estimateNeutral(method);
    },
    solve: async ({ settings, chunkFrames, referenceFrames, refineNeutral }, context) => {
      const s = this.need();
      const applied = s.setSolveSettings({ ...SOLVE_DEFAULTS, ...settings });
      this.applied = applied;
      const frames = s.frameCount;
      const t0 = performance.now();
      // The actor's identity (neutral 'actor'), the same step solveTake runs before the passes.
      const identity = prepareIdentity(s, this.neutralMethod ?? 'mean', applied);
      const identityDone = performance.now();
      // Progress at most every PROGRESS_INTERVAL_MS (and at the end), while the chunks stay small for a quick cancel:
      // each report repaints the solve panel, and every repaint is a frame the compositor draws — in software
      // (SwiftShader) about 60 ms of CPU in Chromium's GPU process (measured: 5.4 s over 87 reports), taken from this
      // worker on a two-core machine. A report per 250-frame chunk was 2,000 frames drawn over a 100,000-frame solve
      // (issue 31 item 11; the figures: e2e/app-solve.bench.ts).
      let progressReports = 0;
      let lastReport = -Infinity;
      const report = (done: number, total: number, rate: number) => {
        const now = performance.now();
        if (done < total && now - lastReport < this.progressIntervalMs) return;
        lastReport = now;
        progressReports++;
        context.onProgress(done, total, rate);
      };
      let cancelled = false;
      let refined: NeutralInfo | undefined;
      if (applied.method === 'fast') {
        // Progress counts frames solved over every pass (the causal pass, then each smoothing sweep), and over each
        // round of neutral refinement: the neutral moves by the solve's mean residual, and the take is solved again.
        const steps = fastSolveSteps(frames, chunkFrames ?? 250, s.smoothness(), applied.smoothSweeps);
        const rounds = Math.max(0, Math.floor(refineNeutral ?? 0));
        const total = (rounds + 1) * steps.reduce((sum, step) => sum + step.count, 0);
        let done = 0;
        solving: for (let round = 0; round <= rounds; round++) {
          if (round > 0) s.refineNeutral();
          for (const step of steps) {
            runFastSolveStep(s, step);
            done += step.count;
            report(done, total, done / ((performance.now() - t0) / 1000));
            await context.yieldToMessages();
            if (context.isCancelled() && done < total) {
              cancelled = true;
              break solving;
            }
          }
        }
        if ((rounds > 0 || identity) && this.neutralMethod) refined = s.neutral(this.neutralMethod);
      } else {
        const count = Math.min(frames, referenceFrames ?? frames);
        s.referenceBegin(0, count);
        const begun = performance.now();
        let iterations = 0;
        while (!s.referenceIterate(5)) {
          iterations += 5;
          // Iterations over the whole take (the reference method solves every frame together), and their rate.
          report(iterations, applied.referenceMaxIterations, iterations / Math.max(1e-9, (performance.now() - begun) / 1000));
          await context.yieldToMessages();
          if (context.isCancelled()) {
            cancelled = true;
            break;
          }
        }
      }
      const passesDone = performance.now();
      const response = {
        ...this.curvesPayload(),
        automatic: s.curves('frame-major'),
        head: s.headRotations(),
        energies: s.frameEnergies(),
        residuals: s.fitResiduals(true),
        rejected: s.rejectedPoints(),
        summary: s.summary(),
        settings: applied,
        smoothness: s.smoothness(),
        seconds: 0,
        cancelled,
        ...(refined ? { neutral: refined } : {}),
        identity,
        unseen: s.sliderVisibility().unseen,
        phases: { identityMs: identityDone - t0, passesMs: passesDone - identityDone, readoutMs: 0, progressReports },
      };
      const end = performance.now();
      response.phases.readoutMs = end - passesDone;
      response.seconds = (end - t0) / 1000;
      warmUpCorrections(s, response.automatic);
      return response;
    },
    teach: async ({ mode, chunkFrames }, context): Promise<TeachResponse> => {
      const s = this.need();
      const t0 = performance.now();
      if (!this.applied) throw new Error('teach: solve the take first');
      const settings = this.applied;
      const report = s.teach(mode);
      const taught = performance.now();
      let cancelled = false;
      let resolveMs = 0;
      let helperUsed = false;
      if (report.resolve) {
        // The take in its parts (fast-solve-steps.ts resolveParts): the helper re-solves the last while this session
        // re-solves the others, each part from the solve the keys teach from, so the curves are the same bit for
        // bit whether the helper answered or the part was re-solved here. Chunks small enough that a newer edit's
        // cancel is read within a few tens of milliseconds.
        const start = performance.now();
        const parts = resolveParts(s.frameCount);
        const chunk = chunkFrames ?? 250;
        const fingerprint = teachFingerprint(s);
        const remotePart = parts.length > 1 ? parts[parts.length - 1] : null;
        const remote = remotePart && this.helperEnabled ? (this.helper?.teachPart({ mode, part: remotePart, chunkFrames: chunk }) ?? null) : null;
        const local = remote ? parts.slice(0, -1) : parts;
        for (const part of local) {
          if (!(await this.resolvePart(s, part, chunk, settings.smoothSweeps, context))) {
            cancelled = true;
            break;
          }
        }
        if (remote && remotePart) {
          if (cancelled) this.helper?.cancelTeachPart();
          const answer = await remote.catch(() => null);
          if (!cancelled && context.isCancelled()) cancelled = true;
          const usable = answer && answer.resolved && !answer.cancelled && answer.fingerprint.every((v, i) => Object.is(v, fingerprint[i]));
          if (!cancelled && usable) s.setFrameState(remotePart.first, remotePart.count, answer.state, answer.iterations);
          else if (!cancelled && !(await this.resolvePart(s, remotePart, chunk, settings.smoothSweeps, context))) cancelled = true;
          helperUsed = !cancelled && !!usable;
        }
        resolveMs = performance.now() - start;
      }
      if (cancelled) {
        // A newer edit took over: its page drops this answer, so the curves, residuals and poses are not read out
        // (the residual strip alone is 30-300 ms of a 5,220-frame take), and the worker turns to that edit at once.
        const none = new Float64Array(0);
        return {
          curves: none, mask: none, corrections: s.correctionCount(), influence: [], blendMilliseconds: 0, automatic: none, head: none, residuals: none,
          rejected: new Int32Array(0), report, summary: s.summary(), seconds: (performance.now() - t0) / 1000,
          phases: { teachMs: taught - t0, resolveMs, blendMs: 0, residualsMs: 0 }, helperUsed, cancelled,
        };
      }
      const beforeBlend = performance.now();
      const payload = this.curvesPayload(t0);
      const automatic = s.curves('frame-major');
      const head = s.headRotations();
      const beforeResiduals = performance.now();
      const residuals = s.fitResiduals(true);
      const end = performance.now();
      return {
        ...payload,
        automatic,
        head,
        residuals,
        rejected: s.rejectedPoints(),
        report,
        summary: s.summary(),
        seconds: (end - t0) / 1000,
        phases: { teachMs: taught - t0, resolveMs, blendMs: beforeResiduals - beforeBlend, residualsMs: end - beforeResiduals },
        helperUsed,
        cancelled,
      };
    },
    teachPart: async ({ mode, part, chunkFrames }, context): Promise<TeachPartResponse> => {
      const s = this.need();
      if (!this.applied) throw new Error('teach: solve the take first');
      const report = s.teach(mode);
      const fingerprint = teachFingerprint(s);
      if (!report.resolve) return { fingerprint, resolved: false, cancelled: false, state: new Float64Array(0), iterations: 0 };
      const before = s.summary().iterations;
      const done = await this.resolvePart(s, part, chunkFrames, this.applied.smoothSweeps, context);
      return { fingerprint, resolved: true, cancelled: !done, state: done ? s.frameState(part.first, part.count) : new Float64Array(0), iterations: s.summary().iterations - before };
    },
    setCorrection: ({ frame, values }) => {
      const since = performance.now();
      this.need().setCorrection(frame, values);
      return this.curvesPayload(since);
    },
    removeCorrection: ({ frame }) => {
      const since = performance.now();
      this.need().removeCorrection(frame);
      return this.curvesPayload(since);
    },
    clearCorrections: () => {
      const since = performance.now();
      this.need().clearCorrections();
      return this.curvesPayload(since);
    },
    liveBegin: ({ space, points, neutral }) => {
      this.live?.stream.end();
      this.live?.session.dispose();
      this.live = null;
      const session = this.api.createSession();
      try {
        session.setRigSpace(space);
        const result = beginLiveSolve(session, space, points, neutral);
        // The estimator gets the same capture, begun the same way, before any frame can request an estimate.
        const estimator = result.neutral ? null : (this.liveEstimator?.(space, points, neutral) ?? null);
        this.live = { session, stream: new LiveStream(session, estimator), frames: 0 };
        return result;
      } catch (error) {
        session.dispose();
        throw error;
      }
    },
    liveFrame: ({ positions }) => {
      if (!this.live) throw new Error('live: the live solve has not begun (capture first)');
      const since = performance.now();
      const live = this.live;
      const result = live.stream.frame(positions);
      live.frames++;
      // Without an estimator the request is estimated here once this frame was answered (the next frame waits).
      if (live.stream.pending) setTimeout(() => this.live === live && live.stream.estimatePending(), 0);
      return { ...result, solveMilliseconds: performance.now() - since };
    },
    liveEstimate: ({ sample }) => {
      if (!this.live) throw new Error('live: the live solve has not begun (capture first)');
      const since = performance.now();
      const estimate = this.live.session.streamEstimateIdentity(sample);
      return { estimate, milliseconds: performance.now() - since };
    },
    liveEnd: () => {
      const frames = this.live?.frames ?? 0;
      this.live?.stream.end();
      this.live?.session.dispose();
      this.live = null;
      return { frames };
    },
    setCorrectionOptions: ({ mode, threshold, widthFrames, radiusScale }) => {
      const since = performance.now();
      this.need().setCorrectionMode(mode);
      this.need().setCorrectionOptions(threshold, widthFrames, radiusScale);
      return this.curvesPayload(since);
    },
  };

  async handle<T extends SolverRequestType>(
    type: T,
    payload: SolverRequests[T]['request'],
    context: RequestContext = NO_CONTEXT,
  ): Promise<SolverRequests[T]['response']> {
    const handler = this.handlers[type] as
      | ((p: SolverRequests[T]['request'], c: RequestContext) => SolverRequests[T]['response'] | Promise<SolverRequests[T]['response']>)
      | undefined;
    if (!handler) throw new Error(`solver: unknown request type "${String(type)}"`);
    return handler(payload, context);
  }

  dispose(): void {
    this.session?.dispose();
    this.session = null;
    this.live?.session.dispose();
    this.live = null;
  }
}

/**
 * Runs one correction edit and undoes it, so that the engine has compiled that code before the artist's first key:
 * in the browser a first call costs 30–60 ms, past the live re-blend's budget. Only on a session without keys, so
 * nothing the artist set is touched. `automatic`: the solve's curves, frame-major.
 */
function warmUpCorrections(s: SolverSession, automatic: Float64Array): void {
  if (s.correctionCount() > 0 || s.frameCount === 0) return;
  s.setCorrection(0, automatic.slice(0, s.sliderCount));
  s.blendedCurves('frame-major');
  s.correctionInfluence();
  s.removeCorrection(0);
}
