// The per-frame error strip under the curves: each frame's fit residual mapped to a colour, so bad stretches stand
// out against the take's own typical error. Levels run from the 5th to the 95th percentile (robust: one outlier
// frame does not wash out the rest, and a take whose every frame has some error is not all red); frames beyond
// either end saturate.

export interface ErrorStripData {
  /** Per-frame level in [0, 1] (NaN for a frame without a residual). */
  levels: Float32Array;
  /** The residuals that map to level 0 and to level 1. */
  floor: number;
  scale: number;
  /** Median and largest residual, for the legend. */
  median: number;
  max: number;
}

export function percentile(sorted: ArrayLike<number>, q: number): number {
  if (sorted.length === 0) return NaN;
  const at = Math.min(sorted.length - 1, Math.max(0, q * (sorted.length - 1)));
  const lo = Math.floor(at);
  const hi = Math.ceil(at);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (at - lo);
}

export function errorStripData(residuals: ArrayLike<number>): ErrorStripData {
  const finite = Float64Array.from(Array.from(residuals).filter((r) => Number.isFinite(r))).sort();
  const floor = finite.length ? percentile(finite, 0.05) : 0;
  let scale = finite.length ? percentile(finite, 0.95) : 1;
  if (!(scale > floor)) scale = floor + (Math.abs(floor) || 1);
  const levels = new Float32Array(residuals.length);
  for (let t = 0; t < residuals.length; t++) {
    const r = residuals[t];
    levels[t] = Number.isFinite(r) ? Math.min(1, Math.max(0, (r - floor) / (scale - floor))) : NaN;
  }
  return { levels, floor, scale, median: percentile(finite, 0.5), max: finite.length ? finite[finite.length - 1] : NaN };
}

/** The points the solve's robust weights rejected (per frame): in all, and the frames with any. */
export function rejectedSummary(rejected: ArrayLike<number>): { points: number; frames: number } {
  let points = 0, frames = 0;
  for (let t = 0; t < rejected.length; t++) {
    points += rejected[t];
    frames += rejected[t] > 0 ? 1 : 0;
  }
  return { points, frames };
}

/** Per pixel column of frames [frameStart, frameEnd], the most points rejected in one of its frames (0: none), so a
 * rejected point is never hidden by zooming out. */
export function binRejected(rejected: ArrayLike<number>, frameStart: number, frameEnd: number, bins: number): Int32Array {
  const out = new Int32Array(bins);
  const span = frameEnd - frameStart;
  for (let b = 0; b < bins; b++) {
    const from = Math.max(0, Math.floor(frameStart + (b / bins) * span));
    const to = Math.min(rejected.length - 1, Math.ceil(frameStart + ((b + 1) / bins) * span));
    for (let t = from; t <= to; t++) out[b] = Math.max(out[b], rejected[t]);
  }
  return out;
}

/** Green → yellow → red for a level in [0, 1]; grey for NaN. As CSS rgb(). */
export function levelColour(level: number): string {
  if (!Number.isFinite(level)) return 'rgb(90,90,90)';
  const l = Math.min(1, Math.max(0, level));
  const r = Math.round(l < 0.5 ? 60 + 2 * l * 180 : 240);
  const g = Math.round(l < 0.5 ? 190 : 190 - (l - 0.5) * 2 * 150);
  return `rgb(${r},${g},60)`;
}

/** Same ramp as 0–1 RGB floats, for per-point colours in the viewer. */
export function levelRgb(level: number): [number, number, number] {
  if (!Number.isFinite(level)) return [0.35, 0.35, 0.35];
  const l = Math.min(1, Math.max(0, level));
  return [l < 0.5 ? (60 + 2 * l * 180) / 255 : 240 / 255, (l < 0.5 ? 190 : 190 - (l - 0.5) * 2 * 150) / 255, 60 / 255];
}

/**
 * Down-samples levels to `bins` columns (one per pixel), keeping each bin's worst frame so a single bad frame
 * is never hidden by zooming out.
 */
export function binLevels(levels: Float32Array, frameStart: number, frameEnd: number, bins: number): Float32Array {
  const out = new Float32Array(bins).fill(NaN);
  const span = frameEnd - frameStart;
  for (let b = 0; b < bins; b++) {
    const from = Math.max(0, Math.floor(frameStart + (b / bins) * span));
    const to = Math.min(levels.length - 1, Math.ceil(frameStart + ((b + 1) / bins) * span));
    let worst = NaN;
    for (let t = from; t <= to; t++) {
      const v = levels[t];
      if (Number.isFinite(v) && !(v <= worst)) worst = v;
    }
    out[b] = worst;
  }
  return out;
}
