// Runs playback: a requestAnimationFrame loop advances the clock while playing, and whenever the frame changes (or
// the curves do) the frame's slider values are handed to a sink — the app's sliders store, which the viewer's
// scene driver applies before rendering. Values are mapped by slider name once per curves/rig change, not per frame.
// A pose the artist made and did not key (issue 31 item 5) is kept over frame changes, those sliders holding their
// posed values over the curves, and told to the sink (the "unkeyed" cue), until a key takes it or it is discarded.
import type { SliderCurves } from '../export/slider-curves';
import type { PlaybackClock } from './playback-clock';

export interface SliderSink {
  /** The rig's slider names, in the sink's order. */
  names(): string[];
  /** Current values in the sink's order (to keep sliders the curves do not carry). */
  current(): ArrayLike<number>;
  write(values: Float64Array): void;
  /** The sliders (sink order) holding an unkeyed pose, told on every change (empty: none). */
  setUnkeyed?(sliders: number[]): void;
  /** Every slider back to its rest value: the curves went (another take or rig), and with them the pose they gave. */
  rest?(): void;
}

export class PlaybackDriver {
  private curves: SliderCurves | null = null;
  private columns: Int32Array = new Int32Array(0);
  private mappedFor: string[] | null = null;
  private raf = 0;
  private last = 0;
  /** What the driver last put on the rig, and at which frame: a rig that differs from it was posed by the artist. */
  private written: { frame: number; values: ArrayLike<number>; names: string[] } | null = null;
  /** The artist's pose not keyed yet: slider (sink order, of `written.names`) → value, over the curves at every frame. */
  private readonly pending = new Map<number, number>();
  /** While the driver writes the sink: what the sink tells meanwhile is the driver's own write, no pose. */
  private writing = false;
  private readonly unsubscribe: () => void;

  constructor(
    private readonly clock: PlaybackClock,
    private readonly sink: SliderSink,
    private readonly onFrame: (frame: number) => void = () => {},
  ) {
    this.unsubscribe = clock.subscribe((frame, playing) => {
      this.writeFrame(frame);
      this.onFrame(frame);
      if (playing) this.start();
    });
  }

  /**
   * New curves (a solve, a re-blend, the take re-solved after a key taught it): the current frame shows them, except
   * on the sliders of the artist's unkeyed pose, which keep it (a re-solve landing seconds after a key must not wipe
   * the next pose being made) — unless the new curves are that pose there (a key at this frame took it).
   */
  setCurves(curves: SliderCurves | null): void {
    this.notePose();
    const had = this.curves;
    this.curves = curves;
    this.mappedFor = null;
    if (!curves) {
      // Nothing to key a pose against. The rig showed the old curves' frame (a key's open mouth): with no curves it
      // shows none of them, it goes back to rest (issue 31 item 1's spirit: nothing of the old solve stays on screen).
      this.clearPending();
      if (had) this.toRest();
      return;
    }
    const frame = this.clock.frame;
    const next = this.valuesAt(frame);
    const current = this.sink.current();
    // The pose became the curves (a key at this frame): it is what the driver shows from now on.
    if (next && this.pending.size && [...this.pending.keys()].every((i) => next[i] === current[i])) this.clearPending();
    this.writeFrame(frame);
  }

  /**
   * Notes the sliders the artist moved since the driver last wrote the rig: they join the unkeyed pose (call on every
   * slider edit, so the cue shows at once; a frame change or new curves note it too).
   */
  notePose(): void {
    if (!this.written || this.writing) return;
    const current = this.sink.current();
    if (this.written.names !== this.sink.names()) {
      // Another rig: what the driver wrote, and the pose, were the old one's.
      this.clearPending();
      this.written = null;
      return;
    }
    const was = this.written.values;
    if (current.length !== was.length) return;
    let changed = false;
    for (let i = 0; i < current.length; i++) {
      if (current[i] !== was[i] && this.pending.get(i) !== current[i]) {
        changed ||= !this.pending.has(i);
        this.pending.set(i, current[i]);
      }
    }
    this.written = { ...this.written, values: current };
    if (changed) this.tellPending();
  }

  /** The sliders holding an unkeyed pose (sink order). */
  unkeyed(): number[] {
    return [...this.pending.keys()].sort((a, b) => a - b);
  }

  /** A key took the pose (K), or the artist discards it: the curves show again from the next write. */
  dropPose(): void {
    this.clearPending();
  }

  /** Discards the unkeyed pose: the curves' values at the current frame go back on every slider. */
  discardPose(): void {
    this.clearPending();
    this.written = null;
    this.writeFrame(this.clock.frame);
  }

  private toRest(): void {
    this.writing = true;
    try {
      this.sink.rest?.();
    } finally {
      this.writing = false;
    }
    // Nothing written from curves: what the artist poses next is measured against nothing (no curves to key it to).
    this.written = null;
  }

  private clearPending(): void {
    if (this.pending.size) {
      this.pending.clear();
      this.tellPending();
    }
  }

  private tellPending(): void {
    this.sink.setUnkeyed?.(this.unkeyed());
  }

  /** Slider values of the curves at a frame, in the sink's order (sliders missing from the curves keep theirs). */
  valuesAt(frame: number): Float64Array | null {
    const curves = this.curves;
    if (!curves || frame < 0 || frame >= curves.frameCount) return null;
    const names = this.sink.names();
    if (this.mappedFor !== names) {
      const column = new Map(curves.sliderNames.map((name, j) => [name, j]));
      this.columns = Int32Array.from(names, (name) => column.get(name) ?? -1);
      this.mappedFor = names;
    }
    const current = this.sink.current();
    const n = curves.sliderNames.length;
    const out = new Float64Array(names.length); // the sink keeps it: a new array per frame
    for (let i = 0; i < names.length; i++) {
      const j = this.columns[i];
      out[i] = j < 0 ? current[i] : curves.values[frame * n + j];
    }
    return out;
  }

  private writeFrame(frame: number): void {
    this.notePose();
    const values = this.valuesAt(frame);
    if (values && values.length > 0) {
      for (const [i, v] of this.pending) values[i] = v;
      this.writing = true;
      try {
        this.sink.write(values);
      } finally {
        this.writing = false;
      }
      // What the sink holds (it may clamp): a difference from it later is the artist's.
      this.written = { frame, values: this.sink.current(), names: this.sink.names() };
    }
  }

  private start(): void {
    if (this.raf || typeof requestAnimationFrame === 'undefined') return;
    this.last = performance.now();
    const tick = (now: number) => {
      this.clock.advance((now - this.last) / 1000);
      this.last = now;
      this.raf = this.clock.playing ? requestAnimationFrame(tick) : 0;
    };
    this.raf = requestAnimationFrame(tick);
  }

  dispose(): void {
    if (this.raf) cancelAnimationFrame(this.raf);
    this.raf = 0;
    this.unsubscribe();
  }
}
