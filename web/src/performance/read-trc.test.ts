import { describe, expect, it } from 'vitest';
import { dropoutStatistics } from './dropout-statistics';
import { importPerformance, readRawPerformance } from './import-performance';
import { readShared, readSharedText } from './test-data';

const trc = (name: string) => importPerformance(readShared(`mocap/${name}`), name);

describe('TRC reader on the real files of SOURCES.md', () => {
  it('subject01_static.trc: 300 rows, 49 dotted names, 60 Hz, times from DataRate not the 3-decimal column', () => {
    const p = trc('subject01_static.trc');
    expect(p.frameCount).toBe(300);
    expect(p.pointNames).toHaveLength(49);
    expect(p.pointNames.slice(0, 3)).toEqual(['R.ASIS', 'L.ASIS', 'V.Sacral']);
    expect(p.pointNames[48]).toBe('Top.Head');
    expect(p.fps).toBe(60);
    expect(p.frameNumbers[0]).toBe(1);
    expect(p.times[1] - p.times[0]).toBeCloseTo(1 / 60, 12);
    expect(p.times[299]).toBeCloseTo(299 / 60, 12);
    expect(dropoutStatistics(p).missingSamples).toBe(0);
    expect(p.conversion).toMatchObject({ sourceUnits: 'mm', unitsFrom: 'file', axesFrom: 'unknown' });
    // Y up: 40…1818 mm.
    const ys = Array.from(p.positions).filter((_, i) => i % 3 === 1);
    expect(Math.min(...ys)).toBeGreaterThan(0.03);
    expect(Math.max(...ys)).toBeLessThan(1.82);
  });

  it('walk_free_01.trc: 73 rows although NumFrames says 900; frames 185–257 and the time offset kept', () => {
    const p = trc('walk_free_01.trc');
    expect(p.frameCount).toBe(73);
    expect(p.pointNames).toHaveLength(41);
    expect(p.frameNumbers[0]).toBe(185);
    expect(p.frameNumbers[72]).toBe(257);
    expect(p.times[0]).toBeCloseTo(3.067, 9);
    expect(p.times[72]).toBeCloseTo(3.067 + 72 / 60, 9);
    expect(p.conversion!.warnings).toContain('NumFrames says 900 but the file has 73 rows: using the rows');
    expect(p.fps).toBe(60);
    expect(p.conversion!.sourceUnits).toBe('mm');
    expect(dropoutStatistics(p).missingSamples).toBe(0);
    const t = importPerformance(readShared('mocap/walk_free_01.trc'), 'walk_free_01.trc', { trim: { first: 200, last: 209 } });
    expect(t.frameCount).toBe(10);
    expect(t.times[0]).toBeCloseTo(3.067 + 15 / 60, 9);
  });

  it('test_file_06_2tab_one_space.trc: CRLF, space-separated line 1, no blank line 6, frames from 0, ij at the origin is real', () => {
    const p = trc('test_file_06_2tab_one_space.trc');
    expect(p.frameCount).toBe(1091);
    expect(p.pointNames).toEqual(['gu', 'centelbow', 'EpL', 'centpxt8', 'centijc7', 'ij', 'ts', 'aa', 'ai']);
    expect(p.frameNumbers[0]).toBe(0);
    expect(p.frameNumbers[1090]).toBe(1090);
    expect(p.fps).toBe(100);
    expect(p.conversion!.sourceUnits).toBe('mm');
    expect(p.times[1090]).toBeCloseTo(10.9, 9);
    const stats = dropoutStatistics(p);
    expect(stats.missingSamples).toBe(0);
    const ij = p.pointNames.indexOf('ij');
    for (const t of [0, 500, 1090]) expect(Array.from(p.positions.slice((t * 9 + ij) * 3, (t * 9 + ij) * 3 + 3))).toEqual([0, 0, 0]);
  });

  it('dataWithBlanksForMissingMarkers.trc equals walking5.c3d frames 1–464 within 5e-6 mm with the same gaps', () => {
    const name = 'dataWithBlanksForMissingMarkers.trc';
    const t = readRawPerformance(readShared(`mocap/${name}`), name);
    const c = readRawPerformance(readShared('mocap/walking5.c3d'), 'walking5.c3d');
    expect(t.frameNumbers).toHaveLength(464);
    expect(t.pointNames).toEqual(c.pointNames);
    expect(t.fps).toBe(250);
    expect(t.units).toBe('mm');
    let emptyCells = 0;
    let worst = 0;
    for (let i = 0; i < t.positions.length; i++) {
      expect(Number.isNaN(t.positions[i])).toBe(Number.isNaN(c.positions[i]));
      if (Number.isNaN(t.positions[i])) emptyCells++;
      else worst = Math.max(worst, Math.abs(t.positions[i] - c.positions[i]));
    }
    expect(emptyCells).toBe(45015);
    // The TRC writes 5 decimals: half a unit of the last one, 5e-6 mm, plus the C3D's float32 noise.
    expect(worst).toBeLessThan(5.001e-6);
    // Row 1 is empty; the file ends at the first complete row.
    const p = importPerformance(readShared(`mocap/${name}`), name);
    const stats = dropoutStatistics(p);
    expect(stats.missingSamples).toBe(15005);
    expect(stats.completeFrames).toBe(1);
    expect(p.positions.slice(0, 120).every(Number.isNaN)).toBe(true);
    // After import both are metres in float32 (coordinates up to a few metres): the same within a few float32 steps.
    const q = importPerformance(readShared('mocap/walking5.c3d'), 'walking5.c3d', { trim: { last: 464 }, up: '+y', forward: '+z' });
    for (let i = 0; i < p.positions.length; i++) {
      if (!Number.isNaN(p.positions[i])) expect(Math.abs(p.positions[i] - q.positions[i])).toBeLessThan(1e-6);
    }
  });
});

describe('TRC errors', () => {
  const text = readSharedText('mocap/subject01_static.trc');
  const lines = text.split('\n');

  it('names the line of a row cut short (a truncated file)', () => {
    const cut = text.slice(0, text.indexOf('\n', text.length / 2) + 100);
    const line = cut.split('\n').length;
    expect(() => importPerformance(cut, 'cut.trc')).toThrow(
      new RegExp(`^cut\\.trc: line ${line}: expected 149 cells \\(Frame#, Time and 3 × 49 coordinates\\), found \\d+$`),
    );
  });

  it('names line, column and marker for text in a number', () => {
    const copy = lines.slice();
    const cells = copy[9].split('\t');
    cells[2 + 3 * 2 + 1] = '12,5';
    copy[9] = cells.join('\t');
    expect(() => importPerformance(copy.join('\n'), 'bad.trc')).toThrow(
      'bad.trc: line 10, column 10 (V.Sacral Y3): "12,5" is not a number',
    );
  });

  it('reads NaN cells as gaps like empty ones', () => {
    const copy = lines.slice();
    const cells = copy[6].split('\t');
    cells[2] = 'NaN';
    copy[6] = cells.join('\t');
    const p = importPerformance(copy.join('\n'), 'nan.trc');
    expect(dropoutStatistics(p).perPoint[0]).toMatchObject({ name: 'R.ASIS', missing: 1, gaps: 1 });
    expect(p.conversion!.warnings).toContain('1 samples had only some of X/Y/Z: treated as missing');
  });

  it('names extra columns, a missing PathFileType, a bad Frame# and zero rows', () => {
    const copy = lines.slice();
    copy[7] = `${copy[7]}1.5\t`;
    expect(() => importPerformance(copy.join('\n'), 'wide.trc')).toThrow(
      'wide.trc: line 8, column 150: "1.5" after the last marker\'s Z: more columns than markers',
    );
    expect(() => importPerformance(`Path\n${lines.slice(1).join('\n')}`, 'h.trc', { format: 'trc' })).toThrow(
      'h.trc: line 1: expected "PathFileType" to start a TRC, found "Path"',
    );
    const frame = lines.slice();
    frame[6] = frame[6].replace(/^1\t/, 'one\t');
    expect(() => importPerformance(frame.join('\n'), 'f.trc')).toThrow('f.trc: line 7, column 1 (Frame#): "one" is not a number');
    expect(() => importPerformance(lines.slice(0, 6).join('\n'), 'empty.trc')).toThrow('empty.trc: no frames: the file has no data rows');
    expect(() => importPerformance(lines.slice(0, 3).join('\n'), 'short.trc')).toThrow(
      'short.trc: line 4: a TRC has at least 5 header lines; this file has 3',
    );
  });
});

// Found by the readers' fuzz test (testing/readers.fuzz.test.ts).
describe('fuzz findings: TRC numbers out of range', () => {
  const tiny = (rate: string, rows: string[]) =>
    ['PathFileType\t4\t(X/Y/Z)\tx.trc', 'DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits', `${rate}\t60\t2\t1\tmm`, 'Frame#\tTime\tA\t\t', '\t\tX1\tY1\tZ1', ...rows].join('\n');

  it('refuses a Time of 1e999 (it was passed on as an infinite time)', () => {
    expect(() => readRawPerformance(tiny('60', ['1\t1e999\t1\t2\t3']), 'x.trc')).toThrow('x.trc: line 6, column 2 (Time): 1e999 is out of range');
  });

  it('refuses a DataRate so small that the frame times overflow', () => {
    expect(() => readRawPerformance(tiny('1e-320', ['1\t0\t1\t2\t3', '2\t0.1\t1\t2\t3']), 'x.trc')).toThrow(
      'x.trc: line 3, column 1 (DataRate): DataRate 1e-320 puts the frames at times out of range',
    );
  });
});
