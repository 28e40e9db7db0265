import { describe, expect, it } from 'vitest';
import { expandKeys, reduceCurve, reduceKeys, unionKeyFrames } from './key-reduction';
import { facecapTakeCurves } from './test-fixtures';

describe('key reduction', () => {
  it('keeps two keys for a straight line and every corner of a zig-zag', () => {
    expect([...reduceCurve([0, 1, 2, 3, 4, 5], 0).frames]).toEqual([0, 5]);
    expect([...reduceCurve([0, 1, 0, 1, 0], 0.1).frames]).toEqual([0, 1, 2, 3, 4]);
    expect([...reduceCurve([0, 1, 0, 1, 0], 1).frames]).toEqual([0, 4]);
    expect([...reduceCurve([7], 0.1).frames]).toEqual([0]);
  });

  it('stays within the tolerance on facecap’s take and reports keys per frame', () => {
    const curves = facecapTakeCurves();
    const loose = reduceKeys(curves, 0.02);
    const tight = reduceKeys(curves, 0.002);
    expect(loose.maxError).toBeLessThanOrEqual(0.02 + 1e-12);
    expect(tight.maxError).toBeLessThanOrEqual(0.002 + 1e-12);
    expect(loose.keysPerFrame).toBeLessThan(tight.keysPerFrame);
    expect(loose.keysPerFrame).toBeLessThan(0.35);
    expect(loose.maxErrorAt).not.toBeNull();
    // Tolerance 0 is lossless.
    expect(reduceKeys(curves, 0).maxError).toBeLessThan(1e-12);
    // Every slider keeps its first and last frame.
    for (const k of loose.keys) expect([k.frames[0], k.frames[k.frames.length - 1]]).toEqual([0, 334]);
    const union = unionKeyFrames(loose.keys);
    expect(union[0]).toBe(0);
    expect(expandKeys(loose.keys[24], 335).length).toBe(335);
  });

  it('rejects a negative tolerance', () => {
    expect(() => reduceCurve([0, 1], -1)).toThrow(/tolerance/);
  });
});
