// OpenFace 2.x FeatureExtraction CSV: `frame, [face_id,] timestamp, confidence, success, …, X_0..X_67, Y_0..Y_67,
// Z_0..Z_67, …`. The header is comma-plus-space separated. The 3D landmarks are in mm in OpenFace's camera frame
// (X right, Y down, Z away from the camera, so the face looks toward -Z). Rows with success = 0 or a confidence
// below the threshold are missing for every point. Points are named P0..P67 (the 68-point Multi-PIE/iBUG layout,
// index i = OpenFace's X_i).
import { PerformanceFileError } from './performance-file-error';
import type { RawPerformance } from './raw-performance';
import { parseCoordinate, parseRequiredInteger, parseRequiredNumber, splitLines } from './text-cells';

export const OPENFACE_POINTS = 68;

/** True when a CSV header is OpenFace's (it has frame/success and the X_0 … Z_67 landmark columns). */
export function looksLikeOpenFace(headerLine: string): boolean {
  const names = new Set(headerLine.split(',').map((c) => c.trim()));
  return names.has('success') && names.has('X_0') && names.has('Z_67');
}

export function readOpenFaceCsv(text: string, file: string, minConfidence: number): RawPerformance {
  const lines = splitLines(text);
  if (lines.length === 0 || lines[0].trim() === '') throw new PerformanceFileError(file, 'empty file: no header line');
  const header = lines[0].split(',').map((c) => c.trim());
  const col = new Map<string, number>();
  header.forEach((name, i) => {
    if (!col.has(name)) col.set(name, i);
  });
  const need = (name: string): number => {
    const i = col.get(name);
    if (i === undefined) throw new PerformanceFileError(file, `OpenFace column "${name}" is missing`, { line: 1 });
    return i;
  };
  const frameCol = need('frame');
  const timeCol = need('timestamp');
  const confidenceCol = need('confidence');
  const successCol = need('success');
  const faceCol = col.get('face_id');
  const xyz: number[][] = [];
  for (let i = 0; i < OPENFACE_POINTS; i++) xyz.push([need(`X_${i}`), need(`Y_${i}`), need(`Z_${i}`)]);

  const rows: { line: number; cells: string[] }[] = [];
  for (let i = 1; i < lines.length; i++) {
    if (lines[i].trim() === '') continue;
    const cells = lines[i].split(',');
    if (cells.length !== header.length) {
      throw new PerformanceFileError(file, `expected ${header.length} cells as in the header, found ${cells.length}`, {
        line: i + 1,
      });
    }
    rows.push({ line: i + 1, cells });
  }

  const warnings: string[] = [];
  if (faceCol !== undefined) {
    const faces = new Set(rows.map((r) => r.cells[faceCol].trim()));
    if (faces.size > 1) {
      throw new PerformanceFileError(
        file,
        `${faces.size} faces (face_id ${[...faces].join(', ')}): a performance is one face; split the file by face_id`,
        { field: 'face_id' },
      );
    }
  }

  const P = rows.length;
  const K = OPENFACE_POINTS;
  const positions = new Float64Array(P * K * 3);
  const frameNumbers = new Int32Array(P);
  const times = new Float64Array(P);
  let rejected = 0;
  rows.forEach(({ line, cells }, t) => {
    frameNumbers[t] = parseRequiredInteger(cells[frameCol], file, line, frameCol + 1, 'frame');
    times[t] = parseRequiredNumber(cells[timeCol], file, line, timeCol + 1, 'timestamp');
    const confidence = parseRequiredNumber(cells[confidenceCol], file, line, confidenceCol + 1, 'confidence');
    const success = parseRequiredNumber(cells[successCol], file, line, successCol + 1, 'success');
    const tracked = success !== 0 && confidence >= minConfidence;
    if (!tracked) rejected++;
    for (let k = 0; k < K; k++) {
      const base = (t * K + k) * 3;
      let missing = !tracked;
      for (let a = 0; a < 3; a++) {
        const c = xyz[k][a];
        // Parse even rejected rows, so text in a number is reported wherever it is.
        const v = parseCoordinate(cells[c], file, line, c + 1, header[c]);
        positions[base + a] = v;
        if (Number.isNaN(v)) missing = true;
      }
      if (missing) positions.fill(Number.NaN, base, base + 3);
    }
  });
  if (rejected > 0) {
    warnings.push(`${rejected} of ${P} rows have success = 0 or confidence < ${minConfidence}: all points missing there`);
  }

  // OpenFace writes timestamp = frame / fps of its input; for image sequences run without -fps it is not a
  // camera's rate (OpenFace_Test.csv advances 0.001 s per frame). Trust it only when it gives a video rate.
  let fps: number | null = null;
  if (P >= 2) {
    const dt = (times[P - 1] - times[0]) / (frameNumbers[P - 1] - frameNumbers[0] || 1);
    const rate = 1 / dt;
    if (Number.isFinite(rate) && rate >= 1 && rate <= 240) fps = Math.round(rate * 1000) / 1000;
    else warnings.push(`timestamps give ${Number.isFinite(rate) ? rate.toFixed(1) : 'no'} frames per second, not a video rate: pass fps`);
  }
  return {
    format: 'openface-csv',
    pointNames: Array.from({ length: K }, (_, i) => `P${i}`),
    positions,
    frameNumbers,
    times: fps === null ? null : times,
    fps,
    units: 'mm',
    up: '-y',
    forward: '-z',
    axesFrom: 'format',
    layout: 'openface-68',
    warnings,
  };
}
