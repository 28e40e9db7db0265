// The solver through the WASM module on real data: facecap's own take (97 points posed by the recorded weights
// and moved by the recorded head motion) solved back to the recorded weights, and the bad-input messages.
import * as THREE from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import type { RigSpace } from '../domain/rig-space';
import { loadFacecapCase, weightMae, type FacecapCase } from './facecap-ground-truth';
import { SolverError, type GlissoirApi } from './glissoir-api';
import { retargetPoints, RetargetInputError } from './retarget-input';
import { setUpSession, solveTake } from './solve-take';
import { loadGlissoirNode } from './wasm-node';
import { tilePoints } from '../cli/bench-command';
import { facecapRecordedHead } from '../export/test-fixtures';

let api: GlissoirApi;
let facecap: FacecapCase;

beforeAll(async () => {
  api = await loadGlissoirNode();
  facecap = await loadFacecapCase();
});

describe('facecap solved back to its recorded weights', () => {
  it('fast: every frame, weight MAE and energies', () => {
    const n = facecap.space.sliderNames.length;
    const p = facecap.points.frameCount;
    const r = solveTake(api, facecap.space, facecap.points, { neutral: 'mean', settings: {} });
    const mae = weightMae(r.curves, facecap.weights, n, p);
    console.log(`fast: weight MAE ${mae.toFixed(4)} over ${p} frames x ${n} sliders, energy fixed ${r.summary.energyFixed.toFixed(2)}, realigned ${r.summary.energyRealigned.toFixed(4)}, ${r.solveSeconds.toFixed(3)} s`);
    // Measured 0.092 with the mean neutral (the take's neutral frames still carry ~0.09 of weight on average).
    expect(mae).toBeLessThan(0.12);
    expect(r.curves.every(Number.isFinite)).toBe(true);
    // The realigned energy is the head motion removed: far below the fixed one.
    expect(r.summary.energyRealigned).toBeLessThan(0.01 * r.summary.energyFixed);
    // jawOpen follows the recording: correlation of the solved and recorded curves.
    const j = facecap.space.sliderNames.indexOf('jawOpen');
    const solved = Array.from({ length: p }, (_, t) => r.curves[j * p + t]);
    const recorded = Array.from({ length: p }, (_, t) => facecap.weights[t * n + j]);
    expect(correlation(solved, recorded)).toBeGreaterThan(0.9);
  });

  it('neutral refinement (beyond the thesis) lowers the energy and the weight error', () => {
    const n = facecap.space.sliderNames.length;
    const p = facecap.points.frameCount;
    const plain = solveTake(api, facecap.space, facecap.points, { neutral: 'mean', settings: {} });
    const refined = solveTake(api, facecap.space, facecap.points, { neutral: 'mean', settings: {}, refineNeutral: 4 });
    const before = weightMae(plain.curves, facecap.weights, n, p);
    const after = weightMae(refined.curves, facecap.weights, n, p);
    console.log(`refine-neutral 4: weight MAE ${before.toFixed(4)} -> ${after.toFixed(4)}, energy ${plain.summary.energyRealigned.toFixed(3)} -> ${refined.summary.energyRealigned.toFixed(3)}`);
    expect(after).toBeLessThan(before);
    expect(refined.summary.energyRealigned).toBeLessThan(0.1 * plain.summary.energyRealigned);
  });

  it('reference (Algorithms 1-2) on the first 60 frames: slower, and no lower an energy than fast', () => {
    const n = facecap.space.sliderNames.length;
    const p = facecap.points.frameCount;
    const frames = 60;
    const ref = solveTake(api, facecap.space, facecap.points, { neutral: 'mean', settings: { method: 'reference', referenceMonotone: true }, referenceFrames: frames });
    const fast = api.createSession();
    setUpSession(fast, facecap.space, facecap.points);
    fast.estimateNeutral('mean');
    fast.setSolveSettings({});
    fast.solveRange(0, p);
    const fastEnergy = fast.frameEnergies().realigned.subarray(0, frames).reduce((a, b) => a + b, 0);
    const fastCurves = fast.curves();
    // The timeline's frame-major copy holds the same numbers, transposed.
    const byFrame = fast.curves('frame-major');
    const blendedByFrame = fast.blendedCurves('frame-major').values;
    for (const [j, t] of [[0, 0], [n - 1, 7], [17, p - 1]]) {
      expect(byFrame[t * n + j]).toBe(fastCurves[j * p + t]);
      expect(blendedByFrame[t * n + j]).toBe(fastCurves[j * p + t]); // no corrections: the blend is the solve
    }
    fast.dispose();
    const refMae = weightMae(ref.curves, facecap.weights, n, p, frames);
    const fastMae = weightMae(fastCurves, facecap.weights, n, p, frames);
    console.log(`reference: ${ref.summary.iterations} iterations, weight MAE ${refMae.toFixed(4)}, energy ${ref.summary.energyRealigned.toFixed(4)}; fast on the same frames: MAE ${fastMae.toFixed(4)}, energy ${fastEnergy.toFixed(4)}`);
    expect(ref.summary.framesSolved).toBe(frames);
    expect(fastEnergy).toBeLessThanOrEqual(ref.summary.energyRealigned);
    expect(refMae).toBeLessThan(0.3);
  });

  // How long the re-blend takes is a figure of `npm run bench` (wasm.correctionReblend), not an assertion here: the
  // machines are shared and noisy.
  it('re-blends a 5,220-frame take when a correction key is added or moved', () => {
    const { points } = tilePoints(facecap.points, 5220);
    const s = api.createSession();
    try {
      setUpSession(s, facecap.space, points);
      s.estimateNeutral('mean');
      s.setSolveSettings({ realign: 0 });
      s.solveRange(0, 5220);
      const n = s.sliderCount;
      const key = s.curves().filter((_, i) => i % 5220 === 100);
      key[facecap.space.sliderNames.indexOf('jawOpen')] = 1;
      const jaw = facecap.space.sliderNames.indexOf('jawOpen');
      s.setCorrection(100, key);
      const { values, mask } = s.blendedCurves();
      expect(values[jaw * 5220 + 100]).toBeCloseTo(1, 9);
      expect(mask[100]).toBe(1);
      expect(values.length).toBe(n * 5220);
      s.removeCorrection(100);
      s.setCorrection(110, key);
      const moved = s.blendedCurves();
      expect(moved.values[jaw * 5220 + 110]).toBeCloseTo(1, 9);
      expect(moved.mask[110]).toBe(1);
    } finally {
      s.dispose();
    }
  });
});

describe('bad input is refused with a message naming it', () => {
  function session(space: RigSpace = facecap.space) {
    const s = api.createSession();
    s.setRigSpace(space);
    return s;
  }

  it('an all-NaN frame is held from the previous one and reported', () => {
    const pts = { ...facecap.points, positions: facecap.points.positions.slice() };
    const k3 = 3 * pts.names.length;
    pts.positions.fill(NaN, 40 * k3, 41 * k3);
    const r = solveTake(api, facecap.space, pts, { neutral: 'mean', settings: {} });
    expect(r.warnings).toContain('frame 40: no tracked point (all NaN); sliders held from the previous frame');
    expect(r.summary.heldFrames).toBe(1);
    expect(r.curves.every(Number.isFinite)).toBe(true);
  });

  it('mismatched point names between the map and the performance', () => {
    const perf = { ...facecap.performance, pointNames: facecap.performance.pointNames.map((n, i) => (i === 3 ? 'renamed' : n)) };
    const map = { zones: [{ id: 'all', label: 'All', closed: false }], points: facecap.points.names.map((name, i) => ({ name, vertex: facecap.points.vertices[i], zone: 'all' })) };
    expect(() => retargetPoints(perf, map, 'm.json')).toThrow(RetargetInputError);
    expect(() => retargetPoints(perf, map, 'm.json')).toThrow(`m.json: 1 point(s) of the map are not in the performance ${perf.source}: "${facecap.points.names[3]}"`);
  });

  it('an empty take', () => {
    const s = session();
    expect(() => s.setPerformance(97, 0, new Float32Array(0))).toThrow('performance: the take is empty (0 frames)');
    s.dispose();
  });

  it('a collinear zone', () => {
    const s = session();
    const pts = facecap.points;
    const positions = pts.positions.slice();
    // Zone 0's points put on one line in every frame.
    const members = [...pts.pointZone.keys()].filter((i) => pts.pointZone[i] === 0);
    for (let t = 0; t < pts.frameCount; t++)
      members.forEach((i, m) => positions.set([m, 2 * m, 3 * m], (t * 97 + i) * 3));
    s.setZones(pts.pointZone, pts.zoneNames);
    s.setPerformance(97, pts.frameCount, positions);
    expect(() => s.estimateNeutral('mean-zones')).toThrow(`neutral: zone "${pts.zoneNames[0]}": its points are collinear or coincident, so its alignment is undefined`);
    s.dispose();
  });

  it('unsorted and duplicate states', () => {
    const space = { ...facecap.space, stateValues: facecap.space.stateValues.slice() };
    const s = api.createSession();
    space.stateValues[space.stateOffsets[4]] = 2; // slider 4: states 2, 1
    expect(() => s.setRigSpace(space)).toThrow(/^rig space: slider 4 states are not strictly increasing \(state 0 = 2\.0+, state 1 = 1\.0+\): unsorted or duplicate states$/);
    space.stateValues[space.stateOffsets[4]] = 1; // slider 4: states 1, 1
    expect(() => s.setRigSpace(space)).toThrow(SolverError);
    expect(() => s.setRigSpace(space)).toThrow(/slider 4 states are not strictly increasing .*unsorted or duplicate states/);
    s.dispose();
  });
});

function correlation(a: number[], b: number[]): number {
  const ma = a.reduce((x, y) => x + y, 0) / a.length;
  const mb = b.reduce((x, y) => x + y, 0) / b.length;
  let sab = 0, saa = 0, sbb = 0;
  for (let i = 0; i < a.length; i++) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) ** 2;
    sbb += (b[i] - mb) ** 2;
  }
  return sab / Math.sqrt(saa * sbb);
}

// The head motion the solve removes, given back as a rotation per frame: facecap's 97 points were moved by the
// recorded head motion (facecap_pose.csv, grp_transform), so the solve must find the same rotations, about the same
// axes and the same way round. Both are compared relative to frame 0 (the solve's are relative to an estimated
// neutral): R_t R_0^-1, the recorded one re-expressed about the rig's axes (test-fixtures.ts).
const quaternion = (q: ArrayLike<number>, t: number) => new THREE.Quaternion(q[4 * t], q[4 * t + 1], q[4 * t + 2], q[4 * t + 3]).normalize();
const sinceFirst = (q: ArrayLike<number>, t: number) => quaternion(q, t).multiply(quaternion(q, 0).invert());

describe('head rotations from the whole-face pose', () => {
  it('recover the recorded head motion of facecap’s take, axis by axis', () => {
    const p = facecap.points.frameCount;
    const r = solveTake(api, facecap.space, facecap.points, { neutral: 'mean', settings: {} });
    const recorded = facecapRecordedHead();
    expect(r.head).toHaveLength(4 * p);
    // Per frame, the angle between the solved and the recorded rotation since frame 0, in degrees; and the same
    // with the solved one inverted or about unturned axes, which a wrong convention would match instead.
    const degrees = (a: THREE.Quaternion, b: THREE.Quaternion) => (a.angleTo(b) * 180) / Math.PI;
    let worst = 0;
    let sum = 0;
    let inverted = 0;
    let largest = 0;
    for (let t = 1; t < p; t++) {
      const solved = sinceFirst(r.head, t);
      const truth = sinceFirst(recorded, t);
      const error = degrees(solved, truth);
      worst = Math.max(worst, error);
      sum += error;
      inverted += degrees(solved.clone().invert(), truth);
      largest = Math.max(largest, degrees(truth, new THREE.Quaternion()));
    }
    const mean = sum / (p - 1);
    console.log(
      `head rotation vs recorded, ${p} frames: mean error ${mean.toFixed(3)}°, worst ${worst.toFixed(3)}° ` +
        `(the head turns up to ${largest.toFixed(1)}°; inverted, the mean error would be ${(inverted / (p - 1)).toFixed(2)}°)`,
    );
    expect(largest).toBeGreaterThan(3); // the take does move the head
    expect(mean).toBeLessThan(0.4);
    expect(worst).toBeLessThan(1);
    expect(inverted / (p - 1)).toBeGreaterThan(10 * mean);
  });
});
