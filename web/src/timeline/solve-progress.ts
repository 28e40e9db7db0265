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
