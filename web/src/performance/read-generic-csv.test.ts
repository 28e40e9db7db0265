import { describe, expect, it } from 'vitest';
import { importPerformance } from './import-performance';
import { readSharedText } from './test-data';

/** A generic wide CSV made from the real OpenFace landmarks (mm, camera frame), as a tracker export would be. */
function genericFromOpenFace(points: number[], withTime: boolean): string {
  const lines = readSharedText('OpenFace_Test.csv').trimEnd().split('\n');
  const header = lines[0].split(',').map((c) => c.trim());
  const head = [withTime ? 'time' : 'frame', ...points.flatMap((k) => [`P${k}_x`, `P${k}_y`, `P${k}_z`])];
  const rows = lines.slice(1).map((line, t) => {
    const cells = line.split(',');
    const value = (name: string) => cells[header.indexOf(name)].trim();
    return [withTime ? (t / 30).toFixed(6) : String(t + 1), ...points.flatMap((k) => [value(`X_${k}`), value(`Y_${k}`), value(`Z_${k}`)])].join(',');
  });
  return [head.join(','), ...rows].join('\n');
}

describe('generic wide CSV', () => {
  it('reads frame + NAME_x,NAME_y,NAME_z columns; --fps gives the rate, --units and axes convert', () => {
    const csv = genericFromOpenFace([0, 8, 16, 30], false);
    expect(() => importPerformance(csv, 'face.csv')).toThrow('face.csv: no frame rate: the file has no time column; give fps');
    const p = importPerformance(csv, 'face.csv', { fps: 30, units: 'mm', up: '-y', forward: '-z' });
    expect(p.frameCount).toBe(100);
    expect(p.pointNames).toEqual(['P0', 'P8', 'P16', 'P30']);
    expect(p.frameNumbers[0]).toBe(1);
    expect(p.times[99]).toBeCloseTo(99 / 30, 9);
    expect(p.conversion).toMatchObject({ unitsFrom: 'option', axesFrom: 'option', fpsFrom: 'option' });
    // Same numbers as the OpenFace importer gives for those points.
    const of = importPerformance(readSharedText('OpenFace_Test.csv'), 'OpenFace_Test.csv');
    for (const [i, k] of [0, 8, 16, 30].entries()) {
      for (let a = 0; a < 3; a++) expect(p.positions[(50 * 4 + i) * 3 + a]).toBeCloseTo(of.positions[(50 * 68 + k) * 3 + a], 7);
    }
  });

  it('takes the rate from a time column and defaults to metres in the Performance axes', () => {
    const p = importPerformance(genericFromOpenFace([0, 30], true), 'face.csv');
    expect(p.fps).toBe(30);
    expect(p.conversion).toMatchObject({ sourceUnits: 'm', unitsFrom: 'format', sourceUp: '+y', sourceForward: '+z' });
  });

  it('reads empty cells and NaN as missing samples, and trims by frame number', () => {
    const csv = 'frame,a_x,a_y,a_z,b_x,b_y,b_z\n10,1,2,3,4,5,6\n11,,2,3,NaN,nan,NaN\n12,1,2,3,4,5,6\n13,1,2,3,4,5,6';
    const p = importPerformance(csv, 'gaps.csv', { fps: 10 });
    expect(Number.isNaN(p.positions[6])).toBe(true);
    expect(Number.isNaN(p.positions[7])).toBe(true); // one empty coordinate makes the whole sample missing
    expect(Number.isNaN(p.positions[9])).toBe(true);
    const t = importPerformance(csv, 'gaps.csv', { fps: 10, trim: { first: 11, last: 12 } });
    expect(Array.from(t.frameNumbers)).toEqual([11, 12]);
    expect(t.conversion!.trim).toEqual({ first: 11, last: 12 });
    expect(() => importPerformance(csv, 'gaps.csv', { fps: 10, trim: { first: 20 } })).toThrow(
      'gaps.csv: trim 20: keeps no frame (the file\'s frames are 10–13)',
    );
  });

  it('fills interior gaps linearly only when asked', () => {
    const csv = 'frame,a_x,a_y,a_z\n1,,,\n2,0,0,0\n3,,,\n4,,,\n5,3,6,9';
    const p = importPerformance(csv, 'g.csv', { fps: 1, fillGaps: 'linear' });
    expect(Number.isNaN(p.positions[0])).toBe(true); // a leading gap is not extrapolated
    expect(Array.from(p.positions.slice(6, 12))).toEqual([1, 2, 3, 2, 4, 6]);
    expect(p.conversion!.filledSamples).toBe(2);
    expect(Number.isNaN(importPerformance(csv, 'g.csv', { fps: 1 }).positions[6])).toBe(true);
  });

  it('refuses to strip subject prefixes that would merge two markers', () => {
    const csv = 'frame,a:eye_x,a:eye_y,a:eye_z,b:eye_x,b:eye_y,b:eye_z\n1,1,2,3,4,5,6';
    expect(() => importPerformance(csv, 'two.csv', { fps: 1, stripSubjectPrefix: true })).toThrow(
      'two.csv: point b:eye: "a:eye" and "b:eye" are both "eye" without their subject prefix: keep the prefixes',
    );
  });

  it('names the column of a wrong header, a text cell and a short row', () => {
    expect(() => importPerformance('frame,a_x,a_y,b_z\n1,1,2,3', 'w.csv')).toThrow(
      'w.csv: line 1, column 2 (a_x): expected three columns NAME_x, NAME_y, NAME_z, found "a_x, a_y, b_z"',
    );
    expect(() => importPerformance('index,a_x,a_y,a_z\n1,1,2,3', 'w.csv')).toThrow(
      'w.csv: line 1, column 1: the first column must be "frame" or "time", found "index"',
    );
    expect(() => importPerformance('frame,a_x,a_y,a_z\n1,1,2,3\n2,1,two,3', 'w.csv')).toThrow(
      'w.csv: line 3, column 3 (a_y): "two" is not a number',
    );
    expect(() => importPerformance('frame,a_x,a_y,a_z\n1,1,2,3\n2,1,2', 'w.csv')).toThrow(
      'w.csv: line 3: expected 4 cells as in the header, found 3',
    );
    expect(() => importPerformance('frame,a_x,a_y,a_z\n', 'w.csv', { fps: 30 })).toThrow('w.csv: no frames: the file has no data rows');
    expect(() => importPerformance('frame,a_x,a_y,a_z\n1.5,1,2,3', 'w.csv', { fps: 30 })).toThrow(
      'w.csv: line 2, column 1 (frame): "1.5" is not a whole frame number',
    );
  });
});

// Found by the readers' fuzz test (testing/readers.fuzz.test.ts): numbers a double cannot hold.
describe('fuzz findings: numbers out of range', () => {
  it('refuses a coordinate that overflows a double (1e999), naming line and column', () => {
    expect(() => importPerformance('frame,time,a_x,a_y,a_z\n0,0,1e999,0,0\n', 'big.csv')).toThrow(
      'big.csv: line 2, column 3 (a_x): 1e999 is out of range',
    );
  });

  it('refuses a frame number past int32, which would wrap round', () => {
    expect(() => importPerformance('frame,a_x,a_y,a_z\n2147483648,0,0,0\n', 'wrap.csv', { fps: 30 })).toThrow(
      'wrap.csv: line 2, column 1 (frame): frame number 2147483648 is out of range',
    );
  });
});

describe('fuzz findings: coordinates past float32', () => {
  it('refuses a coordinate of 1e308, which a performance (float32) would hold as Infinity', () => {
    expect(() => importPerformance('frame,time,a_x,a_y,a_z\n0,0,1e308,0,0\n', 'huge.csv')).toThrow(
      'huge.csv: frame 0, point a: coordinate 1e+308 m is too large for a performance (at most 3.4e38 m)',
    );
  });
});
