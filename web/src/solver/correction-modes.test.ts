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
import { keyFiguresRow, measureKeys, solvedSession, teachAndResolve, type KeyFigures } from './correction-figures';
import { loadFacecapCase, type FacecapCase } from './facecap-ground-truth';
import { CORRECTION_MODES, DEFAULT_CORRECTION_MODE, DEFAULT_TEACH_MODE, type CorrectionMode, type GlissoirApi, type NeutralMethod, type TeachMode } from './glissoir-api';
import type { RetargetPoints } from './retarget-input';
import { loadGlissoirNode } from './wasm-node';

type ModeFigures = KeyFigures;
const measure = measureKeys;
const row = keyFiguresRow;

/** Every mode without teaching (the thesis' blend among them), then the default mode with each way of teaching. */
const CONFIGS: { mode: CorrectionMode; teach: TeachMode }[] = [
  ...CORRECTION_MODES.map((mode) => ({ mode, teach: 'off' as TeachMode })),
  { mode: DEFAULT_CORRECTION_MODE, teach: 'points' },
  { mode: DEFAULT_CORRECTION_MODE, teach: 'sliders' },
  { mode: DEFAULT_CORRECTION_MODE, teach: 'reach' },
  { mode: DEFAULT_CORRECTION_MODE, teach: 'split' },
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
