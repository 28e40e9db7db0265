import { describe, expect, it } from 'vitest';
import { importPerformance } from '../performance/import-performance';
import { mergeCorrections, takeHash } from './merge-corrections';

const key = (frame: number, ...values: number[]) => ({ frame, values: Float64Array.from(values) });

describe('merging a partner’s corrections', () => {
  it('adds their new frames, keeps equal ones, and lets their key win a conflict, mapping sliders by name', () => {
    const ours = { sliderNames: ['a', 'b'], keys: [key(5, 0.1, 0.2), key(10, 0.3, 0.4), key(20, 0.5, 0.6)] };
    // Their slider order differs: values are taken by name.
    const theirs = { sliderNames: ['b', 'a'], keys: [key(10, 0.4, 0.3), key(20, 0.9, 0.5), key(30, 0.7, 0.8)] };
    const m = mergeCorrections(ours, theirs, 'partner.glissoir.zip');
    expect(m.added).toEqual([30]);
    expect(m.same).toEqual([10]);
    expect(m.conflicts).toEqual([20]);
    expect(m.keys.map((k) => [k.frame, ...k.values])).toEqual([
      [5, 0.1, 0.2],
      [10, 0.3, 0.4],
      [20, 0.5, 0.9],
      [30, 0.8, 0.7],
    ]);
  });

  it('refuses keys for other sliders, naming the file', () => {
    expect(() => mergeCorrections({ sliderNames: ['a', 'b'], keys: [] }, { sliderNames: ['a', 'c'], keys: [] }, 'p.zip')).toThrow(
      'p.zip: its curves have other sliders than the project here (no "b") ("c" not here): its keys are for another rig',
    );
  });

  it('tells takes apart by content: one sample changed is another take', async () => {
    const text = 'frame,p_x,p_y,p_z,q_x,q_y,q_z\n0,0,0,0,1,1,1\n1,0,0.1,0,1,1,1\n';
    const a = importPerformance(text, 't.csv', { fps: 30 });
    const b = importPerformance(text.replace('0,0.1,0', '0,0.2,0'), 't.csv', { fps: 30 });
    expect(await takeHash(a)).toBe(await takeHash(importPerformance(text, 'other-name.csv', { fps: 30 })));
    expect(await takeHash(a)).not.toBe(await takeHash(b));
  });
});
