// The playback driver puts the curves of the current frame on the rig, and keeps an artist's pose at that frame when
// new curves land meanwhile (a take re-solved after a key), unless the new curves are that pose (a key there).
import { describe, expect, it } from 'vitest';
import type { SliderCurves } from '../export/slider-curves';
import { PlaybackClock } from './playback-clock';
import { PlaybackDriver, type SliderSink } from './playback-driver';

const curvesOf = (values: number[][]): SliderCurves => ({
  fps: 30,
  startTime: 0,
  sliderNames: ['jawOpen', 'blink'],
  ranges: [
    [0, 1],
    [0, 1],
  ],
  frameCount: values.length,
  values: Float64Array.from(values.flat()),
});

function setUp() {
  const clock = new PlaybackClock();
  clock.setTake(3, 30);
  let rig: ArrayLike<number> = [0, 0];
  const sink: SliderSink = { names: () => ['jawOpen', 'blink'], current: () => rig, write: (v) => (rig = v) };
  const driver = new PlaybackDriver(clock, sink);
  return { clock, driver, rig: () => Array.from(rig), pose: (v: number[]) => (rig = Float64Array.from(v)) };
}

describe('PlaybackDriver', () => {
  it('shows the curves at the frame, and new curves at once when the rig is not posed', () => {
    const { clock, driver, rig } = setUp();
    driver.setCurves(curvesOf([[0.1, 0], [0.2, 0], [0.3, 0]]));
    expect(rig()).toEqual([0.1, 0]);
    clock.seek(1);
    expect(rig()).toEqual([0.2, 0]);
    driver.setCurves(curvesOf([[0.1, 0], [0.25, 0.5], [0.3, 0]]));
    expect(rig()).toEqual([0.25, 0.5]);
  });

  it('keeps a pose made at the frame when curves land, until the frame changes; a key there becomes the shown state', () => {
    const { clock, driver, rig, pose } = setUp();
    driver.setCurves(curvesOf([[0.1, 0], [0.2, 0], [0.3, 0]]));
    clock.seek(1);
    pose([0.9, 0]); // the artist poses the jaw
    driver.setCurves(curvesOf([[0.1, 0], [0.21, 0], [0.3, 0]])); // a re-solve lands
    expect(rig()).toEqual([0.9, 0]);
    driver.setCurves(curvesOf([[0.1, 0], [0.9, 0], [0.3, 0]])); // K: the curves take the pose
    expect(rig()).toEqual([0.9, 0]);
    driver.setCurves(curvesOf([[0.1, 0], [0.2, 0], [0.3, 0]])); // undo: the curves show again
    expect(rig()).toEqual([0.2, 0]);
    pose([0.7, 0]);
    clock.seek(2); // another frame: its curves, the pose is gone
    expect(rig()).toEqual([0.3, 0]);
  });
});
