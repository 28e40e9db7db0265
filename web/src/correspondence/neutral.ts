// The performance's neutral estimate used by auto-suggest: the per-point, per-axis median over frames. A median
// (not the mean of METHOD.md §3.3.1 step 1) because a few expressive or badly tracked frames must not move it, and
// auto-suggest needs no more than a face-shaped cloud to align. Missing samples (NaN) are skipped; a point missing
// in every frame gets NaN. Free of React and three.js.
import type { Performance } from '../domain/performance';

/** 3K coordinates: the median of each point's x, y and z over the frames where it is present. */
export function medianNeutral(performance: Performance): Float64Array {
  const k = performance.pointNames.length;
  const p = performance.frameCount;
  const out = new Float64Array(k * 3);
  const samples = new Float64Array(p);
  for (let i = 0; i < k; i++) {
    for (let a = 0; a < 3; a++) {
      let n = 0;
      for (let t = 0; t < p; t++) {
        const v = performance.positions[(t * k + i) * 3 + a];
        if (!Number.isNaN(v)) samples[n++] = v;
      }
      out[i * 3 + a] = n === 0 ? NaN : median(samples.subarray(0, n));
    }
  }
  return out;
}

function median(values: Float64Array): number {
  const sorted = Float64Array.from(values).sort();
  const mid = sorted.length >> 1;
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
}
