// MediaPipe Face Landmarker results, one per video frame, as JSON (docs/formats.md):
//   {"imageWidth": 640, "imageHeight": 480, "fps": 30,                (fps optional when timestamps are given)
//    "frames": [{"timestampMs": 0, "faceLandmarks": [[{"x":…,"y":…,"z":…}, … 478]]}, …]}
// or a bare array of those frames. `faceLandmarks` is what FaceLandmarker.detectForVideo returns: one list per face;
// an empty list is a frame without a face (all points missing); we take the first face. 478 points (with the irises)
// or 468 (Face Mesh without refineLandmarks).
//
// Frames may instead carry Face Mesh's face geometry, which is metric and needs no assumption (what Glissoir's own
// tracker writes, web/src/tracking/tracked-take.ts):
//   "faceGeometry": [{"mesh": [x0, y0, z0, x1, …] (468 × 3, centimetres, face-local),
//                     "poseTransformMatrix": [16 numbers, column-major, face-local → camera, centimetres]}]
// The points are then pose × mesh: the camera's space in centimetres, Y up, the face toward +Z (the camera looks down
// −Z), the subject's left on +X — the head's motion kept for the solve to find. An empty faceGeometry is a frame
// without a face.
//
// Coordinates are normalised: x right and y down in [0, 1] of the image width and height, z depth (smaller is closer
// to the camera) on roughly the scale of x. We undo the normalisation into image-width units (x, y·H/W, z), then
// make them metric with one assumption: the median distance between landmarks 33 and 263 (the outer eye corners) is
// an average adult's outer canthal width, 90 mm. The axes are the camera's (Y down, face toward -Z), converted like
// OpenFace's.
import { parseJsonText } from '../domain/json-text';
import { PerformanceFileError } from './performance-file-error';
import type { RawPerformance } from './raw-performance';
import { OUTER_CANTHAL_WIDTH_M, OUTER_EYE_CORNERS, unprojectLandmarks } from './unproject-landmarks';

export const MEDIAPIPE_POINTS = 478;
/** The vertical field of view of the camera Face Mesh's face geometry assumes. */
export const FACE_MESH_VERTICAL_FOV_DEGREES = 63;
/** Face Mesh without its iris points, and the face geometry's vertex count. */
export const MEDIAPIPE_MESH_POINTS = 468;
export { OUTER_CANTHAL_WIDTH_M, OUTER_EYE_CORNERS };

interface Frame {
  timestampMs?: unknown;
  faceLandmarks?: unknown;
  faceGeometry?: unknown;
}

export function readMediaPipeJson(text: string, file: string): RawPerformance {
  const json = parseJsonText(text, (place) => new PerformanceFileError(file, `not JSON: ${place}`));
  const root = (Array.isArray(json) ? { frames: json } : json) as Record<string, unknown>;
  if (!root || typeof root !== 'object' || !Array.isArray(root.frames)) {
    throw new PerformanceFileError(file, 'expected {"frames": [...]} or an array of Face Landmarker results', {
      field: 'frames',
    });
  }
  const width = root.imageWidth;
  const height = root.imageHeight;
  if (typeof width !== 'number' || typeof height !== 'number' || !(width > 0 && width < Infinity) || !(height > 0 && height < Infinity)) {
    throw new PerformanceFileError(file, 'imageWidth and imageHeight (pixels) are needed to undo the normalisation', {
      field: 'imageWidth',
    });
  }
  const frames = root.frames as Frame[];
  const P = frames.length;
  const geometry = frames.some((f) => f && typeof f === 'object' && f.faceGeometry !== undefined);
  // Every frame's shape is checked before the positions are allocated: a million entries that are not frames are
  // refused at the first, not after allocating P × 478 × 3 numbers.
  frames.forEach((frame, t) => {
    const where = `frames[${t}]`;
    if (!frame || typeof frame !== 'object') throw new PerformanceFileError(file, 'expected an object', { field: where, frame: t });
    if (geometry) {
      if (!Array.isArray(frame.faceGeometry)) {
        throw new PerformanceFileError(file, 'faceGeometry must be an array of faces (every frame of a geometry take has one)', { field: `${where}.faceGeometry`, frame: t });
      }
    } else if (!Array.isArray(frame.faceLandmarks)) {
      throw new PerformanceFileError(file, 'faceLandmarks must be an array of faces', { field: `${where}.faceLandmarks`, frame: t });
    }
    if (typeof frame.timestampMs === 'number' && !Number.isFinite(frame.timestampMs)) {
      throw new PerformanceFileError(file, 'timestampMs must be a finite number', { field: `${where}.timestampMs`, frame: t });
    }
  });
  if (geometry) return readGeometryFrames(file, root, frames);
  const firstFace = frames.find((f) => (f.faceLandmarks as unknown[]).length > 0)?.faceLandmarks as unknown[] | undefined;
  const firstCount = Array.isArray(firstFace?.[0]) ? (firstFace[0] as unknown[]).length : MEDIAPIPE_POINTS;
  const K = firstCount === MEDIAPIPE_MESH_POINTS ? MEDIAPIPE_MESH_POINTS : MEDIAPIPE_POINTS;
  const positions = new Float64Array(P * K * 3).fill(Number.NaN);
  const times = new Float64Array(P);
  let haveTimes = P > 0;
  let extraFaces = 0;
  const aspect = height / width;
  frames.forEach((frame, t) => {
    const where = `frames[${t}]`;
    if (typeof frame.timestampMs === 'number') times[t] = frame.timestampMs / 1000;
    else haveTimes = false;
    const faces = frame.faceLandmarks as unknown[];
    if (faces.length === 0) return;
    if (faces.length > 1) extraFaces++;
    const landmarks = faces[0];
    if (!Array.isArray(landmarks) || landmarks.length !== K) {
      throw new PerformanceFileError(
        file,
        `expected ${K} landmarks, found ${Array.isArray(landmarks) ? landmarks.length : typeof landmarks}`,
        { field: `${where}.faceLandmarks[0]`, frame: t },
      );
    }
    landmarks.forEach((l: Record<string, unknown>, k: number) => {
      const x = l?.x;
      const y = l?.y;
      const z = l?.z;
      const finite = (v: unknown): v is number => typeof v === 'number' && Number.isFinite(v);
      if (!finite(x) || !finite(y) || !finite(z)) {
        throw new PerformanceFileError(file, 'a landmark needs numeric x, y and z', {
          field: `${where}.faceLandmarks[0][${k}]`,
          frame: t,
        });
      }
      const i = (t * K + k) * 3;
      positions[i] = x;
      positions[i + 1] = y * aspect;
      positions[i + 2] = z;
    });
  });

  const warnings: string[] = [];
  if (extraFaces > 0) warnings.push(`${extraFaces} frames hold more than one face: the first face is used`);
  const fov = takeCameraFov(file, root);
  if (fov > 0) {
    // Glissoir's refined take: the landmarks unprojected through the camera estimated for the take (its header).
    const normalised = positions.map((v, i) => (i % 3 === 1 ? v / aspect : v));
    const metric = unprojectLandmarks(normalised, K, width, height, fov);
    if (!metric.some((v) => !Number.isNaN(v))) throw new PerformanceFileError(file, 'no frame with a face', { field: 'faceLandmarks' });
    return {
      ...commonFields(root, K, metric, haveTimes ? times : null),
      ...CAMERA_SPACE,
      layout: K === MEDIAPIPE_POINTS ? 'mediapipe-478' : 'mediapipe-468',
      camera: { imageWidth: width, imageHeight: height, verticalFovDegrees: fov },
      warnings: [...warnings, `unprojected through the take's camera (${fov}° vertical field of view), the outer eye corners 90 mm apart`],
    };
  }
  const eye = medianEyeCornerDistance(positions, P, K);
  if (!(eye > 0)) {
    throw new PerformanceFileError(file, 'no frame with a face: cannot scale the landmarks', { field: 'faceLandmarks' });
  }
  const metresPerImageWidth = OUTER_CANTHAL_WIDTH_M / eye;
  warnings.push(
    `scale assumed: outer eye corners (landmarks 33, 263) ${OUTER_CANTHAL_WIDTH_M * 1000} mm apart, ` +
      `so one image width is ${metresPerImageWidth.toFixed(3)} m`,
  );
  return {
    ...commonFields(root, K, positions, haveTimes ? times : null),
    units: null,
    up: '-y',
    forward: '-z',
    axesFrom: 'format',
    layout: K === MEDIAPIPE_POINTS ? 'mediapipe-478' : 'mediapipe-468',
    nonMetricUnit: { name: 'image-width', metresPerUnit: metresPerImageWidth },
    warnings,
  };
}

/** The take's camera (`camera.verticalFovDegrees`, Glissoir's refined takes): 0 or absent is weak perspective. */
function takeCameraFov(file: string, root: Record<string, unknown>): number {
  const camera = root.camera as { verticalFovDegrees?: unknown } | undefined;
  if (camera === undefined) return 0;
  const fov = camera?.verticalFovDegrees;
  if (typeof fov !== 'number' || !(fov >= 0 && fov < 180)) {
    throw new PerformanceFileError(file, 'camera.verticalFovDegrees must be a number of degrees in [0, 180) (0: weak perspective)', { field: 'camera.verticalFovDegrees' });
  }
  return fov;
}

function medianEyeCornerDistance(positions: Float64Array, P: number, K: number): number {
  const [a, b] = OUTER_EYE_CORNERS;
  const d: number[] = [];
  for (let t = 0; t < P; t++) {
    const i = (t * K + a) * 3;
    const j = (t * K + b) * 3;
    if (Number.isNaN(positions[i]) || Number.isNaN(positions[j])) continue;
    d.push(Math.hypot(positions[i] - positions[j], positions[i + 1] - positions[j + 1], positions[i + 2] - positions[j + 2]));
  }
  d.sort((x, y) => x - y);
  return d.length ? d[Math.floor(d.length / 2)] : Number.NaN;
}

/** Points in a camera's space: centimetres, Y up, the face toward +Z (the camera looks down −Z). */
const CAMERA_SPACE = { units: 'cm', up: '+y', forward: '+z', axesFrom: 'format' } as const;

const finiteNumber = (v: unknown): v is number => typeof v === 'number' && Number.isFinite(v);

/** Frames of Face Mesh geometry: pose × mesh per frame, centimetres in the camera's space (header comment). */
function readGeometryFrames(file: string, root: Record<string, unknown>, frames: Frame[]): RawPerformance {
  const P = frames.length;
  const K = MEDIAPIPE_MESH_POINTS;
  const positions = new Float64Array(P * K * 3).fill(Number.NaN);
  const times = new Float64Array(P);
  let haveTimes = P > 0;
  let faces = 0;
  frames.forEach((frame, t) => {
    const where = `frames[${t}].faceGeometry`;
    if (typeof frame.timestampMs === 'number') times[t] = frame.timestampMs / 1000;
    else haveTimes = false;
    const list = frame.faceGeometry as unknown[];
    if (list.length === 0) return;
    const face = list[0] as { mesh?: unknown; poseTransformMatrix?: unknown } | null;
    const mesh = face?.mesh;
    const pose = face?.poseTransformMatrix;
    if (!Array.isArray(mesh) || mesh.length !== K * 3) {
      throw new PerformanceFileError(file, `mesh must hold ${K} × 3 numbers, found ${Array.isArray(mesh) ? mesh.length : typeof mesh}`, { field: `${where}[0].mesh`, frame: t });
    }
    if (!Array.isArray(pose) || pose.length !== 16 || !pose.every(finiteNumber)) {
      throw new PerformanceFileError(file, 'poseTransformMatrix must be 16 finite numbers (column-major)', { field: `${where}[0].poseTransformMatrix`, frame: t });
    }
    const m = pose as number[];
    for (let k = 0; k < K; k++) {
      const x = mesh[k * 3];
      const y = mesh[k * 3 + 1];
      const z = mesh[k * 3 + 2];
      if (!finiteNumber(x) || !finiteNumber(y) || !finiteNumber(z)) {
        throw new PerformanceFileError(file, 'a mesh vertex needs finite x, y and z', { field: `${where}[0].mesh[${k * 3}]`, frame: t });
      }
      const i = (t * K + k) * 3;
      positions[i] = m[0] * x + m[4] * y + m[8] * z + m[12];
      positions[i + 1] = m[1] * x + m[5] * y + m[9] * z + m[13];
      positions[i + 2] = m[2] * x + m[6] * y + m[10] * z + m[14];
    }
    faces++;
  });
  if (faces === 0) throw new PerformanceFileError(file, 'no frame with a face', { field: 'faceGeometry' });
  return {
    ...commonFields(root, K, positions, haveTimes ? times : null),
    ...CAMERA_SPACE,
    layout: 'mediapipe-468',
    // Face Mesh fits the pose for its default camera (FACE_GEOMETRY.DEFAULT_CAMERA_PARAMS in its index.d.ts).
    ...(Number.isFinite(root.imageWidth) && Number.isFinite(root.imageHeight)
      ? { camera: { imageWidth: root.imageWidth as number, imageHeight: root.imageHeight as number, verticalFovDegrees: FACE_MESH_VERTICAL_FOV_DEGREES } }
      : {}),
    warnings: [],
  };
}

/** What both kinds of MediaPipe file give alike: the format, the points P0…, one frame number per frame, the rate. */
function commonFields(root: Record<string, unknown>, K: number, positions: Float64Array, times: Float64Array | null) {
  const P = positions.length / (K * 3);
  return {
    format: 'mediapipe-json' as const,
    pointNames: Array.from({ length: K }, (_, i) => `P${i}`),
    positions,
    frameNumbers: Int32Array.from({ length: P }, (_, t) => t),
    times,
    fps: typeof root.fps === 'number' && root.fps > 0 && root.fps < Infinity ? root.fps : null,
  };
}
