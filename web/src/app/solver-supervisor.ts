// Keeps the solver worker alive for the app: when the worker crashes (an uncaught error, a failed load) or its WASM
// module aborts (out of memory), the supervisor reports it, starts a new worker, and rebuilds what the worker held
// (rig space, performance, neutral, solve and correction keys — all re-sent from the stores by re-running the solve,
// which is deterministic for the same inputs). The stores are never touched by a crash: the project stays intact.
import type { SolverClient } from '../solver/solver-client';
import { appStore } from '../store/app-store';
import { timelineStore } from '../store/timeline-store';
import { startSolve } from '../timeline/solve-controller';
import { projectStore } from '../project/project-store';
import { appController } from './app-controller';

/** More crashes than this within RESTART_WINDOW_MS and the supervisor stops restarting (a crash loop). */
const MAX_RESTARTS = 3;
const RESTART_WINDOW_MS = 60_000;
/** An error from a request that means the WASM module is dead (emscripten's abort, a trap). */
const MODULE_DEAD = /Aborted\(|RuntimeError|out of memory|OOM/i;

export class SolverSupervisor {
  private started = false;
  private readonly crashes: number[] = [];
  /** Crashes seen and restarts completed, for the test hook. */
  readonly stats = { crashes: 0, restarts: 0, lastCrash: null as string | null };

  start(): void {
    if (this.started) return;
    this.started = true;
    appController.onSolverFatal = (message, client) => this.onFatal(message, client);
    // A dead WASM module answers every request with its abort: treat that as a crash too.
    this.unsubscribe = timelineStore.subscribe((state, previous) => {
      if (state.solve === previous.solve || state.solve.state !== 'error' || !appController.solver) return;
      // The echo of a crash already handled (its rejected requests) is not a new crash.
      if (this.stats.lastCrash && state.solve.message.includes(this.stats.lastCrash)) return;
      if (MODULE_DEAD.test(state.solve.message)) {
        this.onFatal(state.solve.message, appController.solver);
      }
    });
  }

  private disposing: SolverClient | null = null;
  private unsubscribe: (() => void) | null = null;

  /** Stops supervising (tests). */
  stop(): void {
    this.unsubscribe?.();
    this.unsubscribe = null;
    if (appController.onSolverFatal) appController.onSolverFatal = null;
    this.started = false;
  }

  private onFatal(message: string, client: SolverClient): void {
    if (client === this.disposing || client !== appController.solver) return; // our own dispose, or an old client
    const now = Date.now();
    this.crashes.push(now);
    while (this.crashes.length && now - this.crashes[0] > RESTART_WINDOW_MS) this.crashes.shift();
    this.stats.crashes++;
    this.stats.lastCrash = message;
    const solve = timelineStore.getState().solve;
    const wasSolving = solve.state === 'running';
    const hadSolve = wasSolving || solve.state === 'done';
    if (this.crashes.length > MAX_RESTARTS) {
      appStore.getState().setSolver({ state: 'error', message: `${message} — crashed ${this.crashes.length} times in a minute; not restarting (reload the page; your project is autosaved)` });
      return;
    }
    appStore.getState().setSolver({ state: 'error', message: `${message} — restarting the solver` });
    this.disposing = client;
    client.dispose();
    this.disposing = null;
    appController.solver = null;
    appController.startSolver();
    const fresh = appController.solver as SolverClient | null;
    if (!fresh) return;
    void fresh
      .request('hello', {})
      .then(async () => {
        this.stats.restarts++;
        projectStore.getState().setMessage({
          kind: 'error',
          text: `the solver crashed (${message}) and was restarted; your project is intact${hadSolve ? ' — re-solving to restore the solver session' : ''}`,
        });
        if (!hadSolve) return;
        // Wait for the solve status to leave "running" (the crashed request is rejected), then solve again.
        if (timelineStore.getState().solve.state === 'running') timelineStore.getState().setSolveStatus({ state: 'error', message: `solve interrupted: ${message}` });
        await startSolve();
      })
      .catch(() => undefined);
  }

  /** Test hook: makes the worker throw from a timer (a real uncaught error in the worker). */
  crashForTest(): void {
    const worker = (appController.solver as unknown as { worker?: Worker } | null)?.worker;
    worker?.postMessage({ kind: 'crash-for-test' });
  }
}

export const solverSupervisor = new SolverSupervisor();
