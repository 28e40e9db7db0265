// Axis conversion to the Performance convention: right-handed, Y up, the face looking toward +Z (so +X is the
// subject's left). Given the file's up axis u and face direction f (signed axes), the rotation's rows are
// (u × f, u, f): a signed permutation with determinant +1, so a right-handed file stays right-handed.
import type { SignedAxis } from './import-options';

export type Vec3 = [number, number, number];
/** Row-major 3 x 3. */
export type Mat3 = [Vec3, Vec3, Vec3];

export function axisVector(axis: SignedAxis): Vec3 {
  const s = axis[0] === '-' ? -1 : 1;
  const i = 'xyz'.indexOf(axis[1]);
  const v: Vec3 = [0, 0, 0];
  v[i] = s;
  return v;
}

function cross(a: Vec3, b: Vec3): Vec3 {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

/** The rotation taking file coordinates to Y-up/+Z-forward; throws when up and forward share an axis. */
export function rotationToConvention(up: SignedAxis, forward: SignedAxis): Mat3 {
  if (up[1] === forward[1]) {
    throw new Error(`up axis ${up} and forward axis ${forward} must be different axes`);
  }
  const u = axisVector(up);
  const f = axisVector(forward);
  return [cross(u, f), u, f];
}

export function isIdentity(m: Mat3): boolean {
  return m.every((row, r) => row.every((v, c) => v === (r === c ? 1 : 0)));
}

/** The axis pointing toward a viewer of the C3D screen view: X_SCREEN × Y_SCREEN. */
export function towardScreenViewer(xScreen: SignedAxis, yScreen: SignedAxis): SignedAxis {
  const v = cross(axisVector(xScreen), axisVector(yScreen));
  const i = v.findIndex((x) => x !== 0);
  return `${v[i] > 0 ? '+' : '-'}${'xyz'[i]}` as SignedAxis;
}

/** Applies scale then rotation in place to frame-major xyz triples (NaN stays NaN). */
export function transformPoints(positions: Float64Array, m: Mat3, scale: number): void {
  for (let i = 0; i < positions.length; i += 3) {
    const x = positions[i] * scale;
    const y = positions[i + 1] * scale;
    const z = positions[i + 2] * scale;
    positions[i] = m[0][0] * x + m[0][1] * y + m[0][2] * z;
    positions[i + 1] = m[1][0] * x + m[1][1] * y + m[1][2] * z;
    positions[i + 2] = m[2][0] * x + m[2][1] * y + m[2][2] * z;
  }
}
