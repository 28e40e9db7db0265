/// <reference lib="webworker" />
// The solver Web Worker: loads the WASM module once and answers typed requests (protocol.ts) through SolverService
// (worker-loop.ts). At the first key it starts a helper worker (solver-helper.worker.ts, resolve-helper.ts) that gets
// every request changing the session and re-solves half of the take after keys taught, beside this one. At the first
// live stream it starts a second one, the live helper (the same script), which runs the rolling identity's
// re-estimates on a session begun on the same capture, so no live frame waits for them (live-solve.ts LiveStream).
import createGlissoirModule from '../wasm-build/glissoir.js';
import type { RigSpace } from '../domain/rig-space';
import { GlissoirApi } from './glissoir-api';
import type { LiveIdentityEstimator, LivePoints } from './live-solve';
import { MirroredHelper, type HelperTransport } from './resolve-helper';
import { SolverClient } from './solver-client';
import { SolverService } from './solver-service';
import { runWorkerLoop } from './worker-loop';

const scope = self as unknown as DedicatedWorkerGlobalScope;

/** The helper worker, started at the first key (resolve-helper.ts); if it cannot start, the worker re-solves alone. */
function startHelper(): HelperTransport {
  try {
    const worker = new Worker(new URL('./solver-helper.worker.ts', import.meta.url), { type: 'module', name: 'glissoir-solver-helper' });
    const client = new SolverClient((message) => console.warn(`[solver] the helper stopped: ${message}`), worker);
    return { request: (type, payload, transfer, signal) => client.request(type, payload, transfer, undefined, signal) };
  } catch (error) {
    console.warn(`[solver] no helper worker: ${String(error)}`);
    return { request: () => Promise.reject(new Error('no helper worker')) };
  }
}

const helper = new MirroredHelper(startHelper);

/** The live helper, started at the first live stream and kept (its WASM loads once); apart from the resolve helper,
 * which holds the take's session. */
let liveHelper: SolverClient | null = null;
function liveEstimator(space: RigSpace, points: LivePoints, neutral: boolean): LiveIdentityEstimator | null {
  try {
    liveHelper ??= new SolverClient(
      (message) => {
        console.warn(`[solver] the live helper stopped: ${message}`);
        liveHelper = null; // the next stream starts another
      },
      new Worker(new URL('./solver-helper.worker.ts', import.meta.url), { type: 'module', name: 'glissoir-solver-live-helper' }),
    );
  } catch (error) {
    console.warn(`[solver] no live helper worker: ${String(error)}`);
    return null;
  }
  const client = liveHelper;
  // Its own copy of the capture (the stream's keeps its own); the estimates queue behind this in its loop.
  const begun = client.request('liveBegin', structuredClone({ space, points, neutral }));
  begun.catch(() => {});
  return {
    estimate: (sample) => begun.then(() => client.request('liveEstimate', { sample }, [sample.positions.buffer])).then((r) => r.estimate),
    end: () => void client.request('liveEnd', {}).catch(() => {}),
  };
}

const ready: Promise<SolverService> = createGlissoirModule({ printErr: (t) => console.warn(`[solver] ${t}`) }).then((raw) => {
  const service = new SolverService(new GlissoirApi(raw));
  service.attachHelper(helper);
  service.attachLiveEstimator(liveEstimator);
  return service;
});

runWorkerLoop(scope, ready, {
  beforeRequest: (message) => helper?.mirror(message.id, message.type, message.payload),
  onCancel: (id) => helper?.cancel(id),
});
