// Which frames each correction key reaches (thesis §3.4), for the timeline's key track: the key's RBF activation
// φ_k(t) = exp(−(d(t, k) / σ_k)² / 2), d the RMS distance between the frames' target points (eq. 3.17, the points
// valid in both), σ_k = radius × the median of d(·, k) — the solver core's formula (wasm/src/core/corrections.cpp),
// recomputed here because the blend answer carries only the combined mask. Frames with φ_k ≥ threshold are the
// key's; similar frames far from the key are found the same way as near ones.
import type { CorrectionSettings } from '../store/corrections-store';

/** RMS distance from frame `key` to every frame; −1 where no point is valid in both. `targets`: 3K per frame, NaN = missing. */
export function frameDistances(targets: Float64Array, pointCount: number, key: number): Float64Array {
  const k3 = 3 * pointCount;
  const frames = targets.length / k3;
  const d = new Float64Array(frames);
  const base = key * k3;
  for (let t = 0; t < frames; t++) {
    let sum = 0;
    let used = 0;
    const at = t * k3;
    for (let c = 0; c < k3; c += 3) {
      const x = targets[base + c];
      const y = targets[at + c];
      if (Number.isNaN(x) || Number.isNaN(y)) continue;
      sum += (y - x) ** 2 + (targets[at + c + 1] - targets[base + c + 1]) ** 2 + (targets[at + c + 2] - targets[base + c + 2]) ** 2;
      used++;
    }
    d[t] = used > 0 ? Math.sqrt(sum / used) : -1;
  }
  return d;
}

/** φ_k(t) for every frame (1 at the key itself). */
export function keyActivation(targets: Float64Array, pointCount: number, key: number, radiusScale: number): Float64Array {
  const d = frameDistances(targets, pointCount, key);
  const positive = Array.from(d).filter((v) => v > 0).sort((a, b) => a - b);
  const median = positive.length ? positive[positive.length >> 1] : 0; // the upper median, as nth_element(size / 2)
  const sigma = Math.max(1e-12, radiusScale * median);
  const phi = Float64Array.from(d, (v) => (v >= 0 ? Math.exp(-0.5 * (v / sigma) ** 2) : 0));
  phi[key] = 1;
  return phi;
}

/** The runs [first, last] of frames whose activation to the key passes the threshold. */
export function influenceRuns(activation: Float64Array, threshold: number): [number, number][] {
  const runs: [number, number][] = [];
  let start = -1;
  for (let t = 0; t <= activation.length; t++) {
    const on = t < activation.length && activation[t] >= threshold;
    if (on && start < 0) start = t;
    if (!on && start >= 0) {
      runs.push([start, t - 1]);
      start = -1;
    }
  }
  return runs;
}

export function keyInfluenceRuns(targets: Float64Array, pointCount: number, key: number, settings: CorrectionSettings): [number, number][] {
  return influenceRuns(keyActivation(targets, pointCount, key, settings.radiusScale), settings.threshold);
}
