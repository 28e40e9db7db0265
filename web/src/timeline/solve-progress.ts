// What the solve panel's progress line says while the worker solves a take with the fast method.

/**
 * The fast method's progress counts frames over every pass (the solve, then each smoothing sweep) and over each
 * round of neutral refinement (`rounds`: each round solves the take again): the pass, and the frames done in it.
 */
export function fastSolvePass(done: number, total: number, frames: number, rounds = 0): { phase: string; done: number; total: number } {
  const passes = Math.max(1, Math.round(total / Math.max(1, frames) / (rounds + 1)));
  if (passes === 1 && rounds === 0) return { phase: 'solving', done, total };
  const pass = Math.min(passes * (rounds + 1) - 1, Math.floor(Math.max(0, done - 1) / frames));
  const round = Math.floor(pass / passes);
  const within = pass % passes;
  const what = within === 0 ? 'solving' : `smoothing both ways (sweep ${within} of ${passes - 1})`;
  return { phase: rounds > 0 ? `${round === 0 ? 'first solve' : `neutral refined ${round} of ${rounds}`}: ${what}` : what, done: done - pass * frames, total: frames };
}

/**
 * The reference method (Algorithms 1-2) solves every frame of the take together and counts iterations, not frames:
 * the line says so, with the take's frame count, rather than "10 / 2000 frames · 0 frames/s" on a 3,000-frame take
 * (issue 31 item 10). It stops when it converges, usually well before the most it may take.
 */
export function referenceSolvePass(frames: number): string {
  return `reference solve, all ${frames.toLocaleString('en-US')} frames together`;
}

export interface RunningProgress {
  phase: string;
  done: number;
  total: number;
  /** Frames per second, or iterations per second with unit 'iterations'. */
  framesPerSecond: number;
  unit?: 'frames' | 'iterations';
}

/** The solve panel's progress line under the bar. */
export function progressLine(p: RunningProgress): string {
  if (p.unit === 'iterations') {
    const rate = p.framesPerSecond > 0 ? ` · ${p.framesPerSecond.toFixed(p.framesPerSecond < 10 ? 1 : 0)} iterations/s` : '';
    return `${p.phase}: iteration ${p.done} (at most ${p.total})${rate}`;
  }
  const rate = p.framesPerSecond > 0 ? ` · ${p.framesPerSecond.toFixed(0)} frames/s` : '';
  return `${p.phase}: ${p.done} / ${p.total} frames${rate}`;
}
