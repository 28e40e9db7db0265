import { describe, expect, it } from 'vitest';
import { mapToArkit } from './arkit-names';
import { EYE_LOOK_DOWN_DEG, EYE_LOOK_IN_DEG, EYE_LOOK_OUT_DEG, eyeAngles } from './eye-angles';
import { facecapRecordedEyes, facecapTakeCurves } from './test-fixtures';

const DEGREE = Math.PI / 180;

/** Least squares by the normal equations: the x minimising Σ (rows[i] · x − y[i])². */
function leastSquares(rows: number[][], y: number[]): number[] {
  const k = rows[0].length;
  const m = Array.from({ length: k }, (_, a) => [
    ...Array.from({ length: k }, (_, b) => rows.reduce((s, r) => s + r[a] * r[b], 0)),
    rows.reduce((s, r, i) => s + r[a] * y[i], 0),
  ]);
  for (let a = 0; a < k; a++) {
    for (let b = 0; b < k; b++) {
      if (b === a) continue;
      const f = m[b][a] / m[a][a];
      for (let c = a; c <= k; c++) m[b][c] -= f * m[a][c];
    }
  }
  return m.map((r, a) => r[k] / r[a]);
}

// facecap's recorded take: its 52 weights and its recorded eye rotations, both eyes stacked frame by frame, with the
// rows of the model in eye-angles.ts (yaw: out and in weights signed per eye; pitch: down; up is 0 all take long).
function facecapFit() {
  const curves = facecapTakeCurves();
  const recorded = facecapRecordedEyes();
  const n = curves.sliderNames.length;
  const w = (name: string, t: number) => curves.values[t * n + curves.sliderNames.indexOf(name)];
  const yawRows: number[][] = [];
  const yaw: number[] = [];
  const pitchRows: number[][] = [];
  const pitch: number[] = [];
  for (let t = 0; t < curves.frameCount; t++) {
    for (const [side, toward, eye] of [['L', 1, recorded.left], ['R', -1, recorded.right]] as const) {
      yawRows.push([toward * w(`eyeLookOut_${side}`, t), -toward * w(`eyeLookIn_${side}`, t), 1]);
      yaw.push(eye.yaw[t] / DEGREE);
      pitchRows.push([w(`eyeLookDown_${side}`, t) - w(`eyeLookUp_${side}`, t), 1]);
      pitch.push(eye.pitch[t] / DEGREE);
    }
  }
  const withoutOffset = (rows: number[][]) => rows.map((r) => r.slice(0, -1));
  const eyes = eyeAngles(curves, mapToArkit(curves.sliderNames));
  if (!eyes) throw new Error('facecap maps all eight eyeLook shapes');
  return { curves, recorded, eyes, w, yawRows, yaw, pitchRows, pitch, withoutOffset };
}

describe('eye angles from the eyeLook sliders', () => {
  const fit = facecapFit();

  it('have the gains a least-squares fit on facecap’s recorded eye rotations finds', () => {
    const [out, inward] = leastSquares(fit.withoutOffset(fit.yawRows), fit.yaw);
    const [down] = leastSquares(fit.withoutOffset(fit.pitchRows), fit.pitch);
    console.log(`eye gains, degrees per unit weight: out ${out.toFixed(3)}, in ${inward.toFixed(3)}, down ${down.toFixed(3)}`);
    expect(EYE_LOOK_OUT_DEG).toBeCloseTo(out, 1);
    expect(EYE_LOOK_IN_DEG).toBeCloseTo(inward, 1);
    expect(EYE_LOOK_DOWN_DEG).toBeCloseTo(down, 1);
  });

  it('measure from the eyes’ rest at the identity: a fit with an offset finds none', () => {
    // The GLB's own node rotations (about 10° down) are only the take's first key, when the eyes already look down.
    expect(Math.abs(leastSquares(fit.yawRows, fit.yaw)[2])).toBeLessThan(0.02);
    expect(Math.abs(leastSquares(fit.pitchRows, fit.pitch)[1])).toBeLessThan(0.02);
  });

  it('follow facecap’s recorded eye rotations within 0.05° on average and 0.1° at worst, each eye and axis', () => {
    const { eyes } = fit;
    const report: string[] = [];
    for (const side of ['left', 'right'] as const) {
      for (const axis of ['yaw', 'pitch'] as const) {
        const errors = eyes[side][axis].map((v, t) => Math.abs(v - fit.recorded[side][axis][t]) / DEGREE);
        const mean = errors.reduce((s, e) => s + e, 0) / errors.length;
        const worst = Math.max(...errors);
        report.push(`${side} ${axis} ${mean.toFixed(3)}°/${worst.toFixed(3)}°`);
        expect(mean).toBeLessThan(0.05);
        expect(worst).toBeLessThan(0.1);
      }
    }
    console.log(`eye angles vs recorded, mean/worst: ${report.join(', ')}`);
  });

  it('turn the gaze the way the weights name it: out for the left eye and in for the right are toward +X, down is +pitch', () => {
    const { curves, recorded, eyes, w } = fit;
    const frames = (name: string, above: number) => [...Array(curves.frameCount).keys()].filter((t) => w(name, t) > above);
    // The take looks toward the subject's left and down for long stretches, and inward with the left eye now and then.
    for (const t of frames('eyeLookOut_L', 0.2)) expect(Math.min(recorded.left.yaw[t], eyes.left.yaw[t])).toBeGreaterThan(5 * DEGREE);
    for (const t of frames('eyeLookIn_R', 0.2)) expect(Math.min(recorded.right.yaw[t], eyes.right.yaw[t])).toBeGreaterThan(5 * DEGREE);
    for (const t of frames('eyeLookIn_L', 0.05)) expect(Math.max(recorded.left.yaw[t], eyes.left.yaw[t])).toBeLessThan(-1 * DEGREE);
    for (const t of frames('eyeLookDown_L', 0.5)) expect(Math.min(recorded.left.pitch[t], eyes.left.pitch[t])).toBeGreaterThan(14 * DEGREE);
    expect(frames('eyeLookOut_L', 0.2).length).toBeGreaterThan(20);
    expect(frames('eyeLookIn_R', 0.2).length).toBeGreaterThan(20);
    expect(frames('eyeLookIn_L', 0.05).length).toBeGreaterThan(10);
    expect(frames('eyeLookDown_L', 0.5).length).toBeGreaterThan(20);
  });

  it('are left out when the rig lacks one of the eight eyeLook shapes', () => {
    const curves = facecapTakeCurves();
    const names = curves.sliderNames.map((name) => (name === 'eyeLookUp_R' ? 'lookUpRight' : name));
    expect(eyeAngles({ ...curves, sliderNames: names }, mapToArkit(names))).toBeNull();
  });
});
