// What the solve panel's progress line says while the worker solves a take with the fast method.

/** The fast method's progress counts frames over every pass (the solve, then each smoothing sweep): the pass, and
 * the frames done in it. */
export function fastSolvePass(done: number, total: number, frames: number): { phase: string; done: number; total: number } {
  const passes = Math.max(1, Math.round(total / Math.max(1, frames)));
  if (passes === 1) return { phase: 'solving', done, total };
  const pass = Math.min(passes - 1, Math.floor(Math.max(0, done - 1) / frames));
  return { phase: pass === 0 ? 'solving' : `smoothing both ways (sweep ${pass} of ${passes - 1})`, done: done - pass * frames, total: frames };
}
