import { describe, expect, it } from 'vitest';
import { formatFps, formatLiveLinkTimecode, formatTimecode, parseFrameEntry, timecodeAt } from './timecode';

describe('timecode', () => {
  it('labels frames at the take rate', () => {
    expect(formatTimecode(0, 30)).toBe('00:00:00:00');
    expect(formatTimecode(29, 30)).toBe('00:00:00:29');
    expect(formatTimecode(30, 30)).toBe('00:00:01:00');
    expect(formatTimecode(334, 30)).toBe('00:00:11:04');
    expect(formatTimecode(2999, 100)).toBe('00:00:29:99');
    expect(formatTimecode(60 * 24 + 3, 24)).toBe('00:01:00:03');
    expect(formatTimecode(3600 * 30 + 1, 30)).toBe('01:00:00:01');
  });

  it('carries a take start time', () => {
    // facecap's first key is at 0.0475 s, 1.425 frames at 30 fps
    expect(formatTimecode(0, 30, 0.0475)).toBe('00:00:00:01');
  });

  it('gives Live Link Face its sub-frame thousandths', () => {
    expect(formatLiveLinkTimecode(0, 60)).toBe('00:00:00:00.000');
    expect(formatLiveLinkTimecode(1.5 / 60, 60)).toBe('00:00:00:01.500');
    expect(formatLiveLinkTimecode(61 / 30, 30)).toBe('00:00:02:01.000');
    expect(timecodeAt(10 / 30, 30).frames).toBe(10);
  });

  it('rejects a bad rate or negative time', () => {
    expect(() => formatTimecode(0, 0)).toThrow(/frame rate/);
    expect(() => timecodeAt(-1, 30)).toThrow(/≥ 0/);
  });
});

describe('frame rates and typed frames', () => {
  it('writes a rate with at most three decimals', () => {
    expect(formatFps(23.976024)).toBe('23.976');
    expect(formatFps(30)).toBe('30');
    expect(formatFps(29.97002997)).toBe('29.97');
  });
  it('reads a typed frame number, rounded and kept inside the take', () => {
    expect(parseFrameEntry('40', 100)).toBe(40);
    expect(parseFrameEntry(' 12.6 ', 100)).toBe(13);
    expect(parseFrameEntry('250', 100)).toBe(99);
    expect(parseFrameEntry('-3', 100)).toBe(0);
    expect(parseFrameEntry('', 100)).toBeNull();
    expect(parseFrameEntry('abc', 100)).toBeNull();
  });
});
