// The dense slider curves every exporter takes: one value per slider per frame, frame-major, at the take's rate.
// Exporters depend only on this shape, so they serve the app (the store's solved or corrected curves) and the CLI
// (a glissoir.curves file read back) alike.

export interface SliderCurves {
  fps: number;
  /** Time of frame 0 in seconds (the take's start), 0 when unknown. */
  startTime: number;
  sliderNames: string[];
  /** [min, max] of each slider. */
  ranges: [number, number][];
  frameCount: number;
  /** Frame t, slider j at [t * N + j]. */
  values: Float64Array;
  /**
   * The actor's head rotation relative to the neutral, per frame, as a unit quaternion x, y, z, w in rig space
   * ([4 t + c]): the head motion the solve's whole-face realignment removed. Absent when unknown.
   */
  head?: Float64Array;
}

export function curveValue(curves: SliderCurves, frame: number, slider: number): number {
  return curves.values[frame * curves.sliderNames.length + slider];
}

/** One slider's curve over the take, copied out. */
export function sliderCurve(curves: SliderCurves, slider: number): Float64Array {
  const n = curves.sliderNames.length;
  const out = new Float64Array(curves.frameCount);
  for (let t = 0; t < curves.frameCount; t++) out[t] = curves.values[t * n + slider];
  return out;
}

/** Checks the shape: sizes agree, names unique, values finite. Errors name the frame and slider. */
export function validateCurves(curves: SliderCurves, source: string): void {
  const n = curves.sliderNames.length;
  if (!(curves.fps > 0)) throw new Error(`${source}: fps must be positive, got ${curves.fps}`);
  if (curves.ranges.length !== n) throw new Error(`${source}: ${curves.ranges.length} ranges for ${n} sliders`);
  if (curves.values.length !== n * curves.frameCount) {
    throw new Error(`${source}: ${curves.values.length} values for ${curves.frameCount} frames × ${n} sliders`);
  }
  const seen = new Set<string>();
  for (const name of curves.sliderNames) {
    if (seen.has(name)) throw new Error(`${source}: slider "${name}" appears twice`);
    seen.add(name);
  }
  for (let i = 0; i < curves.values.length; i++) {
    if (!Number.isFinite(curves.values[i])) {
      throw new Error(`${source}: frame ${Math.floor(i / n)}, slider "${curves.sliderNames[i % n]}": value is not a finite number`);
    }
  }
  if (curves.head) {
    if (curves.head.length !== 4 * curves.frameCount) throw new Error(`${source}: ${curves.head.length / 4} head rotations for ${curves.frameCount} frames`);
    for (let i = 0; i < curves.head.length; i++) {
      if (!Number.isFinite(curves.head[i])) throw new Error(`${source}: frame ${Math.floor(i / 4)}: head rotation is not a finite quaternion`);
    }
  }
}

/** Shortest decimal that reads back within 1e-9 of the value (9 significant digits, trailing zeros dropped). */
export function formatValue(v: number): string {
  if (v === 0) return '0';
  return String(Number(v.toPrecision(9)));
}
