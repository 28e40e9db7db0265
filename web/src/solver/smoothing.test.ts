// Temporal smoothing on real data: facecap's own take (recorded weights known) with tracking noise added. The causal
// first pass pulls each frame toward the one before and so trails the motion; the two-sided sweeps
// (fast-solve-steps.ts) solve the whole take's smoothness problem and remove that lag. Figures printed.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadFacecapCase, weightMae, type FacecapCase } from './facecap-ground-truth';
import type { GlissoirApi } from './glissoir-api';
import { solveTake } from './solve-take';
import { loadGlissoirNode } from './wasm-node';

/** Seeded uniform [0, 1) (mulberry32), so the noise is the same every run. */
function uniform(seed: number): () => number {
  let s = seed | 0;
  return () => {
    s = (s + 0x6d2b79f5) | 0;
    let t = Math.imul(s ^ (s >>> 15), 1 | s);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** The take's points with Gaussian noise of `sigma` x the face's width on every coordinate. */
function noisy(points: Float32Array, sigma: number, seed: number): Float32Array {
  let lo = Infinity;
  let hi = -Infinity;
  for (let i = 0; i < points.length; i += 3) {
    if (!Number.isFinite(points[i])) continue;
    lo = Math.min(lo, points[i]);
    hi = Math.max(hi, points[i]);
  }
  const rand = uniform(seed);
  const gauss = () => Math.sqrt(-2 * Math.log(1 - rand())) * Math.cos(2 * Math.PI * rand());
  return Float32Array.from(points, (v) => v + sigma * (hi - lo) * gauss());
}

describe('smoothing on facecap with tracking noise', () => {
  let api: GlissoirApi;
  let facecap: FacecapCase;
  beforeAll(async () => {
    api = await loadGlissoirNode();
    facecap = await loadFacecapCase();
  });

  it('the causal pass trails the recorded weights by about a frame; the two-sided sweeps remove the lag', () => {
    const n = facecap.space.sliderNames.length;
    const p = facecap.points.frameCount;
    const points = { ...facecap.points, positions: noisy(facecap.points.positions, 0.005, 11) };
    const solve = (smooth: number, smoothSweeps: number) => {
      const t0 = performance.now();
      const r = solveTake(api, facecap.space, points, { neutral: 'mean', settings: { smooth, smoothSweeps } });
      // Weight MAE with the curves shifted by d frames: a curve that lags matches best at d > 0.
      const shifted = (d: number) => {
        let sum = 0;
        for (let j = 0; j < n; j++) for (let t = 5; t < p - 5; t++) sum += Math.abs(r.curves[j * p + t + d] - facecap.weights[t * n + j]);
        return sum / (n * (p - 10));
      };
      return { mae: weightMae(r.curves, facecap.weights, n, p), byShift: [-1, 0, 1].map(shifted), ms: performance.now() - t0 };
    };
    const none = solve(0, 0);
    const causal = solve(0.5, 0);
    const twoSided = solve(0.5, 4);
    const row = (name: string, s: typeof none) =>
      `${name}: weight MAE ${s.mae.toFixed(4)}; shifted by -1/0/+1 frame ${s.byShift.map((v) => v.toFixed(4)).join(' / ')}; ${s.ms.toFixed(0)} ms`;
    console.log(
      `facecap, ${p} frames, noise 0.5% of the face:\n  ${row('no smoothing', none)}\n  ${row('smooth 0.5, causal', causal)}\n  ${row('smooth 0.5, two-sided (4 sweeps)', twoSided)}`,
    );
    expect(causal.mae).toBeLessThan(none.mae); // smoothing takes out noise
    expect(causal.byShift[2]).toBeLessThan(causal.byShift[1]); // the causal curves trail: they fit best a frame later
    expect(twoSided.byShift[1]).toBeLessThan(Math.min(twoSided.byShift[0], twoSided.byShift[2])); // no lag
    expect(twoSided.mae).toBeLessThan(causal.mae);
  });
});
