import { describe, expect, it } from 'vitest';
import { readCurvesCsv, writeCurvesCsv } from './curves-csv';
import { facecapTakeCurves } from './test-fixtures';

describe('curves CSV', () => {
  it('round-trips facecap’s recorded take through our reader within 1e-6', () => {
    const curves = facecapTakeCurves();
    const text = writeCurvesCsv(curves);
    expect(text.split('\n')[0]).toBe(['frame', 'time_s', ...curves.sliderNames].join(','));
    const back = readCurvesCsv(text, 'take.csv');
    expect(back.sliderNames).toEqual(curves.sliderNames);
    expect(back.frameCount).toBe(335);
    expect(back.fps).toBeCloseTo(30, 6);
    expect(back.startTime).toBeCloseTo(0.0475, 9);
    let worst = 0;
    for (let i = 0; i < curves.values.length; i++) worst = Math.max(worst, Math.abs(back.values[i] - curves.values[i]));
    expect(worst).toBeLessThan(1e-6);
  });

  it('names the line and column of a bad cell', () => {
    const text = 'frame,time_s,jawOpen,eyeBlink_L\n0,0,0.1,0.2\n1,0.0333,0.1,oops\n';
    expect(() => readCurvesCsv(text, 'bad.csv')).toThrow('bad.csv: line 3, column 4 ("eyeBlink_L"): "oops" is not a number');
    expect(() => readCurvesCsv('time,x\n', 'h.csv')).toThrow(/h\.csv: line 1 must start/);
  });

  it('refuses a non-finite value naming the frame and slider', () => {
    const curves = facecapTakeCurves();
    curves.values[10 * 52 + 24] = NaN;
    expect(() => writeCurvesCsv(curves)).toThrow('csv export: frame 10, slider "jawOpen": value is not a finite number');
  });
});
