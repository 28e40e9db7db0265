// The generic wide CSV (docs/formats.md): a `frame` and/or `time` column first, then NAME_x,NAME_y,NAME_z per
// point. Comma separated, spaces around cells ignored, an empty cell or NaN is a missing value. The file states no
// unit or axes: it is taken to be in the Performance convention (metres, Y up, face toward +Z) unless the user
// says otherwise.
import { PerformanceFileError } from './performance-file-error';
import type { RawPerformance } from './raw-performance';
import { parseCoordinate, parseRequiredInteger, parseRequiredNumber, splitLines } from './text-cells';

const AXIS_SUFFIX = /^(.+)_([xyz])$/i;

export function readGenericCsv(text: string, file: string): RawPerformance {
  const lines = splitLines(text);
  const headerIndex = lines.findIndex((l) => l.trim() !== '' && !l.trimStart().startsWith('#'));
  if (headerIndex < 0) throw new PerformanceFileError(file, 'empty file: no header line');
  const header = lines[headerIndex].split(',').map((c) => c.trim());
  const headerLine = headerIndex + 1;

  let frameColumn = -1;
  let timeColumn = -1;
  let c = 0;
  for (; c < header.length && c < 2; c++) {
    const name = header[c].toLowerCase();
    if (name === 'frame' && frameColumn < 0) frameColumn = c;
    else if ((name === 'time' || name === 'time_s') && timeColumn < 0) timeColumn = c;
    else break;
  }
  if (frameColumn < 0 && timeColumn < 0) {
    throw new PerformanceFileError(file, `the first column must be "frame" or "time", found "${header[0]}"`, {
      line: headerLine,
      column: 1,
    });
  }
  const firstPointColumn = c;
  const pointNames: string[] = [];
  for (; c < header.length; c += 3) {
    const triple = header.slice(c, c + 3);
    const match = triple.map((h) => AXIS_SUFFIX.exec(h));
    const base = match[0]?.[1];
    const ok =
      triple.length === 3 &&
      match.every((m) => m && m[1] === base) &&
      match.map((m) => m![2].toLowerCase()).join('') === 'xyz';
    if (!ok) {
      throw new PerformanceFileError(
        file,
        `expected three columns NAME_x, NAME_y, NAME_z, found "${triple.join(', ')}"`,
        { line: headerLine, column: c + 1, field: header[c] },
      );
    }
    if (pointNames.includes(base!)) {
      throw new PerformanceFileError(file, `point "${base}" appears twice`, { line: headerLine, column: c + 1 });
    }
    pointNames.push(base!);
  }
  if (pointNames.length === 0) {
    throw new PerformanceFileError(file, 'no point columns (NAME_x, NAME_y, NAME_z) after the frame/time column', {
      line: headerLine,
    });
  }

  const K = pointNames.length;
  const columnCount = firstPointColumn + 3 * K;
  const rows: { line: number; cells: string[] }[] = [];
  for (let i = headerIndex + 1; i < lines.length; i++) {
    if (lines[i].trim() === '') continue;
    const cells = lines[i].split(',');
    if (cells.length !== columnCount) {
      throw new PerformanceFileError(file, `expected ${columnCount} cells as in the header, found ${cells.length}`, {
        line: i + 1,
      });
    }
    rows.push({ line: i + 1, cells });
  }
  const P = rows.length;
  const positions = new Float64Array(P * K * 3);
  const frameNumbers = new Int32Array(P);
  const times = timeColumn >= 0 ? new Float64Array(P) : null;
  rows.forEach(({ line, cells }, t) => {
    frameNumbers[t] =
      frameColumn >= 0 ? parseRequiredInteger(cells[frameColumn], file, line, frameColumn + 1, 'frame') : t;
    if (times) times[t] = parseRequiredNumber(cells[timeColumn], file, line, timeColumn + 1, header[timeColumn]);
    for (let k = 0; k < K; k++) {
      const base = (t * K + k) * 3;
      let missing = false;
      for (let a = 0; a < 3; a++) {
        const col = firstPointColumn + 3 * k + a;
        const v = parseCoordinate(cells[col], file, line, col + 1, header[col]);
        positions[base + a] = v;
        if (Number.isNaN(v)) missing = true;
      }
      // One missing coordinate makes the whole sample missing (the contract: NaN in all three).
      if (missing) positions.fill(Number.NaN, base, base + 3);
    }
  });
  return {
    format: 'generic-csv',
    pointNames,
    positions,
    frameNumbers,
    times,
    fps: null,
    units: null,
    up: '+y',
    forward: '+z',
    axesFrom: 'format',
    warnings: [],
  };
}
