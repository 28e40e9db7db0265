// A rig's eyelid margins, from its rest positions, its head mesh's triangles and what its eyeBlink slider moves, and
// MediaPipe 468's eye contours. Free of React and three.js. Used by scripts/make-demo-content.ts to bind each lid
// landmark to the rig's lid margin (and the ring around it to the skin around the margin), and by
// map-symmetry.test.ts to check the shipped maps.
//
// - The eye opening: in the eye box (around the two eye-corner anchors), the triangles whose three vertices are on
//   the front surface (no head vertex within 2 mm across the face lies 6 mm in front of it) and their boundary
//   loops, coincident vertices merged. The opening is the loop the blink moves most (the most vertices moved by
//   over a quarter of the most the blink moves any front vertex in the box). facecap: the head mesh's own eye hole
//   (24 vertices, its corners the anchors); Rocketbox: the head's eye hole is closed by a fan to a vertex 23 mm
//   inside the head and covered by an eye shell (a separate dome that no slider moves), so the opening is the ring
//   the hidden fan leaves (16 vertices).
// - Corners: the opening's vertices nearest to the two corner anchors; the two arcs between them are the upper lid
//   (the higher) and the lower lid, each ordered from the outer corner to the inner one, corners left out.
// - Inside (the eye, not the skin around it): a vertex of the box inside the opening's outline seen from the front,
//   or on another part of the mesh than the lid's (Rocketbox's eye shell, wider than the opening, behind the lids).

// MediaPipe's FACEMESH_RIGHT_EYE / LEFT_EYE contours (subject's sides; the right eye on −X), each lid from the outer
// corner to the inner one, and the ring just outside them (the points 247 … 190 above and 130 … 243 below the
// right eye). Checked on the canonical face (mediapipe-canonical.ts, map-symmetry.test.ts): every upper-lid point
// above the lower-lid point at the same place, corners 33 / 133 and 263 / 362, the left eye the mirror of the right
// point for point.
export interface MediaPipeEye {
  /** Outer and inner corner. */
  corners: [number, number];
  upper: number[];
  lower: number[];
  /** The second ring, above and below the lid contour. */
  aboveRing: number[];
  belowRing: number[];
}

export const MP_RIGHT_EYE: MediaPipeEye = {
  corners: [33, 133],
  upper: [246, 161, 160, 159, 158, 157, 173],
  lower: [7, 163, 144, 145, 153, 154, 155],
  aboveRing: [247, 30, 29, 27, 28, 56, 190],
  belowRing: [130, 25, 110, 24, 23, 22, 26, 112, 243],
};

export const MP_LEFT_EYE: MediaPipeEye = {
  corners: [263, 362],
  upper: [466, 388, 387, 386, 385, 384, 398],
  lower: [249, 390, 373, 374, 380, 381, 382],
  aboveRing: [467, 260, 259, 257, 258, 286, 414],
  belowRing: [359, 255, 339, 254, 253, 252, 256, 341, 463],
};

/** A lid margin vertex moves down by the blink at least this share of the most any front vertex of the box does,
 *  for the opening loop to be the one the blink moves (the outline of the box and the eye shell do not move). */
const MOVING_SHARE = 0.25;
const FRONT_RADIUS_MM = 2;
const FRONT_AHEAD_MM = 6;
/** Coincident vertices (UV seams) are merged within this distance (mm). */
const MERGE_MM = 0.01;

export interface RigEyeLids {
  /** The opening's loop, in order (merged vertices: the lowest index of each coincident set). */
  loop: number[];
  /** Outer and inner corner: loop vertices nearest to the corner anchors. */
  corners: [number, number];
  /** Upper and lower lid margin, outer corner to inner corner, corners left out. */
  upper: number[];
  lower: number[];
  /** Every vertex on the margin (the loop's vertices and the vertices coincident with them). */
  margin: Set<number>;
  /** The eye's vertices rather than the skin around it: in the box, inside the opening's outline seen from the front
   *  (not on the margin) or on another part of the mesh than the lid's (Rocketbox's eye shell). */
  inside: Set<number>;
  /** The opening's height: the highest upper-lid vertex above the lowest lower-lid vertex, mm. */
  heightMm: number;
}

export interface RigEyeLidsInput {
  /** 3N rest positions, rig units, Y up, face toward +Z. */
  rest: ArrayLike<number>;
  /** 3N positions with this eye's eyeBlink at its maximum. */
  blink: ArrayLike<number>;
  /** The head mesh's triangles, 3 vertex indices each. */
  triangles: ArrayLike<number>;
  /** This eye's outer and inner corner anchors. */
  corners: [number, number];
  mmPerUnit: number;
}

export class EyeLidError extends Error {}

export function findRigEyeLids({ rest, blink, triangles, corners, mmPerUnit }: RigEyeLidsInput): RigEyeLids {
  const n = rest.length / 3;
  const [a, b] = corners;
  const cx = (rest[3 * a] + rest[3 * b]) / 2;
  const cy = (rest[3 * a + 1] + rest[3 * b + 1]) / 2;
  const half = Math.abs(rest[3 * b] - rest[3 * a]) / 2;
  const inBox = (v: number) => Math.abs(rest[3 * v] - cx) < half * 1.4 && Math.abs(rest[3 * v + 1] - cy) < half * 1.2;
  const box = Array.from({ length: n }, (_, v) => v).filter(inBox);
  const r2 = (FRONT_RADIUS_MM / mmPerUnit) ** 2;
  const ahead = FRONT_AHEAD_MM / mmPerUnit;
  const front = new Set(box.filter((v) => !box.some((u) => (rest[3 * u] - rest[3 * v]) ** 2 + (rest[3 * u + 1] - rest[3 * v + 1]) ** 2 < r2 && rest[3 * u + 2] > rest[3 * v + 2] + ahead)));

  // Coincident vertices merged: each to the lowest index at its position.
  const rep = new Int32Array(n);
  const seen = new Map<string, number>();
  const cell = mmPerUnit / MERGE_MM;
  for (let v = 0; v < n; v++) {
    const key = `${Math.round(rest[3 * v] * cell)},${Math.round(rest[3 * v + 1] * cell)},${Math.round(rest[3 * v + 2] * cell)}`;
    const first = seen.get(key);
    if (first === undefined) seen.set(key, v);
    rep[v] = first ?? v;
  }

  // Boundary edges of the front triangles in the box.
  const edges = new Map<string, number>();
  for (let t = 0; t + 2 < triangles.length; t += 3) {
    const tri = [triangles[t], triangles[t + 1], triangles[t + 2]];
    if (!tri.every((v) => front.has(v))) continue;
    const r = tri.map((v) => rep[v]);
    if (r[0] === r[1] || r[1] === r[2] || r[0] === r[2]) continue;
    for (let e = 0; e < 3; e++) {
      const p = r[e];
      const q = r[(e + 1) % 3];
      const key = p < q ? `${p},${q}` : `${q},${p}`;
      edges.set(key, (edges.get(key) ?? 0) + 1);
    }
  }
  const adjacent = new Map<number, number[]>();
  for (const [key, count] of edges) {
    if (count !== 1) continue;
    const [p, q] = key.split(',').map(Number);
    for (const [x, y] of [[p, q], [q, p]]) {
      if (!adjacent.has(x)) adjacent.set(x, []);
      adjacent.get(x)!.push(y);
    }
  }
  const used = new Set<string>();
  const loops: number[][] = [];
  for (const start of [...adjacent.keys()].sort((x, y) => x - y)) {
    for (const next of adjacent.get(start)!) {
      if (used.has(`${start},${next}`)) continue;
      const loop = [start];
      let previous = start;
      let current = next;
      used.add(`${start},${next}`).add(`${next},${start}`);
      while (current !== start) {
        loop.push(current);
        const onward = adjacent.get(current)!.find((x) => x !== previous && !used.has(`${current},${x}`));
        if (onward === undefined) break;
        used.add(`${current},${onward}`).add(`${onward},${current}`);
        previous = current;
        current = onward;
      }
      if (current === start && loop.length >= 6) loops.push(loop);
    }
  }

  const down = (v: number) => (rest[3 * v + 1] - blink[3 * v + 1]) * mmPerUnit;
  const most = [...front].reduce((m, v) => Math.max(m, down(v)), 0);
  if (!(most > 0)) throw new EyeLidError('eyelid-contours: the blink moves no front vertex of the eye down');
  const score = (loop: number[]) => loop.filter((v) => down(v) > MOVING_SHARE * most).length;
  const loop = loops.reduce<number[] | null>((best, l) => (!best || score(l) > score(best) || (score(l) === score(best) && l.length < best.length) ? l : best), null);
  if (!loop || score(loop) === 0) throw new EyeLidError('eyelid-contours: no boundary loop of the eye moves with the blink');

  const nearest = (anchor: number) => loop.reduce((best, v) => (distance2(rest, v, anchor) < distance2(rest, best, anchor) ? v : best), loop[0]);
  const outer = nearest(a);
  const inner = nearest(b);
  const io = loop.indexOf(outer);
  const ii = loop.indexOf(inner);
  if (io === ii) throw new EyeLidError('eyelid-contours: both corners fall on one vertex of the opening');
  const arc = (from: number, to: number) => {
    const out: number[] = [];
    for (let k = (from + 1) % loop.length; k !== to; k = (k + 1) % loop.length) out.push(loop[k]);
    return out;
  };
  const first = arc(io, ii); // outer → inner one way round
  const second = arc(ii, io).reverse(); // outer → inner the other way
  const meanY = (vs: number[]) => vs.reduce((s, v) => s + rest[3 * v + 1], 0) / Math.max(1, vs.length);
  const [upper, lower] = meanY(first) >= meanY(second) ? [first, second] : [second, first];
  if (upper.length === 0 || lower.length === 0) throw new EyeLidError('eyelid-contours: a lid of the opening has no vertex between the corners');

  const onLoop = new Set(loop);
  const margin = new Set<number>();
  for (let v = 0; v < n; v++) if (onLoop.has(rep[v])) margin.add(v);
  // The parts of the mesh (coincident vertices merged): a box vertex on another part than the lid's is the eye's.
  const part = Int32Array.from({ length: n }, (_, v) => rep[v]);
  const root = (v: number): number => {
    while (part[v] !== v) v = part[v] = part[part[v]];
    return v;
  };
  for (let t = 0; t + 2 < triangles.length; t += 3) {
    const r = [root(triangles[t]), root(triangles[t + 1]), root(triangles[t + 2])];
    part[r[1]] = r[0];
    part[root(r[2])] = root(r[0]);
  }
  const lidPart = root(loop[0]);
  const inside = new Set<number>();
  for (const v of box) if (!margin.has(v) && (root(v) !== lidPart || insideOutline(rest, loop, rest[3 * v], rest[3 * v + 1]))) inside.add(v);
  const heightMm = (Math.max(...upper.map((v) => rest[3 * v + 1])) - Math.min(...lower.map((v) => rest[3 * v + 1]))) * mmPerUnit;
  return { loop, corners: [outer, inner], upper, lower, margin, inside, heightMm };
}

function distance2(p: ArrayLike<number>, u: number, v: number): number {
  return (p[3 * u] - p[3 * v]) ** 2 + (p[3 * u + 1] - p[3 * v + 1]) ** 2 + (p[3 * u + 2] - p[3 * v + 2]) ** 2;
}

/** Whether (x, y) lies inside the loop's outline in the front view (x–y), even–odd rule. */
function insideOutline(p: ArrayLike<number>, loop: number[], x: number, y: number): boolean {
  let inside = false;
  for (let k = 0, j = loop.length - 1; k < loop.length; j = k++) {
    const xi = p[3 * loop[k]];
    const yi = p[3 * loop[k] + 1];
    const xj = p[3 * loop[j]];
    const yj = p[3 * loop[j] + 1];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

/**
 * Binds K lid points, in order along the lid, to a lid's margin vertices, in order along it (several points may
 * share a vertex, none go back): the assignment k → j(k), j non-decreasing, minimising Σ cost(k, j(k)).
 */
export function bindInOrder(points: number, vertices: number, cost: (point: number, vertex: number) => number): number[] {
  const total = Array.from({ length: points }, () => new Float64Array(vertices).fill(Infinity));
  const from = Array.from({ length: points }, () => new Int32Array(vertices).fill(-1));
  for (let j = 0; j < vertices; j++) total[0][j] = cost(0, j);
  for (let k = 1; k < points; k++) {
    let best = Infinity;
    let bestJ = -1;
    for (let j = 0; j < vertices; j++) {
      if (total[k - 1][j] < best) {
        best = total[k - 1][j];
        bestJ = j;
      }
      total[k][j] = best + cost(k, j);
      from[k][j] = bestJ;
    }
  }
  let j = 0;
  for (let m = 1; m < vertices; m++) if (total[points - 1][m] < total[points - 1][j]) j = m;
  const out = new Array<number>(points);
  for (let k = points - 1; k >= 0; k--) {
    out[k] = j;
    j = from[k][j];
  }
  return out;
}

/**
 * Each point's place along a polyline (3N positions, the points' indices in order): its arc length from the first
 * point over the whole length, 0 … 1. A lid's landmarks and its margin vertices, each with their corners at the
 * ends, are matched by it: the tracked face's alignment on the rig (on four eye corners of seven anchors) may leave
 * the contour a few millimetres off the margin (Rocketbox: its corner anchors lie on the eye shell's rim), but not
 * out of order along it.
 */
export function arcFractions(positions: ArrayLike<number>, indices: readonly number[]): number[] {
  const lengths = [0];
  for (let k = 1; k < indices.length; k++) {
    const u = indices[k - 1];
    const v = indices[k];
    lengths.push(lengths[k - 1] + Math.sqrt(distance2(positions, u, v)));
  }
  const total = lengths[lengths.length - 1];
  return lengths.map((l) => (total > 0 ? l / total : 0));
}
