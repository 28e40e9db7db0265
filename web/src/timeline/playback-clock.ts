// The playback clock of the timeline, free of React and three.js: the current frame, playing or paused, stepping and
// seeking, advanced by the render loop with the elapsed wall time. The playhead is read inside the render loop
// (STYLE.md: per-frame values never go through React); listeners hear only play/pause and frame changes, so the
// few views that show the frame number can redraw themselves without re-rendering the app.

export type ClockListener = (frame: number, playing: boolean) => void;

export class PlaybackClock {
  private frameCountValue = 0;
  private fpsValue = 30;
  private position = 0; // fractional frame, so playback at any display rate keeps the take's speed
  private playingValue = false;
  private loop = true;
  private readonly listeners = new Set<ClockListener>();

  get frame(): number {
    return Math.floor(this.position + 1e-9);
  }
  get playing(): boolean {
    return this.playingValue;
  }
  get frameCount(): number {
    return this.frameCountValue;
  }
  get fps(): number {
    return this.fpsValue;
  }

  /** A new take: frame count and rate; the playhead is kept when it still fits. */
  setTake(frameCount: number, fps: number): void {
    if (!(frameCount >= 0) || !Number.isInteger(frameCount)) throw new Error(`playback: bad frame count ${frameCount}`);
    if (!(fps > 0)) throw new Error(`playback: frame rate must be positive, got ${fps}`);
    this.frameCountValue = frameCount;
    this.fpsValue = fps;
    if (frameCount === 0) this.playingValue = false;
    this.position = Math.min(this.position, Math.max(0, frameCount - 1));
    this.emit();
  }

  setLoop(loop: boolean): void {
    this.loop = loop;
  }

  play(): void {
    if (this.frameCountValue < 2 || this.playingValue) return;
    if (!this.loop && this.frame >= this.frameCountValue - 1) this.position = 0;
    this.playingValue = true;
    this.emit();
  }

  pause(): void {
    if (!this.playingValue) return;
    this.playingValue = false;
    this.position = this.frame;
    this.emit();
  }

  toggle(): void {
    if (this.playingValue) this.pause();
    else this.play();
  }

  /** Jumps to a frame (clamped to the take); pausing is the caller's choice. */
  seek(frame: number): void {
    const last = Math.max(0, this.frameCountValue - 1);
    const next = Math.min(last, Math.max(0, Math.round(frame)));
    if (next === this.frame && this.position === next) return;
    this.position = next;
    this.emit();
  }

  /** Steps by whole frames from the current one (arrow keys); pauses playback. */
  step(delta: number): void {
    this.playingValue = false;
    this.seek(this.frame + delta);
    this.emit();
  }

  /** Advances by elapsed wall time while playing; returns whether the frame changed. Called by the render loop. */
  advance(elapsedSeconds: number): boolean {
    if (!this.playingValue || this.frameCountValue < 2) return false;
    const before = this.frame;
    const count = this.frameCountValue;
    // Cap a long pause (hidden tab) to one second so playback does not leap.
    this.position += Math.min(elapsedSeconds, 1) * this.fpsValue;
    if (this.position > count - 1) {
      if (this.loop) this.position = this.position % count;
      else {
        this.position = count - 1;
        this.playingValue = false;
      }
    }
    const changed = this.frame !== before;
    if (changed || !this.playingValue) this.emit();
    return changed;
  }

  subscribe(listener: ClockListener): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  private lastEmitted: [number, boolean] = [-1, false];

  private emit(): void {
    const frame = this.frame;
    if (this.lastEmitted[0] === frame && this.lastEmitted[1] === this.playingValue) return;
    this.lastEmitted = [frame, this.playingValue];
    for (const listener of this.listeners) listener(frame, this.playingValue);
  }
}
