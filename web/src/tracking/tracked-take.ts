// A tracked video as a take: the MediaPipe JSON with face geometry that the performance importer reads
// (read-mediapipe-json.ts, docs/formats.md), so a take tracked here and one tracked elsewhere take the same path, and
// the user can save what was tracked. Also the ranges of frames without a face, reported to the user. Framework-free.
import { estimateTakeCamera, type TakeCamera } from './take-camera';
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
  /** Tracker mode `refined`: per frame the 468 normalised landmarks × 3, or null; the take is then these, written
   * as Face Landmarker results with the camera estimated for the take (take-camera.ts), and meshes/poses unused. */
  landmarks?: (Float32Array | null)[];
  /** The camera to write for refined landmarks (a live recording's: the one live mode solved through); absent: the
   * camera estimated on the take's frames (take-camera.ts). */
  camera?: TakeCamera;
}

/** Rounded to 10 µm (centimetre values with 3 decimals): below the tracker's noise, a third of the text. */
const cm = (v: number) => Math.round(v * 1000) / 1000;
const unit = (v: number) => Math.round(v * 1e7) / 1e7;

/** Normalised coordinates to 1e-6 of the picture (under a thousandth of a pixel). */
const norm = (v: number) => Math.round(v * 1e6) / 1e6;

export function trackedTakeJson(take: TrackedVideo): string {
  if (take.landmarks) return refinedTakeJson(take, take.landmarks);
  const frames = take.meshes.map((mesh, t) => {
    const pose = take.poses[t];
    const timestampMs = Math.round(take.frameTimes[t] * 1e6) / 1e3;
    if (!mesh || !pose) return `{"timestampMs":${timestampMs},"faceGeometry":[]}`;
    const m = Array.from(mesh, cm).join(',');
    const p = Array.from(pose, unit).join(',');
    return `{"timestampMs":${timestampMs},"faceGeometry":[{"mesh":[${m}],"poseTransformMatrix":[${p}]}]}`;
  });
  return takeJson(take, 'face geometry', {}, frames);
}

/** The file: its header (what tracked it, the video, its size and rate, `extra`), then one frame a line. */
function takeJson(take: TrackedVideo, what: string, extra: Record<string, unknown>, frames: string[]): string {
  const header = {
    source: `Glissoir tracker, @mediapipe/face_mesh ${FACE_MESH_VERSION}, ${what} (${FACE_MESH_POINTS} points)`,
    video: take.name,
    imageWidth: take.width,
    imageHeight: take.height,
    fps: Math.round(take.fps * 1e6) / 1e6,
    ...extra,
  };
  return `${JSON.stringify(header).slice(0, -1)},"frames":[\n${frames.join(',\n')}\n]}\n`;
}

/** A refined take: Face Landmarker JSON (docs/formats.md) with the take's camera (`camera.verticalFovDegrees`), through which the reader unprojects the landmarks. */
function refinedTakeJson(take: TrackedVideo, landmarks: (Float32Array | null)[]): string {
  const camera = take.camera ?? estimateTakeCamera(landmarks, take.width, take.height);
  const frames = landmarks.map((points, t) => {
    const timestampMs = Math.round(take.frameTimes[t] * 1e6) / 1e3;
    if (!points) return `{"timestampMs":${timestampMs},"faceLandmarks":[]}`;
    const list: string[] = [];
    for (let k = 0; k < points.length / 3; k++) list.push(`{"x":${norm(points[k * 3])},"y":${norm(points[k * 3 + 1])},"z":${norm(points[k * 3 + 2])}}`);
    return `{"timestampMs":${timestampMs},"faceLandmarks":[[${list.join(',')}]]}`;
  });
  return takeJson(take, 'refined landmarks', { camera: { verticalFovDegrees: camera.verticalFovDegrees, estimatedFrom: camera.from } }, frames);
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
