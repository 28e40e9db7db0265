// The playback driver puts the curves of the current frame on the rig, and keeps an artist's unkeyed pose over new
// curves (a take re-solved after a key) and over frame changes, unless the new curves are that pose (a key there),
// until it is keyed or discarded.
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
  const names = ['jawOpen', 'blink'];
  const told: number[][] = [];
  const sink: SliderSink = { names: () => names, current: () => rig, write: (v) => (rig = v), setUnkeyed: (sliders) => told.push(sliders), rest: () => (rig = Float64Array.of(0, 0)) };
  const driver = new PlaybackDriver(clock, sink);
  return { clock, driver, told, rig: () => Array.from(rig), pose: (v: number[]) => (rig = Float64Array.from(v)) };
}

describe('PlaybackDriver', () => {
  it('puts the rig back to rest when the curves go (another take or rig), not in the old take\'s keyed pose', () => {
    const { clock, driver, told, rig, pose } = setUp();
    driver.setCurves(curvesOf([[0.1, 0], [0.8, 0.3], [0.3, 0]])); // a key opened the mouth at frame 1
    clock.seek(1);
    expect(rig()).toEqual([0.8, 0.3]);
    pose([0.8, 0.9]); // and an unkeyed blink on top
    driver.setCurves(null); // the take replaced
    expect(rig()).toEqual([0, 0]);
    expect(told.at(-1)).toEqual([]);
    clock.seek(2); // no curves: nothing written, the rig stays at rest
    expect(rig()).toEqual([0, 0]);
    driver.setCurves(curvesOf([[0.5, 0], [0.6, 0], [0.7, 0.1]])); // the new take solved: its frame shows
    expect(rig()).toEqual([0.7, 0.1]);
  });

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
  });

  it('keeps an unkeyed pose over frame steps, the other sliders following the curves, until keyed or discarded', () => {
    const { clock, driver, told, rig, pose } = setUp();
    const curves = curvesOf([[0.1, 0], [0.2, 0.4], [0.3, 0.6]]);
    driver.setCurves(curves);
    pose([0.7, 0]); // the jaw posed at frame 0, not keyed
    driver.notePose();
    expect(driver.unkeyed()).toEqual([0]);
    expect(told).toEqual([[0]]);
    clock.seek(1); // a step: the jaw keeps the pose, the blink follows the curves
    expect(rig()).toEqual([0.7, 0.4]);
    clock.seek(2);
    expect(rig()).toEqual([0.7, 0.6]);
    pose([0.7, 0.9]); // the blink too
    clock.seek(1);
    expect(rig()).toEqual([0.7, 0.9]);
    expect(driver.unkeyed()).toEqual([0, 1]);
    // Discarded: the curves again, at this frame and the next.
    driver.discardPose();
    expect(rig()).toEqual([0.2, 0.4]);
    expect(driver.unkeyed()).toEqual([]);
    expect(told[told.length - 1]).toEqual([]);
    clock.seek(2);
    expect(rig()).toEqual([0.3, 0.6]);
    // Keyed (K): the pose is the key's, the next frame shows the curves.
    pose([0.5, 0.6]);
    driver.notePose();
    driver.dropPose();
    clock.seek(1);
    expect(rig()).toEqual([0.2, 0.4]);
    expect(driver.unkeyed()).toEqual([]);
  });
});
