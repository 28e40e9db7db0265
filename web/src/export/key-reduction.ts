// Key reduction on export: for each slider, the fewest linear keys (placed on frames, at the curve's own values)
// whose piecewise-linear interpolation stays within a tolerance of the dense curve at every frame.
//
// Greedy furthest reach, in O(P) per slider: from a key at frame i, the slope s of a segment to frame j must satisfy
// |v_i + s·(k − i) − v_k| ≤ tol for every frame i < k < j, i.e. s lies in the intersection of the intervals
// [(v_k − tol − v_i)/(k − i), (v_k + tol − v_i)/(k − i)]. The intersection only shrinks as j grows, so we extend j
// while the exact slope to j lies in it and the intersection is non-empty, and put the next key at the furthest
// such j. Each segment is as long as it can be, which keeps the count low; it is not a proven minimum, because
// keys sit on the curve's own values and a sub-segment of a feasible segment need not be feasible. Douglas–Peucker
// was the alternative: no better count in practice, and O(P log P) to O(P²) instead of O(P).
import type { SliderCurves } from './slider-curves';

export interface SliderKeys {
  /** Key frames, increasing, always including the first and last frame. */
  frames: Int32Array;
  values: Float64Array;
}

export interface KeyReduction {
  tolerance: number;
  keys: SliderKeys[];
  totalKeys: number;
  /** Keys kept per dense sample: totalKeys / (sliders × frames). */
  keysPerFrame: number;
  /** Largest |reduced − dense| over all sliders and frames, measured after the fact. */
  maxError: number;
  /** Where it happens. */
  maxErrorAt: { slider: string; frame: number } | null;
}

/** Reduces one curve (values at frames 0..P−1). */
export function reduceCurve(values: ArrayLike<number>, tolerance: number): SliderKeys {
  if (!(tolerance >= 0)) throw new Error(`key reduction: tolerance must be ≥ 0, got ${tolerance}`);
  const count = values.length;
  if (count === 0) return { frames: new Int32Array(0), values: new Float64Array(0) };
  const frames: number[] = [0];
  // A hair of slack so rounding in the slope test never rejects an exactly representable line.
  const tol = tolerance + 1e-12;
  let i = 0;
  while (i < count - 1) {
    let lo = -Infinity;
    let hi = Infinity;
    let reach = i + 1;
    for (let j = i + 1; j < count; j++) {
      const s = (values[j] - values[i]) / (j - i);
      if (s < lo || s > hi) break;
      reach = j;
      // Frame j becomes an interior frame of any longer segment.
      lo = Math.max(lo, (values[j] - tol - values[i]) / (j - i));
      hi = Math.min(hi, (values[j] + tol - values[i]) / (j - i));
      if (lo > hi) break;
    }
    frames.push(reach);
    i = reach;
  }
  const keyFrames = Int32Array.from(frames);
  return { frames: keyFrames, values: Float64Array.from(keyFrames, (f) => values[f]) };
}

/** The reduced curve's value at every frame (linear between keys). */
export function expandKeys(keys: SliderKeys, frameCount: number): Float64Array {
  const out = new Float64Array(frameCount);
  for (let k = 0; k + 1 < keys.frames.length; k++) {
    const f0 = keys.frames[k];
    const f1 = keys.frames[k + 1];
    for (let t = f0; t <= f1; t++) out[t] = keys.values[k] + ((keys.values[k + 1] - keys.values[k]) * (t - f0)) / (f1 - f0);
  }
  if (keys.frames.length === 1) out.fill(keys.values[0]);
  return out;
}

export function reduceKeys(curves: SliderCurves, tolerance: number): KeyReduction {
  const n = curves.sliderNames.length;
  const keys: SliderKeys[] = [];
  let maxError = 0;
  let maxErrorAt: KeyReduction['maxErrorAt'] = null;
  const dense = new Float64Array(curves.frameCount);
  for (let j = 0; j < n; j++) {
    for (let t = 0; t < curves.frameCount; t++) dense[t] = curves.values[t * n + j];
    const reduced = reduceCurve(dense, tolerance);
    keys.push(reduced);
    const back = expandKeys(reduced, curves.frameCount);
    for (let t = 0; t < curves.frameCount; t++) {
      const e = Math.abs(back[t] - dense[t]);
      if (e > maxError) {
        maxError = e;
        maxErrorAt = { slider: curves.sliderNames[j], frame: t };
      }
    }
  }
  const totalKeys = keys.reduce((sum, k) => sum + k.frames.length, 0);
  return { tolerance, keys, totalKeys, keysPerFrame: totalKeys / Math.max(1, n * curves.frameCount), maxError, maxErrorAt };
}

/** Frames that are a key of any slider (the sampler times of a glTF channel that carries several sliders). */
export function unionKeyFrames(keys: SliderKeys[]): Int32Array {
  const set = new Set<number>();
  for (const k of keys) for (const f of k.frames) set.add(f);
  return Int32Array.from([...set].sort((a, b) => a - b));
}
