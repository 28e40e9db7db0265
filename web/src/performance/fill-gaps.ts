// Gap filling, only when the user asks: each point's interior gaps (missing samples with a valid sample on both
// sides) are filled by linear interpolation in frame index. Leading and trailing gaps stay missing, since there is
// nothing to interpolate from and extrapolating a face marker invents motion.
export function fillGapsLinear(positions: Float32Array, frameCount: number, pointCount: number): number {
  let filled = 0;
  for (let k = 0; k < pointCount; k++) {
    let previous = -1;
    for (let t = 0; t < frameCount; t++) {
      const i = (t * pointCount + k) * 3;
      if (Number.isNaN(positions[i])) continue;
      if (previous >= 0 && t - previous > 1) {
        const p = (previous * pointCount + k) * 3;
        for (let g = previous + 1; g < t; g++) {
          const w = (g - previous) / (t - previous);
          const j = (g * pointCount + k) * 3;
          for (let a = 0; a < 3; a++) positions[j + a] = positions[p + a] * (1 - w) + positions[i + a] * w;
          filled++;
        }
      }
      previous = t;
    }
  }
  return filled;
}
