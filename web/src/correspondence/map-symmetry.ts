// Left–right symmetry of a correspondence map (issue 27 item 3), free of React and three.js: a point layout's mirror
// pairing (point i ↔ point m(i), midline points paired with themselves), a rig's mirror plane and the mirror vertex
// of a bound vertex, and how far a map is from binding mirrored points to mirrored vertices.
//
// Why: a symmetric smile read through a map whose right side is bound a few millimetres off the mirror of its left
// side asks the solver for an asymmetric pose, so the sliders come out lopsided (mouthSmile_L 0.38 against _R 0.10 on
// a real broad smile through the first MediaPipe → facecap map). The measure below is per mirror pair:
// |x(v(m(i))) − R x(v(i))|, the rest position of the vertex bound to m(i) against the mirror image of the vertex
// bound to i, R the reflection in the rig's mirror plane.
//
// Measured (scripts/make-demo-content.ts, the test map-symmetry.test.ts; the eyelids: eyelid-contours.ts):
// - MediaPipe's canonical face (the pinned Face Mesh's geometry metadata, mediapipe-canonical.ts) is exactly
//   symmetric about x = 0: 220 pairs and 28 midline points, an involution, nearest mirror residual 0, the second
//   nearest ≥ 1.2 mm away. The real actor's tracked face (the fixture's per-frame canonical-space meshes, mean over
//   frames) is not: nearest-to-mirror on it is no involution (61 points disagree, margins down to 0.01 mm), so
//   the pairing comes from the canonical face and the actor's face is only checked against it (median 2.7 mm).
// - facecap's head is symmetric about a plane tilted 1.9° (normal 0.9994, −0.0326, −0.0103; through x ≈ 0.001):
//   about x = 0 a vertex's nearest mirror is 2.3 mm off (median, 8.1 mm max), about the fitted plane 0.43 mm (max
//   0.87). Rocketbox's head is symmetric about x = 0 (median 0.19 mm; the back of the head, z < 0.025 m, is not).

export interface MirrorPlane {
  /** Unit normal. */
  normal: [number, number, number];
  /** The plane is normal · x = offset. */
  offset: number;
}

export const X_MIRROR: MirrorPlane = { normal: [1, 0, 0], offset: 0 };

export class MapSymmetryError extends Error {}

/** Reflects point `index` of a 3N array in the plane. */
export function reflect(plane: MirrorPlane, positions: ArrayLike<number>, index: number, out: number[] = [0, 0, 0]): number[] {
  const [nx, ny, nz] = plane.normal;
  const x = positions[3 * index];
  const y = positions[3 * index + 1];
  const z = positions[3 * index + 2];
  const s = 2 * (nx * x + ny * y + nz * z - plane.offset);
  out[0] = x - s * nx;
  out[1] = y - s * ny;
  out[2] = z - s * nz;
  return out;
}

export interface NearestMirrors {
  /** For each point, the point nearest to its mirror image (itself on the midline). */
  index: Int32Array;
  /** That distance, in the positions' units. */
  residual: Float64Array;
}

/** For each of the N points (3N positions; NaN points skipped, index −1), the point nearest to its mirror image. */
export function nearestMirrors(positions: ArrayLike<number>, plane: MirrorPlane): NearestMirrors {
  const n = positions.length / 3;
  const index = new Int32Array(n).fill(-1);
  const residual = new Float64Array(n).fill(NaN);
  const q = [0, 0, 0];
  for (let i = 0; i < n; i++) {
    if (!Number.isFinite(positions[3 * i])) continue;
    reflect(plane, positions, i, q);
    const nearest = nearestPoint(positions, q);
    index[i] = nearest.index;
    residual[i] = Math.sqrt(nearest.squared);
  }
  return { index, residual };
}

/** The point of a 3N array nearest to p (NaN points never), with its squared distance. */
export function nearestPoint(positions: ArrayLike<number>, p: ArrayLike<number>, allowed?: ArrayLike<number>): { index: number; squared: number } {
  let best = -1;
  let bestSquared = Infinity;
  const count = allowed ? allowed.length : positions.length / 3;
  for (let k = 0; k < count; k++) {
    const m = allowed ? allowed[k] : k;
    const d = (positions[3 * m] - p[0]) ** 2 + (positions[3 * m + 1] - p[1]) ** 2 + (positions[3 * m + 2] - p[2]) ** 2;
    if (d < bestSquared) {
      bestSquared = d;
      best = m;
    }
  }
  return { index: best, squared: bestSquared };
}

export interface FitMirrorPlaneOptions {
  /** Starting plane; the fit refines it. */
  initial: MirrorPlane;
  iterations: number;
  /** Share of the points, those with the smallest nearest-mirror residual, that fit the plane (the rest may be
   *  parts that are not symmetric: Rocketbox's back of the head). */
  keep: number;
}

export const FIT_MIRROR_PLANE_DEFAULTS: FitMirrorPlaneOptions = { initial: X_MIRROR, iterations: 12, keep: 0.5 };

/**
 * The plane a point cloud is most nearly symmetric about: pair each point with the point nearest to its mirror
 * image, keep the best-paired share, take the normal along their differences (each turned to +x) and the offset
 * from their midpoints, and repeat. facecap: the median residual 2.3 mm → 0.43 mm in five rounds.
 */
export function fitMirrorPlane(positions: ArrayLike<number>, options: Partial<FitMirrorPlaneOptions> = {}): MirrorPlane {
  const { initial, iterations, keep } = { ...FIT_MIRROR_PLANE_DEFAULTS, ...options };
  let plane: MirrorPlane = { normal: [...initial.normal], offset: initial.offset };
  for (let round = 0; round < iterations; round++) {
    const { index, residual } = nearestMirrors(positions, plane);
    const order = Array.from(residual.keys()).filter((i) => index[i] >= 0).sort((a, b) => residual[a] - residual[b]);
    const kept = order.slice(0, Math.max(3, Math.floor(order.length * keep)));
    const sum = [0, 0, 0];
    for (const i of kept) {
      const j = index[i];
      if (j === i) continue;
      const d = [0, 1, 2].map((a) => positions[3 * i + a] - positions[3 * j + a]);
      const sign = d[0] * plane.normal[0] + d[1] * plane.normal[1] + d[2] * plane.normal[2] >= 0 ? 1 : -1;
      for (let a = 0; a < 3; a++) sum[a] += sign * d[a];
    }
    const length = Math.hypot(sum[0], sum[1], sum[2]);
    if (!(length > 0)) break;
    const normal: [number, number, number] = [sum[0] / length, sum[1] / length, sum[2] / length];
    let offset = 0;
    for (const i of kept) {
      const j = index[i];
      for (let a = 0; a < 3; a++) offset += (normal[a] * (positions[3 * i + a] + positions[3 * j + a])) / 2;
    }
    plane = { normal, offset: offset / kept.length };
  }
  return plane;
}

/**
 * A layout's mirror pairing from a symmetric face of it (MediaPipe: its canonical face): each point's nearest
 * mirror. Throws MapSymmetryError naming the points when that is not an involution (m(m(i)) = i) or a residual
 * exceeds `tolerance` (the positions' units).
 */
export function mirrorPairing(positions: ArrayLike<number>, plane: MirrorPlane = X_MIRROR, tolerance = Infinity): Int32Array {
  const { index, residual } = nearestMirrors(positions, plane);
  const bad: string[] = [];
  index.forEach((j, i) => {
    if (j < 0 || index[j] !== i) bad.push(`${i}→${j}→${j < 0 ? -1 : index[j]}`);
    else if (residual[i] > tolerance) bad.push(`${i}→${j} (${residual[i].toPrecision(3)} off)`);
  });
  if (bad.length > 0) throw new MapSymmetryError(`map-symmetry: the nearest-mirror pairing is not an involution within ${tolerance}: ${bad.slice(0, 12).join(', ')}${bad.length > 12 ? ', …' : ''}`);
  return index;
}

/** True when m is a pairing of 0..N−1: m(m(i)) = i for every i. */
export function isInvolution(m: ArrayLike<number>): boolean {
  for (let i = 0; i < m.length; i++) if (m[i] < 0 || m[i] >= m.length || m[m[i]] !== i) return false;
  return true;
}

export interface PairAsymmetry {
  /** Point index i ≤ m(i). */
  point: number;
  mirror: number;
  /** |x(v(m(i))) − R x(v(i))|, in millimetres. */
  distance: number;
}

export interface MapAsymmetry {
  /** Pairs measured (i ≤ m(i), both bound; midline points count once). */
  pairs: number;
  mean: number;
  max: number;
  /** The worst pairs, largest first. */
  worst: PairAsymmetry[];
  /** Every measured pair, in point order. */
  all: PairAsymmetry[];
}

/**
 * How far a map is from symmetric. bound: 3K rest positions of the vertices the K points are bound to (NaN for
 * unbound points), in rig units; mirror: the layout's pairing; plane: the rig's mirror plane; mmPerUnit: the
 * rig's scale (facecap 100: decimetres; Rocketbox 1000: metres).
 */
export function mapAsymmetry(bound: ArrayLike<number>, mirror: ArrayLike<number>, plane: MirrorPlane, mmPerUnit: number, worstCount = 8): MapAsymmetry {
  const all: PairAsymmetry[] = [];
  const q = [0, 0, 0];
  for (let i = 0; i < mirror.length; i++) {
    const j = mirror[i];
    if (j < i || !Number.isFinite(bound[3 * i]) || !Number.isFinite(bound[3 * j])) continue;
    reflect(plane, bound, i, q);
    const distance = Math.hypot(bound[3 * j] - q[0], bound[3 * j + 1] - q[1], bound[3 * j + 2] - q[2]) * mmPerUnit;
    all.push({ point: i, mirror: j, distance });
  }
  const mean = all.reduce((s, p) => s + p.distance, 0) / Math.max(1, all.length);
  const max = all.reduce((s, p) => Math.max(s, p.distance), 0);
  const worst = [...all].sort((a, b) => b.distance - a.distance).slice(0, worstCount);
  return { pairs: all.length, mean, max, worst, all };
}

/**
 * The mirror plane of a face whose pairing is known (a tracked actor's neutral, in camera space): the normal along
 * the summed differences x_i − x_m(i) (each turned toward +x), the offset from the pairs' midpoints.
 */
export function planeFromPairing(positions: ArrayLike<number>, mirror: ArrayLike<number>): MirrorPlane {
  const sum = [0, 0, 0];
  for (let i = 0; i < mirror.length; i++) {
    const j = mirror[i];
    if (j === i || !Number.isFinite(positions[3 * i]) || !Number.isFinite(positions[3 * j])) continue;
    const d = [0, 1, 2].map((a) => positions[3 * i + a] - positions[3 * j + a]);
    const sign = d[0] >= 0 ? 1 : -1;
    for (let a = 0; a < 3; a++) sum[a] += sign * d[a];
  }
  const length = Math.hypot(sum[0], sum[1], sum[2]);
  if (!(length > 0)) throw new MapSymmetryError('map-symmetry: no mirrored pair to fit a plane on');
  const normal: [number, number, number] = [sum[0] / length, sum[1] / length, sum[2] / length];
  let offset = 0;
  let count = 0;
  for (let i = 0; i < mirror.length; i++) {
    const j = mirror[i];
    if (!Number.isFinite(positions[3 * i]) || !Number.isFinite(positions[3 * j])) continue;
    for (let a = 0; a < 3; a++) offset += (normal[a] * (positions[3 * i + a] + positions[3 * j + a])) / 2;
    count++;
  }
  return { normal, offset: offset / count };
}

/** The mirror-symmetrised face: each point averaged with its mirror's mirror image, (x_i + R x_m(i)) / 2. */
export function symmetrise(positions: ArrayLike<number>, mirror: ArrayLike<number>, plane: MirrorPlane): Float64Array {
  const out = new Float64Array(positions.length);
  const q = [0, 0, 0];
  for (let i = 0; i < mirror.length; i++) {
    reflect(plane, positions, mirror[i], q);
    for (let a = 0; a < 3; a++) out[3 * i + a] = (positions[3 * i + a] + q[a]) / 2;
  }
  return out;
}
