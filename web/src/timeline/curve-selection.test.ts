import { describe, expect, it } from 'vitest';
import type { SliderCurves } from '../export/slider-curves';
import { timelineStore } from '../store/timeline-store';
import { defaultSelection } from './curve-selection';

/** Curves whose slider j follows values(t)[j]. */
function curvesOf(names: string[], frames: number, values: (t: number) => number[]): SliderCurves {
  const flat = new Float64Array(frames * names.length);
  for (let t = 0; t < frames; t++) flat.set(values(t), t * names.length);
  return { fps: 30, startTime: 0, sliderNames: names, ranges: names.map(() => [0, 1]), frameCount: frames, values: flat };
}

describe('the curves shown by default', () => {
  it('are the widest-moving sliders, leaving out the unseen and the flat ones', () => {
    const names = ['jawOpen', 'eyeWide_L', 'mouthSmile_L', 'browInnerUp', 'cheekPuff', 'noseSneer_L', 'tongueOut'];
    // eyeWide_L moves most here but the map cannot see it; tongueOut is flat.
    const curves = curvesOf(names, 50, (t) => [t / 49, 0.9 * Math.sin(t), 0.5 * (t / 49), 0.3 * (t % 2), 0.2 * (t / 49), 0.1 * (t / 49), 0.2]);
    expect(defaultSelection(curves, ['eyeWide_L'])).toEqual(['jawOpen', 'mouthSmile_L', 'browInnerUp', 'cheekPuff']);
    // Without the visibility, the unseen one would lead (what issue 31 item 10 saw).
    expect(defaultSelection(curves)[0]).toBe('eyeWide_L');
  });
  it('shows fewer than four rather than a flat line', () => {
    const curves = curvesOf(['a', 'b', 'c'], 10, (t) => [t / 9, 0.25, 0.25 + 1e-5 * t]);
    expect(defaultSelection(curves)).toEqual(['a']);
    expect(defaultSelection(curves, ['a'])).toEqual([]);
  });
});

describe('the timeline store', () => {
  it('shows the default selection without the sliders the solve reports unseen', () => {
    const names = ['jawOpen', 'eyeWide_L', 'mouthSmile_L'];
    const curves = curvesOf(names, 20, (t) => [t / 19, Math.cos(t), 0.2 * (t / 19)]);
    timelineStore.getState().clear();
    timelineStore.getState().setSolved(curves, null, null, ['eyeWide_L']);
    expect(timelineStore.getState().selected).toEqual(['jawOpen', 'mouthSmile_L']);
  });
});
