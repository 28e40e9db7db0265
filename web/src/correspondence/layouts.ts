// Known tracking layouts with their zones assigned, so that a performance in a known layout arrives with every
// point already in its zone (the thesis asks the user to group points by zone, METHOD.md "Correspondence").
// Free of React and three.js.
//
// Sides are the SUBJECT's: "eyeL" is the subject's left eye, which sits on +X once the importer has converted the
// performance to Y up, face toward +Z (web/src/domain/performance.ts).
import { DEFAULT_ZONES, type Zone } from '../domain/correspondence';
import { guessZonesFromPositions } from './positional-zones';

export interface KnownLayout {
  id: string;
  label: string;
  pointCount: number;
  /** Zone id of the point with layout index i. */
  zoneOf(index: number): string;
  /** Extra zones the layout needs beyond DEFAULT_ZONES. */
  extraZones: Zone[];
  /** The five-plus anchors auto-suggest asks for first: eye corners, nose tip, mouth corners (layout indices). */
  anchors: { index: number; label: string }[];
}

// OpenFace 2.x, dlib and the iBUG 300-W annotations share the 68-point Multi-PIE layout. Its indices run in IMAGE
// order: jaw 0–16 from the image's left (the subject's right) to its right, brows 17–21 (subject's right) and 22–26,
// nose bridge 27–30 and base 31–35, eyes 36–41 (subject's right) and 42–47, outer lips 48–59, inner lips 60–67.
function openFace68Zone(i: number): string {
  if (i <= 16) return 'jaw';
  if (i <= 21) return 'browR';
  if (i <= 26) return 'browL';
  if (i <= 35) return 'nose';
  if (i <= 41) return 'eyeR';
  if (i <= 47) return 'eyeL';
  if (i <= 59) return 'outerLips';
  return 'innerLips';
}

export const OPENFACE_68: KnownLayout = {
  id: 'openface-68',
  label: '68-point Multi-PIE / iBUG (OpenFace, dlib)',
  pointCount: 68,
  zoneOf: openFace68Zone,
  extraZones: [],
  anchors: [
  { index: 36, label: 'right eye, outer corner' },
  { index: 39, label: 'right eye, inner corner' },
  { index: 42, label: 'left eye, inner corner' },
  { index: 45, label: 'left eye, outer corner' },
  { index: 30, label: 'nose tip' },
  { index: 48, label: 'right mouth corner' },
  { index: 54, label: 'left mouth corner' },
  ],
};

// MediaPipe Face Mesh / Face Landmarker, 468 mesh points + 10 iris points. Groups from MediaPipe's published
// connection sets (mediapipe/python/solutions/face_mesh_connections.py: FACEMESH_LIPS, _LEFT_EYE, _RIGHT_EYE,
// _LEFT_EYEBROW, _RIGHT_EYEBROW, _LEFT_IRIS, _RIGHT_IRIS, _FACE_OVAL), written here from that file as we know it;
// MediaPipe's "left" is the subject's left. The nose group is the midline and nostril-base points we are sure of;
// every other mesh point is a cheek point (below the brows) or forehead point (above them), decided by position
// in assignZones() because the connection sets do not name them.
const MP_OUTER_LIPS = [61, 146, 91, 181, 84, 17, 314, 405, 321, 375, 291, 185, 40, 39, 37, 0, 267, 269, 270, 409];
const MP_INNER_LIPS = [78, 95, 88, 178, 87, 14, 317, 402, 318, 324, 308, 191, 80, 81, 82, 13, 312, 311, 310, 415];
const MP_EYE_L = [263, 249, 390, 373, 374, 380, 381, 382, 362, 466, 388, 387, 386, 385, 384, 398];
const MP_EYE_R = [33, 7, 163, 144, 145, 153, 154, 155, 133, 246, 161, 160, 159, 158, 157, 173];
const MP_BROW_L = [276, 283, 282, 295, 285, 300, 293, 334, 296, 336];
const MP_BROW_R = [46, 53, 52, 65, 55, 70, 63, 105, 66, 107];
const MP_IRIS_L = [473, 474, 475, 476, 477];
const MP_IRIS_R = [468, 469, 470, 471, 472];
const MP_FACE_OVAL = [
  10, 338, 297, 332, 284, 251, 389, 356, 454, 323, 361, 288, 397, 365, 379, 378, 400, 377, 152, 148, 176, 149, 150, 136,
  172, 58, 132, 93, 234, 127, 162, 21, 54, 103, 67, 109,
];
const MP_NOSE = [1, 2, 4, 5, 6, 19, 94, 97, 98, 168, 195, 197, 326, 327];

/** Zone for a MediaPipe point, or '' where only its position can decide (cheeks or forehead). */
const MEDIAPIPE_ZONES = new Map<number, string>();
for (const [zone, indices] of [
  ['jaw', MP_FACE_OVAL],
  ['nose', MP_NOSE],
  ['outerLips', MP_OUTER_LIPS],
  ['innerLips', MP_INNER_LIPS],
  ['eyeL', MP_EYE_L],
  ['eyeR', MP_EYE_R],
  ['browL', MP_BROW_L],
  ['browR', MP_BROW_R],
  ['irisL', MP_IRIS_L],
  ['irisR', MP_IRIS_R],
] as const) {
  for (const i of indices) MEDIAPIPE_ZONES.set(i, zone);
}

const MEDIAPIPE_ANCHORS: KnownLayout['anchors'] = [
  { index: 33, label: 'right eye, outer corner' },
  { index: 133, label: 'right eye, inner corner' },
  { index: 362, label: 'left eye, inner corner' },
  { index: 263, label: 'left eye, outer corner' },
  { index: 1, label: 'nose tip' },
  { index: 61, label: 'right mouth corner' },
  { index: 291, label: 'left mouth corner' },
];

export const MEDIAPIPE_478: KnownLayout = {
  id: 'mediapipe-478',
  label: 'MediaPipe Face Mesh 478 (468 + irises)',
  pointCount: 478,
  zoneOf: (i) => MEDIAPIPE_ZONES.get(i) ?? '',
  extraZones: [
    { id: 'irisL', label: 'Iris L', closed: true },
    { id: 'irisR', label: 'Iris R', closed: true },
  ],
  anchors: MEDIAPIPE_ANCHORS,
};

/** Face Mesh without the irises: what its metric face geometry (Glissoir's tracker) and refineLandmarks off give. */
export const MEDIAPIPE_468: KnownLayout = {
  id: 'mediapipe-468',
  label: 'MediaPipe Face Mesh 468',
  pointCount: 468,
  zoneOf: (i) => MEDIAPIPE_ZONES.get(i) ?? '',
  extraZones: [],
  anchors: MEDIAPIPE_ANCHORS,
};

export const KNOWN_LAYOUTS: KnownLayout[] = [OPENFACE_68, MEDIAPIPE_478, MEDIAPIPE_468];

/** The layout index of a point name: its trailing integer ("X_48", "48", "lm48" → 48), or -1. */
export function layoutIndexOf(name: string): number {
  const match = /(\d+)$/.exec(name);
  return match ? Number(match[1]) : -1;
}

/**
 * The known layout of a performance: by its declared layout id, or else by point count when every name ends in a
 * distinct index 0..K-1. Null when none fits.
 */
export function findLayout(pointNames: string[], declared?: string): KnownLayout | null {
  const byId = KNOWN_LAYOUTS.find((l) => l.id === declared);
  if (byId && byId.pointCount === pointNames.length) return byId;
  const layout = KNOWN_LAYOUTS.find((l) => l.pointCount === pointNames.length);
  if (!layout) return null;
  const seen = new Set(pointNames.map(layoutIndexOf));
  for (let i = 0; i < layout.pointCount; i++) if (!seen.has(i)) return null;
  return layout;
}

/**
 * The zones of a set of points. Known layouts assign them from their index; points a layout leaves open are put by
 * position (neutral, 3K, Y up): above the brows' mean height → forehead, else cheeks. An unknown layout's zones are
 * guessed from the face's geometry (positional-zones.ts). With no neutral they all go to cheeks, for the user to sort.
 */
export function assignZones(
  pointNames: string[],
  layout: KnownLayout | null,
  neutral: ArrayLike<number> | null,
): { zones: Zone[]; zoneOfPoint: string[] } {
  const zones = [...DEFAULT_ZONES.map((z) => ({ ...z })), ...(layout?.extraZones ?? []).map((z) => ({ ...z }))];
  if (!layout && neutral) return { zones, zoneOfPoint: guessZonesFromPositions(neutral, pointNames.length).zoneOfPoint };
  const zoneOfPoint = pointNames.map((name) => (layout ? layout.zoneOf(layoutIndexOf(name)) : ''));
  let browHeight = Infinity;
  if (neutral) {
    let sum = 0;
    let n = 0;
    zoneOfPoint.forEach((z, i) => {
      if ((z === 'browL' || z === 'browR') && Number.isFinite(neutral[i * 3 + 1])) {
        sum += neutral[i * 3 + 1];
        n++;
      }
    });
    if (n > 0) browHeight = sum / n;
  }
  for (let i = 0; i < zoneOfPoint.length; i++) {
    if (zoneOfPoint[i]) continue;
    const y = neutral ? neutral[i * 3 + 1] : NaN;
    zoneOfPoint[i] = Number.isFinite(y) && y > browHeight ? 'forehead' : 'cheeks';
  }
  return { zones, zoneOfPoint };
}
