import { describe, expect, it } from 'vitest';
import { binLevels, binRejected, errorStripData, levelColour, rejectedSummary } from './error-strip';

describe('error strip', () => {
  it('spreads levels between the 5th and 95th percentile so one outlier does not hide the rest', () => {
    const residuals = Array.from({ length: 100 }, (_, t) => (t === 50 ? 100 : 1 + t / 100));
    const data = errorStripData(residuals);
    expect(data.max).toBe(100);
    expect(data.scale).toBeLessThan(2);
    expect(data.levels[50]).toBe(1);
    expect(data.levels[0]).toBe(0);
    expect(data.levels[49]).toBeGreaterThan(0.4);
    expect(data.levels[49]).toBeLessThan(0.6);
    // A constant error is not an alarm everywhere.
    expect(errorStripData([2, 2, 2]).levels[1]).toBe(0);
  });

  it('keeps each bin’s worst frame and marks missing frames', () => {
    const levels = new Float32Array(1000).fill(0.1);
    levels[437] = 0.9;
    levels[10] = NaN;
    const bins = binLevels(levels, 0, 999, 50);
    expect(Math.max(...bins)).toBeCloseTo(0.9, 6);
    expect(errorStripData([NaN, 1, 2]).levels[0]).toBeNaN();
    expect(levelColour(NaN)).toBe('rgb(90,90,90)');
    expect(levelColour(0)).not.toBe(levelColour(1));
  });
});

describe('rejected points on the error strip', () => {
  it('counts the rejected points and the frames with any, and never hides a frame with one when zoomed out', () => {
    const rejected = new Int32Array(1000);
    rejected[3] = 2;
    rejected[777] = 1;
    expect(rejectedSummary(rejected)).toEqual({ points: 3, frames: 2 });
    const bins = binRejected(rejected, 0, 999, 100);
    expect(bins.filter((v) => v > 0).length).toBeGreaterThanOrEqual(2);
    expect(bins[0]).toBe(2);
    expect(bins[Math.floor((777 / 999) * 100)]).toBe(1);
    // Zoomed in past one frame a column: the frame's own columns only.
    const near = binRejected(rejected, 0, 9, 100);
    expect(near.some((v) => v === 2)).toBe(true);
    expect(near[99]).toBe(0);
  });
});
