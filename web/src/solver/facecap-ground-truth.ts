// The facecap ground truth, shared by the Vitest suite, the CLI's bench and its tests: facecap's own 97-point take
// (public/rigs/facecap-track-97.csv: head vertices posed by the recorded morph weights and moved by the recorded
// head motion, made by scripts/make-demo-content.ts), its map, the rig space of those vertices, and the recorded
// weights (../shared/data/facecap_weights.csv) to compare a solve with.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseMap } from '../correspondence/map-io';
import type { Performance } from '../domain/performance';
import type { RigSpace } from '../domain/rig-space';
import { importPerformance } from '../performance/import-performance';
import { loadRig } from '../rig/load-rig';
import { buildRigSpace } from '../rig/rig-space-builder';
import { retargetPoints, type RetargetPoints } from './retarget-input';
import { readArrayBuffer } from '../node/read-array-buffer';

export const REPO_ROOT = join(import.meta.dirname, '..', '..', '..');
export const PUBLIC_RIGS = join(REPO_ROOT, 'public', 'rigs');
export const SHARED_DATA = join(REPO_ROOT, '..', 'shared', 'data');

export interface FacecapCase {
  space: RigSpace;
  points: RetargetPoints;
  performance: Performance;
  /** Recorded weights, frame-major P x N in space.sliderNames order. */
  weights: Float64Array;
  fps: number;
}

/** The recorded weights CSV (time_s + 52 names), reordered to `names`. Errors name the file and row. */
export function readRecordedWeights(path: string, names: string[]): Float64Array {
  const lines = readFileSync(path, 'utf8').trim().split(/\r?\n/);
  const header = lines[0].split(',');
  const columns = names.map((n) => {
    const c = header.indexOf(n);
    if (c < 0) throw new Error(`${path}: no column "${n}"`);
    return c;
  });
  const out = new Float64Array((lines.length - 1) * names.length);
  for (let r = 1; r < lines.length; r++) {
    const cells = lines[r].split(',');
    columns.forEach((c, j) => {
      const v = Number(cells[c]);
      if (!Number.isFinite(v)) throw new Error(`${path}: row ${r + 1}, column "${names[j]}" is not a number`);
      out[(r - 1) * names.length + j] = v;
    });
  }
  return out;
}

export async function loadFacecapCase(): Promise<FacecapCase> {
  const { rig } = await loadRig(readArrayBuffer(join(PUBLIC_RIGS, 'facecap.glb')), 'facecap.glb');
  const mapFile = 'facecap97-facecap.map.json';
  const map = parseMap(readFileSync(join(PUBLIC_RIGS, mapFile), 'utf8'), mapFile);
  const performance = importPerformance(readFileSync(join(PUBLIC_RIGS, 'facecap-track-97.csv'), 'utf8'), 'facecap-track-97.csv', { fps: 30 });
  const points = retargetPoints(performance, map, mapFile);
  const space = buildRigSpace(rig, points.vertices);
  const weights = readRecordedWeights(join(SHARED_DATA, 'facecap_weights.csv'), space.sliderNames);
  return { space, points, performance, weights, fps: performance.fps };
}

/** Mean absolute error between slider-major curves and frame-major weights (both N sliders x P frames). */
export function weightMae(curves: Float64Array, weights: Float64Array, n: number, p: number, frames = p): number {
  let sum = 0;
  for (let j = 0; j < n; j++) for (let t = 0; t < frames; t++) sum += Math.abs(curves[j * p + t] - weights[t * n + j]);
  return sum / (n * frames);
}
