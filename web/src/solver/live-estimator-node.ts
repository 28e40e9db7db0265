// The live stream's identity estimator under Node (`glissoir bench --live`, the tests): a worker thread
// (live-estimator-thread.ts) with a session of its own begun on the same capture, so each re-estimate runs beside the
// stream, as the worker's live helper runs it in the app (solver.worker.ts), and no frame waits for it.
import { Worker } from 'node:worker_threads';
import type { RigSpace } from '../domain/rig-space';
import type { LiveIdentityEstimator, LiveIdentitySample, LivePoints } from './live-solve';

export class NodeLiveEstimator implements LiveIdentityEstimator {
  private readonly worker: Worker;
  private next = 1;
  private readonly waiting = new Map<number, { resolve: (estimate: Float64Array) => void; reject: (error: Error) => void }>();
  /** Each estimate's milliseconds in the thread (its own time, not the wait). */
  readonly threadMilliseconds: number[] = [];

  /** Begins the thread's session on the capture the stream began on (the same points and neutral). */
  constructor(space: RigSpace, points: LivePoints, neutral: boolean) {
    this.worker = new Worker(new URL('./live-estimator-thread.mjs', import.meta.url), { workerData: { space, points, neutral } });
    this.worker.on('message', (m: { id: number; ok: boolean; estimate?: Float64Array; milliseconds?: number; error?: string }) => {
      const w = this.waiting.get(m.id);
      this.waiting.delete(m.id);
      if (m.ok && m.estimate) {
        this.threadMilliseconds.push(m.milliseconds ?? 0);
        w?.resolve(m.estimate);
      } else w?.reject(new Error(`live estimator: ${m.error}`));
    });
    this.worker.on('error', (error) => {
      for (const w of this.waiting.values()) w.reject(error);
      this.waiting.clear();
    });
  }

  estimate(sample: LiveIdentitySample): Promise<Float64Array> {
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      this.worker.postMessage({ id, sample });
    });
  }

  dispose(): Promise<number> {
    return this.worker.terminate();
  }
}

/** Lets the estimator thread's answer in between two frames (a camera's frames come apart; a bench's back to back). */
export const betweenFrames = () => new Promise<void>((resolve) => setImmediate(resolve));
