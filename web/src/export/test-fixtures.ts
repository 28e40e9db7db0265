// Real data for the exporter tests: facecap's recorded take (facecap_weights.csv, 335 frames × 52 ARKit weights at
// 30 fps, decoded from the GLB's own animation) as slider curves, and the shared rigs.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { SliderCurves } from './slider-curves';
import { readArrayBuffer } from '../node/read-array-buffer';

export const SHARED_DATA = join(__dirname, '..', '..', '..', '..', 'shared', 'data');

export function readShared(name: string): ArrayBuffer {
  return readArrayBuffer(join(SHARED_DATA, name));
}

export function facecapTakeCurves(): SliderCurves {
  const lines = readFileSync(join(SHARED_DATA, 'facecap_weights.csv'), 'utf8').trim().split(/\r?\n/);
  const names = lines[0].split(',').slice(1);
  const frameCount = lines.length - 1;
  const values = new Float64Array(frameCount * names.length);
  let startTime = 0;
  lines.slice(1).forEach((line, t) => {
    const cells = line.split(',').map(Number);
    if (t === 0) startTime = cells[0];
    values.set(cells.slice(1), t * names.length);
  });
  return { fps: 30, startTime, sliderNames: names, ranges: names.map(() => [0, 1]), frameCount, values };
}

/** facecap's recorded head rotation (facecap_pose.csv, grp_transform), normalised quaternions x, y, z, w per frame. */
export function facecapRecordedHead(): Float64Array {
  const lines = readFileSync(join(SHARED_DATA, 'facecap_pose.csv'), 'utf8').trim().split(/\r?\n/);
  const first = lines[0].split(',').indexOf('grp_transform.rotation.qx');
  const head = new Float64Array(4 * (lines.length - 1));
  lines.slice(1).forEach((line, t) => {
    const q = line.split(',').slice(first, first + 4).map(Number);
    const norm = Math.hypot(...q);
    q.forEach((v, c) => (head[4 * t + c] = v / norm));
  });
  return head;
}
