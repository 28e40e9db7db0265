// The messages between the app and the tracker document (tracker.html, docs/tracking.md). The tracker runs MediaPipe
// Face Mesh (its glue rewritten without eval, face-mesh-glue.ts) in a document of the app's origin under the app's
// policy; it loads the model files from `mediapipe/` beside it, and gets by postMessage the video as a Blob, or the
// frames themselves as ImageBitmaps (a rig rendered with known curves: the chain measured against its truth). The
// CLI drives the same document through `window.glissoirTracker` with the same messages (cli/track-command.ts).

/** The @mediapipe/face_mesh version served from our origin (../shared/docs/TOOLCHAIN.md: the newest aborts). */
export const FACE_MESH_VERSION = '0.4.1633559619';

/** The package's files the tracker may ask for by name through locateFile (all served under `mediapipe/`, pinned by
 * SHA-256 in face-mesh-glue.ts). */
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

/** Face Mesh's point count with its face geometry (refineLandmarks off: geometry fails with the 10 iris points), and
 * the points a refined take keeps (the 10 iris points dropped: the maps bind the 468 of the mesh). */
export const FACE_MESH_POINTS = 468;

/**
 * How Face Mesh is run (docs/tracking.md, "Tracker modes"):
 * - `refined` (the default): `refineLandmarks` on (its attention model refines the lids and lips), face geometry off;
 *   the take is the normalised landmarks, unprojected through a camera estimated for the take (take-camera.ts).
 * - `geometry`: `refineLandmarks` off, face geometry on: metric points through Face Mesh's 63° camera.
 */
export type TrackerMode = 'refined' | 'geometry';
export const TRACKER_MODES: readonly TrackerMode[] = ['refined', 'geometry'];
export const DEFAULT_TRACKER_MODE: TrackerMode = 'refined';

/** What is tracked: a video seeked frame by frame, or frames already drawn (transferred, closed once sent). */
export type TrackSource =
  | {
      kind: 'video';
      video: Blob;
      /** The video time to seek to for each frame (the middle of its presentation interval; mp4-frames.ts
       * videoSeekPlan, the app's and the CLI's); also each frame's Face Mesh timestamp. */
      seekTimes: number[];
    }
  | { kind: 'frames'; frames: ImageBitmap[] };

export interface TrackRequest {
  type: 'track';
  source: TrackSource;
  /** Absent: DEFAULT_TRACKER_MODE. */
  mode?: TrackerMode;
}

/** Live (live-tracker.ts): Face Mesh loaded once, then one camera frame at a time, each answered before the next is
 * sent (the host drops the frames that come meanwhile, so the latency stays one frame's tracking). */
export type ToLiveTracker = { type: 'live-start'; mode?: TrackerMode } | { type: 'live-frame'; index: number; frame: ImageBitmap } | { type: 'live-stop' };

export type ToTracker = TrackRequest | { type: 'cancel' } | ToLiveTracker;

/** A live frame tracked: as a TrackedFrame (in mode `refined` the landmarks, mesh and pose null), with the time Face
 * Mesh took on it. */
export interface LiveTrackedFrame {
  type: 'live-frame';
  index: number;
  mesh: Float32Array | null;
  pose: Float32Array | null;
  landmarks: Float32Array | null;
  width: number;
  height: number;
  trackMilliseconds: number;
}

export interface TrackedFrame {
  type: 'frame';
  index: number;
  /** The face mesh in MediaPipe's face-local metric space (centimetres), 468 × 3; null when no face was found. */
  mesh: Float32Array | null;
  /** Column-major 4×4 from face-local to camera space (centimetres; the camera looks down −Z, Y up). */
  pose: Float32Array | null;
  /** Mode `refined`: the 468 normalised landmarks (x right, y down in [0, 1] of the picture, z depth on x's scale),
   * 468 × 3; null without a face (mesh and pose are then null). */
  landmarks?: Float32Array | null;
}

/** The tracker document's entry for a driver that is not its parent page (the CLI, through Playwright). */
export interface TrackerDriver {
  track(request: TrackRequest, post: (message: FromTracker) => void): Promise<void>;
}

export type FromTracker =
  | { type: 'ready' }
  | { type: 'initialized'; milliseconds: number; width: number; height: number; duration: number }
  | TrackedFrame
  | { type: 'done'; frames: number; milliseconds: number }
  | { type: 'cancelled'; frames: number }
  | { type: 'error'; message: string }
  | { type: 'live-ready'; milliseconds: number }
  | LiveTrackedFrame;
