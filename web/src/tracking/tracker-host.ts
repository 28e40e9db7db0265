// The app's side of the face tracker: opens the tracker document (tracker-page.ts: the app's origin and policy) in an
// iframe, so Face Mesh's globals and GL context live and die with the frame, hands it the video (or frames already
// drawn, as ImageBitmaps: a rendered rig), and gathers the frames it posts back. Browser only.
import { TRACKER_PAGE } from './tracker-page';
import { DEFAULT_TRACKER_MODE, type FromTracker, type ToTracker, type TrackerMode, type TrackSource } from './tracker-protocol';
import type { TrackedVideo } from './tracked-take';
import type { VideoSeekPlan } from '../video/mp4-frames';

export interface TrackProgress {
  frames: number;
  total: number;
  /** Frames tracked per second since the first frame. */
  framesPerSecond: number;
}

export interface TrackResult {
  width: number;
  height: number;
  mode: TrackerMode;
  meshes: (Float32Array | null)[];
  poses: (Float32Array | null)[];
  /** Mode `refined`: the normalised landmarks per frame (meshes and poses are then null). */
  landmarks: (Float32Array | null)[];
  /** Loading Face Mesh and the video, then tracking, milliseconds. */
  initMilliseconds: number;
  trackMilliseconds: number;
}

export class TrackingCancelled extends Error {
  constructor(readonly frames: number) {
    super(`tracking cancelled after ${frames} frames`);
  }
}

/** How long a loaded tracker page may take to say it is ready. */
const READY_GRACE_MS = 3000;
/** How long one frame may take before the tracker counts as stuck (a frame takes 0.1–0.3 s here). */
const STALL_SECONDS = 60;

/**
 * Tracks every frame of `video` as `plan` says (video/mp4-frames.ts videoSeekPlan: the CLI's too). Rejects with
 * TrackingCancelled when `signal` aborts, or with the tracker's error; the iframe is removed either way.
 */
export function trackVideo(video: Blob, plan: Pick<VideoSeekPlan, 'seekTimes'>, onProgress: (p: TrackProgress) => void, signal?: AbortSignal, mode: TrackerMode = DEFAULT_TRACKER_MODE): Promise<TrackResult> {
  return runTracker({ kind: 'video', video, seekTimes: plan.seekTimes }, onProgress, signal, mode);
}

/**
 * Tracks frames already drawn (a rig rendered with known curves, viewer/rendered-take.ts), in order, the same way as
 * a video's: the same tracker document, the same Face Mesh settings, the same result. The bitmaps are transferred
 * to the tracker (unusable here afterwards) and closed there once sent; all of them should have one size.
 */
export function trackFrames(frames: ImageBitmap[], onProgress: (p: TrackProgress) => void, signal?: AbortSignal, mode: TrackerMode = DEFAULT_TRACKER_MODE): Promise<TrackResult> {
  return runTracker({ kind: 'frames', frames }, onProgress, signal, mode);
}

/** Per frame what was found (the landmarks of a refined run, else the mesh), null without a face. */
export function facesOf(result: TrackResult): (Float32Array | null)[] {
  return result.mode === 'refined' ? result.landmarks : result.meshes;
}

/** The take to write (tracked-take.ts) from a run, its name and frame times. */
export function trackedVideoOf(result: TrackResult, name: string, fps: number, frameTimes: Float64Array): TrackedVideo {
  return { name, width: result.width, height: result.height, fps, frameTimes, meshes: result.meshes, poses: result.poses, ...(result.mode === 'refined' ? { landmarks: result.landmarks } : {}) };
}

function runTracker(source: TrackSource, onProgress: (p: TrackProgress) => void, signal: AbortSignal | undefined, mode: TrackerMode): Promise<TrackResult> {
  const frame = document.createElement('iframe');
  frame.title = 'face tracker';
  frame.className = 'tracker-frame';
  frame.setAttribute('aria-hidden', 'true');
  frame.src = new URL(TRACKER_PAGE, document.baseURI).href;
  const total = source.kind === 'video' ? source.seekTimes.length : source.frames.length;
  const meshes: (Float32Array | null)[] = new Array(total).fill(null);
  const poses: (Float32Array | null)[] = new Array(total).fill(null);
  const landmarks: (Float32Array | null)[] = new Array(total).fill(null);
  let received = 0;
  let initMilliseconds = 0;
  let size = { width: 0, height: 0 };
  let started = 0;
  let ready = false;

  return new Promise<TrackResult>((resolve, reject) => {
    const send = (message: ToTracker, transfer: Transferable[] = []) => frame.contentWindow?.postMessage(message, location.origin, transfer);
    let watchdog: ReturnType<typeof setTimeout> | null = null;
    let sent = false;
    const finish = () => {
      // Frames never handed over are still this page's to free.
      if (!sent && source.kind === 'frames') for (const bitmap of source.frames) bitmap.close();
      window.removeEventListener('message', onMessage);
      signal?.removeEventListener('abort', onAbort);
      if (watchdog) clearTimeout(watchdog);
      frame.remove();
    };
    // Cancel does not wait for the tracker to agree: a tracker stuck inside Face Mesh would never answer. Removing
    // its document stops it.
    const onAbort = () => {
      send({ type: 'cancel' });
      finish();
      reject(new TrackingCancelled(received));
    };
    // A tracker that stops sending frames (Face Mesh aborted inside its WASM without a word) is an error, not a wait
    // for ever: the app's page stays usable and says where it stopped.
    const armWatchdog = () => {
      if (watchdog) clearTimeout(watchdog);
      watchdog = setTimeout(() => {
        finish();
        reject(new Error(`face tracker: no answer for ${STALL_SECONDS} s after frame ${received} of ${total}; nothing was kept of this run`));
      }, STALL_SECONDS * 1000);
    };
    const onMessage = (event: MessageEvent<FromTracker>) => {
      if (event.source !== frame.contentWindow || event.origin !== location.origin) return;
      const message = event.data;
      switch (message.type) {
        case 'ready':
          ready = true;
          sent = true;
          send({ type: 'track', source, mode }, source.kind === 'frames' ? source.frames : []);
          break;
        case 'initialized':
          initMilliseconds = message.milliseconds;
          size = { width: message.width, height: message.height };
          started = performance.now();
          armWatchdog();
          break;
        case 'frame':
          armWatchdog();
          meshes[message.index] = message.mesh;
          poses[message.index] = message.pose;
          landmarks[message.index] = message.landmarks ?? null;
          received = message.index + 1;
          onProgress({ frames: received, total, framesPerSecond: received / Math.max(1e-3, (performance.now() - started) / 1000) });
          break;
        case 'done':
          finish();
          resolve({ ...size, mode, meshes, poses, landmarks, initMilliseconds, trackMilliseconds: message.milliseconds });
          break;
        case 'cancelled':
          finish();
          reject(new TrackingCancelled(message.frames));
          break;
        case 'error':
          finish();
          reject(new Error(`face tracker: ${message.message}`));
          break;
      }
    };
    window.addEventListener('message', onMessage);
    signal?.addEventListener('abort', onAbort);
    // The page's script says 'ready' as it loads; a page that loaded and stays silent is an error page (a build
    // without the tracker, a server that lost it) or not the tracker. Its message and the load event come from two
    // task sources, so the message gets a grace period after the load.
    frame.addEventListener('load', () => {
      if (ready) return;
      window.setTimeout(() => {
        if (ready) return;
        finish();
        reject(new Error(`its page (${TRACKER_PAGE}) did not load: this build or its server does not have the face tracker`));
      }, READY_GRACE_MS);
    });
    document.body.append(frame);
  });
}
