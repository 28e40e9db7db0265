// Correction keys as an artist sets them, measured against known truth (the actor cases of actor-cases.ts): keys one
// by one at the frame the current curves get most wrong, the recorded weights as values, the keys teaching the solve
// after each (the worker's steps), and what that did to the frames the keys reach and to the take. Shared by
// correction-modes.test.ts and teach-reach.test.ts, so both print the same figures.
import { fastSolveSteps, resolveTake, runFastSolveStep } from './fast-solve-steps';
import type { FacecapCase } from './facecap-ground-truth';
import type { CorrectionMode, GlissoirApi, NeutralMethod, SolveSettings, SolverSession, TeachMode } from './glissoir-api';
import type { RetargetPoints } from './retarget-input';
import { prepareIdentity, setUpSession } from './solve-take';

export interface KeyFigures {
  mode: CorrectionMode;
  teach: TeachMode;
  /** One key: the frames its RBF activation reaches (the influence track), the key frame excluded. */
  reached: number;
  /** One key: share of its reached frames whose error is at least halved, and share made worse (by > 1e-4). */
  halvedShare: number;
  worseShare: number;
  /** One key: the largest error increase among its reached frames (and among every frame the mask moves). */
  worstWorsening: number;
  worstWorseningMasked: number;
  /** Take MAE after 0, 1, 3 and 10 keys. */
  mae: number[];
  /** Take MAE after each key, 0 to 10. */
  maeEach: number[];
  /** The curves' jitter (mean |change per frame|) after 0 and 10 keys, and the truth's. */
  jitter: [number, number];
  truthJitter: number;
  /** Largest |change| of a mask-0 frame against the automatic solve, over the 1-key and 10-key blends. */
  unreachedChange: number;
  /** One key: share of the unreached frames the re-solve made better, made worse (by > 1e-4), the worst change. */
  unreachedBetter: number;
  unreachedWorse: number;
  unreachedWorst: number;
}

/** A session with the take solved as the app solves it by default (settings {}, the identity step for 'actor'). */
export function solvedSession(api: GlissoirApi, facecap: FacecapCase, points: RetargetPoints, neutral: NeutralMethod): { session: SolverSession; settings: SolveSettings } {
  const session = api.createSession();
  setUpSession(session, facecap.space, points);
  session.estimateNeutral(neutral);
  const settings = session.setSolveSettings({});
  prepareIdentity(session, neutral, settings);
  for (const step of fastSolveSteps(points.frameCount, 500, session.smoothness(), settings.smoothSweeps)) runFastSolveStep(session, step);
  return { session, settings };
}

/** What the worker does after each edit: the keys teach, then the take is re-solved (or the base restored). */
export function teachAndResolve(session: SolverSession, settings: SolveSettings, teach: TeachMode): void {
  const report = session.teach(teach);
  if (report.resolve) resolveTake(session, 500, settings.smoothSweeps);
}

/** Mean |change per frame| of slider-major curves (N by P), over every slider. */
export function curveJitter(curves: Float64Array, n: number, p: number, frameMajor = false): number {
  let sum = 0;
  for (let j = 0; j < n; j++)
    for (let t = 1; t < p; t++) sum += Math.abs(frameMajor ? curves[t * n + j] - curves[(t - 1) * n + j] : curves[j * p + t] - curves[j * p + t - 1]);
  return sum / (n * (p - 1));
}

/** Ten keys one by one (`keys`, default 10) in one mode and way of teaching, the session left untaught after. */
export function measureKeys(session: SolverSession, settings: SolveSettings, truth: Float64Array, n: number, p: number, mode: CorrectionMode, teach: TeachMode, keys = 10): KeyFigures {
  session.clearCorrections();
  teachAndResolve(session, settings, 'off');  // the untaught solve
  const auto = session.curves();
  const frameError = (curves: Float64Array, t: number) => {
    let sum = 0;
    for (let j = 0; j < n; j++) sum += Math.abs(curves[j * p + t] - truth[t * n + j]);
    return sum / n;
  };
  const errors = (curves: Float64Array) => Array.from({ length: p }, (_, t) => frameError(curves, t));
  const mean = (e: number[]) => e.reduce((a, b) => a + b, 0) / e.length;
  // Mask-0 frames must show the automatic solve exactly: the untaught one, or the one the keys taught.
  const unreached = (blended: { values: Float64Array; mask: Float64Array }) => {
    const automatic = session.curves();
    let worst = 0;
    for (let t = 0; t < p; t++) if (blended.mask[t] === 0) for (let j = 0; j < n; j++) worst = Math.max(worst, Math.abs(blended.values[j * p + t] - automatic[j * p + t]));
    return worst;
  };
  const autoErrors = errors(auto);
  session.setCorrectionMode(mode);
  const set = new Set<number>();
  let currentErrors = autoErrors;
  let current = auto;
  const mae = [mean(autoErrors)];
  const maeEach = [mean(autoErrors)];
  let oneKey: Pick<KeyFigures, 'reached' | 'halvedShare' | 'worseShare' | 'worstWorsening' | 'worstWorseningMasked' | 'unreachedBetter' | 'unreachedWorse' | 'unreachedWorst'> | null = null;
  let unreachedChange = 0;
  for (let count = 1; count <= keys; count++) {
    let worst = -1;
    for (let t = 0; t < p; t++) if (!set.has(t) && (worst < 0 || currentErrors[t] > currentErrors[worst])) worst = t;
    set.add(worst);
    session.setCorrection(worst, truth.slice(worst * n, (worst + 1) * n));
    teachAndResolve(session, settings, teach);
    const blended = session.blendedCurves();
    current = blended.values;
    currentErrors = errors(current);
    if (count === 1) {
      const reached: number[] = [];
      for (const [first, last] of session.correctionInfluence()[0].runs) for (let t = first; t <= last; t++) if (t !== worst) reached.push(t);
      let masked = -Infinity;
      for (let t = 0; t < p; t++) if (blended.mask[t] > 0 && t !== worst) masked = Math.max(masked, currentErrors[t] - autoErrors[t]);
      const outside = Array.from({ length: p }, (_, t) => t).filter((t) => blended.mask[t] === 0);
      oneKey = {
        reached: reached.length,
        halvedShare: reached.filter((t) => currentErrors[t] <= autoErrors[t] / 2).length / Math.max(1, reached.length),
        worseShare: reached.filter((t) => currentErrors[t] > autoErrors[t] + 1e-4).length / Math.max(1, reached.length),
        worstWorsening: reached.length ? Math.max(...reached.map((t) => currentErrors[t] - autoErrors[t])) : 0,
        worstWorseningMasked: masked,
        unreachedBetter: outside.filter((t) => currentErrors[t] < autoErrors[t]).length / Math.max(1, outside.length),
        unreachedWorse: outside.filter((t) => currentErrors[t] > autoErrors[t] + 1e-4).length / Math.max(1, outside.length),
        unreachedWorst: outside.length ? Math.max(...outside.map((t) => currentErrors[t] - autoErrors[t])) : 0,
      };
    }
    if (count === 1 || count === keys) unreachedChange = Math.max(unreachedChange, unreached(blended));
    if (count === 1 || count === 3 || count === 10) mae.push(mean(currentErrors));
    maeEach.push(mean(currentErrors));
  }
  const jitter: [number, number] = [curveJitter(auto, n, p), curveJitter(current, n, p)];
  session.clearCorrections();
  teachAndResolve(session, settings, 'off');
  return { mode, teach, ...oneKey!, mae, maeEach, jitter, truthJitter: curveJitter(truth, n, p, true), unreachedChange };
}

export const keyFiguresRow = (f: KeyFigures) =>
  `${f.mode.padEnd(6)} teach ${f.teach.padEnd(7)} 1 key: ${f.reached} frames reached, ${(100 * f.halvedShare).toFixed(0)}% with the error halved, ` +
  `${(100 * f.worseShare).toFixed(0)}% worse, worst worsening ${f.worstWorsening.toFixed(4)} (${f.worstWorseningMasked.toFixed(4)} over all frames the mask moves); ` +
  `MAE 0/1/3/10 keys ${f.mae.map((v) => v.toFixed(4)).join(' / ')} (10 keys: -${(100 * (1 - f.mae[f.mae.length - 1] / f.mae[0])).toFixed(0)}%); ` +
  `jitter ${f.jitter[0].toFixed(4)} -> ${f.jitter[1].toFixed(4)} (truth ${f.truthJitter.toFixed(4)}); ` +
  `unreached frames' max change from the automatic solve ${f.unreachedChange.toExponential(1)}` +
  (f.teach !== 'off' ? `; the re-solve made ${(100 * f.unreachedBetter).toFixed(0)}% of the unreached frames better, ${(100 * f.unreachedWorse).toFixed(0)}% worse (worst change ${f.unreachedWorst.toFixed(4)})` : '') +
  `\n         MAE after each key: ${f.maeEach.map((v) => v.toFixed(4)).join(' ')}`;
