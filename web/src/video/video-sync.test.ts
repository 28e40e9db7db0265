import { describe, expect, it } from 'vitest';
import { driftFrames, videoFrameAt, videoTimeAt } from './video-sync';

describe('reference video sync', () => {
  const same = { takeFps: 30, videoFps: 30, offsetFrames: 0, duration: 19.69 };

  it('puts take frame N on video frame N when both run at one rate, seeking to the middle of the frame', () => {
    expect(videoTimeAt(0, same)).toBeCloseTo(0.5 / 30, 12);
    expect(videoFrameAt(100, same)).toBe(100);
    expect(videoTimeAt(100, same)).toBeCloseTo(100.5 / 30, 12);
    // Past the end, or before the start: no picture.
    expect(videoTimeAt(30 * 19.69 + 1, same)).toBeNull();
    expect(videoTimeAt(-1, same)).toBeNull();
  });

  it('maps a 60 fps take onto a 30 fps video (two take frames per video frame) and honours the offset', () => {
    const s = { takeFps: 60, videoFps: 30, offsetFrames: 12, duration: 10 };
    expect(videoTimeAt(11, s)).toBeNull();
    expect(videoFrameAt(12, s)).toBe(0);
    expect(videoFrameAt(13, s)).toBe(0);
    expect(videoFrameAt(14, s)).toBe(1);
    expect(videoFrameAt(12 + 600 - 1, s)).toBe(299);
    // The last frame stays inside the video.
    expect(videoTimeAt(12 + 599, s)!).toBeLessThan(10);
  });

  it('measures drift in video frames', () => {
    expect(driftFrames(1.1, 30, same)).toBeCloseTo(3, 9);
  });
});
