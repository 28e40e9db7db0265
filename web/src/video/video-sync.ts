// Where the reference video is at a frame of the take, and back: the take's frames and the video's own clock are
// two timelines, joined by an offset the user sets (in take frames: "the video starts at take frame N") and by each
// one's rate — the take's fps and the video's, which often differ (a 60 fps capture against a 30 fps reference).
// Framework-free, so the app, the tests and the tracker share it.
//
// When the video's own frame times are known (MP4/QuickTime sample tables, mp4-frames.ts), they decide: a take at
// the video's rate (a take tracked from it, or recorded with it) is locked frame for frame — exact even for a video
// whose rate varies — and a take at another rate finds the video frame covering its time.
import { frameSeekTime } from './mp4-frames';

export interface VideoSync {
  /** The take's frame rate. */
  takeFps: number;
  /** The video's frame rate when known (a tracked video: by construction; else the user's or 30). */
  videoFps: number;
  /** The take frame the video's first frame shows (may be negative: the video started before the take). */
  offsetFrames: number;
  /** The video's duration, seconds. */
  duration: number;
  /** Each video frame's presentation time, seconds, ascending; null when the file's tables could not be read. */
  frameTimes?: Float64Array | null;
}

/** Whether take frames and video frames are one to one (same rate within 0.1%). */
function frameLocked(s: VideoSync): boolean {
  return Math.abs(s.takeFps - s.videoFps) <= 1e-3 * s.videoFps;
}

/** With frame times: the video frame showing take frame `frame`, or null outside the video. */
function tableFrameAt(frame: number, s: VideoSync, times: Float64Array): number | null {
  let index: number;
  if (frameLocked(s)) {
    index = Math.round(frame - s.offsetFrames);
  } else {
    const t = times[0] + (frame - s.offsetFrames) / s.takeFps;
    if (t < times[0] - 1e-9) return null;
    let lo = 0;
    let hi = times.length - 1; // the last frame starting at or before t
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (times[mid] <= t + 1e-9) lo = mid;
      else hi = mid - 1;
    }
    index = lo;
    if (index === times.length - 1 && t >= s.duration) return null;
  }
  return index >= 0 && index < times.length ? index : null;
}

/**
 * The video time (seconds) that shows take frame `frame`: the middle of the video frame that covers it, so a seek
 * lands inside that frame and never on a boundary where the decoder may show the one before. Null when the video
 * has no picture there (before its start or after its end).
 */
export function videoTimeAt(frame: number, s: VideoSync): number | null {
  if (s.frameTimes?.length) {
    const index = tableFrameAt(frame, s, s.frameTimes);
    return index === null ? null : frameSeekTime({ times: s.frameTimes, fps: s.videoFps }, index);
  }
  const t = (frame - s.offsetFrames) / s.takeFps;
  if (t < 0 || t >= s.duration) return null;
  const videoFrame = Math.floor(t * s.videoFps + 1e-9);
  return Math.min(s.duration - 0.5 / s.videoFps, (videoFrame + 0.5) / s.videoFps);
}

/** The video frame index (0-based) shown at take frame `frame`, or null outside the video. */
export function videoFrameAt(frame: number, s: VideoSync): number | null {
  if (s.frameTimes?.length) return tableFrameAt(frame, s, s.frameTimes);
  const t = videoTimeAt(frame, s);
  return t === null ? null : Math.floor(t * s.videoFps);
}

/** How far (in video frames) the playing video is from where the take's frame says it should be. */
export function driftFrames(videoTime: number, frame: number, s: VideoSync): number {
  const index = s.frameTimes?.length ? tableFrameAt(frame, s, s.frameTimes) : null;
  const t = index !== null && s.frameTimes ? s.frameTimes[index] : (frame - s.offsetFrames) / s.takeFps;
  return (videoTime - t) * s.videoFps;
}
