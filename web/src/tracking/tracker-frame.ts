// The tracker document's script (web/tracker.html), built as a classic script (vite.config.ts: the sandboxed page
// has an opaque origin, and a module script would need CORS from whatever host serves the app). It loads MediaPipe
// Face Mesh from the bytes the app posts (blob: URLs of this document), seeks the posted video to each frame (or
// draws each posted frame on a canvas: a rendered rig, tracker-host.ts trackFrames) and posts back each frame's face
// geometry. It never reaches the app but by postMessage.
import { FACE_MESH_FILES, FACE_MESH_POINTS, type FromTracker, type ToTracker, type TrackRequest } from './tracker-protocol';

interface FaceMeshResults {
  multiFaceGeometry?: { getMesh(): { getVertexBufferList(): Float32Array }; getPoseTransformMatrix(): { getPackedDataList(): number[] } }[];
}
interface FaceMeshInstance {
  setOptions(options: Record<string, unknown>): void;
  onResults(listener: (results: FaceMeshResults) => void): void;
  initialize(): Promise<void>;
  send(input: { image: HTMLVideoElement | HTMLCanvasElement }): Promise<void>;
  close(): Promise<void>;
}
declare const FaceMesh: new (config: { locateFile: (file: string) => string }) => FaceMeshInstance;

const post = (message: FromTracker, transfer: Transferable[] = []) => window.parent.postMessage(message, '*', transfer);
let cancelled = false;
let busy = false;

function mimeOf(name: string): string {
  if (name.endsWith('.wasm')) return 'application/wasm';
  if (name.endsWith('.js')) return 'text/javascript';
  return 'application/octet-stream';
}

function loadScript(url: string): Promise<void> {
  return new Promise((resolve, reject) => {
    const script = document.createElement('script');
    script.src = url;
    script.onload = () => resolve();
    script.onerror = () => reject(new Error('face_mesh.js did not load'));
    document.head.append(script);
  });
}

function waitFor(target: EventTarget, event: string): Promise<void> {
  return new Promise((resolve, reject) => {
    const ok = () => {
      target.removeEventListener('error', fail);
      resolve();
    };
    const fail = () => {
      target.removeEventListener(event, ok);
      reject(new Error(`the video failed while waiting for ${event}`));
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

async function track(request: TrackRequest): Promise<void> {
  const urls = new Map<string, string>();
  for (const name of FACE_MESH_FILES) {
    const bytes = request.assets[name];
    if (!bytes) throw new Error(`the tracker was not given ${name}`);
    urls.set(name, URL.createObjectURL(new Blob([bytes], { type: mimeOf(name) })));
  }
  await loadScript(urls.get('face_mesh.js')!);
  const faceMesh = new FaceMesh({
    locateFile: (file) => {
      const url = urls.get(file);
      if (!url) throw new Error(`Face Mesh asked for ${file}, which the app does not serve`);
      return url;
    },
  });
  // CPU inference: under software WebGL it is about 10× faster than the GPU path (TOOLCHAIN.md, measured).
  faceMesh.setOptions({ maxNumFaces: 1, refineLandmarks: false, enableFaceGeometry: true, useCpuInference: true, minDetectionConfidence: 0.5, minTrackingConfidence: 0.5 });
  let latest: FaceMeshResults | null = null;
  faceMesh.onResults((results) => {
    latest = results;
  });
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
    show = async (index) => {
      video.currentTime = source.seekTimes[index];
      await waitFor(video, 'seeked');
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
    latest = null;
    await faceMesh.send({ image }); // the results callback has run when send resolves
    const geometry = (latest as FaceMeshResults | null)?.multiFaceGeometry?.[0];
    const mesh = geometry ? meshPositions(geometry.getMesh().getVertexBufferList()) : null;
    const pose = geometry && mesh ? Float32Array.from(geometry.getPoseTransformMatrix().getPackedDataList()) : null;
    post({ type: 'frame', index, mesh, pose: pose && pose.length === 16 ? pose : null }, mesh && pose ? [mesh.buffer, pose.buffer] : []);
  }
  post({ type: 'done', frames: total, milliseconds: performance.now() - trackStart });
  await faceMesh.close();
}

window.addEventListener('message', (event: MessageEvent<ToTracker>) => {
  if (event.source !== window.parent) return;
  const message = event.data;
  if (message?.type === 'cancel') {
    cancelled = true;
    return;
  }
  if (message?.type !== 'track' || busy) return;
  busy = true;
  cancelled = false;
  track(message).catch((error: unknown) => post({ type: 'error', message: error instanceof Error ? error.message : String(error) }));
});
post({ type: 'ready' });
