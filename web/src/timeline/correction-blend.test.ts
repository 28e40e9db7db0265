// The correction blend of thesis §3.4 as the app uses it (through the solver session the worker runs), on the demo
// take: a key at frame t changes frames similar to t, leaves frames far from every key unchanged, and does not jump
// at the mask's edge; and a 5,000-frame take re-blends after each edit without a re-solve (its speed is a figure
// of `npm run bench`, not a timed test).
import { beforeAll, describe, expect, it } from 'vitest';
import type { SolverSession } from '../solver/glissoir-api';
import { loadDemoTake, solvedSession } from './demo-take-fixture';
import type { SolveInputs } from './solve-inputs';

/** RMS distance between two frames' target points (the RBF space of §3.4), skipping missing points. */
function frameDistance(a: Float64Array, b: Float64Array): number {
  let sum = 0;
  let count = 0;
  for (let i = 0; i < a.length; i += 3) {
    if (Number.isNaN(a[i]) || Number.isNaN(b[i])) continue;
    sum += (a[i] - b[i]) ** 2 + (a[i + 1] - b[i + 1]) ** 2 + (a[i + 2] - b[i + 2]) ** 2;
    count++;
  }
  return Math.sqrt(sum / Math.max(1, count));
}

describe('correction blend (thesis §3.4) on the demo take', () => {
  let inputs: SolveInputs;
  let session: SolverSession;
  let auto: Float64Array;
  let n: number;
  let p: number;
  let jaw: number;
  const keyFrame = 120;

  beforeAll(async () => {
    ({ inputs } = await loadDemoTake());
    ({ session } = await solvedSession(inputs));
    auto = session.curves();
    n = session.sliderCount;
    p = session.frameCount;
    jaw = inputs.space.sliderNames.indexOf('jawOpen');
  });

  const at = (curves: Float64Array, j: number, t: number) => curves[j * p + t]; // slider-major (glissoir_api.h)

  it('a key at frame t reproduces its values there and changes the frames most similar to t', () => {
    const key = Float64Array.from({ length: n }, (_, j) => at(auto, j, keyFrame));
    key[jaw] = Math.min(1, key[jaw] + 0.4);
    session.setCorrectionOptions(0.5, 10, 0.5);
    session.setCorrection(keyFrame, key);
    const { values, mask } = session.blendedCurves();
    expect(at(values, jaw, keyFrame)).toBeCloseTo(key[jaw], 9);
    expect(mask[keyFrame]).toBeCloseTo(1, 9);

    const targets = Array.from({ length: p }, (_, t) => session.targets(t));
    const nearest = Array.from({ length: p }, (_, t) => ({ t, d: frameDistance(targets[t], targets[keyFrame]) }))
      .filter((f) => f.t !== keyFrame)
      .sort((a, b) => a.d - b.d)
      .slice(0, 5);
    for (const { t } of nearest) expect(Math.abs(at(values, jaw, t) - at(auto, jaw, t))).toBeGreaterThan(0.01);
    session.clearCorrections();
  });

  it('leaves frames far from every key unchanged (1e-6) and has no jump at the mask edge', () => {
    const key = Float64Array.from({ length: n }, (_, j) => at(auto, j, keyFrame));
    const delta = 0.4;
    key[jaw] = Math.min(1, key[jaw] + delta);
    session.setCorrection(keyFrame, key);
    const { values, mask } = session.blendedCurves();
    let unchangedFrames = 0;
    let worstOutside = 0;
    for (let t = 0; t < p; t++) {
      if (mask[t] > 0) continue;
      unchangedFrames++;
      for (let j = 0; j < n; j++) worstOutside = Math.max(worstOutside, Math.abs(at(values, j, t) - at(auto, j, t)));
    }
    expect(unchangedFrames).toBeGreaterThan(p / 2);
    expect(worstOutside).toBeLessThan(1e-6);
    // The mask is a step smoothed by a Gaussian of FWHM 10 frames (σ = 10 / 2.355): it can change by at most
    // 1 / (σ√(2π)) ≈ 0.094 per frame, except at the key frame itself, which is pinned to 1 to reproduce the key.
    let worstMaskStep = 0;
    for (let t = 1; t < p; t++) {
      if (Math.abs(t - keyFrame) <= 1) continue;
      worstMaskStep = Math.max(worstMaskStep, Math.abs(mask[t] - mask[t - 1]));
    }
    expect(worstMaskStep).toBeLessThan(0.1);
    // Where the mask starts or ends, the output has barely left the automatic solve: nothing jumps.
    let edges = 0;
    let worstAtEdge = 0;
    for (let t = 1; t < p; t++) {
      if ((mask[t] > 0) === (mask[t - 1] > 0)) continue;
      edges++;
      const inside = mask[t] > 0 ? t : t - 1;
      for (let j = 0; j < n; j++) worstAtEdge = Math.max(worstAtEdge, Math.abs(at(values, j, inside) - at(auto, j, inside)));
    }
    expect(edges).toBeGreaterThanOrEqual(2);
    expect(worstAtEdge).toBeLessThan(0.01);
    session.clearCorrections();
  });

  it('the key track’s influence (the solver’s own reach, activation ≥ threshold) is where its mask is on', () => {
    session.estimateNeutral('rbf-zones');
    session.solveRange(0, p);
    auto = session.curves();
    let wide = 0;
    for (const frame of [40, keyFrame, 250]) {
      const key = Float64Array.from({ length: n }, (_, j) => at(auto, j, frame));
      key[jaw] = Math.min(1, key[jaw] + 0.3);
      session.setCorrection(frame, key);
      const { mask } = session.blendedCurves();
      const influence = session.correctionInfluence();
      expect(influence.map((i) => i.frame)).toEqual([frame]);
      const runs = influence[0].runs;
      const covered = runs.reduce((sum, [a, b]) => sum + b - a + 1, 0);
      expect(covered).toBeGreaterThan(1);
      expect(runs.some(([a, b]) => a <= frame && frame <= b)).toBe(true);
      // Every frame the key reaches is corrected (mask on), and the frames whose mask is fully on are all reached.
      for (const [a, b] of runs) for (let t = a; t <= b; t++) expect(mask[t]).toBeGreaterThan(0);
      const reached = new Set(runs.flatMap(([a, b]) => Array.from({ length: b - a + 1 }, (_, i) => a + i)));
      for (let t = 0; t < p; t++) if (mask[t] > 0.999) expect(reached.has(t)).toBe(true);
      // A stricter threshold reaches fewer frames: the reach follows the blend's options.
      session.setCorrectionOptions(0.95, 10, 0.5);
      const strict = session.correctionInfluence()[0].runs.reduce((sum, [a, b]) => sum + b - a + 1, 0);
      expect(strict).toBeLessThanOrEqual(covered);
      if (strict < covered) wide++;
      session.setCorrectionOptions(0.5, 10, 0.5);
      session.clearCorrections();
    }
    expect(wide).toBeGreaterThan(0);
  });

  it('re-blends a 5,000-frame take after each edit, incrementally, without a re-solve', async () => {
    // The demo track repeated to 5,025 frames (15 × 335): real motion, a long take.
    const repeats = 15;
    const long: SolveInputs = { ...inputs, frameCount: inputs.frameCount * repeats, positions: new Float32Array(inputs.positions.length * repeats) };
    for (let r = 0; r < repeats; r++) long.positions.set(inputs.positions, r * inputs.positions.length);
    const { session: big } = await solvedSession(long);
    const bigAuto = big.curves();
    const frames = big.frameCount;
    for (let k = 0; k < 6; k++) {
      const frame = 400 + 700 * k;
      const values = Float64Array.from({ length: n }, (_, j) => bigAuto[j * frames + frame]);
      values[jaw] = Math.min(1, values[jaw] + 0.3);
      big.setCorrection(frame, values);
      const { values: blended } = big.blendedCurves();
      expect(blended.length).toBe(n * frames);
      // The new key's frame takes the key's jaw value; the automatic solve there is left behind.
      expect(blended[jaw * frames + frame]).toBeCloseTo(values[jaw], 3);
    }
    big.dispose();
  });
});
