// TRC, the Motion Analysis / OpenSim marker text format:
//   line 1  PathFileType  4  (X/Y/Z)  <name>          (tabs, or runs of spaces in some writers)
//   line 2  DataRate CameraRate NumFrames NumMarkers Units OrigDataRate OrigDataStartFrame OrigNumFrames
//   line 3  their values (NumFrames may be space-padded, and may disagree with the rows)
//   line 4  Frame# Time name1 <tab><tab> name2 …     (each name followed by two empty cells)
//   line 5  X1 Y1 Z1 X2 …
//   then the rows, after a blank line 6 or not: Frame#, Time, 3 cells per marker; an empty cell is a gap.
// (0, 0, 0) is a real position in a TRC (test_file_06's `ij` marker sits at the origin), never a gap.
// Times are derived from DataRate, since writers round them to 3 decimals.
import { parseLengthUnit } from './import-options';
import { PerformanceFileError } from './performance-file-error';
import type { RawPerformance } from './raw-performance';
import { parseCoordinate, parseRequiredInteger, parseRequiredNumber, splitLines } from './text-cells';

/** Header cells: tab-separated, or whitespace-separated when a line has no tab. */
function headerCells(line: string): string[] {
  const cells = line.includes('\t') ? line.split('\t') : line.trim().split(/\s+/);
  return cells.map((c) => c.trim());
}

export function readTrc(text: string, file: string): RawPerformance {
  const lines = splitLines(text);
  if (lines.length < 5) {
    throw new PerformanceFileError(file, `a TRC has at least 5 header lines; this file has ${lines.length}`, {
      line: lines.length + 1,
    });
  }
  if (!/^PathFileType\b/.test(lines[0])) {
    throw new PerformanceFileError(file, `expected "PathFileType" to start a TRC, found "${lines[0].slice(0, 30)}"`, {
      line: 1,
    });
  }
  const keys = headerCells(lines[1]);
  const values = headerCells(lines[2]);
  const header = new Map<string, string>();
  keys.forEach((k, i) => {
    if (k) header.set(k, values[i] ?? '');
  });
  const headerNumber = (key: string): number | null => {
    const v = header.get(key);
    if (v === undefined || v === '') return null;
    const column = keys.indexOf(key) + 1;
    return parseRequiredNumber(v, file, 3, column, key);
  };
  const dataRate = headerNumber('DataRate');
  const numFrames = headerNumber('NumFrames');
  const numMarkers = headerNumber('NumMarkers');
  const unitText = header.get('Units');
  const warnings: string[] = [];

  const nameCells = lines[3].split('\t');
  if (nameCells[0]?.trim() !== 'Frame#') {
    throw new PerformanceFileError(file, `expected "Frame#" in the first column, found "${nameCells[0]?.trim()}"`, {
      line: 4,
      column: 1,
    });
  }
  const pointNames: string[] = [];
  for (let c = 2; c < nameCells.length; c++) {
    const name = nameCells[c].trim();
    if (!name) continue;
    if ((c - 2) % 3 !== 0) {
      throw new PerformanceFileError(file, `marker name "${name}" is not at the start of a 3-column X/Y/Z group`, {
        line: 4,
        column: c + 1,
      });
    }
    pointNames.push(name);
  }
  if (pointNames.length === 0) throw new PerformanceFileError(file, 'no marker names', { line: 4 });
  if (numMarkers !== null && numMarkers !== pointNames.length) {
    warnings.push(`NumMarkers says ${numMarkers} but line 4 names ${pointNames.length} markers: using the names`);
  }

  // Line 5 (X1 Y1 Z1 …) is skipped; data rows start after it, with or without a blank line.
  const K = pointNames.length;
  const expected = 2 + 3 * K;
  const rows: { line: number; cells: string[] }[] = [];
  for (let i = 5; i < lines.length; i++) {
    if (lines[i].trim() === '') continue;
    const cells = lines[i].split('\t');
    if (cells.length < expected) {
      throw new PerformanceFileError(
        file,
        `expected ${expected} cells (Frame#, Time and 3 × ${K} coordinates), found ${cells.length}`,
        { line: i + 1 },
      );
    }
    for (let c = expected; c < cells.length; c++) {
      if (cells[c].trim() !== '') {
        throw new PerformanceFileError(file, `"${cells[c].trim()}" after the last marker's Z: more columns than markers`, {
          line: i + 1,
          column: c + 1,
        });
      }
    }
    rows.push({ line: i + 1, cells });
  }

  const P = rows.length;
  if (numFrames !== null && numFrames !== P) {
    warnings.push(`NumFrames says ${numFrames} but the file has ${P} rows: using the rows`);
  }
  const positions = new Float64Array(P * K * 3);
  const frameNumbers = new Int32Array(P);
  const times = new Float64Array(P);
  let partial = 0;
  rows.forEach(({ line, cells }, t) => {
    frameNumbers[t] = parseRequiredInteger(cells[0], file, line, 1, 'Frame#');
    times[t] = parseRequiredNumber(cells[1], file, line, 2, 'Time');
    if (t > 0 && frameNumbers[t] <= frameNumbers[t - 1]) {
      throw new PerformanceFileError(file, `Frame# ${frameNumbers[t]} does not follow ${frameNumbers[t - 1]}`, {
        line,
        column: 1,
      });
    }
    for (let k = 0; k < K; k++) {
      const base = (t * K + k) * 3;
      let missing = 0;
      for (let a = 0; a < 3; a++) {
        const c = 2 + 3 * k + a;
        const v = parseCoordinate(cells[c], file, line, c + 1, `${pointNames[k]} ${'XYZ'[a]}${k + 1}`);
        positions[base + a] = v;
        if (Number.isNaN(v)) missing++;
      }
      if (missing > 0) {
        if (missing < 3) partial++;
        positions.fill(Number.NaN, base, base + 3);
      }
    }
  });
  if (partial > 0) warnings.push(`${partial} samples had only some of X/Y/Z: treated as missing`);

  const unit = unitText === undefined ? null : parseLengthUnit(unitText);
  if (unitText === undefined) warnings.push('no Units in the header: give units (assuming mm)');
  else if (unit === null) warnings.push(`Units "${unitText}" is not mm, cm or m: give units (assuming mm)`);
  if (dataRate === null || !(dataRate > 0)) warnings.push('no DataRate in the header: the rate comes from the Time column');

  // Derive time from DataRate (start at the file's first time), since written times are rounded.
  const rateTimes =
    dataRate && dataRate > 0 ? Float64Array.from({ length: P }, (_, t) => times[0] + (frameNumbers[t] - frameNumbers[0]) / dataRate) : null;
  if (rateTimes && !rateTimes.every(Number.isFinite)) {
    throw new PerformanceFileError(file, `DataRate ${dataRate} puts the frames at times out of range`, {
      line: 3,
      column: keys.indexOf('DataRate') + 1,
      field: 'DataRate',
    });
  }
  return {
    format: 'trc',
    pointNames,
    positions,
    frameNumbers,
    times: rateTimes ?? times,
    fps: rateTimes ? dataRate : null,
    units: unit,
    up: null,
    forward: null,
    axesFrom: 'unknown',
    warnings,
  };
}
