// Where the reference video is at a frame of the take, and back: the take's frames and the video's own clock are
// two timelines, joined by an offset the user sets (in take frames: "the video starts at take frame N") and by each
// one's rate — the take's fps and the video's, which often differ (a 60 fps capture against a 30 fps reference).
// Framework-free, so the app, the tests and the tracker share it.

export interface VideoSync {
  /** The take's frame rate. */
  takeFps: number;
  /** The video's frame rate when known (a tracked video: by construction; else the user's or 30). */
  videoFps: number;
  /** The take frame the video's first frame shows (may be negative: the video started before the take). */
  offsetFrames: number;
  /** The video's duration, seconds. */
  duration: number;
}

/**
 * The video time (seconds) that shows take frame `frame`: the middle of the video frame that covers it, so a seek
 * lands inside that frame and never on a boundary where the decoder may show the one before. Null when the video
 * has no picture there (before its start or after its end).
 */
export function videoTimeAt(frame: number, s: VideoSync): number | null {
  const t = (frame - s.offsetFrames) / s.takeFps;
  if (t < 0 || t >= s.duration) return null;
  const videoFrame = Math.floor(t * s.videoFps + 1e-9);
  return Math.min(s.duration - 0.5 / s.videoFps, (videoFrame + 0.5) / s.videoFps);
}

/** The video frame index (0-based) shown at take frame `frame`, or null outside the video. */
export function videoFrameAt(frame: number, s: VideoSync): number | null {
  const t = videoTimeAt(frame, s);
  return t === null ? null : Math.floor(t * s.videoFps);
}

/** How far (in video frames) the playing video is from where the take's frame says it should be. */
export function driftFrames(videoTime: number, frame: number, s: VideoSync): number {
  const t = (frame - s.offsetFrames) / s.takeFps;
  return (videoTime - t) * s.videoFps;
}
