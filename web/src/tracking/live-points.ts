// Face Mesh's output as the points a take holds, one frame at a time (live tracking), as read-mediapipe-json.ts reads
// a tracked take, then metres as the importer converts it (units cm, Y up, face toward +Z: no rotation), so a live
// frame and the same frame read from a take are the same points: in the tracker's default mode (`refined`) the
// landmarks unprojected through the live camera (performance/unproject-landmarks.ts; the camera estimated as a take's,
// take-camera.ts, on the first capture's frames, then fixed: app/live-controller.ts), else the face geometry (pose ×
// mesh, Face Mesh's 63° camera).
// Framework-free.
import type { Performance } from '../domain/performance';
import { FACE_MESH_VERTICAL_FOV_DEGREES } from '../performance/read-mediapipe-json';
import { unprojectLandmarks } from '../performance/unproject-landmarks';
import { FACE_MESH_POINTS } from './tracker-protocol';

const METRES_PER_CM = 0.01;

/** 468 × 3 points (metres, the camera's space) of one frame into out at offset (3 × 468 floats). */
export function faceGeometryPoints(mesh: Float32Array, pose: Float32Array, out: Float32Array, offset = 0): void {
  const m = pose;
  for (let k = 0; k < FACE_MESH_POINTS; k++) {
    const x = mesh[k * 3];
    const y = mesh[k * 3 + 1];
    const z = mesh[k * 3 + 2];
    const i = offset + k * 3;
    out[i] = (m[0] * x + m[4] * y + m[8] * z + m[12]) * METRES_PER_CM;
    out[i + 1] = (m[1] * x + m[5] * y + m[9] * z + m[13]) * METRES_PER_CM;
    out[i + 2] = (m[2] * x + m[6] * y + m[10] * z + m[14]) * METRES_PER_CM;
  }
}

export interface GeometryFrame {
  mesh: Float32Array;
  pose: Float32Array;
}

/** Normalised as a take's file holds them (tracked-take.ts: to 1e-6 of the picture), so a live frame's points are
 * its take frame's. */
const norm = (v: number) => Math.round(v * 1e6) / 1e6;

/** 468 × 3 points (metres, the camera's space) of one frame's refined landmarks (468 × 3 normalised) through a
 * camera of the given vertical field of view, into out at offset: the reader's unprojection (read-mediapipe-json.ts). */
export function landmarkPoints(landmarks: Float32Array, width: number, height: number, verticalFovDegrees: number, out: Float32Array, offset = 0): void {
  const normalised = Float64Array.from(landmarks.subarray(0, FACE_MESH_POINTS * 3), norm);
  const cm = unprojectLandmarks(normalised, FACE_MESH_POINTS, width, height, verticalFovDegrees);
  for (let i = 0; i < cm.length; i++) out[offset + i] = cm[i] * METRES_PER_CM;
}

/** Frames of 468 points each (write(frame, positions, offset) puts one frame's) as a Performance, the capture the
 * live solve starts from, as the importer gives a take seen through that camera. */
function livePerformance<F>(frames: F[], write: (frame: F, out: Float32Array, offset: number) => void, fps: number, width: number, height: number, verticalFovDegrees: number, source: string): Performance {
  const positions = new Float32Array(frames.length * FACE_MESH_POINTS * 3);
  frames.forEach((f, t) => write(f, positions, t * FACE_MESH_POINTS * 3));
  return {
    source,
    pointNames: Array.from({ length: FACE_MESH_POINTS }, (_, i) => `P${i}`),
    fps,
    frameCount: frames.length,
    positions,
    frameNumbers: Int32Array.from(frames, (_, t) => t),
    times: Float64Array.from(frames, (_, t) => t / fps),
    layout: 'mediapipe-468',
    camera: { imageWidth: width, imageHeight: height, verticalFovDegrees },
  };
}

/** Frames of refined landmarks as a Performance, as the importer gives a refined take through that camera. */
export function landmarkPerformance(frames: Float32Array[], fps: number, width: number, height: number, verticalFovDegrees: number, source: string): Performance {
  return livePerformance(frames, (f, out, offset) => landmarkPoints(f, width, height, verticalFovDegrees, out, offset), fps, width, height, verticalFovDegrees, source);
}

/** Frames of face geometry as a Performance, as the importer gives it (Face Mesh's camera). */
export function geometryPerformance(frames: GeometryFrame[], fps: number, width: number, height: number, source: string): Performance {
  return livePerformance(frames, (f, out, offset) => faceGeometryPoints(f.mesh, f.pose, out, offset), fps, width, height, FACE_MESH_VERTICAL_FOV_DEGREES, source);
}

/** For the solver's points (named P0…P467 by the take), the index of each among Face Mesh's 468. */
export function meshIndices(pointNames: string[]): Int32Array {
  return Int32Array.from(pointNames, (name) => {
    const i = /^P(\d+)$/.exec(name) ? Number(name.slice(1)) : -1;
    if (!(i >= 0 && i < FACE_MESH_POINTS)) throw new Error(`live: the map's point "${name}" is not one of Face Mesh's P0…P${FACE_MESH_POINTS - 1}`);
    return i;
  });
}

/** One frame's solver points: the 468 points (faceGeometryPoints) picked in solver order. */
export function solverPoints(points: Float32Array, indices: Int32Array, out: Float32Array = new Float32Array(indices.length * 3)): Float32Array {
  for (let i = 0; i < indices.length; i++) {
    const from = indices[i] * 3;
    out[i * 3] = points[from];
    out[i * 3 + 1] = points[from + 1];
    out[i * 3 + 2] = points[from + 2];
  }
  return out;
}
