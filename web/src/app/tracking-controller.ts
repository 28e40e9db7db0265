// Tracks the reference video into a take (issue 15, docs/tracking.md): the video's frames from its sample tables
// (every frame once; a WebM without tables: its duration at its rate), Face Mesh in the tracker document
// (tracking/tracker-host.ts), the frames written as MediaPipe JSON with face geometry (tracking/tracked-take.ts) and
// opened like any take file — asked over work on screen, one undoable edit — with the video locked to it frame for
// frame (offset 0, the video's own rate).
import { performanceStore } from '../store/performance-store';
import { trackingStore } from '../store/tracking-store';
import { videoStore } from '../store/video-store';
import { describeRanges, missingRanges, trackedTakeJson } from '../tracking/tracked-take';
import { TrackingCancelled, facesOf, trackVideo, trackedVideoOf } from '../tracking/tracker-host';
import { videoSeekPlan } from '../video/mp4-frames';
import { projectController } from './project-controller';

let running: AbortController | null = null;

function baseName(name: string): string {
  return name.replace(/\.[^.]+$/, '');
}

export async function trackReferenceVideo(): Promise<boolean> {
  const { video, fps } = videoStore.getState();
  const tracking = trackingStore.getState();
  if (!video || running) return false;
  // The frames and their seek times: the CLI's plan too (cli/track-video.ts).
  const plan = videoSeekPlan(video.frameTable, video.duration, fps);
  const { frames: table, seekTimes } = plan;
  running = new AbortController();
  tracking.set({ phase: 'loading', frames: 0, total: seekTimes.length, framesPerSecond: 0, message: { kind: 'info', text: `loading the face tracker for ${video.name}…` } });
  try {
    const result = await trackVideo(
      new Blob([video.bytes], { type: video.type }),
      plan,
      (p) => trackingStore.getState().set({ phase: 'tracking', frames: p.frames, framesPerSecond: p.framesPerSecond, message: null }),
      running.signal,
      tracking.mode,
    );
    const missing = missingRanges(facesOf(result));
    const found = result.meshes.length - missing.reduce((n, [a, b]) => n + b - a + 1, 0);
    const framesPerSecond = result.meshes.length / Math.max(1e-3, result.trackMilliseconds / 1000);
    if (found === 0) {
      trackingStore.getState().set({ phase: 'error', message: { kind: 'error', text: `${video.name}: no face found in any of its ${result.meshes.length} frames; nothing was opened` } });
      return false;
    }
    const json = trackedTakeJson(trackedVideoOf(result, video.name, table.fps, table.times));
    const file = new File([json], `${baseName(video.name)}.mediapipe.json`, { type: 'application/json' });
    const sha256 = video.sha256;
    const landed = await projectController.openPerformanceFile(file);
    if (!landed) {
      trackingStore.getState().set({ phase: 'cancelled', message: { kind: 'info', text: `tracked ${result.meshes.length} frames; the take on screen was kept` } });
      return false;
    }
    // The take is the video's frames: lock them (the video may have been replaced meanwhile: then leave it be).
    if (videoStore.getState().video?.sha256 === sha256) videoStore.getState().setSync({ fps: table.fps, offsetFrames: 0 });
    const share = (100 * found) / result.meshes.length;
    const gaps = missing.length ? `; no face in frames ${describeRanges(missing)} (missing in the take: the solve holds across them)` : '';
    trackingStore.getState().set({
      phase: 'done',
      lastTake: { file, video: video.name, missing, framesPerSecond },
      message: {
        kind: 'info',
        text: `tracked ${result.meshes.length} frames of ${video.name} in ${(result.trackMilliseconds / 1000).toFixed(1)} s (${framesPerSecond.toFixed(1)} frames/s); a face in ${found} (${share.toFixed(1)}%)${gaps}`,
      },
    });
    return true;
  } catch (error) {
    if (error instanceof TrackingCancelled) {
      trackingStore.getState().set({ phase: 'cancelled', message: { kind: 'info', text: `${error.message}; nothing was opened` } });
    } else {
      trackingStore.getState().set({ phase: 'error', message: { kind: 'error', text: `${video.name}: ${(error as Error).message}; nothing was opened` } });
    }
    return false;
  } finally {
    running = null;
  }
}

export function cancelTracking(): void {
  running?.abort();
}

/** Whether the take on screen is the last one tracked (its points can be saved as the file it was opened from). */
export function lastTrackedTakeOnScreen(): boolean {
  const last = trackingStore.getState().lastTake;
  const status = performanceStore.getState().status;
  return !!last && status.state === 'loaded' && status.performance.source === last.file.name;
}
