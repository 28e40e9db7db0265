// The thesis' additive rig model f(S) on a RigSpace (METHOD.md "Rig model", eq. 3.4–3.5), and how far it is from
// the true rig: f(S) = Neutral_rig + Σ_j (g(A[j], B[j], S_j) − Neutral_rig), g piecewise-linear between states and
// clamped outside [B_0, B_L]. Exact for morph targets (linear in their weights); for joints it is a linearisation.
import type { RigSpace } from '../domain/rig-space';
import { locateState } from './rig-pose';

/** f(S) for slider values in the space's slider order (eq. 3.5). */
export function additivePositions(space: RigSpace, values: ArrayLike<number>): Float64Array {
  const size = 3 * space.pointCount;
  const out = Float64Array.from(space.neutral);
  for (let j = 0; j < space.sliderNames.length; j++) {
    const begin = space.stateOffsets[j];
    const states = space.stateValues.subarray(begin, space.stateOffsets[j + 1]);
    const { l, a } = locateState(states, values[j]);
    const p0 = (begin + l) * size;
    const p1 = p0 + size;
    for (let c = 0; c < size; c++) {
      // eq. 3.4 (weights as corrected in METHOD.md): g = A_l + a (A_{l+1} − A_l)
      const g = a === 0 ? space.statePositions[p0 + c] : space.statePositions[p0 + c] * (1 - a) + space.statePositions[p1 + c] * a;
      out[c] += g - space.neutral[c];
    }
  }
  return out;
}

export interface PointErrors {
  /** Root mean square of the point distances. */
  rms: number;
  /** Largest point distance. */
  max: number;
}

/** Distances between two 3K position arrays. */
export function pointErrors(a: ArrayLike<number>, b: ArrayLike<number>): PointErrors {
  let sum = 0;
  let max = 0;
  const k = a.length / 3;
  for (let i = 0; i < k; i++) {
    const d = Math.hypot(a[3 * i] - b[3 * i], a[3 * i + 1] - b[3 * i + 1], a[3 * i + 2] - b[3 * i + 2]);
    sum += d * d;
    if (d > max) max = d;
  }
  return { rms: Math.sqrt(sum / Math.max(1, k)), max };
}
