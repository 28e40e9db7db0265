// Keeps a <video> element on the take's frame: paused, each frame the timeline shows (a scrub, a step, a seek) is a
// seek to the middle of the video frame that covers it (video-sync.ts), so the picture is the take's frame exactly;
// playing, the video plays on its own clock and is put back when it drifts more than a frame from the timeline's.
// Framework-free: the video panel attaches it to its element; the tests read what it last presented.
import { playbackClock } from '../store/timeline-store';
import { videoStore } from '../store/video-store';
import { driftFrames, videoFrameAt, videoTimeAt, type VideoSync } from './video-sync';

export interface PresentedFrame {
  /** The take frame the follower last put the video on. */
  takeFrame: number;
  /** The media time of the picture the browser presented for it (requestVideoFrameCallback), or null. */
  mediaTime: number | null;
}

export class VideoFollower {
  /** The follower of the video on screen (one at a time), for the tests. */
  static current: VideoFollower | null = null;

  /** What it shows now: the take frame it was put on, the picture presented, the element's own state. */
  static state() {
    const f = VideoFollower.current;
    if (!f) return null;
    const el = f.element;
    return { presented: f.presented, outside: f.outside, currentTime: el.currentTime, paused: el.paused, seeking: el.seeking, readyState: el.readyState };
  }

  /** What the element shows, for tests and the panel's readout. */
  presented: PresentedFrame | null = null;
  /** The take frame the video has no picture for (before its start or after its end), or null. */
  outside = false;
  private readonly stops: (() => void)[] = [];
  private wanted: number | null = null;
  /** The video time last sought to (paused), or null. */
  private target: number | null = null;

  constructor(
    readonly element: HTMLVideoElement,
    private readonly sync: () => VideoSync | null,
    private readonly onChange: () => void = () => {},
  ) {
    this.stops.push(playbackClock.subscribe(() => this.follow()));
    this.stops.push(videoStore.subscribe((s, p) => (s.offsetFrames !== p.offsetFrames || s.fps !== p.fps || s.video !== p.video) && this.follow(true)));
    const onPresented = (_now: number, meta: VideoFrameCallbackMetadata) => {
      // A picture from before the last seek (its callback can run after the seek began) is not the one asked for:
      // only a picture within a frame of the time asked counts (the tests then check it is exactly that frame).
      const s = this.sync();
      // With the file's frame times, only a picture of the wanted frame's own interval counts (a live recording's
      // frames are as far apart as the tracker was slow, and the decoder may show the one before on its way there).
      const index = s?.frameTimes?.length && this.wanted !== null ? videoFrameAt(this.wanted, s) : null;
      const times = s?.frameTimes;
      const near =
        this.target !== null && s !== null &&
        (index !== null && times
          ? meta.mediaTime >= times[index] - 1e-3 && (index + 1 >= times.length || meta.mediaTime < times[index + 1] - 1e-3)
          : Math.abs(meta.mediaTime - this.target) <= 1 / s.videoFps);
      if (this.wanted !== null && (near || playbackClock.playing)) this.presented = { takeFrame: this.wanted, mediaTime: meta.mediaTime };
      this.onChange();
      if (typeof element.requestVideoFrameCallback === 'function') element.requestVideoFrameCallback(onPresented);
    };
    if (typeof element.requestVideoFrameCallback === 'function') element.requestVideoFrameCallback(onPresented);
    const onSeeked = () => {
      if (typeof element.requestVideoFrameCallback !== 'function' && this.wanted !== null) this.presented = { takeFrame: this.wanted, mediaTime: element.currentTime };
      this.onChange();
    };
    const onLoaded = () => this.follow(true);
    element.addEventListener('seeked', onSeeked);
    element.addEventListener('loadeddata', onLoaded);
    this.stops.push(() => element.removeEventListener('seeked', onSeeked));
    this.stops.push(() => element.removeEventListener('loadeddata', onLoaded));
    this.follow(true);
    VideoFollower.current = this;
  }

  /** Brings the element to the timeline's frame (force: even if that frame was the last one asked). */
  follow(force = false): void {
    const s = this.sync();
    if (!s || this.element.readyState < 1) return;
    const frame = playbackClock.frame;
    const time = videoTimeAt(frame, s);
    this.outside = time === null;
    if (time === null) {
      if (!this.element.paused) this.element.pause();
      this.wanted = null;
      this.onChange();
      return;
    }
    if (playbackClock.playing) {
      // The video plays itself at the take's speed; it is only put back when it drifts past a frame.
      this.element.playbackRate = 1;
      if (this.element.paused) {
        this.element.currentTime = time;
        void this.element.play().catch(() => {});
      } else if (Math.abs(driftFrames(this.element.currentTime, frame, s)) > 1.5) {
        this.element.currentTime = time;
      }
      this.wanted = frame;
      this.target = null;
      return;
    }
    // Just stopped playing: seek anyway. The playing picture was counted as the frame it was asked for while it ran,
    // and where the video stopped may be the frame before (a video at the take's own rate stops within the frame).
    const wasPlaying = !this.element.paused;
    if (wasPlaying) this.element.pause();
    if (!force && !wasPlaying && this.wanted === frame && Math.abs(this.element.currentTime - time) < 0.25 / s.videoFps) return;
    this.wanted = frame;
    this.presented = null;
    this.target = time;
    this.element.currentTime = time;
  }

  dispose(): void {
    if (VideoFollower.current === this) VideoFollower.current = null;
    for (const stop of this.stops) stop();
    this.element.pause();
  }
}
