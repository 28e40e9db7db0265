// Runs playback: a requestAnimationFrame loop advances the clock while playing, and whenever the frame changes (or
// the curves do) the frame's slider values are handed to a sink — the app's sliders store, which the viewer's
// scene driver applies before rendering. Values are mapped by slider name once per curves/rig change, not per frame.
import type { SliderCurves } from '../export/slider-curves';
import type { PlaybackClock } from './playback-clock';

export interface SliderSink {
  /** The rig's slider names, in the sink's order. */
  names(): string[];
  /** Current values in the sink's order (to keep sliders the curves do not carry). */
  current(): ArrayLike<number>;
  write(values: Float64Array): void;
}

export class PlaybackDriver {
  private curves: SliderCurves | null = null;
  private columns: Int32Array = new Int32Array(0);
  private mappedFor: string[] | null = null;
  private raf = 0;
  private last = 0;
  /** What the driver last put on the rig, and at which frame: a rig that differs from it was posed by the artist. */
  private written: { frame: number; values: ArrayLike<number> } | null = null;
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
   * New curves (a solve, a re-blend, the take re-solved after a key taught it): the current frame shows them — unless
   * the artist has posed the rig at this frame since the driver last wrote it, and the pose is not what the new
   * curves say there: a re-solve landing seconds after a key must not wipe the next pose being made. Moving to
   * another frame (or playing) puts the curves back on the rig as always.
   */
  setCurves(curves: SliderCurves | null): void {
    this.curves = curves;
    this.mappedFor = null;
    if (!curves) return;
    const frame = this.clock.frame;
    const posed = !this.clock.playing && this.written?.frame === frame && !sameValues(this.sink.current(), this.written.values);
    if (posed) {
      const next = this.valuesAt(frame);
      // The pose became the curves (a key at this frame): it is what the driver shows from now on.
      if (next && sameValues(next, this.sink.current())) this.written = { frame, values: this.sink.current() };
      return;
    }
    this.writeFrame(frame);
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
    const values = this.valuesAt(frame);
    if (values && values.length > 0) {
      this.sink.write(values);
      this.written = { frame, values };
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

function sameValues(a: ArrayLike<number>, b: ArrayLike<number>): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}
