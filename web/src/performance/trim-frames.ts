// Trimming: keep the frames whose original frame numbers lie in [first, last] (inclusive; an omitted end is open).
import type { RawPerformance } from './raw-performance';
import { PerformanceFileError } from './performance-file-error';

export function trimFrames(raw: RawPerformance, file: string, range: { first?: number; last?: number }): RawPerformance {
  const first = range.first ?? Number.NEGATIVE_INFINITY;
  const last = range.last ?? Number.POSITIVE_INFINITY;
  const keep: number[] = [];
  raw.frameNumbers.forEach((f, t) => {
    if (f >= first && f <= last) keep.push(t);
  });
  if (keep.length === 0) {
    const P = raw.frameNumbers.length;
    const span = P ? `${raw.frameNumbers[0]}–${raw.frameNumbers[P - 1]}` : 'none';
    throw new PerformanceFileError(
      file,
      `trim ${range.first ?? ''}:${range.last ?? ''} keeps no frame (the file's frames are ${span})`,
    );
  }
  const K = raw.pointNames.length;
  const positions = new Float64Array(keep.length * K * 3);
  keep.forEach((t, i) => positions.set(raw.positions.subarray(t * K * 3, (t + 1) * K * 3), i * K * 3));
  return {
    ...raw,
    positions,
    frameNumbers: Int32Array.from(keep, (t) => raw.frameNumbers[t]),
    times: raw.times ? Float64Array.from(keep, (t) => raw.times![t]) : null,
  };
}
