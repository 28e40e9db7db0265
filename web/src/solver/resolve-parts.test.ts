// The re-solve after keys taught, in parts (fast-solve-steps.ts resolveParts; core/session.h set_resolve_part): the
// worker re-solves the first half of the take while its helper (resolve-helper.ts) re-solves the second. Measured
// where the truth is known (facecap's take as another actor, with tracking noise, played forward, back and forward
// again: 1,005 frames): the curves with the helper are those without it, bit for bit; the seam between the halves
// costs nothing measurable against a re-solve in one piece; a helper that is behind or taught from another solve is
// not used, and the answer is the same.
import { beforeAll, describe, expect, it } from 'vitest';
import { makeActorCase, type ActorCase } from './actor-cases';
import { loadFacecapCase, weightMae, type FacecapCase } from './facecap-ground-truth';
import { resolveParts, resolveSteps, runFastSolveStep } from './fast-solve-steps';
import type { GlissoirApi } from './glissoir-api';
import type { SolverRequests, SolverRequestType } from './protocol';
import { HELPER_MAX_FRAMES, MirroredHelper, type HelperTransport } from './resolve-helper';
import { SolverService, type RequestContext } from './solver-service';
import { loadGlissoirNode } from './wasm-node';

let api: GlissoirApi;
let facecap: FacecapCase;
let take: ActorCase;

beforeAll(async () => {
  api = await loadGlissoirNode();
  facecap = await loadFacecapCase();
  const p = facecap.points.frameCount;
  const forward = Array.from({ length: p }, (_, t) => t);
  take = makeActorCase(api, facecap, { identitySeed: 2, noise: 0.0035, missing: 0.05, frames: [...forward, ...[...forward].reverse(), ...forward] });
});

const context = (isCancelled: () => boolean = () => false): RequestContext => ({ onProgress: () => {}, isCancelled, yieldToMessages: async () => {} });

/** A service in this thread answering one request at a time, in order, as a worker's loop does. */
function queuedTransport(service: SolverService): HelperTransport & { hold(): () => void } {
  let queue: Promise<unknown> = Promise.resolve();
  return {
    request<T extends SolverRequestType>(type: T, payload: SolverRequests[T]['request'], _transfer: Transferable[], signal: AbortSignal) {
      const answer = queue.then(() => service.handle(type, payload, context(() => signal.aborted)));
      queue = answer.catch(() => undefined);
      return answer;
    },
    /** Holds the queue until the returned function is called (a helper still busy with an earlier request). */
    hold() {
      let release!: () => void;
      const gate = new Promise<void>((resolve) => (release = resolve));
      queue = queue.then(() => gate);
      return release;
    },
  };
}

/** The worker's side: each request mirrored to the helper (when there is one), then handled. */
class Worker {
  private id = 0;
  constructor(readonly service: SolverService, readonly helper: MirroredHelper | null) {
    service.attachHelper(helper);
  }
  request<T extends SolverRequestType>(type: T, payload: SolverRequests[T]['request']): Promise<SolverRequests[T]['response']> {
    this.helper?.mirror(++this.id, type, payload);
    return this.service.handle(type, payload, context());
  }
}

async function openWorker(withHelper: boolean): Promise<{ worker: Worker; transport: ReturnType<typeof queuedTransport> | null }> {
  const transport = withHelper ? queuedTransport(new SolverService(api)) : null;
  const worker = new Worker(new SolverService(api), transport ? new MirroredHelper(() => transport) : null);
  const pts = take.points;
  await worker.request('openRigSpace', { space: facecap.space });
  await worker.request('loadPerformance', { pointCount: pts.names.length, frameCount: pts.frameCount, positions: pts.positions, pointZone: pts.pointZone, zoneNames: pts.zoneNames });
  await worker.request('estimateNeutral', { method: 'actor' });
  await worker.request('solve', { settings: {}, chunkFrames: 250 });
  return { worker, transport };
}

const keyAt = (t: number) => take.weights.slice(t * facecap.space.sliderNames.length, (t + 1) * facecap.space.sliderNames.length);

describe('the re-solve after keys taught, in two parts', () => {
  it('gives the same curves bit for bit with the helper as without it, over keys set, moved and removed', async () => {
    const p = take.points.frameCount;
    expect(resolveParts(p)).toEqual([{ first: 0, count: 502 }, { first: 502, count: 503 }]);
    const parallel = await openWorker(true);
    const alone = await openWorker(false);
    const edits: [string, (w: Worker) => Promise<unknown>][] = [
      ['key at 200', (w) => w.request('setCorrection', { frame: 200, values: keyAt(200) })],
      ['key at 800', (w) => w.request('setCorrection', { frame: 800, values: keyAt(800) })],
      ['key at 200 changed', (w) => w.request('setCorrection', { frame: 200, values: keyAt(201) })],
      ['key at 800 removed', (w) => w.request('removeCorrection', { frame: 800 })],
    ];
    // The helper starts at the first key and is given the rig, the take, the neutral and the solve first.
    expect(parallel.worker.helper!.started).toBe(false);
    for (const [name, edit] of edits) {
      await edit(parallel.worker);
      await edit(alone.worker);
      expect(parallel.worker.helper!.started).toBe(true);
      // Caught up: everything sent before has been answered (the worker would not ask it while it solves).
      await parallel.transport!.request('hello', {}, [], new AbortController().signal);
      const a = await parallel.worker.request('teach', { mode: 'points' });
      const b = await alone.worker.request('teach', { mode: 'points' });
      expect(a.helperUsed, name).toBe(true);
      expect(b.helperUsed, name).toBe(false);
      expect(Array.from(a.automatic), name).toEqual(Array.from(b.automatic));
      expect(Array.from(a.head), name).toEqual(Array.from(b.head));
      expect(Array.from(a.residuals), name).toEqual(Array.from(b.residuals));
      expect(a.summary, name).toEqual(b.summary);
    }
  });

  it('is not asked while a solve keeps it behind, nor trusted when it taught from other keys: the answer stays the same', async () => {
    const alone = await openWorker(false);
    await alone.worker.request('setCorrection', { frame: 300, values: keyAt(300) });
    const expected = await alone.worker.request('teach', { mode: 'points' });
    // Behind: a long request (here a new neutral estimate) still waiting on the helper.
    const late = await openWorker(true);
    await late.worker.request('setCorrection', { frame: 300, values: keyAt(300) });
    await late.transport!.request('hello', {}, [], new AbortController().signal);
    const release = late.transport!.hold();
    late.worker.helper!.mirror(10_000, 'estimateNeutral', { method: 'actor' });
    expect(late.worker.helper!.behind).toBe(true);
    const behind = await late.worker.request('teach', { mode: 'points' });
    release();
    expect(behind.helperUsed).toBe(false);
    expect(Array.from(behind.automatic)).toEqual(Array.from(expected.automatic));
    // The worker keys frame 300; its helper got another key instead (as if it had missed an edit): it is not
    // trusted, and the worker alone gives the expected take.
    const distrustedWith = async (sequence: number, key: { frame: number; values: Float64Array }) => {
      const opened = await openWorker(true);
      await opened.worker.request('setCorrection', { frame: 300, values: keyAt(300) });
      opened.worker.helper!.mirror(sequence, 'setCorrection', key);
      await opened.transport!.request('hello', {}, [], new AbortController().signal);
      const taught = await opened.worker.request('teach', { mode: 'points' });
      expect(taught.helperUsed).toBe(false);
      expect(Array.from(taught.automatic)).toEqual(Array.from(expected.automatic));
    };
    await distrustedWith(10_001, { frame: 900, values: keyAt(900) });  // a key at another frame
    await distrustedWith(10_002, { frame: 300, values: keyAt(900) });  // the same count of keys, other values
  });

  it('starts at the first key with what the worker did since the rig; a take longer than HELPER_MAX_FRAMES is not given to it', async () => {
    const sent: string[] = [];
    const helper = new MirroredHelper(() => ({ request: (type) => (sent.push(type), Promise.resolve(undefined as never)) }));
    const take = (frameCount: number) => ({ pointCount: 1, frameCount, positions: new Float32Array(3), pointZone: new Int32Array(1), zoneNames: ['all'] });
    helper.mirror(1, 'openRigSpace', { space: facecap.space });
    helper.mirror(2, 'loadPerformance', take(100));
    helper.mirror(3, 'openRigSpace', { space: facecap.space });
    helper.mirror(4, 'loadPerformance', take(200));
    helper.mirror(5, 'estimateNeutral', { method: 'actor' });
    helper.mirror(6, 'solve', { settings: {} });
    expect(sent).toEqual([]);
    expect(helper.behind).toBe(true);
    helper.mirror(7, 'setCorrection', { frame: 3, values: new Float64Array(52) });
    expect(helper.started).toBe(true);
    expect(sent).toEqual(['openRigSpace', 'loadPerformance', 'estimateNeutral', 'solve', 'setCorrection']);
    sent.length = 0;
    helper.mirror(8, 'loadPerformance', take(HELPER_MAX_FRAMES + 1));
    helper.mirror(9, 'estimateNeutral', { method: 'actor' });
    helper.mirror(10, 'openRigSpace', { space: facecap.space });
    helper.mirror(11, 'solve', { settings: {} });
    await Promise.resolve();
    expect(helper.teachPart({ mode: 'points', part: { first: 0, count: 1 }, chunkFrames: 250 })).toBeNull();
    helper.mirror(12, 'loadPerformance', take(HELPER_MAX_FRAMES));
    helper.mirror(13, 'estimateNeutral', { method: 'actor' });
    expect(sent).toEqual(['openRigSpace', 'loadPerformance', 'estimateNeutral']);
  });

  it('costs nothing measurable at the seam against a re-solve in one piece (figures printed)', async () => {
    const n = facecap.space.sliderNames.length, p = take.points.frameCount;
    const { worker } = await openWorker(false);
    const base = await worker.request('teach', { mode: 'points' });
    const maeOf = (frameMajor: Float64Array) => {
      const sliderMajor = new Float64Array(n * p);
      for (let t = 0; t < p; t++) for (let j = 0; j < n; j++) sliderMajor[j * p + t] = frameMajor[t * n + j];
      return weightMae(sliderMajor, take.weights, n, p);
    };
    const keys = [200, 700, 950];
    const rows: string[] = [];
    for (const frame of keys) {
      await worker.request('setCorrection', { frame, values: keyAt(frame) });
      const parts = await worker.request('teach', { mode: 'points' });
      // The same teach, re-solved in one piece with no part set (what the worker did before parts).
      const session = (worker.service as unknown as { session: import('./glissoir-api').SolverSession }).session;
      session.teach('points');
      for (const step of resolveSteps({ first: 0, count: p }, 250, session.smoothness(), 4)) runFastSolveStep(session, step);
      const whole = session.curves('frame-major');
      const a = maeOf(parts.automatic), b = maeOf(whole);
      rows.push(`${keys.indexOf(frame) + 1} key(s): MAE in two parts ${a.toFixed(5)}, in one piece ${b.toFixed(5)}`);
      expect(Math.abs(a - b)).toBeLessThan(2e-4);
    }
    console.log(`re-solve after keys taught (1,005 frames, before any key MAE ${maeOf(base.automatic).toFixed(5)}): ${rows.join('; ')}`);
  });
});
