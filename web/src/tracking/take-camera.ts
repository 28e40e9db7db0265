// The camera a refined take's landmarks are unprojected through (docs/tracking.md, "Tracker modes"). Face Mesh's
// landmarks are where the camera saw each point (x, y) and a depth on x's scale (z); which camera saw them is not in
// the picture of one frame, but it is in a take: through the wrong camera the face's rigid part (forehead, nose
// bridge, eye corners) changes shape as the head turns and moves across the picture, through
// the right one it keeps it. So each candidate camera unprojects the take (performance/unproject-landmarks.ts), the
// rigid points of every frame are fitted rigidly (Horn's quaternion method) to their mean shape (generalised
// Procrustes, two rounds), and the camera with the smallest RMS misfit is the take's. Framework-free.
import { unprojectLandmarks } from '../performance/unproject-landmarks';
import { FACE_MESH_POINTS } from './tracker-protocol';

export interface TakeCamera {
  /** Vertical field of view, degrees. */
  verticalFovDegrees: number;
  /** How it was found, for the take's header. */
  from: string;
}

/**
 * The candidates, widest first: Face Mesh's own 63° camera down to 30° (a 38 mm lens, 35 mm-equivalent, on a 16:9
 * picture). Narrower is not tried: Face Mesh's depth is its network's weak-perspective reading, so on a take with
 * little perspective in it the misfit keeps falling toward weak perspective (the Pexels clip: 0.21 cm at 30°, 0.16 at
 * 10°, 0.15 at 5°) and would put a close-up's camera metres away (her eye corners 145 pixels apart: 42 cm at 30°,
 * 128 cm at 10°). docs/tracking.md "Tracker modes" gives what each camera meets.
 */
export const CANDIDATE_FOVS = [63, 45, 30] as const;

/** Face Mesh landmarks that do not move with expressions: the forehead, the nose bridge and the eye corners (the
 * cheekbones rise in a laugh, the temples are on the face's silhouette, the lids, brows, lips and jaw move). */
export const RIGID_LANDMARKS = [10, 151, 9, 8, 168, 6, 197, 195, 5, 33, 133, 362, 263] as const;

/** At most this many frames are measured (evenly spread): the estimate's cost stays small on a long take. */
const MAX_FRAMES = 240;

/** The rotation (row-major 3×3) that best takes the centred points a onto the centred points b (Horn 1987). */
function hornRotation(a: Float64Array, b: Float64Array, n: number): number[] {
  const S = new Array(9).fill(0);
  for (let i = 0; i < n; i++) for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) S[r * 3 + c] += a[i * 3 + r] * b[i * 3 + c];
  const [xx, xy, xz, yx, yy, yz, zx, zy, zz] = S;
  const N = [
    [xx + yy + zz, yz - zy, zx - xz, xy - yx],
    [yz - zy, xx - yy - zz, xy + yx, zx + xz],
    [zx - xz, xy + yx, -xx + yy - zz, yz + zy],
    [xy - yx, zx + xz, yz + zy, -xx - yy + zz],
  ];
  // The eigenvector of N's largest eigenvalue is the rotation's quaternion: power iteration on N + sI (s shifts the
  // spectrum positive; the Frobenius norm bounds it).
  const shift = Math.sqrt(N.flat().reduce((s, v) => s + v * v, 0)) + 1e-12;
  let q = [1, 0, 0, 0];
  for (let it = 0; it < 60; it++) {
    const next = N.map((row, r) => row.reduce((s, v, c) => s + v * q[c], 0) + shift * q[r]);
    const norm = Math.hypot(...next);
    q = next.map((v) => v / norm);
  }
  const [w, x, y, z] = q;
  return [
    w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y),
    2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x),
    2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z,
  ];
}

function centred(points: Float64Array, n: number): Float64Array {
  const c = [0, 0, 0];
  for (let i = 0; i < n; i++) for (let d = 0; d < 3; d++) c[d] += points[i * 3 + d] / n;
  return points.map((v, i) => v - c[i % 3]);
}

/**
 * The RMS misfit (cm) of the rigid landmarks of `frames` (each n × 3, centred) after a rigid fit to their mean
 * shape; the mean shape refitted twice.
 */
function procrustesRms(frames: Float64Array[], n: number): number {
  let reference = frames[0];
  let aligned = frames;
  for (let round = 0; round < 3; round++) {
    aligned = frames.map((f) => {
      const R = hornRotation(f, reference, n);
      const out = new Float64Array(n * 3);
      for (let i = 0; i < n; i++) for (let r = 0; r < 3; r++) out[i * 3 + r] = R[r * 3] * f[i * 3] + R[r * 3 + 1] * f[i * 3 + 1] + R[r * 3 + 2] * f[i * 3 + 2];
      return out;
    });
    const mean = new Float64Array(n * 3);
    for (const f of aligned) for (let i = 0; i < n * 3; i++) mean[i] += f[i] / aligned.length;
    reference = mean;
  }
  let sum = 0;
  for (const f of aligned) for (let i = 0; i < n * 3; i++) sum += (f[i] - reference[i]) ** 2;
  return Math.sqrt(sum / (aligned.length * n));
}

/** Per candidate field of view, the rigid landmarks' RMS misfit (cm) through it. */
export function cameraMisfits(landmarks: (ArrayLike<number> | null)[], width: number, height: number, fovs: readonly number[] = CANDIDATE_FOVS, rigid: readonly number[] = RIGID_LANDMARKS): { verticalFovDegrees: number; rms: number }[] {
  const present = landmarks.map((l, t) => (l ? t : -1)).filter((t) => t >= 0);
  const step = Math.max(1, present.length / MAX_FRAMES);
  const chosen = Array.from({ length: Math.min(present.length, MAX_FRAMES) }, (_, i) => present[Math.floor(i * step)]);
  const K = FACE_MESH_POINTS;
  const n = rigid.length;
  const normalised = new Float64Array(chosen.length * K * 3);
  chosen.forEach((t, j) => normalised.set(Array.from(landmarks[t]!).slice(0, K * 3), j * K * 3));
  return fovs.map((fov) => {
    const metric = unprojectLandmarks(normalised, K, width, height, fov);
    const frames = chosen.map((_, j) => {
      const f = new Float64Array(n * 3);
      rigid.forEach((k, i) => f.set(metric.subarray((j * K + k) * 3, (j * K + k) * 3 + 3), i * 3));
      return centred(f, n);
    });
    return { verticalFovDegrees: fov, rms: procrustesRms(frames, n) };
  });
}

export function estimateTakeCamera(landmarks: (ArrayLike<number> | null)[], width: number, height: number): TakeCamera {
  const misfits = cameraMisfits(landmarks, width, height);
  const best = misfits.reduce((a, b) => (b.rms < a.rms ? b : a));
  const list = misfits.map((m) => `${m.verticalFovDegrees}° ${m.rms.toFixed(3)}`).join(', ');
  return { verticalFovDegrees: best.verticalFovDegrees, from: `the rigid landmarks' RMS misfit (cm) through each candidate camera: ${list}` };
}
