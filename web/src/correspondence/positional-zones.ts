// Zones and anchors for a marker set of no known layout, read off its neutral's geometry (Y up, the face toward +Z,
// the subject's left on +X: the importer's axes). Issue 14: a C3D of 38 unnamed markers used to land all in one
// zone with no hint of where to start.
//
// The frame is the face's own: the nose tip (the most forward point near the midline) is the origin and the face's
// width (the 5–95% spread of x) the unit, so the bands below hold for a head of any size. They were read off two
// real sets whose zones are known (OpenFace's 68 points on its test take, the 38 markers of Facial-Sing.c3d zoned
// by hand) and match average proportions: brows 0.32–0.55 of the face width above the nose tip, eyes 0.18–0.32
// (at least 0.10 off the midline), the mouth 0.13–0.42 below it and within 0.26 of the midline, the jaw below that or
// out along the face's contour. An eye needs four points to be a zone (a contour): fewer are cheek markers.
import type { KnownLayout } from './layouts';

export interface PositionalGuess {
  zoneOfPoint: string[];
  /** The points to bind first, best spread (eye corners or brow ends, nose tip, mouth corners, chin). */
  anchors: KnownLayout['anchors'];
}

const EYE_MIN_POINTS = 4;

/** Zones and anchors from a neutral (3K numbers; NaN where a point is missing): cheeks where nothing decides. */
export function guessZonesFromPositions(neutral: ArrayLike<number>, K: number): PositionalGuess {
  const zoneOfPoint: string[] = new Array(K).fill('cheeks');
  const finite = (i: number) => Number.isFinite(neutral[i * 3]) && Number.isFinite(neutral[i * 3 + 1]) && Number.isFinite(neutral[i * 3 + 2]);
  const xs = [...Array(K).keys()].filter(finite).map((i) => neutral[i * 3]).sort((a, b) => a - b);
  if (xs.length < 3) return { zoneOfPoint, anchors: [] };
  const width = xs[Math.min(xs.length - 1, Math.floor(xs.length * 0.95))] - xs[Math.floor(xs.length * 0.05)];
  const midline = xs[xs.length >> 1];
  if (!(width > 0)) return { zoneOfPoint, anchors: [] };
  let nose = -1;
  for (let i = 0; i < K; i++) {
    if (!finite(i) || Math.abs(neutral[i * 3] - midline) > 0.15 * width) continue;
    if (nose < 0 || neutral[i * 3 + 2] > neutral[nose * 3 + 2]) nose = i;
  }
  if (nose < 0) return { zoneOfPoint, anchors: [] };
  const dx = (i: number) => (neutral[i * 3] - neutral[nose * 3]) / width;
  const dy = (i: number) => (neutral[i * 3 + 1] - neutral[nose * 3 + 1]) / width;
  const side = (i: number) => (dx(i) > 0 ? 'L' : 'R');

  for (let i = 0; i < K; i++) {
    if (!finite(i)) continue;
    const x = Math.abs(dx(i));
    const y = dy(i);
    let zone = 'cheeks';
    if (y > 0.55) zone = 'forehead';
    else if (y < -0.42 || x >= 0.5 || (y < 0 && x - y >= 0.58)) zone = 'jaw';
    else if (y >= 0.32) zone = x < 0.05 ? 'forehead' : `brow${side(i)}`;
    else if (y >= 0.18 && x >= 0.1) zone = `eye${side(i)}`;
    else if (x < 0.155 && y >= -0.13) zone = 'nose';
    else if (y >= -0.42 && y < -0.13 && x < 0.26) zone = 'outerLips';
    zoneOfPoint[i] = zone;
  }
  for (const eye of ['eyeL', 'eyeR']) {
    const members = zoneOfPoint.flatMap((z, i) => (z === eye ? [i] : []));
    if (members.length < EYE_MIN_POINTS) for (const i of members) zoneOfPoint[i] = 'cheeks';
  }

  const inZone = (zone: string) => zoneOfPoint.flatMap((z, i) => (z === zone && finite(i) ? [i] : []));
  const extreme = (points: number[], score: (i: number) => number) => points.reduce((best, i) => (best < 0 || score(i) > score(best) ? i : best), -1);
  const anchors: KnownLayout['anchors'] = [];
  const add = (index: number, label: string) => {
    if (index >= 0 && !anchors.some((a) => a.index === index)) anchors.push({ index, label });
  };
  const [eyeR, eyeL] = [inZone('eyeR'), inZone('eyeL')];
  if (eyeR.length && eyeL.length) {
    add(extreme(eyeR, (i) => -dx(i)), 'right eye, outer corner');
    add(extreme(eyeR, (i) => dx(i)), 'right eye, inner corner');
    add(extreme(eyeL, (i) => -dx(i)), 'left eye, inner corner');
    add(extreme(eyeL, (i) => dx(i)), 'left eye, outer corner');
  } else {
    add(extreme(inZone('browR'), (i) => -dx(i)), 'right brow, outer end');
    add(extreme(inZone('browL'), (i) => dx(i)), 'left brow, outer end');
  }
  add(nose, 'nose tip');
  const mouth = inZone('outerLips');
  add(extreme(mouth, (i) => -dx(i)), 'right mouth corner');
  add(extreme(mouth, (i) => dx(i)), 'left mouth corner');
  if (anchors.length < 7) add(extreme(inZone('jaw'), (i) => -Math.abs(dx(i)) * 0.5 - dy(i)), 'chin');
  return { zoneOfPoint, anchors };
}
