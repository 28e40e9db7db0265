import { describe, expect, it } from 'vitest';
import { fastSolvePass, progressLine, referenceSolvePass } from './solve-progress';

describe('fast solve progress', () => {
  it('shows the plain solve as frames of the take', () => {
    expect(fastSolvePass(250, 335, 335)).toEqual({ phase: 'solving', done: 250, total: 335 });
  });

  it('splits the passes of a smoothed solve: the causal pass, then each sweep, as frames of the take', () => {
    // 335 frames, 2 sweeps: the worker counts 1,005 frame solves.
    expect(fastSolvePass(335, 1005, 335)).toEqual({ phase: 'solving', done: 335, total: 335 });
    expect(fastSolvePass(470, 1005, 335)).toEqual({ phase: 'smoothing both ways (sweep 1 of 2)', done: 135, total: 335 });
    expect(fastSolvePass(1005, 1005, 335)).toEqual({ phase: 'smoothing both ways (sweep 2 of 2)', done: 335, total: 335 });
  });

  it('names the round of neutral refinement, each a new solve of the take', () => {
    // 100 frames, no smoothing, 2 rounds: 300 frame solves.
    expect(fastSolvePass(100, 300, 100, 2)).toEqual({ phase: 'first solve: solving', done: 100, total: 100 });
    expect(fastSolvePass(250, 300, 100, 2)).toEqual({ phase: 'neutral refined 2 of 2: solving', done: 50, total: 100 });
    // With 1 sweep: 100 frames x 2 passes x 2 solves.
    expect(fastSolvePass(350, 400, 100, 1)).toEqual({ phase: 'neutral refined 1 of 1: smoothing both ways (sweep 1 of 1)', done: 50, total: 100 });
  });
});

describe('the reference solve\'s progress', () => {
  it('counts iterations over the whole take, not frames', () => {
    const line = progressLine({ phase: referenceSolvePass(3000), done: 10, total: 2000, framesPerSecond: 2.5, unit: 'iterations' });
    expect(line).toBe('reference solve, all 3,000 frames together: iteration 10 (at most 2000) · 2.5 iterations/s');
    expect(line).not.toMatch(/frames\/s|\/ 2000 frames/);
  });
  it('leaves out a rate it has not measured yet', () => {
    expect(progressLine({ phase: 'solving', done: 0, total: 100, framesPerSecond: 0 })).toBe('solving: 0 / 100 frames');
    expect(progressLine({ phase: 'solving', done: 50, total: 100, framesPerSecond: 812.4 })).toBe('solving: 50 / 100 frames · 812 frames/s');
  });
});
