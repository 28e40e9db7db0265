// The import dialog's live preview (issue 14): the take's mean points seen from the front and from the side with the
// axes and unit the user has chosen, so an answer that would tip the face over shows before the take lands.
// Framework-free: the dialog (ui/ImportPreview.tsx) draws what this computes.
import type { Performance } from '../domain/performance';
import { rotationToConvention } from './axes';
import type { SignedAxis } from './import-options';

/** At most this many points are previewed (a take of thousands of points is strided). */
const PREVIEW_POINTS = 2000;

export interface ImportPreview {
  names: string[];
  /** Each point's mean over the take, in the file's axes and units (3 per point). */
  points: Float64Array;
}

export interface PreviewView {
  /** Per point: x (right), y (up), z (toward the viewer) in the convention, metres, centred on the points' middle. */
  points: Float64Array;
  /** The highest point (Y up) and the most forward one (+Z): what an upright face has on its crown and its nose. */
  top: string;
  front: string;
  /** Chin to crown (the Y extent), metres with the unit chosen. */
  heightMetres: number;
}

/** The take's mean points as imported (before any answer): file axes, file units. */
export function importPreview(p: Performance): ImportPreview {
  const k = p.pointNames.length;
  const stride = Math.max(1, Math.ceil(k / PREVIEW_POINTS));
  const metresPerFileUnit = p.conversion?.metresPerUnit ?? 1;
  const names: string[] = [];
  const points: number[] = [];
  for (let i = 0; i < k; i += stride) {
    const sum = [0, 0, 0];
    let n = 0;
    for (let t = 0; t < p.frameCount; t++) {
      const o = (t * k + i) * 3;
      if (!Number.isFinite(p.positions[o])) continue;
      for (let a = 0; a < 3; a++) sum[a] += p.positions[o + a];
      n++;
    }
    if (n === 0) continue;
    names.push(p.pointNames[i]);
    points.push(...sum.map((s) => s / n / metresPerFileUnit));
  }
  return { names, points: Float64Array.from(points) };
}

/** The preview under an answer: the points turned to Y up / +Z forward and scaled to metres. Null: no such axes. */
export function previewView(preview: ImportPreview, up: SignedAxis, forward: SignedAxis, metresPerUnit: number): PreviewView | null {
  if (up[1] === forward[1] || preview.names.length === 0) return null;
  const m = rotationToConvention(up, forward);
  const n = preview.names.length;
  const out = new Float64Array(n * 3);
  const mean = [0, 0, 0];
  for (let i = 0; i < n; i++) {
    for (let r = 0; r < 3; r++) {
      const v = (m[r][0] * preview.points[i * 3] + m[r][1] * preview.points[i * 3 + 1] + m[r][2] * preview.points[i * 3 + 2]) * metresPerUnit;
      out[i * 3 + r] = v;
      mean[r] += v / n;
    }
  }
  let top = 0;
  let front = 0;
  let low = Infinity;
  let high = -Infinity;
  for (let i = 0; i < n; i++) {
    for (let r = 0; r < 3; r++) out[i * 3 + r] -= mean[r];
    if (out[i * 3 + 1] > out[top * 3 + 1]) top = i;
    if (out[i * 3 + 2] > out[front * 3 + 2]) front = i;
    low = Math.min(low, out[i * 3 + 1]);
    high = Math.max(high, out[i * 3 + 1]);
  }
  return { points: out, top: preview.names[top], front: preview.names[front], heightMetres: high - low };
}
