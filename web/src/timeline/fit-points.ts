// The two point sets the viewer shows together on demand, computed on the main thread from what a solve already
// sent us (no worker round trip per frame):
//  - the fitted rig points f(S_t) of the linearised rig (eq. 3.5: Neutral_rig + Σ_j (g(A_j, B_j, S_j) − Neutral_rig),
//    g piecewise-linear between states and clamped, eq. 3.4);
//  - the tracked points carried onto the rig (eq. 3.17: Target = s_z R_z (Track − Neutral_track) + Neutral_rig, with
//    the neutral and the per-zone transforms of the solve's neutral estimation), the fixed target of METHOD.md.
// Both match the solver core's own gl_session_evaluate / gl_session_targets (fit-points.test.ts).
import type { RigSpace } from '../domain/rig-space';

/** f(S) of eq. 3.5 for slider values S (N, solver order) → out (3K). */
export function evaluateRigSpace(space: RigSpace, values: ArrayLike<number>, out = new Float64Array(3 * space.pointCount)): Float64Array {
  const size = 3 * space.pointCount;
  out.set(space.neutral.subarray(0, size));
  for (let j = 0; j < space.sliderNames.length; j++) {
    const first = space.stateOffsets[j];
    const last = space.stateOffsets[j + 1] - 1;
    const x = values[j];
    const B = space.stateValues;
    // Segment l with B_l ≤ x ≤ B_{l+1}, clamped outside [B_first, B_last] (eq. 3.4).
    let l = first;
    let a = 0;
    if (last > first) {
      if (x >= B[last]) {
        l = last - 1;
        a = 1;
      } else if (x > B[first]) {
        while (x > B[l + 1]) l++;
        a = (x - B[l]) / (B[l + 1] - B[l]);
      }
    }
    const p0 = l * size;
    const p1 = Math.min(l + 1, last) * size;
    const A = space.statePositions;
    for (let c = 0; c < size; c++) out[c] += A[p0 + c] + a * (A[p1 + c] - A[p0 + c]) - space.neutral[c];
  }
  return out;
}

export interface NeutralAlignment {
  /** Actor's neutral, 3K (track space). */
  trackNeutral: Float64Array;
  /** Per zone, 13 values: R (3×3 column-major), s, t (3). */
  transforms: Float64Array;
  /** Zone of each point. */
  pointZone: Int32Array;
}

/** The fixed target of frame t (eq. 3.17) from the frame's tracked points (3K, NaN where missing). */
export function fixedTarget(space: RigSpace, alignment: NeutralAlignment, track: ArrayLike<number>, out = new Float64Array(3 * space.pointCount)): Float64Array {
  const { trackNeutral, transforms, pointZone } = alignment;
  for (let i = 0; i < space.pointCount; i++) {
    const z = pointZone[i] * 13;
    const s = transforms[z + 9];
    const dx = track[3 * i] - trackNeutral[3 * i];
    const dy = track[3 * i + 1] - trackNeutral[3 * i + 1];
    const dz = track[3 * i + 2] - trackNeutral[3 * i + 2];
    for (let r = 0; r < 3; r++) {
      // R column-major: R[r][c] at transforms[z + 3c + r].
      out[3 * i + r] = s * (transforms[z + r] * dx + transforms[z + 3 + r] * dy + transforms[z + 6 + r] * dz) + space.neutral[3 * i + r];
    }
  }
  return out;
}

/** Distance per point between two 3K point sets (NaN where either is missing). */
export function pointResiduals(a: ArrayLike<number>, b: ArrayLike<number>, out = new Float64Array(a.length / 3)): Float64Array {
  for (let i = 0; i < out.length; i++) out[i] = Math.hypot(a[3 * i] - b[3 * i], a[3 * i + 1] - b[3 * i + 1], a[3 * i + 2] - b[3 * i + 2]);
  return out;
}
