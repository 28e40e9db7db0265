// The tracker document's script (tracker.html), built as a classic script (vite-tracker-plugin.ts). It loads
// MediaPipe Face Mesh from `mediapipe/` beside the page (the pinned files, the glue without eval), seeks the posted
// video to each frame (or draws each posted frame on a canvas: a rendered rig, tracker-host.ts trackFrames) and posts
// back each frame's face geometry: to the parent page (the app's iframe), or to the driver's callback
// (`window.glissoirTracker`, the CLI's headless Chromium).
import { FACE_MESH_DIR } from './tracker-page';
import { DEFAULT_TRACKER_MODE, FACE_MESH_FILES, FACE_MESH_POINTS, type FromTracker, type ToTracker, type TrackerDriver, type TrackerMode, type TrackRequest } from './tracker-protocol';

interface FaceMeshResults {
  multiFaceLandmarks?: { x: number; y: number; z: number }[][];
  multiFaceGeometry?: { getMesh(): { getVertexBufferList(): Float32Array }; getPoseTransformMatrix(): { getPackedDataList(): number[] } }[];
}
interface FaceMeshInstance {
  setOptions(options: Record<string, unknown>): void;
  onResults(listener: (results: FaceMeshResults) => void): void;
  initialize(): Promise<void>;
  /** `timestamp` in milliseconds (absent: performance.now()); it must grow from one frame to the next. */
  send(input: { image: HTMLVideoElement | HTMLCanvasElement }, timestamp?: number): Promise<void>;
  close(): Promise<void>;
}
declare const FaceMesh: new (config: { locateFile: (file: string) => string }) => FaceMeshInstance;

type Post = (message: FromTracker, transfer?: Transferable[]) => void;
let cancelled = false;
let busy = false;

function loadScript(url: string): Promise<void> {
  return new Promise((resolve, reject) => {
    const script = document.createElement('script');
    script.src = url;
    script.onload = () => resolve();
    script.onerror = () => reject(new Error(`${url} did not load`));
    document.head.append(script);
  });
}

/** What the browser says of a video it cannot read (MediaError's code and message). */
function videoError(video: HTMLVideoElement): string {
  const error = video.error;
  if (!error) return 'the browser could not read it';
  const why = error.code === 4 ? 'this browser cannot play its format or codec' : error.code === 3 ? 'its data could not be decoded' : 'the browser could not read it';
  return error.message ? `${why} (${error.message})` : why;
}

function waitFor(target: HTMLVideoElement, event: string): Promise<void> {
  return new Promise((resolve, reject) => {
    const ok = () => {
      target.removeEventListener('error', fail);
      resolve();
    };
    const fail = () => {
      target.removeEventListener(event, ok);
      reject(new Error(`the video failed while waiting for ${event}: ${videoError(target)}`));
    };
    target.addEventListener(event, ok, { once: true });
    target.addEventListener('error', fail, { once: true });
  });
}

/** 468 × 3 positions out of the mesh's vertex buffer (x, y, z, u, v per vertex). */
function meshPositions(buffer: Float32Array): Float32Array | null {
  if (buffer.length !== FACE_MESH_POINTS * 5) return null;
  const out = new Float32Array(FACE_MESH_POINTS * 3);
  for (let i = 0; i < FACE_MESH_POINTS; i++) out.set(buffer.subarray(i * 5, i * 5 + 3), i * 3);
  return out;
}

/** Face Mesh from `mediapipe/` beside the page, with the settings every run of a mode uses (a video, frames, live). */
async function createFaceMesh(mode: TrackerMode): Promise<{ faceMesh: FaceMeshInstance; latest: () => FaceMeshResults | null; clear: () => void }> {
  const served = new Set<string>(FACE_MESH_FILES);
  const urlOf = (file: string) => new URL(`${FACE_MESH_DIR}${file}`, document.baseURI).href;
  if (typeof FaceMesh === 'undefined') await loadScript(urlOf('face_mesh.js'));
  const faceMesh = new FaceMesh({
    locateFile: (file) => {
      if (!served.has(file)) throw new Error(`Face Mesh asked for ${file}, which the app does not serve`);
      return urlOf(file);
    },
  });
  // CPU inference: under software WebGL it is about 10× faster than the GPU path (TOOLCHAIN.md, measured).
  // Refined: the attention model's lids and lips; its face geometry is off (it fails with the iris points).
  const refined = mode === 'refined';
  faceMesh.setOptions({ maxNumFaces: 1, refineLandmarks: refined, enableFaceGeometry: !refined, useCpuInference: true, minDetectionConfidence: 0.5, minTrackingConfidence: 0.5 });
  let latest: FaceMeshResults | null = null;
  faceMesh.onResults((results) => {
    latest = results;
  });
  return { faceMesh, latest: () => latest, clear: () => (latest = null) };
}

/** The face geometry of Face Mesh's last results: the mesh's positions and its pose, or nulls without a face. */
function geometryOf(results: FaceMeshResults | null): { mesh: Float32Array | null; pose: Float32Array | null } {
  const geometry = results?.multiFaceGeometry?.[0];
  const mesh = geometry ? meshPositions(geometry.getMesh().getVertexBufferList()) : null;
  const pose = geometry && mesh ? Float32Array.from(geometry.getPoseTransformMatrix().getPackedDataList()) : null;
  return pose && pose.length === 16 ? { mesh, pose } : { mesh: null, pose: null };
}

/** The first 468 normalised landmarks of Face Mesh's last results (the irises dropped), or null without a face. */
function landmarksOf(results: FaceMeshResults | null): Float32Array | null {
  const face = results?.multiFaceLandmarks?.[0];
  if (!face || face.length < FACE_MESH_POINTS) return null;
  const out = new Float32Array(FACE_MESH_POINTS * 3);
  for (let i = 0; i < FACE_MESH_POINTS; i++) {
    out[i * 3] = face[i].x;
    out[i * 3 + 1] = face[i].y;
    out[i * 3 + 2] = face[i].z;
  }
  return out;
}

/** How long a seeked frame may take to be presented before the picture is sent as it is (a frame takes 0.1–0.3 s). */
const PRESENT_TIMEOUT_MS = 5000;

type FrameCallbackVideo = HTMLVideoElement & { requestVideoFrameCallback?(callback: (now: number, metadata: { mediaTime: number }) => void): number };

/**
 * The next presented frame of `video` whose presentation time satisfies `wanted` (requestVideoFrameCallback's
 * mediaTime, seconds), or null after PRESENT_TIMEOUT_MS or where the browser has no frame callbacks. After `seeked`
 * the picture WebGL uploads from the video element can still be the frame before the seek: Face Mesh was sent the
 * Pexels clip's frame 39 at frame 40's time under load (docs/tracking.md Limits), so the seek waits for its frame.
 */
function framePresented(video: FrameCallbackVideo, wanted: (mediaTime: number) => boolean): Promise<number | null> {
  if (!video.requestVideoFrameCallback) return Promise.resolve(null);
  return new Promise((resolve) => {
    let settled = false;
    const timer = setTimeout(() => {
      settled = true;
      resolve(null);
    }, PRESENT_TIMEOUT_MS);
    const check = (_now: number, metadata: { mediaTime: number }) => {
      if (settled) return;
      if (!wanted(metadata.mediaTime)) return void video.requestVideoFrameCallback!(check);
      settled = true;
      clearTimeout(timer);
      resolve(metadata.mediaTime);
    };
    video.requestVideoFrameCallback!(check);
  });
}

/** Face Mesh's timestamp for a frame, milliseconds: its seek time, or (frames already drawn) 30 frames a second. */
function frameTimestamp(source: TrackRequest['source'], index: number): number {
  return source.kind === 'video' ? source.seekTimes[index] * 1000 : (index * 1000) / 30;
}

async function track(request: TrackRequest, post: Post): Promise<void> {
  const mode = request.mode ?? DEFAULT_TRACKER_MODE;
  const { faceMesh, latest, clear } = await createFaceMesh(mode);
  const start = performance.now();
  await faceMesh.initialize();
  const source = request.source;
  const total = source.kind === 'video' ? source.seekTimes.length : source.frames.length;
  // The picture each frame is sent from: the video seeked to the frame, or a canvas the posted frame is drawn on.
  let image: HTMLVideoElement | HTMLCanvasElement;
  let show: (index: number) => Promise<void>;
  if (source.kind === 'video') {
    const video = document.createElement('video');
    video.muted = true;
    video.playsInline = true;
    video.preload = 'auto';
    video.src = URL.createObjectURL(source.video);
    await waitFor(video, 'loadeddata');
    post({ type: 'initialized', milliseconds: performance.now() - start, width: video.videoWidth, height: video.videoHeight, duration: video.duration });
    image = video;
    // The presentation time of the frame on screen, and each seek's frame: presented after the previous frame's seek
    // time and at or before this one's (each seek time is inside its frame's interval). A seek to the frame already on
    // screen presents nothing new, so it is not waited for. -1 stands for the video's first frame, which `loadeddata`
    // has put on screen: the seek plan (video/mp4-frames.ts videoSeekPlan) always starts at that frame, so the first
    // seek is not waited for; every later one is.
    let onScreen = -1;
    const seekedFrame = (index: number) => {
      const after = index > 0 ? source.seekTimes[index - 1] + 1e-6 : -Infinity;
      const upTo = source.seekTimes[index] + 1e-6;
      return (mediaTime: number) => mediaTime > after && mediaTime <= upTo;
    };
    show = async (index) => {
      const wanted = seekedFrame(index);
      const presented = wanted(onScreen) ? null : framePresented(video, wanted);
      video.currentTime = source.seekTimes[index];
      await waitFor(video, 'seeked');
      if (presented) onScreen = (await presented) ?? onScreen;
    };
  } else {
    const first = source.frames[0];
    const canvas = document.createElement('canvas');
    canvas.width = first?.width ?? 1;
    canvas.height = first?.height ?? 1;
    const context = canvas.getContext('2d');
    if (!context) throw new Error('no 2D canvas to draw the frames on');
    post({ type: 'initialized', milliseconds: performance.now() - start, width: canvas.width, height: canvas.height, duration: 0 });
    image = canvas;
    show = async (index) => {
      const frame = source.frames[index];
      context.drawImage(frame, 0, 0, canvas.width, canvas.height);
      frame.close();
    };
  }
  const closeRest = (from: number) => {
    if (source.kind === 'frames') for (let i = from; i < source.frames.length; i++) source.frames[i].close();
  };
  const trackStart = performance.now();
  for (let index = 0; index < total; index++) {
    if (cancelled) {
      closeRest(index);
      post({ type: 'cancelled', frames: index });
      await faceMesh.close();
      return;
    }
    await show(index);
    clear();
    // The frame's own time as Face Mesh's timestamp, not the wall clock: every run hands the graph the same packets.
    await faceMesh.send({ image }, frameTimestamp(source, index)); // the results callback has run when send resolves
    if (mode === 'refined') {
      const landmarks = landmarksOf(latest());
      post({ type: 'frame', index, mesh: null, pose: null, landmarks }, landmarks ? [landmarks.buffer] : []);
    } else {
      const { mesh, pose } = geometryOf(latest());
      post({ type: 'frame', index, mesh, pose }, mesh && pose ? [mesh.buffer, pose.buffer] : []);
    }
  }
  post({ type: 'done', frames: total, milliseconds: performance.now() - trackStart });
  await faceMesh.close();
}

/** Live: Face Mesh loaded once, then each posted camera frame drawn on a canvas and tracked, in order. */
class LiveRun {
  private ready: Promise<Awaited<ReturnType<typeof createFaceMesh>>>;
  private canvas = document.createElement('canvas');
  private chain: Promise<void> = Promise.resolve();
  private stopped = false;

  constructor(
    private readonly post: Post,
    private readonly mode: TrackerMode,
  ) {
    const start = performance.now();
    // The same mode as a video's (DEFAULT_TRACKER_MODE unless asked): the refined landmarks, which the app unprojects
    // through the live camera (live-points.ts), or the face geometry.
    this.ready = createFaceMesh(mode).then(async (mesh) => {
      await mesh.faceMesh.initialize();
      post({ type: 'live-ready', milliseconds: performance.now() - start });
      return mesh;
    });
    this.ready.catch((error: unknown) => post({ type: 'error', message: error instanceof Error ? error.message : String(error) }));
  }

  frame(index: number, bitmap: ImageBitmap): void {
    this.chain = this.chain.then(async () => {
      if (this.stopped) return bitmap.close();
      const { faceMesh, latest, clear } = await this.ready;
      const started = performance.now();
      if (this.canvas.width !== bitmap.width || this.canvas.height !== bitmap.height) {
        this.canvas.width = bitmap.width;
        this.canvas.height = bitmap.height;
      }
      const context = this.canvas.getContext('2d');
      if (!context) throw new Error('no 2D canvas to draw the camera frames on');
      context.drawImage(bitmap, 0, 0);
      bitmap.close();
      clear();
      await faceMesh.send({ image: this.canvas });
      const size = { width: this.canvas.width, height: this.canvas.height, trackMilliseconds: performance.now() - started };
      if (this.mode === 'refined') {
        const landmarks = landmarksOf(latest());
        this.post({ type: 'live-frame', index, mesh: null, pose: null, landmarks, ...size }, landmarks ? [landmarks.buffer] : []);
      } else {
        const { mesh, pose } = geometryOf(latest());
        this.post({ type: 'live-frame', index, mesh, pose, landmarks: null, ...size }, mesh && pose ? [mesh.buffer, pose.buffer] : []);
      }
    }).catch((error: unknown) => this.post({ type: 'error', message: error instanceof Error ? error.message : String(error) }));
  }

  stop(): void {
    this.stopped = true;
    void this.ready.then(({ faceMesh }) => faceMesh.close()).catch(() => {});
  }
}
let live: LiveRun | null = null;

/** One run at a time; its failure is posted as an error message, never thrown at the driver. */
function run(request: TrackRequest, post: Post): Promise<void> {
  if (busy) {
    post({ type: 'error', message: 'the tracker is already tracking' });
    return Promise.resolve();
  }
  busy = true;
  cancelled = false;
  return track(request, post)
    .catch((error: unknown) => post({ type: 'error', message: error instanceof Error ? error.message : String(error) }))
    .finally(() => {
      busy = false;
    });
}

const driver: TrackerDriver = { track: (request, post) => run(request, (message) => post(message)) };
(window as unknown as { glissoirTracker: TrackerDriver }).glissoirTracker = driver;

// In the app's iframe: the parent page posts the request and gets the frames back the same way.
if (window.parent !== window) {
  const toParent: Post = (message, transfer = []) => window.parent.postMessage(message, location.origin, transfer);
  window.addEventListener('message', (event: MessageEvent<ToTracker>) => {
    if (event.source !== window.parent || event.origin !== location.origin) return;
    const message = event.data;
    if (message?.type === 'cancel') cancelled = true;
    else if (message?.type === 'track') void run(message, toParent);
    else if (message?.type === 'live-start') live ??= new LiveRun(toParent, message.mode ?? DEFAULT_TRACKER_MODE);
    else if (message?.type === 'live-frame') {
      if (live) live.frame(message.index, message.frame);
      else message.frame.close();
    } else if (message?.type === 'live-stop') {
      live?.stop();
      live = null;
    }
  });
  toParent({ type: 'ready' });
}
