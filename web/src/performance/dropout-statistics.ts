// Per-point dropout statistics, shown after import so the user sees which markers are unreliable before binding
// them to rig vertices.
import type { Performance } from '../domain/performance';

export interface PointDropout {
  name: string;
  /** Frames where the point is missing. */
  missing: number;
  /** missing / frameCount, in [0, 1]. */
  fraction: number;
  /** Longest run of consecutive missing frames. */
  longestGap: number;
  /** Number of separate runs of missing frames. */
  gaps: number;
}

export interface DropoutStatistics {
  frames: number;
  points: number;
  /** Missing samples over all points and frames. */
  missingSamples: number;
  /** Frames where every point is present. */
  completeFrames: number;
  /** Frames where no point is present. */
  emptyFrames: number;
  perPoint: PointDropout[];
}

export function dropoutStatistics(p: Performance): DropoutStatistics {
  const K = p.pointNames.length;
  const P = p.frameCount;
  const perPoint: PointDropout[] = p.pointNames.map((name) => ({ name, missing: 0, fraction: 0, longestGap: 0, gaps: 0 }));
  const run = new Int32Array(K);
  let completeFrames = 0;
  let emptyFrames = 0;
  let missingSamples = 0;
  for (let t = 0; t < P; t++) {
    let missingHere = 0;
    for (let k = 0; k < K; k++) {
      const s = perPoint[k];
      if (Number.isNaN(p.positions[(t * K + k) * 3])) {
        s.missing++;
        missingHere++;
        if (run[k] === 0) s.gaps++;
        run[k]++;
        if (run[k] > s.longestGap) s.longestGap = run[k];
      } else {
        run[k] = 0;
      }
    }
    missingSamples += missingHere;
    if (missingHere === 0) completeFrames++;
    if (missingHere === K) emptyFrames++;
  }
  for (const s of perPoint) s.fraction = P ? s.missing / P : 0;
  return { frames: P, points: K, missingSamples, completeFrames, emptyFrames, perPoint };
}
