// The solve's fit in an artist's words: how far the rig's points land from the tracked ones, as a share of the
// face's width (a tenth of a percent is a hair's breadth; several percent is a visibly wrong mouth), never in the
// rig's own units, which differ from rig to rig. Framework-free.

/** The face's width in rig units: the x extent of the rig's neutral at the map's points (3K). 0 when unknown. */
export function faceWidth(neutral: ArrayLike<number>): number {
  let lo = Infinity;
  let hi = -Infinity;
  for (let i = 0; i < neutral.length; i += 3) {
    const x = neutral[i];
    if (!Number.isFinite(x)) continue;
    lo = Math.min(lo, x);
    hi = Math.max(hi, x);
  }
  return hi > lo ? hi - lo : 0;
}

/** "0.42%" of the face for a distance in rig units (two significant digits; "—" without a face width). */
export function percentOfFace(distance: number, face: number): string {
  if (!(face > 0) || !Number.isFinite(distance)) return '—';
  return `${Number(((100 * distance) / face).toPrecision(2))}%`;
}

export interface FitFigures {
  median: number;
  worst: number;
  worstFrame: number;
}

/** Median and worst of the per-frame fit residuals (NaN frames skipped); null when no frame has one. */
export function fitFigures(residuals: ArrayLike<number>): FitFigures | null {
  const finite: number[] = [];
  let worst = -Infinity;
  let worstFrame = -1;
  for (let t = 0; t < residuals.length; t++) {
    const r = residuals[t];
    if (!Number.isFinite(r)) continue;
    finite.push(r);
    if (r > worst) {
      worst = r;
      worstFrame = t;
    }
  }
  if (finite.length === 0) return null;
  finite.sort((a, b) => a - b);
  const mid = finite.length >> 1;
  const median = finite.length % 2 ? finite[mid] : (finite[mid - 1] + finite[mid]) / 2;
  return { median, worst, worstFrame };
}

/** "fit: points land within 0.42% of the face (median frame); worst 1.3% at frame 57". */
export function fitSentence(residuals: ArrayLike<number>, face: number): string | null {
  const f = fitFigures(residuals);
  if (!f) return null;
  return `fit: points land within ${percentOfFace(f.median, face)} of the face width (median frame); worst ${percentOfFace(f.worst, face)} at frame ${f.worstFrame}`;
}
