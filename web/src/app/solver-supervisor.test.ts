// The supervisor's decisions, with the worker replaced by a stand-in client (Node has no Web Worker): what it
// reports, when it restarts, when it gives up, and that an aborted WASM module counts as a crash.
import { afterEach, beforeEach, describe, expect, it } from 'vitest';
import type { SolverClient } from '../solver/solver-client';
import { projectStore } from '../project/project-store';
import { appStore } from '../store/app-store';
import { timelineStore } from '../store/timeline-store';
import { appController } from './app-controller';
import { SolverSupervisor } from './solver-supervisor';

class StandInClient {
  disposed = false;
  requests: string[] = [];
  async request(type: string): Promise<unknown> {
    this.requests.push(type);
    return { version: 'test', build: 'stand-in' };
  }
  dispose(): void {
    this.disposed = true;
  }
}

const clients: StandInClient[] = [];
const flush = () => new Promise((resolve) => setTimeout(resolve, 0));

describe('solver supervisor', () => {
  let supervisor: SolverSupervisor;
  beforeEach(() => {
    clients.length = 0;
    // startSolver makes a new client, as the real one does (without a Worker).
    appController.startSolver = function startSolver(this: typeof appController) {
      if (this.solver) return;
      const client = new StandInClient();
      clients.push(client);
      this.solver = client as unknown as SolverClient;
    };
    appController.solver = null;
    appController.startSolver();
    supervisor = new SolverSupervisor();
    supervisor.start();
    timelineStore.getState().setSolveStatus({ state: 'idle' });
  });
  afterEach(() => supervisor.stop());

  it('reports a crash, disposes the dead client, starts a new one and says the project is intact', async () => {
    const first = clients[0];
    appController.onSolverFatal!('solver worker error: Uncaught RangeError: boom', first as unknown as SolverClient);
    expect(appStore.getState().solver).toEqual({ state: 'error', message: 'solver worker error: Uncaught RangeError: boom — restarting the solver' });
    expect(first.disposed).toBe(true);
    expect(clients).toHaveLength(2);
    expect(appController.solver).toBe(clients[1]);
    await flush();
    expect(clients[1].requests).toContain('hello');
    expect(supervisor.stats).toMatchObject({ crashes: 1, restarts: 1 });
    expect(projectStore.getState().message?.text).toBe('the solver crashed (solver worker error: Uncaught RangeError: boom) and was restarted; your project is intact');
  });

  it('ignores the fatal of a client it is disposing or has replaced', () => {
    const first = clients[0];
    appController.onSolverFatal!('boom', first as unknown as SolverClient);
    appController.onSolverFatal!('solver stopped', first as unknown as SolverClient);
    expect(supervisor.stats.crashes).toBe(1);
    expect(clients).toHaveLength(2);
  });

  it('treats an aborted WASM module (out of memory) as a crash, but not the echo of one already handled', () => {
    timelineStore.getState().setSolveStatus({ state: 'error', message: 'Aborted(OOM). Build with -sASSERTIONS for more info.' });
    expect(supervisor.stats.crashes).toBe(1);
    expect(clients).toHaveLength(2);
    timelineStore.getState().setSolveStatus({ state: 'error', message: 'solve failed: Aborted(OOM). Build with -sASSERTIONS for more info.' });
    expect(supervisor.stats.crashes).toBe(1);
    timelineStore.getState().setSolveStatus({ state: 'error', message: 'bind at least 3 tracked points' });
    expect(supervisor.stats.crashes).toBe(1);
  });

  it('stops restarting after more than three crashes in a minute', () => {
    for (let i = 0; i < 4; i++) appController.onSolverFatal!(`crash ${i}`, appController.solver!);
    expect(supervisor.stats.crashes).toBe(4);
    expect(clients).toHaveLength(4); // the first, and three restarts
    expect(appStore.getState().solver).toMatchObject({ state: 'error' });
    expect((appStore.getState().solver as { message: string }).message).toMatch(/crash 3 — crashed 4 times in a minute; not restarting/);
  });
});
