// The fast method's work on a take, cut into steps small enough to report progress and honour a cancel between
// them: the causal pass in chunks (solve_range, each frame warm-started from the one before), then, with smoothing,
// the two-sided sweeps (smooth_sweep: each frame against both neighbours), alternately backward and forward, each
// sweep's chunks taken in its own direction. The CLI, the benchmark and the worker run the same steps.
//
// The sweeps are block Gauss-Seidel on the whole take's problem (fast_solver.h), over-relaxed: plain sweeps converge
// slowly on the slow, smooth modes the smoothness couples. Measured once (2026-12-17) on facecap's take with tracking
// noise of 0.5% of the face, smoothness 0.5: the causal pass lags the recorded weights by about a frame (weight MAE
// 0.139); plain sweeps reached MAE 0.133 only after 32, four over-relaxed by 1.8 reached it too (smoothing.test.ts
// prints the causal and default figures; session_test.cpp checks over-relaxation gets further than plain sweeps).
// The last sweep is plain, so every frame's energy and pose belong to its sliders.
import type { SolverSession } from './glissoir-api';

export interface FastSolveStep {
  /** solve: solve_range (warm start from the frame before); resolve: resolve_range after teach (from its own);
   * smooth: the directional model's fit and smoother over the whole take (smooth_take), between pass and sweeps. */
  kind: 'solve' | 'resolve' | 'smooth' | 'sweep';
  first: number;
  count: number;
  backward: boolean;
  /** Sweeps: each frame's move is scaled by this (1 = plain Gauss-Seidel). */
  relaxation: number;
}

export const SMOOTH_RELAXATION = 1.8;

/** Frames [first, first + count) in chunks of at most chunkFrames. */
function chunksOf(first: number, count: number, chunkFrames: number): { first: number; count: number }[] {
  const chunk = Math.max(1, Math.floor(chunkFrames));
  const chunks: { first: number; count: number }[] = [];
  for (let f = first; f < first + count; f += chunk) chunks.push({ first: f, count: Math.min(chunk, first + count - f) });
  return chunks;
}

/** smoothness: the one the session solves with (SolverSession.smoothness(), after any identity estimate). */
export function fastSolveSteps(frames: number, chunkFrames: number, smoothness: number, smoothSweeps: number): FastSolveStep[] {
  return passSteps(chunksOf(0, frames, chunkFrames), smoothness, smoothSweeps);
}

function passSteps(chunks: { first: number; count: number }[], smoothness: number, smoothSweeps: number): FastSolveStep[] {
  const steps: FastSolveStep[] = chunks.map((c) => ({ kind: 'solve', ...c, backward: false, relaxation: 1 }));
  // The directional model smooths the whole take once its pass is done (a no-op with the global model). It counts
  // no frames in the progress: a smoother over the directions costs a small fraction of a pass.
  if (smoothness > 0 && chunks.length > 0) steps.push({ kind: 'smooth', first: chunks[0].first, count: 0, backward: false, relaxation: 1 });
  const sweeps = smoothness > 0 ? smoothSweeps : 0;
  for (let sweep = 0; sweep < sweeps; sweep++) {
    const backward = sweep % 2 === 0;
    const relaxation = sweep === sweeps - 1 ? 1 : SMOOTH_RELAXATION;
    for (const c of backward ? [...chunks].reverse() : chunks) steps.push({ kind: 'sweep', ...c, backward, relaxation });
  }
  return steps;
}

/** Sweeps of a re-solve after keys taught, at most (the base solve was already smoothed). */
export const RESOLVE_SWEEPS = 2;

/** Takes from this many frames on are re-solved in two parts (resolveParts). */
export const RESOLVE_SPLIT_FRAMES = 500;

export interface FramePart {
  first: number;
  count: number;
}

/**
 * The independent parts a re-solve after keys taught works on (SolverSession.setResolvePart): two halves from
 * RESOLVE_SPLIT_FRAMES frames on, so that the worker re-solves one while its helper worker re-solves the other. The
 * rule depends on the take alone, never on the machine's cores, so the app, the CLI and the benchmark give the same
 * curves bit for bit, in parallel or not. Measured (2026-12-18, correction-modes.test.ts): the seam, where each half
 * reads its neighbour from the solve the keys teach from, changes the take's MAE by under 1e-4.
 */
export function resolveParts(frames: number): FramePart[] {
  if (frames < RESOLVE_SPLIT_FRAMES) return [{ first: 0, count: frames }];
  const half = Math.floor(frames / 2);
  return [
    { first: 0, count: half },
    { first: half, count: frames - half },
  ];
}

/**
 * The re-solve of one part after keys taught (SolverSession.teach), every frame starting from its own base solve
 * (sliders and pose). Without smoothing: one pass, each frame re-solved on its own. With smoothing the base is
 * already smooth and close: two sweeps (backward over-relaxed, then forward plain) and no causal pass. Measured
 * (2026-12-17, facecap's take as another actor with 0.5 mm noise and 5% of points missing, three keys): the full
 * recipe (causal pass + 4 sweeps) gave weight MAE 0.0661 in 0.49 s, two sweeps 0.0665 in 0.18 s, one sweep 0.0747;
 * (2026-12-18) one pass instead of the two sweeps halves the time but costs 0.002-0.011 of MAE after ten keys on
 * the noisy cases.
 */
export function resolveSteps(part: FramePart, chunkFrames: number, smoothness: number, smoothSweeps: number): FastSolveStep[] {
  const steps = passSteps(chunksOf(part.first, part.count, chunkFrames), smoothness, Math.min(RESOLVE_SWEEPS, smoothSweeps));
  const sweeps = steps.filter((s) => s.kind === 'sweep');
  return sweeps.length > 0 ? sweeps : steps.filter((s) => s.kind === 'solve').map((s) => ({ ...s, kind: 'resolve' }));
}

/** The whole re-solve after keys taught, part after part in this session (the CLI, the benchmark, the tests). */
export function resolveTake(session: SolverSession, chunkFrames: number, smoothSweeps: number): void {
  for (const part of resolveParts(session.frameCount)) {
    session.setResolvePart(part.first, part.count);
    for (const step of resolveSteps(part, chunkFrames, session.smoothness(), smoothSweeps)) runFastSolveStep(session, step);
  }
  session.setResolvePart(0, 0);
}

export function runFastSolveStep(session: SolverSession, step: FastSolveStep): void {
  if (step.kind === 'solve') session.solveRange(step.first, step.count);
  else if (step.kind === 'resolve') session.resolveRange(step.first, step.count);
  else if (step.kind === 'smooth') session.smoothTake();
  else session.smoothSweep(step.first, step.count, step.backward, step.relaxation);
}
