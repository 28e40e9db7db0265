// A tracked video as a take: the MediaPipe JSON with face geometry that the performance importer reads
// (read-mediapipe-json.ts, docs/formats.md), so a take tracked here and one tracked elsewhere take the same path, and
// the user can save what was tracked. Also the ranges of frames without a face, reported to the user. Framework-free.
import { FACE_MESH_POINTS, FACE_MESH_VERSION } from './tracker-protocol';

export interface TrackedVideo {
  /** The video's file name. */
  name: string;
  width: number;
  height: number;
  fps: number;
  /** Each frame's presentation time, seconds. */
  frameTimes: Float64Array;
  /** Per frame: 468 × 3 face-local mesh (cm) and its 4×4 pose, or null where no face was found. */
  meshes: (Float32Array | null)[];
  poses: (Float32Array | null)[];
}

/** Rounded to 10 µm (centimetre values with 3 decimals): below the tracker's noise, a third of the text. */
const cm = (v: number) => Math.round(v * 1000) / 1000;
const unit = (v: number) => Math.round(v * 1e7) / 1e7;

export function trackedTakeJson(take: TrackedVideo): string {
  const frames = take.meshes.map((mesh, t) => {
    const pose = take.poses[t];
    const timestampMs = Math.round(take.frameTimes[t] * 1e6) / 1e3;
    if (!mesh || !pose) return `{"timestampMs":${timestampMs},"faceGeometry":[]}`;
    const m = Array.from(mesh, cm).join(',');
    const p = Array.from(pose, unit).join(',');
    return `{"timestampMs":${timestampMs},"faceGeometry":[{"mesh":[${m}],"poseTransformMatrix":[${p}]}]}`;
  });
  const header = {
    source: `Glissoir tracker, @mediapipe/face_mesh ${FACE_MESH_VERSION}, face geometry (${FACE_MESH_POINTS} points)`,
    video: take.name,
    imageWidth: take.width,
    imageHeight: take.height,
    fps: Math.round(take.fps * 1e6) / 1e6,
  };
  return `${JSON.stringify(header).slice(0, -1)},"frames":[\n${frames.join(',\n')}\n]}\n`;
}

/** Runs of consecutive frames without a face, [first, last] inclusive. */
export function missingRanges(meshes: readonly (unknown | null)[]): [number, number][] {
  const ranges: [number, number][] = [];
  meshes.forEach((mesh, t) => {
    if (mesh) return;
    const last = ranges[ranges.length - 1];
    if (last && last[1] === t - 1) last[1] = t;
    else ranges.push([t, t]);
  });
  return ranges;
}

/** "frames 12–40, 97" for the user. */
export function describeRanges(ranges: [number, number][]): string {
  return ranges.map(([a, b]) => (a === b ? `${a}` : `${a}–${b}`)).join(', ');
}
