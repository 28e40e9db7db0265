// The live identity estimator's worker thread under Node (live-estimator-node.ts): loads the WASM solver, begins a
// session of its own on the stream's capture (beginLiveSolve, as the stream's session was), then answers each
// re-estimate request with that session's estimate (core/session.h stream_estimate_identity).
import { parentPort, workerData } from 'node:worker_threads';
import type { RigSpace } from '../domain/rig-space';
import { beginLiveSolve, type LiveIdentitySample, type LivePoints } from './live-solve';
import { loadGlissoirNode } from './wasm-node';

const port = parentPort!;
const { space, points, neutral } = workerData as { space: RigSpace; points: LivePoints; neutral: boolean };

const ready = loadGlissoirNode().then((api) => {
  const session = api.createSession();
  beginLiveSolve(session, space, points, neutral);
  return session;
});
ready.catch(() => {});

port.on('message', async ({ id, sample }: { id: number; sample: LiveIdentitySample }) => {
  try {
    const session = await ready;
    const since = performance.now();
    const estimate = session.streamEstimateIdentity(sample);
    port.postMessage({ id, ok: true, estimate, milliseconds: performance.now() - since }, [estimate.buffer as ArrayBuffer]);
  } catch (error) {
    port.postMessage({ id, ok: false, error: error instanceof Error ? error.message : String(error) });
  }
});
