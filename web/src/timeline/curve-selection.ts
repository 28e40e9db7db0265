// Which sliders the curve editor shows when curves first land: the ones that move most over the take, what an
// artist looks at first, but never a slider the map cannot see (the solve holds it near rest: a flat line that says
// nothing, issue 31 item 10) nor one that does not move at all.
import type { SliderCurves } from '../export/slider-curves';

/** At most this many curves are shown by default. */
export const DEFAULT_CURVE_COUNT = 4;
/** A slider whose curve spans less than this (in its own units) over the take is flat: not shown by default. */
export const FLAT_SPREAD = 1e-3;

/** Each slider's range over the take (max - min), slider order. */
export function curveSpreads(curves: SliderCurves): Float64Array {
  const n = curves.sliderNames.length;
  const lo = new Float64Array(n).fill(Infinity);
  const hi = new Float64Array(n).fill(-Infinity);
  for (let t = 0; t < curves.frameCount; t++) {
    for (let j = 0; j < n; j++) {
      const v = curves.values[t * n + j];
      if (v < lo[j]) lo[j] = v;
      if (v > hi[j]) hi[j] = v;
    }
  }
  return Float64Array.from(lo, (l, j) => (Number.isFinite(l) ? hi[j] - l : 0));
}

/**
 * The default selection: the DEFAULT_CURVE_COUNT sliders with the widest spread, leaving out `unseen` (by name: the
 * solve's sliderVisibility().unseen) and flat curves. Empty when nothing moves.
 */
export function defaultSelection(curves: SliderCurves, unseen: readonly string[] = []): string[] {
  const hidden = new Set(unseen);
  const spread = curveSpreads(curves);
  return curves.sliderNames
    .map((name, j) => ({ name, spread: spread[j] }))
    .filter((s) => !hidden.has(s.name) && s.spread >= FLAT_SPREAD)
    .sort((a, b) => b.spread - a.spread)
    .slice(0, DEFAULT_CURVE_COUNT)
    .map((s) => s.name);
}
