// A `glissoir batch` worker thread: loads the WASM solver once (as `glissoir solve` does, wasm-node.ts), then
// solves the jobs the main thread posts one at a time with solveJob, the code path of `glissoir solve`, and
// answers each with the summary or the error's message. A failing take never ends the worker.
import { parentPort } from 'node:worker_threads';
import { loadGlissoirNode } from '../solver/wasm-node';
import { solveJob } from './solve-job';
import type { WorkerReply, WorkerRequest } from './batch-protocol';

const port = parentPort!;
const api = loadGlissoirNode();
// A module that cannot load fails each job with its message (awaited below), not the thread with an unhandled rejection.
api.catch(() => {});

port.on('message', async ({ id, job }: WorkerRequest) => {
  let reply: WorkerReply;
  try {
    const summary = await solveJob(await api, job);
    reply = { id, ok: true, summary };
  } catch (error) {
    reply = { id, ok: false, error: error instanceof Error ? error.message : String(error) };
  }
  port.postMessage(reply);
});
port.postMessage({ ready: true });
