import { describe, expect, it } from 'vitest';
import { fullView, pan, tickStep, viewMapping, zoomTime, zoomValue, VIEW_LIMIT_DEFAULTS } from './view-range';

const limits = { frameCount: 335, ...VIEW_LIMIT_DEFAULTS };

describe('curve view range', () => {
  it('zooms about the pointer: the frame under it stays put', () => {
    const view = fullView(335);
    const zoomed = zoomTime(view, 0.5, 100, limits);
    const before = viewMapping(view, 800, 200).frameToX(100);
    const after = viewMapping(zoomed, 800, 200).frameToX(100);
    expect(after).toBeCloseTo(before, 9);
    expect(zoomed.frameEnd - zoomed.frameStart).toBeCloseTo(167, 9);
  });

  it('never zooms below the minimum span or out past the take', () => {
    let view = fullView(335);
    for (let i = 0; i < 50; i++) view = zoomTime(view, 0.5, 200, limits);
    expect(view.frameEnd - view.frameStart).toBe(8);
    for (let i = 0; i < 50; i++) view = zoomTime(view, 2, 200, limits);
    expect([view.frameStart, view.frameEnd]).toEqual([0, 334]);
  });

  it('pans in time within the take and freely in value', () => {
    const view = zoomTime(fullView(335), 0.1, 0, limits);
    const panned = pan(view, -50, 0.25, limits);
    expect(panned.frameStart).toBe(0);
    expect(panned.valueMin).toBeCloseTo(view.valueMin + 0.25, 12);
    const right = pan(view, 1000, 0, limits);
    expect(right.frameEnd).toBe(334);
  });

  it('maps values to pixels with y down and back', () => {
    const view = { frameStart: 0, frameEnd: 100, valueMin: 0, valueMax: 1 };
    const m = viewMapping(view, 1000, 100);
    expect(m.valueToY(1)).toBe(0);
    expect(m.valueToY(0)).toBe(100);
    expect(m.yToValue(m.valueToY(0.37))).toBeCloseTo(0.37, 12);
    expect(m.xToFrame(m.frameToX(42.5))).toBeCloseTo(42.5, 12);
    expect(zoomValue(view, 0.001, 0.5, limits).valueMax - zoomValue(view, 0.001, 0.5, limits).valueMin).toBeCloseTo(0.01, 12);
  });

  it('picks 1-2-5 tick steps', () => {
    expect(tickStep(334, 10)).toBe(50);
    expect(tickStep(1, 5)).toBeCloseTo(0.2, 12);
    expect(tickStep(3000, 10)).toBe(500);
  });
});
