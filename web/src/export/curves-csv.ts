// CSV of the curves: one row per frame, `frame,time_s,<slider>,…` — what a spreadsheet, a DCC script or an engine
// importer reads without knowing our JSON. The reader is ours, for round trips and for the CLI.
import { formatValue, type SliderCurves, validateCurves } from './slider-curves';

export function writeCurvesCsv(curves: SliderCurves): string {
  validateCurves(curves, 'csv export');
  const n = curves.sliderNames.length;
  for (const name of curves.sliderNames) {
    if (/[",\r\n]/.test(name)) throw new Error(`csv export: slider name "${name}" holds a comma, quote or newline`);
  }
  const lines = [['frame', 'time_s', ...curves.sliderNames].join(',')];
  for (let t = 0; t < curves.frameCount; t++) {
    const row = [String(t), formatValue(curves.startTime + t / curves.fps)];
    for (let j = 0; j < n; j++) row.push(formatValue(curves.values[t * n + j]));
    lines.push(row.join(','));
  }
  return `${lines.join('\n')}\n`;
}

/**
 * Reads a curves CSV back. The rate comes from the time column (or `fps` when there is one frame); ranges are not
 * in a CSV and are returned as each column's observed [min, max].
 */
export function readCurvesCsv(text: string, fileName: string, fps?: number): SliderCurves {
  const lines = text.split(/\r?\n/).filter((l) => l.length > 0);
  if (lines.length === 0) throw new Error(`${fileName}: empty file`);
  const header = lines[0].split(',');
  if (header[0] !== 'frame' || header[1] !== 'time_s') {
    throw new Error(`${fileName}: line 1 must start with "frame,time_s", found "${header.slice(0, 2).join(',')}"`);
  }
  const names = header.slice(2);
  const n = names.length;
  const frameCount = lines.length - 1;
  const values = new Float64Array(frameCount * n);
  const times = new Float64Array(frameCount);
  for (let t = 0; t < frameCount; t++) {
    const cells = lines[t + 1].split(',');
    if (cells.length !== n + 2) throw new Error(`${fileName}: line ${t + 2} has ${cells.length} cells, expected ${n + 2}`);
    if (Number(cells[0]) !== t) throw new Error(`${fileName}: line ${t + 2}, column 1: frame ${cells[0]}, expected ${t}`);
    times[t] = Number(cells[1]);
    for (let j = 0; j < n; j++) {
      const v = Number(cells[j + 2]);
      if (cells[j + 2].trim() === '' || !Number.isFinite(v)) {
        throw new Error(`${fileName}: line ${t + 2}, column ${j + 3} ("${names[j]}"): "${cells[j + 2]}" is not a number`);
      }
      values[t * n + j] = v;
    }
  }
  const rate = frameCount > 1 ? (frameCount - 1) / (times[frameCount - 1] - times[0]) : fps;
  if (!(rate && rate > 0)) throw new Error(`${fileName}: cannot tell the frame rate (one frame and no fps given)`);
  const ranges = names.map((_, j): [number, number] => {
    let lo = Infinity;
    let hi = -Infinity;
    for (let t = 0; t < frameCount; t++) {
      lo = Math.min(lo, values[t * n + j]);
      hi = Math.max(hi, values[t * n + j]);
    }
    return [lo, hi];
  });
  return { fps: rate, startTime: times[0] ?? 0, sliderNames: names, ranges, frameCount, values };
}
