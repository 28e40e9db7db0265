import { describe, expect, it } from 'vitest';
import { importPerformance } from './import-performance';
import { readSharedText } from './test-data';

const OPENFACE = readSharedText('OpenFace_Test.csv');
const lines = OPENFACE.split('\n');
const header = lines[0].split(',').map((c) => c.trim());
const column = (name: string) => header.indexOf(name);

/** The file with cells replaced: [line index (1 = first data row), column name, new text]. */
function withCells(...edits: [number, string, string][]): string {
  const copy = lines.slice();
  for (const [row, name, value] of edits) {
    const cells = copy[row].split(',');
    cells[column(name)] = value;
    copy[row] = cells.join(',');
  }
  return copy.join('\n');
}

describe('OpenFace 2.x CSV', () => {
  it('imports OpenFace_Test.csv: 100 frames of the 68-point layout, mm camera frame to metres Y up', () => {
    const p = importPerformance(OPENFACE, 'OpenFace_Test.csv');
    expect(p.frameCount).toBe(100);
    expect(p.pointNames).toHaveLength(68);
    expect(p.pointNames[48]).toBe('P48');
    expect(p.layout).toBe('openface-68');
    expect(p.conversion).toMatchObject({ format: 'openface-csv', sourceUnits: 'mm', sourceUp: '-y', sourceForward: '-z' });
    // Row 1's X_0 / Y_0 / Z_0 are in mm in the camera frame; Y and Z flip (180° about X), then mm → m.
    const cells = lines[1].split(',');
    const x0 = Number(cells[column('X_0')]);
    const y0 = Number(cells[column('Y_0')]);
    const z0 = Number(cells[column('Z_0')]);
    expect(p.positions[0]).toBeCloseTo(x0 / 1000, 7);
    expect(p.positions[1]).toBeCloseTo(-y0 / 1000, 7);
    expect(p.positions[2]).toBeCloseTo(-z0 / 1000, 7);
    // The jaw (points 0–16) is about 150 mm wide, and the chin (P8) is below the nose tip (P30) after the flip.
    const at = (k: number, a: number) => p.positions[k * 3 + a];
    expect(Math.abs(at(16, 0) - at(0, 0))).toBeGreaterThan(0.12);
    expect(Math.abs(at(16, 0) - at(0, 0))).toBeLessThan(0.18);
    expect(at(8, 1)).toBeLessThan(at(30, 1));
    // The subject's left (P16, image right) is on +X, and the nose tip is nearer the camera (+Z) than the jaw.
    expect(at(16, 0)).toBeGreaterThan(at(0, 0));
    expect(at(30, 2)).toBeGreaterThan(at(0, 2));
  });

  it('does not believe a 1000 fps timestamp: assumes 30 fps and says so, or takes --fps', () => {
    const p = importPerformance(OPENFACE, 'OpenFace_Test.csv');
    expect(p.fps).toBe(30);
    expect(p.conversion!.fpsFrom).toBe('format');
    expect(p.conversion!.warnings.join(' ')).toMatch(/1000\.0 frames per second/);
    expect(p.times[99]).toBeCloseTo(99 / 30, 9);
    const q = importPerformance(OPENFACE, 'OpenFace_Test.csv', { fps: 25 });
    expect(q.fps).toBe(25);
    expect(q.times[99]).toBeCloseTo(99 / 25, 9);
  });

  it('treats success = 0 and low-confidence rows as missing for every point', () => {
    const p = importPerformance(withCells([3, 'success', ' 0'], [5, 'confidence', ' 0.2']), 'of.csv');
    const K = 68;
    const missingRows = [...Array(p.frameCount).keys()].filter((t) => Number.isNaN(p.positions[t * K * 3]));
    expect(missingRows).toEqual([2, 4]);
    expect(p.conversion!.warnings.join(' ')).toMatch(/2 of 100 rows have success = 0 or confidence < 0\.75/);
  });

  it('names line, column and field for text in a number', () => {
    expect(() => importPerformance(withCells([7, 'Y_12', ' 1O.5']), 'of.csv')).toThrow(
      `of.csv: line 8, column ${column('Y_12') + 1} (Y_12): "1O.5" is not a number`,
    );
  });

  it('names the missing landmark column', () => {
    const broken = OPENFACE.replace(', Z_30,', ', Z_30b,');
    expect(() => importPerformance(broken, 'of.csv', { format: 'openface-csv' })).toThrow(
      'of.csv: line 1: OpenFace column "Z_30" is missing',
    );
  });

  it('names the line of a truncated row', () => {
    const truncated = OPENFACE.slice(0, OPENFACE.trimEnd().lastIndexOf('\n') + 200); // cut inside the last row
    const lastLine = truncated.split('\n').length;
    expect(() => importPerformance(truncated, 'of.csv')).toThrow(
      new RegExp(`^of\\.csv: line ${lastLine}: expected 431 cells as in the header, found \\d+$`),
    );
  });

  it('refuses a file with a header and no rows', () => {
    expect(() => importPerformance(`${lines[0]}\n`, 'of.csv')).toThrow('of.csv: no frames: the file has no data rows');
  });
});
