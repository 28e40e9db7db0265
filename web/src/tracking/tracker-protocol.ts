// The messages between the app and the tracker document (web/tracker.html, docs/tracking.md). The tracker runs
// MediaPipe Face Mesh, which needs 'unsafe-eval', in a sandboxed iframe with an opaque origin and its own CSP, so
// the app's own policy stays as strict as it is; everything it needs comes in by postMessage: the model files' bytes
// (it cannot fetch from the app's origin) and the video as a Blob, or the frames themselves as ImageBitmaps (a rig
// rendered with known curves: the chain measured against its truth, docs/tracking.md).

/** The @mediapipe/face_mesh version served from our origin (../shared/docs/TOOLCHAIN.md: the newest aborts). */
export const FACE_MESH_VERSION = '0.4.1633559619';

/** The package's files the tracker may ask for by name through locateFile (all served under `mediapipe/`). */
export const FACE_MESH_FILES = [
  'face_mesh.js',
  'face_mesh.binarypb',
  'face_mesh_solution_packed_assets.data',
  'face_mesh_solution_packed_assets_loader.js',
  'face_mesh_solution_simd_wasm_bin.js',
  'face_mesh_solution_simd_wasm_bin.wasm',
  'face_mesh_solution_wasm_bin.js',
  'face_mesh_solution_wasm_bin.wasm',
] as const;

/** Face Mesh's point count with its face geometry (refineLandmarks off: geometry fails with the 10 iris points). */
export const FACE_MESH_POINTS = 468;

/** What is tracked: a video seeked frame by frame, or frames already drawn (transferred, closed once sent). */
export type TrackSource =
  | {
      kind: 'video';
      video: Blob;
      /** The video time to seek to for each frame (the middle of its presentation interval). */
      seekTimes: number[];
    }
  | { kind: 'frames'; frames: ImageBitmap[] };

export interface TrackRequest {
  type: 'track';
  /** File name → bytes, for every name in FACE_MESH_FILES. */
  assets: Record<string, ArrayBuffer>;
  source: TrackSource;
}

export type ToTracker = TrackRequest | { type: 'cancel' };

export interface TrackedFrame {
  type: 'frame';
  index: number;
  /** The face mesh in MediaPipe's face-local metric space (centimetres), 468 × 3; null when no face was found. */
  mesh: Float32Array | null;
  /** Column-major 4×4 from face-local to camera space (centimetres; the camera looks down −Z, Y up). */
  pose: Float32Array | null;
}

export type FromTracker =
  | { type: 'ready' }
  | { type: 'initialized'; milliseconds: number; width: number; height: number; duration: number }
  | TrackedFrame
  | { type: 'done'; frames: number; milliseconds: number }
  | { type: 'cancelled'; frames: number }
  | { type: 'error'; message: string };
