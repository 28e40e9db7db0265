// A rig's lips, from its rest positions and what its jawOpen slider moves, and MediaPipe 468's lip contours. Free of
// React and three.js. Used by scripts/make-demo-content.ts to bind each lip landmark to the right lip and contour,
// and by map-symmetry.test.ts to check the shipped maps.
//
// - Upper or lower lip: in the mouth box (around the two mouth-corner anchors), a vertex the jaw moves by more than
//   60 % of the most it moves any front vertex there is on the lower lip (or chin), one it moves by less than 25 %
//   on the upper lip; the band between is left out.
// - Front surface: no vertex within 2 mm (across the face) lies more than 6 mm in front of it: the mouth's inside
//   (facecap's mouth bag behind the opening) is not lip.
// - Inner or outer contour: a lip vertex's gap is its distance to the nearest front vertex of the other lip. The
//   inner contour (where the lips meet, facecap's opening rim) is the vertices with a gap under INNER_GAP_MM; the
//   outer contour (the skin/lip border) is at least OUTER_GAP_MM from the other lip. The rigs' textures are not read,
//   so the outer edge is "farther from the lip line than the inner band", not the drawn vermilion border.

// MediaPipe's FACEMESH_LIPS rings, from the right mouth corner (61, 78) along the lower lip to the left corner
// (291, 308) and back along the upper lip. Checked on the real tracked face (the fixture): every inner point lies
// between its outer neighbours and the lip line.
export const MP_OUTER_LOWER = [146, 91, 181, 84, 17, 314, 405, 321, 375];
export const MP_OUTER_UPPER = [409, 270, 269, 267, 0, 37, 39, 40, 185];
export const MP_OUTER_CORNERS = [61, 291];
export const MP_INNER_LOWER = [95, 88, 178, 87, 14, 317, 402, 318, 324];
export const MP_INNER_UPPER = [415, 310, 311, 312, 13, 82, 81, 80, 191];
export const MP_INNER_CORNERS = [78, 308];

export const INNER_GAP_MM = 2.5;
export const OUTER_GAP_MM = 4;

export type Lip = 'upper' | 'lower' | 'corner';
export type Contour = 'outer' | 'inner';

/** The lip and contour of a MediaPipe 468 point, or null when it is not a lip point. */
export function mediaPipeLip(index: number): { lip: Lip; contour: Contour } | null {
  if (MP_OUTER_LOWER.includes(index)) return { lip: 'lower', contour: 'outer' };
  if (MP_OUTER_UPPER.includes(index)) return { lip: 'upper', contour: 'outer' };
  if (MP_OUTER_CORNERS.includes(index)) return { lip: 'corner', contour: 'outer' };
  if (MP_INNER_LOWER.includes(index)) return { lip: 'lower', contour: 'inner' };
  if (MP_INNER_UPPER.includes(index)) return { lip: 'upper', contour: 'inner' };
  if (MP_INNER_CORNERS.includes(index)) return { lip: 'corner', contour: 'inner' };
  return null;
}

export interface RigLips {
  /** Per vertex: 'upper', 'lower' or '' (not a front lip vertex). */
  lip: ('upper' | 'lower' | '')[];
  /** Per vertex: distance to the nearest front vertex of the other lip, mm (NaN off the lips). */
  gapMm: Float64Array;
}

export interface RigLipsInput {
  /** 3N rest positions, rig units, Y up, face toward +Z. */
  rest: ArrayLike<number>;
  /** 3N positions with jawOpen at its maximum. */
  jawOpen: ArrayLike<number>;
  /** The two mouth-corner vertices. */
  corners: [number, number];
  mmPerUnit: number;
}

export function findRigLips({ rest, jawOpen, corners, mmPerUnit }: RigLipsInput): RigLips {
  const n = rest.length / 3;
  const [a, b] = corners;
  const cx = (rest[3 * a] + rest[3 * b]) / 2;
  const cy = (rest[3 * a + 1] + rest[3 * b + 1]) / 2;
  const half = Math.abs(rest[3 * b] - rest[3 * a]) / 2;
  const inBox = (v: number) => Math.abs(rest[3 * v] - cx) < half * 1.15 && Math.abs(rest[3 * v + 1] - cy) < half * 0.9;
  const box = Array.from({ length: n }, (_, v) => v).filter(inBox);
  const r2 = (2 / mmPerUnit) ** 2;
  const ahead = 6 / mmPerUnit;
  const front = box.filter((v) => !box.some((u) => (rest[3 * u] - rest[3 * v]) ** 2 + (rest[3 * u + 1] - rest[3 * v + 1]) ** 2 < r2 && rest[3 * u + 2] > rest[3 * v + 2] + ahead));
  const moved = (v: number) => Math.hypot(jawOpen[3 * v] - rest[3 * v], jawOpen[3 * v + 1] - rest[3 * v + 1], jawOpen[3 * v + 2] - rest[3 * v + 2]);
  const most = front.reduce((m, v) => Math.max(m, moved(v)), 0);
  const lip: RigLips['lip'] = new Array(n).fill('');
  for (const v of front) {
    const d = moved(v);
    if (d > 0.6 * most) lip[v] = 'lower';
    else if (d < 0.25 * most) lip[v] = 'upper';
  }
  const gapMm = new Float64Array(n).fill(NaN);
  const upper = front.filter((v) => lip[v] === 'upper');
  const lower = front.filter((v) => lip[v] === 'lower');
  for (const [mine, other] of [[upper, lower], [lower, upper]]) {
    for (const v of mine) {
      let best = Infinity;
      for (const u of other) best = Math.min(best, Math.hypot(rest[3 * u] - rest[3 * v], rest[3 * u + 1] - rest[3 * v + 1], rest[3 * u + 2] - rest[3 * v + 2]));
      gapMm[v] = best * mmPerUnit;
    }
  }
  return { lip, gapMm };
}

/** Whether vertex v may carry a lip point of this lip and contour. */
export function fitsLip(lips: RigLips, v: number, want: { lip: Lip; contour: Contour }): boolean {
  const side = lips.lip[v];
  if (!side || (want.lip !== 'corner' && side !== want.lip)) return false;
  const gap = lips.gapMm[v];
  return want.contour === 'inner' ? gap < INNER_GAP_MM : gap >= OUTER_GAP_MM;
}
