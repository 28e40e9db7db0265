import { describe, expect, it } from 'vitest';
import { readShared } from '../performance/test-data';
import { importOptionsFromFlags, joinAxisArguments } from '../performance/import-args';
import { performanceReport } from './performance-command';

describe('glissoir performance', () => {
  it('reports Facial-Sing.c3d with per-point dropout, trimmed and converted', () => {
    const r = performanceReport(readShared('mocap/Facial-Sing.c3d'), 'Facial-Sing.c3d', {
      up: '+z',
      forward: '-y',
      trim: '101:400',
    });
    expect(r).toMatchObject({ format: 'c3d', frames: 300, firstFrame: 101, lastFrame: 400, fps: 100, points: 38 });
    expect(r.axes).toEqual({ up: '+z', forward: '-y', from: 'option' });
    expect(r.units).toEqual({ source: 'mm', from: 'file', metresPerUnit: 0.001 });
    expect(r.dropout.perPoint).toHaveLength(38);
    expect(r.dropout.missingSamples).toBe(r.dropout.perPoint.reduce((s, p) => s + p.missing, 0));
  });

  it('fills gaps when asked, and counts what it filled', () => {
    const r = performanceReport(readShared('mocap/Facial-Sing.c3d'), 'Facial-Sing.c3d', { 'fill-gaps': 'linear' });
    expect(r.gapFill.filledSamples).toBeGreaterThan(0);
    const before = performanceReport(readShared('mocap/Facial-Sing.c3d'), 'Facial-Sing.c3d', {});
    expect(r.dropout.missingSamples).toBe(before.dropout.missingSamples - r.gapFill.filledSamples);
  });

  it('suggests the axes a file leaves open, as the flags to give (what the app asks, with the same guess)', () => {
    const open = performanceReport(readShared('mocap/Facial-Sing.c3d'), 'Facial-Sing.c3d', {});
    expect(open.suggested?.flags).toBe('--up +z --forward -y');
    expect(open.suggested?.why).toContain('mirror-symmetric');
    const given = performanceReport(readShared('mocap/Facial-Sing.c3d'), 'Facial-Sing.c3d', { up: '+z', forward: '-y' });
    expect(given.suggested).toBeUndefined();
  });

  it('names the flag when a value is wrong', () => {
    expect(() => importOptionsFromFlags({ units: 'inch' })).toThrow('--units "inch": expected mm, cm, m');
    expect(() => importOptionsFromFlags({ fps: '0' })).toThrow('--fps "0": expected a positive number');
    expect(() => importOptionsFromFlags({ up: 'w' })).toThrow('--up "w": expected one of +x, -x, +y, -y, +z, -z');
    expect(() => importOptionsFromFlags({ trim: '9:3' })).toThrow('trim "9:3": the last frame 3 is before the first frame 9');
    expect(() => importOptionsFromFlags({ format: 'fbx' })).toThrow(/^--format "fbx": expected one of generic-csv, csv/);
    expect(importOptionsFromFlags({ up: 'Z', forward: '-y', format: 'openface' })).toEqual({
      up: '+z',
      forward: '-y',
      format: 'openface-csv',
    });
    expect(joinAxisArguments(['--up', '+z', '--forward', '-y', '--fps', '30'])).toEqual(['--up', '+z', '--forward=-y', '--fps', '30']);
  });
});
