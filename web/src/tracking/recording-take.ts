// A live recording as a take (issue 29 item 2): the recording's video holds exactly the frames the tracker saw (the
// recorder draws each tracked camera frame into the video, app/live-recorder.ts), so take frame i is video frame i,
// locked through the video's frame times (video/webm-frames.ts, video-sync.ts). The tracked frames are matched to the
// video's frames by index, or, when the counts differ (the encoder dropped a frame, a crash cut the file), by time.
// A recording tracked in mode 'refined' (the default) becomes a refined take: its landmarks, as the offline tracker
// writes a video's (tracked-take.ts), through the camera live mode solved them through (so its offline solve and
// its live curves come from the same points); the camera estimated on all its frames, as a video's, only when live
// mode had not fixed one. Else the face geometry.
// Framework-free.
import type { RecordedFrame } from '../project/recording-db';
import type { VideoFrameTable } from '../video/mp4-frames';
import { missingRanges, trackedTakeJson } from './tracked-take';

export interface RecordingTake {
  json: string;
  frames: number;
  fps: number;
  missing: [number, number][];
  /** How the points were matched to the video's frames. */
  matched: 'index' | 'time';
  /** What the take holds: the refined landmarks (with the camera estimated on its frames) or the face geometry. */
  points: string;
}

export function recordingTake(name: string, width: number, height: number, table: VideoFrameTable, recorded: RecordedFrame[]): RecordingTake {
  const n = table.times.length;
  const meshes: (Float32Array | null)[] = new Array(n).fill(null);
  const poses: (Float32Array | null)[] = new Array(n).fill(null);
  const landmarks: (Float32Array | null)[] = new Array(n).fill(null);
  const refined = recorded.some((f) => f.landmarks);
  const sorted = [...recorded].sort((a, b) => a.index - b.index);
  const byIndex = sorted.length === n && sorted.every((f, i) => f.index === i);
  if (byIndex) {
    sorted.forEach((f, i) => {
      meshes[i] = f.mesh;
      poses[i] = f.pose;
      landmarks[i] = f.landmarks ?? null;
    });
  } else if (sorted.length > 0) {
    // Nearest in time, within half the frame interval around it.
    const t0 = sorted[0].time;
    let k = 0;
    for (let j = 0; j < n; j++) {
      const tau = table.times[j] - table.times[0];
      while (k + 1 < sorted.length && Math.abs(sorted[k + 1].time - t0 - tau) <= Math.abs(sorted[k].time - t0 - tau)) k++;
      const gap = Math.min(j > 0 ? table.times[j] - table.times[j - 1] : Infinity, j + 1 < n ? table.times[j + 1] - table.times[j] : Infinity);
      if (Math.abs(sorted[k].time - t0 - tau) <= 0.5 * (Number.isFinite(gap) ? gap : 1 / table.fps)) {
        meshes[j] = sorted[k].mesh;
        poses[j] = sorted[k].pose;
        landmarks[j] = sorted[k].landmarks ?? null;
      }
    }
  }
  const live = recorded.find((f) => f.camera)?.camera ?? undefined;
  const camera = live ? { verticalFovDegrees: live.verticalFovDegrees, from: `live mode's camera: ${live.from}` } : undefined;
  const json = trackedTakeJson({ name, width, height, fps: table.fps, frameTimes: table.times, meshes, poses, ...(refined ? { landmarks, camera } : {}) });
  const header = JSON.parse(json.slice(0, json.indexOf(',"frames":[')) + '}') as { camera?: { verticalFovDegrees: number } };
  const fov = header.camera?.verticalFovDegrees;
  const points = refined ? (live ? `refined landmarks through live mode's ${fov}° camera` : `refined landmarks through a ${fov}° camera estimated on its frames`) : 'face geometry';
  return { json, frames: n, fps: table.fps, missing: missingRanges(refined ? landmarks : meshes), matched: byIndex ? 'index' : 'time', points };
}
