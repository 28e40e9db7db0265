// Correction keys as an artist uses them, on real data with known truth: keys at the frames of largest error with the
// recorded weights as values, both modes (core/corrections.h) measured in the same run and printed; the issue's
// targets asserted for the default mode (docs/corrections.md has the figures).
//   (a) facecap's own take with the thesis' global-mean neutral (large errors);
//   (b) another actor: facecap's take posed with an identity field (seed 1), the default 'actor' neutral.
// Reached frames: those a key's RBF activation reaches (phi >= threshold, the influence track), the key frame excluded.
// Unreached frames: mask 0, which must keep the automatic solve exactly.
import { beforeAll, describe, expect, it } from 'vitest';
import { makeActorCase } from './actor-cases';
import { fastSolveSteps, runFastSolveStep } from './fast-solve-steps';
import { loadFacecapCase, type FacecapCase } from './facecap-ground-truth';
import { CORRECTION_MODES, DEFAULT_CORRECTION_MODE, type CorrectionMode, type GlissoirApi, type NeutralMethod, type SolverSession } from './glissoir-api';
import type { RetargetPoints } from './retarget-input';
import { prepareIdentity, setUpSession } from './solve-take';
import { loadGlissoirNode } from './wasm-node';

interface ModeFigures {
  mode: CorrectionMode;
  reached: number;
  /** One key: share of its reached frames whose error is at least halved. */
  halvedShare: number;
  /** One key: the largest error increase among its reached frames (and among every frame the mask moves). */
  worstWorsening: number;
  worstWorseningMasked: number;
  /** Take MAE after 0, 1, 3 and 10 keys. */
  mae: number[];
  /** Largest |change| of a mask-0 frame, over the 1-key and 10-key blends. */
  unreachedChange: number;
}

function solvedSession(api: GlissoirApi, facecap: FacecapCase, points: RetargetPoints, neutral: NeutralMethod): SolverSession {
  const session = api.createSession();
  setUpSession(session, facecap.space, points);
  session.estimateNeutral(neutral);
  const settings = session.setSolveSettings({});
  prepareIdentity(session, neutral, settings);
  for (const step of fastSolveSteps(points.frameCount, 500, session.smoothness(), settings.smoothSweeps)) runFastSolveStep(session, step);
  return session;
}

function measure(session: SolverSession, truth: Float64Array, n: number, p: number, mode: CorrectionMode): ModeFigures {
  const auto = session.curves();
  const frameError = (curves: Float64Array, t: number) => {
    let sum = 0;
    for (let j = 0; j < n; j++) sum += Math.abs(curves[j * p + t] - truth[t * n + j]);
    return sum / n;
  };
  const errors = (curves: Float64Array) => Array.from({ length: p }, (_, t) => frameError(curves, t));
  const mean = (e: number[]) => e.reduce((a, b) => a + b, 0) / e.length;
  const unreached = (blended: { values: Float64Array; mask: Float64Array }) => {
    let worst = 0;
    for (let t = 0; t < p; t++) if (blended.mask[t] === 0) for (let j = 0; j < n; j++) worst = Math.max(worst, Math.abs(blended.values[j * p + t] - auto[j * p + t]));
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
  let oneKey: Pick<ModeFigures, 'reached' | 'halvedShare' | 'worstWorsening' | 'worstWorseningMasked'> | null = null;
  let unreachedChange = 0;
  for (let count = 1; count <= 10; count++) {
    let worst = -1;
    for (let t = 0; t < p; t++) if (!keys.has(t) && (worst < 0 || currentErrors[t] > currentErrors[worst])) worst = t;
    keys.add(worst);
    session.setCorrection(worst, truth.slice(worst * n, (worst + 1) * n));
    const blended = session.blendedCurves();
    current = blended.values;
    currentErrors = errors(current);
    if (count === 1) {
      const reached: number[] = [];
      for (const [first, last] of session.correctionInfluence()[0].runs) for (let t = first; t <= last; t++) if (t !== worst) reached.push(t);
      let masked = -Infinity;
      for (let t = 0; t < p; t++) if (blended.mask[t] > 0 && t !== worst) masked = Math.max(masked, currentErrors[t] - autoErrors[t]);
      oneKey = {
        reached: reached.length,
        halvedShare: reached.filter((t) => currentErrors[t] <= autoErrors[t] / 2).length / Math.max(1, reached.length),
        worstWorsening: Math.max(...reached.map((t) => currentErrors[t] - autoErrors[t])),
        worstWorseningMasked: masked,
      };
    }
    if (count === 1 || count === 10) unreachedChange = Math.max(unreachedChange, unreached(blended));
    if (count === 1 || count === 3 || count === 10) mae.push(mean(currentErrors));
  }
  session.clearCorrections();
  return { mode, ...oneKey!, mae, unreachedChange };
}

const row = (f: ModeFigures) =>
  `${f.mode.padEnd(6)} 1 key: ${f.reached} frames reached, ${(100 * f.halvedShare).toFixed(0)}% with the error halved, ` +
  `worst worsening ${f.worstWorsening.toFixed(4)} (${f.worstWorseningMasked.toFixed(4)} over all frames the mask moves); ` +
  `MAE 0/1/3/10 keys ${f.mae.map((v) => v.toFixed(4)).join(' / ')} (10 keys: -${(100 * (1 - f.mae[3] / f.mae[0])).toFixed(0)}%); ` +
  `unreached frames' max change ${f.unreachedChange.toExponential(1)}`;

describe('correction modes on real data with known truth', () => {
  let api: GlissoirApi;
  let facecap: FacecapCase;
  beforeAll(async () => {
    api = await loadGlissoirNode();
    facecap = await loadFacecapCase();
  });

  const run = (label: string, points: () => RetargetPoints, truth: () => Float64Array, neutral: NeutralMethod) => {
    const session = solvedSession(api, facecap, points(), neutral);
    try {
      const n = facecap.space.sliderNames.length;
      const p = points().frameCount;
      const figures = CORRECTION_MODES.map((mode) => measure(session, truth(), n, p, mode));
      console.log(`${label}, ${p} frames:\n  ${figures.map(row).join('\n  ')}`);
      return Object.fromEntries(figures.map((f) => [f.mode, f])) as Record<CorrectionMode, ModeFigures>;
    } finally {
      session.dispose();
    }
  };

  it("facecap's own take, the thesis' mean neutral", () => {
    const figures = run("facecap's take, 'mean' neutral", () => facecap.points, () => facecap.weights, 'mean');
    const f = figures[DEFAULT_CORRECTION_MODE];
    for (const m of CORRECTION_MODES) expect(figures[m].unreachedChange).toBeLessThanOrEqual(1e-12);
    expect(f.halvedShare).toBeGreaterThanOrEqual(0.8);
    expect(f.worstWorsening).toBeLessThanOrEqual(0.01);
    expect(1 - f.mae[3] / f.mae[0]).toBeGreaterThanOrEqual(0.7);
  });

  it('another actor (identity field, seed 1), the actor neutral', () => {
    let actor: ReturnType<typeof makeActorCase> | null = null;
    const get = () => (actor ??= makeActorCase(api, facecap, { identitySeed: 1 }));
    const figures = run("another actor (identity seed 1), 'actor' neutral", () => get().points, () => get().weights, 'actor');
    const f = figures[DEFAULT_CORRECTION_MODE];
    for (const m of CORRECTION_MODES) expect(figures[m].unreachedChange).toBeLessThanOrEqual(1e-12);
    expect(f.halvedShare).toBeGreaterThanOrEqual(0.8);
    expect(f.worstWorsening).toBeLessThanOrEqual(0.01);
    expect(1 - f.mae[3] / f.mae[0]).toBeGreaterThanOrEqual(0.7);
  });
});
