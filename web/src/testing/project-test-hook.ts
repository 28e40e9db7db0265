// window.__glissoir.project: the project file, autosave, app-wide history and solver supervisor, for e2e tests.
import { skipMemoryCheckForTest, startSolve } from '../timeline/solve-controller';
import { projectController } from '../app/project-controller';
import { solverSupervisor } from '../app/solver-supervisor';
import { appController } from '../app/app-controller';
import type { SolverClient } from '../solver/solver-client';
import { historyStore } from '../project/edit-history';
import { projectStore } from '../project/project-store';
import type { Performance } from '../domain/performance';
import { currentPerformance, performanceStore } from '../store/performance-store';

/**
 * The performance on screen stretched to `frames` frames by playing it forwards and backwards (no jumps), as a long
 * take (e2e: the 100,000-frame take). Same points, so the same map binds it. Returns the time to build it and the
 * time the app took to take it in (the store's subscribers: point cloud, neutral, timeline), in ms.
 */
function loadStretchedTake(frames: number): { buildMs: number; loadMs: number } {
  const started = performance.now();
  const p = currentPerformance(performanceStore.getState());
  if (!p) throw new Error('no performance to stretch');
  const stride = p.pointNames.length * 3;
  const positions = new Float32Array(frames * stride);
  const period = 2 * (p.frameCount - 1);
  for (let t = 0; t < frames; t++) {
    const k = t % period;
    const src = k < p.frameCount ? k : period - k;
    positions.set(p.positions.subarray(src * stride, (src + 1) * stride), t * stride);
  }
  const long: Performance = {
    ...p,
    source: p.source.replace(/(\.[^.]+)?$/, `-${frames}$1`),
    frameCount: frames,
    positions,
    frameNumbers: Int32Array.from({ length: frames }, (_, t) => t + 1),
    times: Float64Array.from({ length: frames }, (_, t) => t / p.fps),
  };
  const built = performance.now();
  performanceStore.getState().setStatus({ state: 'loaded', performance: long });
  return { buildMs: built - started, loadMs: performance.now() - built };
}

export function projectTestApi() {
  return {
    /** The project as a .glissoir.json text (what Save writes). */
    text: () => projectController.projectText(),
    open: (text: string, fileName: string) => projectController.openProjectText(text, fileName),
    /** Resolves when the start-up restore of the last session is over. */
    ready: () => projectController.ready,
    /** Writes the pending autosave now (instead of after its debounce). */
    flushAutosave: () => projectController.autosave(),
    autosave: () => projectStore.getState().autosave,
    message: () => projectStore.getState().message,
    undoLabels: () => historyStore.getState().past.map((e) => e.label),
    redoLabels: () => historyStore.getState().future.map((e) => e.label),
    undo: () => projectController.step('undo'),
    redo: () => projectController.step('redo'),
    crashSolver: () => solverSupervisor.crashForTest(),
    /** Sends a take past the memory estimate anyway (solve-controller.ts), to run the worker out of memory for real. */
    skipMemoryCheck: (skip: boolean) => skipMemoryCheckForTest(skip),
    /** Starts a solve as the Solve button does (past the memory check, whose refusal disables the button). */
    solveNow: () => void startSolve(),
    /** The solver worker's helper (resolve-helper.ts): started, used, still busy with a solve; `enabled` switches its use. */
    solverHelper: (enabled?: boolean) => (appController.solver as SolverClient | null)?.request('helperStatus', enabled === undefined ? {} : { enabled }) ?? null,
    supervisor: () => ({ ...solverSupervisor.stats }),
    loadStretchedTake,
    /** Chromium's JS heap in use (bytes), or null elsewhere. */
    heapBytes: () => (performance as unknown as { memory?: { usedJSHeapSize: number } }).memory?.usedJSHeapSize ?? null,
  };
}
