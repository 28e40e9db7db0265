// Correction keys as an artist uses them, on real data with known truth: keys at the frames of largest error with the
// recorded weights as values, both modes (core/corrections.h) and, with the offset mode, keys that teach the solve
// (core/teach.h: after each key the actor's offset from the keys, then the take re-solved) measured in the same run
// and printed; the targets asserted for the default (docs/corrections.md has the figures).
//   (a) facecap's own take with the thesis' global-mean neutral (large errors);
//   (b) another actor: facecap's take posed with an identity field (seed 1), the default 'actor' neutral.
// Reached frames: those a key's RBF activation reaches (phi >= threshold, the influence track), the key frame excluded.
// Unreached frames: mask 0, which must keep the automatic solve exactly (with teaching: the re-solved one; how much
// the re-solve moved them is printed beside).
import { beforeAll, describe, expect, it } from 'vitest';
import { makeActorCase } from './actor-cases';
import { fastSolveSteps, resolveTake, runFastSolveStep } from './fast-solve-steps';
import { loadFacecapCase, type FacecapCase } from './facecap-ground-truth';
import { CORRECTION_MODES, DEFAULT_CORRECTION_MODE, DEFAULT_TEACH_MODE, type CorrectionMode, type GlissoirApi, type NeutralMethod, type SolveSettings, type SolverSession, type TeachMode } from './glissoir-api';
import type { RetargetPoints } from './retarget-input';
import { prepareIdentity, setUpSession } from './solve-take';
import { loadGlissoirNode } from './wasm-node';

interface ModeFigures {
  mode: CorrectionMode;
  teach: TeachMode;
  reached: number;
  /** One key: share of its reached frames whose error is at least halved. */
  halvedShare: number;
  /** One key: the largest error increase among its reached frames (and among every frame the mask moves). */
  worstWorsening: number;
  worstWorseningMasked: number;
  /** Take MAE after 0, 1, 3 and 10 keys. */
  mae: number[];
  /** Take MAE after each key, 0 to 10. */
  maeEach: number[];
  /** Largest |change| of a mask-0 frame against the automatic solve, over the 1-key and 10-key blends. */
  unreachedChange: number;
  /** One key: share of the unreached frames the re-solve made better, and the largest worsening among them. */
  unreachedBetter: number;
  unreachedWorst: number;
}

function solvedSession(api: GlissoirApi, facecap: FacecapCase, points: RetargetPoints, neutral: NeutralMethod): { session: SolverSession; settings: SolveSettings } {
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

function measure(session: SolverSession, settings: SolveSettings, truth: Float64Array, n: number, p: number, mode: CorrectionMode, teach: TeachMode): ModeFigures {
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
  session.clearCorrections();
  session.setCorrectionMode(mode);
  // Keys one by one, each at the frame the current curves get most wrong, as an artist would.
  const keys = new Set<number>();
  let current = auto;
  let currentErrors = autoErrors;
  const mae = [mean(autoErrors)];
  const maeEach = [mean(autoErrors)];
  let oneKey: Pick<ModeFigures, 'reached' | 'halvedShare' | 'worstWorsening' | 'worstWorseningMasked' | 'unreachedBetter' | 'unreachedWorst'> | null = null;
  let unreachedChange = 0;
  for (let count = 1; count <= 10; count++) {
    let worst = -1;
    for (let t = 0; t < p; t++) if (!keys.has(t) && (worst < 0 || currentErrors[t] > currentErrors[worst])) worst = t;
    keys.add(worst);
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
        worstWorsening: Math.max(...reached.map((t) => currentErrors[t] - autoErrors[t])),
        worstWorseningMasked: masked,
        unreachedBetter: outside.filter((t) => currentErrors[t] < autoErrors[t]).length / Math.max(1, outside.length),
        unreachedWorst: outside.length ? Math.max(...outside.map((t) => currentErrors[t] - autoErrors[t])) : 0,
      };
    }
    if (count === 1 || count === 10) unreachedChange = Math.max(unreachedChange, unreached(blended));
    if (count === 1 || count === 3 || count === 10) mae.push(mean(currentErrors));
    maeEach.push(mean(currentErrors));
  }
  session.clearCorrections();
  teachAndResolve(session, settings, 'off');
  return { mode, teach, ...oneKey!, mae, maeEach, unreachedChange };
}

const row = (f: ModeFigures) =>
  `${f.mode.padEnd(6)} teach ${f.teach.padEnd(7)} 1 key: ${f.reached} frames reached, ${(100 * f.halvedShare).toFixed(0)}% with the error halved, ` +
  `worst worsening ${f.worstWorsening.toFixed(4)} (${f.worstWorseningMasked.toFixed(4)} over all frames the mask moves); ` +
  `MAE 0/1/3/10 keys ${f.mae.map((v) => v.toFixed(4)).join(' / ')} (10 keys: -${(100 * (1 - f.mae[3] / f.mae[0])).toFixed(0)}%); ` +
  `unreached frames' max change from the automatic solve ${f.unreachedChange.toExponential(1)}` +
  (f.teach !== 'off' ? `; the re-solve made ${(100 * f.unreachedBetter).toFixed(0)}% of the unreached frames better (worst change ${f.unreachedWorst.toFixed(4)})` : '') +
  `\n         MAE after each key: ${f.maeEach.map((v) => v.toFixed(4)).join(' ')}`;

/** Every mode without teaching (the thesis' blend among them), then the default mode with each way of teaching. */
const CONFIGS: { mode: CorrectionMode; teach: TeachMode }[] = [
  ...CORRECTION_MODES.map((mode) => ({ mode, teach: 'off' as TeachMode })),
  { mode: DEFAULT_CORRECTION_MODE, teach: 'points' },
  { mode: DEFAULT_CORRECTION_MODE, teach: 'sliders' },
];
const key = (mode: CorrectionMode, teach: TeachMode) => `${mode}/${teach}`;

/** The targets for the default (offset mode, keys teaching); every configuration keeps mask-0 frames exact. */
function assertTargets(figures: Record<string, ModeFigures>): void {
  for (const f of Object.values(figures)) expect(f.unreachedChange).toBeLessThanOrEqual(1e-12);
  const f = figures[key(DEFAULT_CORRECTION_MODE, DEFAULT_TEACH_MODE)];
  expect(f.halvedShare).toBeGreaterThanOrEqual(0.8);
  expect(f.worstWorsening).toBeLessThanOrEqual(0.01);
  expect(1 - f.mae[3] / f.mae[0]).toBeGreaterThanOrEqual(0.7);
  // The whole take improves: 1, 3 and 10 keys each lower its MAE, and teaching beats the offsets alone.
  expect(f.mae[1]).toBeLessThan(f.mae[0]);
  expect(f.mae[2]).toBeLessThan(f.mae[1]);
  expect(f.mae[3]).toBeLessThan(f.mae[2]);
  expect(f.mae[2]).toBeLessThan(figures[key(DEFAULT_CORRECTION_MODE, 'off')].mae[2]);
}

describe('correction modes on real data with known truth', () => {
  let api: GlissoirApi;
  let facecap: FacecapCase;
  beforeAll(async () => {
    api = await loadGlissoirNode();
    facecap = await loadFacecapCase();
  });

  const run = (label: string, points: () => RetargetPoints, truth: () => Float64Array, neutral: NeutralMethod) => {
    const { session, settings } = solvedSession(api, facecap, points(), neutral);
    try {
      const n = facecap.space.sliderNames.length;
      const p = points().frameCount;
      const figures = CONFIGS.map((c) => measure(session, settings, truth(), n, p, c.mode, c.teach));
      console.log(`${label}, ${p} frames:\n  ${figures.map(row).join('\n  ')}`);
      return Object.fromEntries(figures.map((f) => [key(f.mode, f.teach), f])) as Record<string, ModeFigures>;
    } finally {
      session.dispose();
    }
  };

  it("facecap's own take, the thesis' mean neutral", () => {
    const figures = run("facecap's take, 'mean' neutral", () => facecap.points, () => facecap.weights, 'mean');
    assertTargets(figures);
  });

  it('another actor (identity field, seed 1), the actor neutral', () => {
    let actor: ReturnType<typeof makeActorCase> | null = null;
    const get = () => (actor ??= makeActorCase(api, facecap, { identitySeed: 1 }));
    const figures = run("another actor (identity seed 1), 'actor' neutral", () => get().points, () => get().weights, 'actor');
    assertTargets(figures);
  });

  it('another actor tracked with 0.5 mm of noise and 5% of the points missing: teaching still helps, never harms unreached frames', () => {
    let actor: ReturnType<typeof makeActorCase> | null = null;
    const get = () => (actor ??= makeActorCase(api, facecap, { identitySeed: 1, noise: 0.0035, missing: 0.05 }));
    const figures = run("another actor, 0.5 mm noise, 5% missing, 'actor' neutral", () => get().points, () => get().weights, 'actor');
    for (const f of Object.values(figures)) expect(f.unreachedChange).toBeLessThanOrEqual(1e-12);
    const taught = figures[key(DEFAULT_CORRECTION_MODE, DEFAULT_TEACH_MODE)];
    const offsets = figures[key(DEFAULT_CORRECTION_MODE, 'off')];
    expect(taught.halvedShare).toBeGreaterThanOrEqual(0.8);
    expect(taught.worstWorsening).toBeLessThanOrEqual(0.01);
    expect(taught.mae[2]).toBeLessThan(offsets.mae[2]);
    expect(taught.unreachedWorst).toBeLessThanOrEqual(0.01);
  });

  it('undo is exact: with a key removed the keys teach from the same base, and the curves are those from before it, bit for bit', () => {
    const c = makeActorCase(api, facecap, { identitySeed: 2 });
    const { session, settings } = solvedSession(api, facecap, c.points, 'actor');
    try {
      const n = facecap.space.sliderNames.length;
      const keyAt = (t: number) => session.setCorrection(t, c.weights.slice(t * n, (t + 1) * n));
      const snapshot = () => [session.curves(), session.blendedCurves().values];
      const untaught = snapshot();
      keyAt(40);
      teachAndResolve(session, settings, DEFAULT_TEACH_MODE);
      const one = snapshot();
      keyAt(200);
      teachAndResolve(session, settings, DEFAULT_TEACH_MODE);
      const two = snapshot();
      expect(two[0]).not.toEqual(one[0]);
      session.removeCorrection(200); // undo
      teachAndResolve(session, settings, DEFAULT_TEACH_MODE);
      expect(snapshot()).toEqual(one);
      keyAt(200); // redo
      teachAndResolve(session, settings, DEFAULT_TEACH_MODE);
      expect(snapshot()).toEqual(two);
      session.clearCorrections();
      teachAndResolve(session, settings, DEFAULT_TEACH_MODE);
      expect(snapshot()).toEqual(untaught);
    } finally {
      session.dispose();
    }
  });
});
