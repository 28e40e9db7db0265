// The floor of the rig's own noisy face (issue 28 item 1, docs/solver.md "The temporal model", the floor): facecap's
// recorded take posed on facecap's own 97 mapped vertices with 0.5 mm of noise and 5% of the points missing, solved
// by estimators handed the truth (noise-floor-oracle.ts: the true pose and identity, the linear rig, the motion's
// statistics fitted to the TRUE curves), beside the default and the global model in the same run. Figures printed
// per estimator and per slider; what is asserted is only what makes them oracles (each at least as good as the
// default on the take it is handed).
import { beforeAll, describe, expect, it } from 'vitest';
import { makeActorCase } from './actor-cases';
import { loadFacecapCase, weightMae, type FacecapCase } from './facecap-ground-truth';
import type { GlissoirApi } from './glissoir-api';
import {
  boundedSmoother,
  clampCurves,
  emAutoregressive,
  emProcessCovariance,
  gaussianSmoother,
  linearTake,
  matVec,
  sliderMae,
  spdInverse,
  symmetricEigen,
  truthStatistics,
  withRidge,
  type ArShape,
  type LinearTake,
  type MotionModel,
} from './noise-floor-oracle';
import { solveTake } from './solve-take';
import { loadGlissoirNode } from './wasm-node';
import { FACE_WIDTH_M } from './actor-cases';

let api: GlissoirApi;
let facecap: FacecapCase;

beforeAll(async () => {
  api = await loadGlissoirNode();
  facecap = await loadFacecapCase();
});

/** One direction's local level smoothed (temporal.h T8): z, r per frame (r infinite: nothing measured), q. */
function localLevelSmooth(z: number[], r: number[], q: number): number[] {
  const p = z.length;
  const first = r.findIndex((v) => Number.isFinite(v));
  const mean = new Array<number>(p).fill(0), v = new Array<number>(p).fill(0);
  let x = z[first], vv = r[first];
  mean[first] = x;
  v[first] = vv;
  for (let t = first + 1; t < p; t++) {
    const pred = vv + q;
    if (Number.isFinite(r[t])) {
      const gain = pred / (pred + r[t]);
      x += gain * (z[t] - x);
      vv = (1 - gain) * pred;
    } else vv = pred;
    mean[t] = x;
    v[t] = vv;
  }
  const out = new Array<number>(p).fill(0);
  out[p - 1] = mean[p - 1];
  for (let t = p - 2; t >= first; t--) out[t] = mean[t] + (v[t] / (v[t] + q)) * (out[t + 1] - mean[t]);
  for (let t = 0; t < first; t++) out[t] = out[first];
  return out;
}

/** facecap's own face with 0.5 mm noise + 5% missing, and the take as linear measurements (true pose). */
function floorCase() {
  const space = facecap.space;
  const n = space.sliderNames.length, k = space.pointCount;
  const noise = 0.0035;
  const c = makeActorCase(api, facecap, { noise, missing: 0.05 });
  const p = c.points.frameCount;
  const truth = c.weights;
  const lo = Float64Array.from({ length: n }, (_, j) => space.stateValues[space.stateOffsets[j]]);
  const hi = Float64Array.from({ length: n }, (_, j) => space.stateValues[space.stateOffsets[j + 1] - 1]);
  const rest = space.restValues;

  // B: each slider's full move at the points; the rig is linear if n + B s reproduces its evaluation.
  const session = api.createSession();
  const b = new Float64Array(3 * k * n);
  let nonlinear = 0;
  try {
    session.setRigSpace(space);
    const zero = session.evaluate(new Float64Array(n));
    for (let j = 0; j < n; j++) {
      const e = new Float64Array(n);
      e[j] = 1;
      const m = session.evaluate(e);
      for (let r = 0; r < 3 * k; r++) b[r * n + j] = m[r] - zero[r];
    }
    for (let t = 0; t < p; t += 17) {
      const m = session.evaluate(Float64Array.from(truth.subarray(t * n, (t + 1) * n)));
      for (let r = 0; r < 3 * k; r++) {
        let s = zero[r];
        for (let j = 0; j < n; j++) s += b[r * n + j] * truth[t * n + j];
        nonlinear = Math.max(nonlinear, Math.abs(m[r] - s));
      }
    }
  } finally {
    session.dispose();
  }
  const take: LinearTake = linearTake(c.points.positions, c.poses, space.neutral, b, truth, noise * FACE_WIDTH_M, lo, hi);

  return { space, n, p, c, truth, lo, hi, rest, take, nonlinear, noise };
}

describe('the floor of the rig\'s own noisy face: estimators handed the truth', () => {
  it('0.5 mm noise + 5% missing: the default, the global model and the oracles (a) true q, (b) the truth\'s statistics, (c) the posterior std (table printed)', () => {
    const { space, n, p, c, truth, lo, hi, rest, take, nonlinear, noise } = floorCase();
    // The pipeline in the same run.
    const rows: { name: string; curves: Float64Array }[] = [];
    rows.push({ name: 'directional (the default, cap 4 frames)', curves: solveTake(api, space, c.points, { neutral: 'actor', settings: { temporal: 'directional' } }).curves });
    rows.push({ name: 'global (one weight)', curves: solveTake(api, space, c.points, { neutral: 'actor', settings: { temporal: 'global' } }).curves });
    rows.push({ name: 'coupled (full Q by EM, T12)', curves: solveTake(api, space, c.points, { neutral: 'actor', settings: { temporal: 'coupled' } }).curves });

    // Per frame alone: the unbounded minimiser y_t = H_t^-1 c_t (a tiny ridge for what no point sees), and clamped.
    const measured: Float64Array[] = take.info.map((h, t) => {
      const hr = withRidge(h, n, 1e-9);
      const inv = spdInverse(hr, n);
      return Float64Array.from({ length: n }, (_, i) => {
        let s = 0;
        for (let j = 0; j < n; j++) s += inv[i * n + j] * take.data[t][j];
        return s;
      });
    });
    const perFrame = new Float64Array(n * p);
    for (let t = 0; t < p; t++) for (let j = 0; j < n; j++) perFrame[j * p + t] = measured[t][j];
    rows.push({ name: 'per frame, clamped (no temporal model)', curves: clampCurves(perFrame, lo, hi, p) });

    // (a) The directional model (temporal.h T7-T8) with the true q_k: the directions of the mean H, each direction's
    // process variance from the TRUE curves; the per-direction RTS clamped (T8), and the same model's bounded MAP
    // with every frame's own H_t (what the sweeps T9 converge to).
    const hbar = new Float64Array(n * n);
    for (const h of take.info) for (let i = 0; i < n * n; i++) hbar[i] += h[i] / p;
    const { values: mu, vectors: u } = symmetricEigen(hbar, n);
    const trueQ = new Float64Array(n);
    for (let kk = 0; kk < n; kk++) {
      let s = 0;
      for (let t = 1; t < p; t++) {
        let d = 0;
        for (let j = 0; j < n; j++) d += u[j * n + kk] * (truth[t * n + j] - truth[(t - 1) * n + j]);
        s += d * d;
      }
      trueQ[kk] = Math.max(s / (p - 1), 1e-12);
    }
    const share = Array.from({ length: p }, (_, t) => {
      let tr = 0, trBar = 0;
      for (let j = 0; j < n; j++) {
        tr += take.info[t][j * n + j];
        trBar += hbar[j * n + j];
      }
      return tr / trBar;
    });
    const directional = (q: Float64Array) => {
      const x = new Float64Array(n * p);
      for (let kk = 0; kk < n; kk++) {
        const info = Math.max(mu[kk], 1e-12 * mu[n - 1]);
        const z = measured.map((y) => y.reduce((s, v, j) => s + u[j * n + kk] * v, 0));
        const r = share.map((s) => (s > 0 ? 1 / (info * s) : Infinity));
        const xs = localLevelSmooth(z, r, q[kk]);
        for (let j = 0; j < n; j++) for (let t = 0; t < p; t++) x[j * p + t] += u[j * n + kk] * xs[t];
      }
      return clampCurves(x, lo, hi, p);
    };
    const capped = trueQ.map((q, kk) => Math.max(q, 1 / (Math.max(mu[kk], 1e-12 * mu[n - 1]) * 16)));
    const directionMetric = (q: Float64Array) => {
      const qi = new Float64Array(n * n);
      for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) for (let kk = 0; kk < n; kk++) qi[i * n + j] += (u[i * n + kk] * u[j * n + kk]) / q[kk];
      return qi;
    };
    const diffuse = (() => {
      const m = new Float64Array(n * n);
      for (let j = 0; j < n; j++) m[j * n + j] = 1e-4;
      return m;
    })();
    const randomWalk = (qi: Float64Array): MotionModel => ({ transition: null, processInverse: qi, mean: Float64Array.from(rest), priorInverse: diffuse });
    const modelA = randomWalk(directionMetric(trueQ));
    const modelACapped = randomWalk(directionMetric(capped));
    rows.push({ name: '(a) directional RTS, true q, cap 4, clamped', curves: directional(capped) });
    rows.push({ name: '(a) directional RTS, true q, no cap, clamped', curves: directional(trueQ) });
    rows.push({ name: '(a) bounded MAP, true q, cap 4 (sweeps\' target)', curves: boundedSmoother(take, modelACapped).curves });
    rows.push({ name: '(a) bounded MAP, true q, no cap', curves: boundedSmoother(take, modelA).curves });

    // (b) The truth's own statistics: a random walk with the full covariance of the true changes; then the truth's
    // mean, covariance and per-slider AR(1) coefficient (a stationary prior: it knows where each slider sits).
    const stats = truthStatistics(truth, n, p);
    const modelB = randomWalk(spdInverse(withRidge(stats.change, n, 1e-6), n));
    const transition = new Float64Array(n * n);
    for (let j = 0; j < n; j++) transition[j * n + j] = stats.ar[j];
    const modelAr: MotionModel = {
      transition,
      processInverse: spdInverse(withRidge(stats.residual, n, 1e-6), n),
      mean: stats.mean,
      priorInverse: spdInverse(withRidge(stats.cov, n, 1e-6), n),
    };
    const smoothB = gaussianSmoother(take, modelB);
    const smoothAr = gaussianSmoother(take, modelAr);
    const smoothA = gaussianSmoother(take, modelA);
    rows.push({ name: '(b) random walk, true change covariance, clamped', curves: clampCurves(smoothB.curves, lo, hi, p) });
    rows.push({ name: '(b) random walk, true change covariance, bounded MAP', curves: boundedSmoother(take, modelB).curves });
    rows.push({ name: '(b) AR(1), true mean + covariance, clamped', curves: clampCurves(smoothAr.curves, lo, hi, p) });
    rows.push({ name: '(b) AR(1), true mean + covariance, bounded MAP', curves: boundedSmoother(take, modelAr).curves });

    const fmt = (v: number) => v.toFixed(4);
    const lines = rows.map((r) => `  ${r.name}: ${fmt(weightMae(r.curves, truth, n, p))}`);

    // (c) The posterior std of the linear smoothers (unbounded): expected MAE ~ sqrt(2/pi) std per slider and
    // frame; a slider the points do not see is at its prior (the random walk's diffuse one: capped at the error of
    // holding it at rest, which any estimator can do).
    const atRest = Float64Array.from({ length: n }, (_, j) => {
      let s = 0;
      for (let t = 0; t < p; t++) s += Math.abs(truth[t * n + j] - rest[j]);
      return s / p;
    });
    const expected = (variance: Float64Array, capAtRest: boolean) =>
      Float64Array.from({ length: n }, (_, j) => {
        let s = 0;
        for (let t = 0; t < p; t++) s += Math.sqrt((2 / Math.PI) * variance[j * p + t]);
        return capAtRest ? Math.min(s / p, atRest[j]) : s / p;
      });
    const cr = {
      '(c) posterior std, directional true q (random walk)': expected(smoothA.variance!, true),
      '(c) posterior std, true change covariance (random walk)': expected(smoothB.variance!, true),
      '(c) posterior std, AR(1) true mean + covariance': expected(smoothAr.variance!, false),
    };
    for (const [name, v] of Object.entries(cr)) lines.push(`  ${name}: expected ${fmt(v.reduce((a, x) => a + x, 0) / n)}`);
    lines.push(`  (the rig is linear to ${nonlinear.toExponential(1)} rig units; noise ${(noise * FACE_WIDTH_M * 1000).toFixed(2)} mm; holding every slider at rest: ${fmt(atRest.reduce((a, x) => a + x, 0) / n)})`);

    // Per slider: each estimator's contribution to the MAE (slider MAE / N), the worst of the default first.
    const perSlider = rows.map((r) => sliderMae(r.curves, truth, n, p));
    const order = Array.from({ length: n }, (_, j) => j).sort((x, y) => perSlider[0][y] - perSlider[0][x]);
    const pick = ['directional (the default, cap 4 frames)', 'coupled (full Q by EM, T12)', '(a) bounded MAP, true q, no cap', '(b) random walk, true change covariance, clamped', '(b) AR(1), true mean + covariance, bounded MAP'].map((name) => rows.findIndex((r) => r.name === name));
    const crA = cr['(c) posterior std, directional true q (random walk)'];
    const crAr = cr['(c) posterior std, AR(1) true mean + covariance'];
    const sliderLines = order.slice(0, 16).map((j) => {
      const cells = pick.map((i) => fmt(perSlider[i][j] / n)).join(' / ');
      return `  ${space.sliderNames[j]}: ${cells} | (c) ${fmt(crA[j] / n)} / ${fmt(crAr[j] / n)} (truth's mean ${truth.reduce((s, v, i) => (i % n === j ? s + v / p : s), 0).toFixed(2)}, info per frame ${take.info.reduce((s, h) => s + h[j * n + j] / p, 0).toExponential(1)})`;
    });
    console.log(
      `the floor, facecap's own face with 0.5 mm noise + 5% missing (weight MAE):\n${lines.join('\n')}\n` +
        `per slider (contribution to the MAE: ${pick.map((i) => rows[i].name).join(' / ')} | (c) directional / AR(1)):\n${sliderLines.join('\n')}`,
    );
    const mae = (name: string) => weightMae(rows.find((r) => r.name === name)!.curves, truth, n, p);
    // Handed the truth, the bounded MAPs are no worse than the model before (what makes them a floor); the default
    // is no worse than the model before either.
    expect(mae('coupled (full Q by EM, T12)')).toBeLessThanOrEqual(mae('directional (the default, cap 4 frames)'));
    expect(mae('(b) AR(1), true mean + covariance, bounded MAP')).toBeLessThan(mae('directional (the default, cap 4 frames)'));
    expect(mae('(a) bounded MAP, true q, no cap')).toBeLessThan(mae('directional (the default, cap 4 frames)') + 0.005);
  }, 600_000);

  it('the full process covariance estimated from the noisy take by EM (no truth; the true pose and linear rig kept), figures per iteration', () => {
    const { n, p, truth, lo, hi, rest, take } = floorCase();
    // Start: every slider moving 0.02 per frame, independently (the truth's mean |change| is 0.008).
    const start = new Float64Array(n * n);
    for (let j = 0; j < n; j++) start[j * n + j] = 0.02 ** 2;
    const trace: string[] = [];
    const q = emProcessCovariance(take, start, Float64Array.from(rest), 30, (it, _q, curves) => {
      if (it % 5 === 4 || it < 3) trace.push(`${it + 1}: ${weightMae(clampCurves(curves, lo, hi, p), truth, n, p).toFixed(4)}`);
    });
    const model: MotionModel = { transition: null, processInverse: spdInverse(q, n), mean: Float64Array.from(rest), priorInverse: (() => {
      const m = new Float64Array(n * n);
      for (let j = 0; j < n; j++) m[j * n + j] = 1e-4;
      return m;
    })() };
    const clamped = weightMae(clampCurves(gaussianSmoother(take, model).curves, lo, hi, p), truth, n, p);
    const bounded = weightMae(boundedSmoother(take, model).curves, truth, n, p);
    console.log(`EM full Q from the noisy take: clamped MAE by iteration ${trace.join(', ')}; final clamped ${clamped.toFixed(4)}, bounded MAP ${bounded.toFixed(4)}`);
    expect(bounded).toBeLessThan(0.1068);
  }, 600_000);

  it('a mean-reverting model (AR(1)) fitted by EM on the noisy take itself, and where the coupled model loses against EM (table printed)', () => {
    const { space, n, p, c, truth, lo, hi, rest, take } = floorCase();
    const fmt = (v: number) => v.toFixed(4);
    const lines: string[] = [];
    const row = (name: string, curves: Float64Array) => {
      const v = weightMae(curves, truth, n, p);
      lines.push(`  ${name}: ${fmt(v)}`);
      return v;
    };
    // The pipeline in the same run.
    const directional = row('directional (the default)', solveTake(api, space, c.points, { neutral: 'actor', settings: { temporal: 'directional' } }).curves);
    const coupled = row('coupled (T12)', solveTake(api, space, c.points, { neutral: 'actor', settings: { temporal: 'coupled' } }).curves);
    // Measured once and kept in docs/solver.md rather than re-run here: the observability prior off (0.0432) and 16
    // sweeps (0.0378) do not close coupled's gap; nor a full A (0.0507, over-fitted: the likelihood rises as A shrinks).

    // The core's approximation of each frame's information (T7): rho_t H_bar in place of H_t, with the frame's own
    // unbounded estimate y_t as its measurement.
    const hbar = new Float64Array(n * n);
    for (const h of take.info) for (let i = 0; i < n * n; i++) hbar[i] += h[i] / p;
    let trBar = 0;
    for (let j = 0; j < n; j++) trBar += hbar[j * n + j];
    const approx: LinearTake = { ...take, info: [], data: [] };
    take.info.forEach((h, t) => {
      let tr = 0;
      for (let j = 0; j < n; j++) tr += h[j * n + j];
      const rho = tr / trBar;
      const y = matVec(spdInverse(withRidge(h, n, 1e-9), n), take.data[t], n);
      const ht = hbar.map((v) => v * rho);
      approx.info.push(ht);
      approx.data.push(matVec(ht, y, n));
    });
    const diffuse = new Float64Array(n * n);
    for (let j = 0; j < n; j++) diffuse[j * n + j] = 1e-4;
    const start = new Float64Array(n * n);
    for (let j = 0; j < n; j++) start[j * n + j] = 0.02 ** 2;
    const walk = (q: Float64Array): MotionModel => ({ transition: null, processInverse: spdInverse(q, n), mean: Float64Array.from(rest), priorInverse: diffuse });
    const iterations = 30;
    const qExact = emProcessCovariance(take, start, Float64Array.from(rest), iterations);
    const rwExact = row(`random walk, full Q by EM on H_t (${iterations} it.), clamped`, clampCurves(gaussianSmoother(take, walk(qExact)).curves, lo, hi, p));
    row('  the same, bounded MAP', boundedSmoother(take, walk(qExact)).curves);
    const qApprox = emProcessCovariance(approx, start, Float64Array.from(rest), iterations);
    row('random walk, full Q by EM on rho_t H_bar (the core\'s T12), clamped', clampCurves(gaussianSmoother(approx, walk(qApprox)).curves, lo, hi, p));
    row('  the same Q, smoothed with H_t, bounded MAP (the sweeps\' target)', boundedSmoother(take, walk(qApprox)).curves);

    // The mean-reverting model fitted on the noisy take (no truth).
    const ar = (fitOn: LinearTake, shape: ArShape, label: string) => {
      const trace: string[] = [];
      const model = emAutoregressive(fitOn, { mean: Float64Array.from(rest), process: start, coefficient: 0.98 }, iterations, shape, (it, _m, curves) => {
        if (it % 10 === 9 || it < 2) trace.push(`${it + 1}: ${fmt(weightMae(clampCurves(curves, lo, hi, p), truth, n, p))}`);
      });
      const clamped = row(`AR(1) ${shape} A by EM on ${label}, clamped (by iteration ${trace.join(', ')})`, clampCurves(gaussianSmoother(fitOn, model).curves, lo, hi, p));
      const bounded = row('  the same model, smoothed with H_t, bounded MAP', boundedSmoother(take, model).curves);
      let roots = 0;
      for (let j = 0; j < n; j++) roots += model.transition![j * n + j] / n;
      lines.push(`    (mean diagonal of A ${roots.toFixed(3)}; |mu - truth's mean| ${fmt(model.mean.reduce((s, m, j) => s + Math.abs(m - truth.reduce((a, v, i) => (i % n === j ? a + v / p : a), 0)), 0) / n)})`);
      return Math.min(clamped, bounded);
    };
    const perSlider = ar(take, 'diagonal', 'H_t');
    console.log(`mean reversion fitted on facecap's own noisy face (0.5 mm + 5% missing; weight MAE):\n${lines.join('\n')}`);
    // Fitted on the take alone (no truth), one coefficient per slider is no worse than the random walk's EM on the
    // same take and beats the pipeline's models (it has the true pose and a linear rig).
    expect(perSlider).toBeLessThanOrEqual(rwExact + 0.001);
    expect(perSlider).toBeLessThan(Math.min(directional, coupled));
  }, 900_000);
});
