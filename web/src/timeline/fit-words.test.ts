import { describe, expect, it } from 'vitest';
import { faceWidth, fitFigures, fitSentence, percentOfFace } from './fit-words';

describe('the fit in words', () => {
  it('measures the face by its width and says distances as a share of it', () => {
    expect(faceWidth([-0.07, 0, 0, 0.08, 1, 2, NaN, 0, 0])).toBeCloseTo(0.15, 12);
    expect(faceWidth([])).toBe(0);
    expect(percentOfFace(0.00063, 0.15)).toBe('0.42%');
    expect(percentOfFace(0.01, 0)).toBe('—');
  });

  it('takes the median and the worst frame, skipping frames without a fit', () => {
    expect(fitFigures([0.1, NaN, 0.3, 0.2])).toEqual({ median: 0.2, worst: 0.3, worstFrame: 2 });
    expect(fitFigures([0.1, 0.4])).toEqual({ median: 0.25, worst: 0.4, worstFrame: 1 });
    expect(fitFigures([NaN])).toBeNull();
    expect(fitSentence([0.0003, 0.0009, 0.0006], 0.15)).toBe('fit: points land within 0.4% of the face width (median frame); worst 0.6% at frame 1');
  });
});
