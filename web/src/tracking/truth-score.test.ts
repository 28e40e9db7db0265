import { describe, expect, it } from 'vitest';
import { correlation, formatTruthScore, scoreAgainstTruth, type Curves } from './truth-score';

const curves = (sliderNames: string[], rows: number[][]): Curves => ({ sliderNames, values: rows.flat(), frames: rows.length });

describe('scoreAgainstTruth', () => {
  const truth = curves(['jawOpen', 'eyeBlink_L', 'tongueOut'], [[0, 0, 0], [0.5, 1, 0], [1, 0, 0], [0.5, 1, 0]]);

  it('scores a perfect solve at zero error and full correlation, groups by name, leaves ungrouped sliders out', () => {
    const score = scoreAgainstTruth(truth, truth);
    expect(score.groups.map((g) => g.group)).toEqual(['jaw', 'blinks/eyes']);
    expect(score.sliders.map((s) => s.name)).toEqual(['jawOpen', 'eyeBlink_L']);
    expect(score.overall.mae).toBe(0);
    expect(score.overall.correlation).toBeCloseTo(1, 12);
    expect(score.overall.restMae).toBeCloseTo((0.5 + 0.5) / 2, 12);
  });

  it('counts a slider the solve lacks as left at rest, and a flat solve as uncorrelated', () => {
    const solved = curves(['jawOpen'], [[0.2], [0.2], [0.2], [0.2]]);
    const score = scoreAgainstTruth(truth, solved);
    const jaw = score.groups.find((g) => g.group === 'jaw')!;
    expect(jaw.mae).toBeCloseTo((0.2 + 0.3 + 0.8 + 0.3) / 4, 12);
    expect(jaw.correlation).toBe(0);
    const eyes = score.groups.find((g) => g.group === 'blinks/eyes')!;
    expect(eyes.mae).toBeCloseTo(eyes.restMae, 12);
    expect(formatTruthScore('x', score)).toContain('blinks/eyes');
  });

  it('refuses curves of another length', () => {
    expect(() => scoreAgainstTruth(truth, curves(['jawOpen'], [[0]]))).toThrow(/4 truth frames against 1 solved/);
  });

  it('correlation is Pearson’s r', () => {
    expect(correlation([1, 2, 3], [2, 4, 6])).toBeCloseTo(1, 12);
    expect(correlation([1, 2, 3], [3, 2, 1])).toBeCloseTo(-1, 12);
  });
});
