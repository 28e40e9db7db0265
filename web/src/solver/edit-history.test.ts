// The curves an artist gets must depend on the keys alone, never on the edits that led to them (issue 31 item 13):
// a seeded run of edits as the app sends them to its worker — keys added, re-keyed, moved, removed, each edit's
// teach-and-re-solve cancelled by the next edit more often than not, the helper re-solving the second half, a worker
// crash half-way (a new worker re-solved and given the keys in frame order, as the supervisor and the correction sync
// do) — then a fresh worker given the same keys: the same curves, bit for bit.
//
// The take is facecap's played forward, back and forward again (1,005 frames, two re-solve parts), clean: like the
// app's stretched demo take, many frames have exactly the same points, so two keys can sit on frames that look the
// same. Their activation rows are then equal, the keys' RBF system is singular, and before the fix its solution
// depended on the order the keys were set in (corrections.cpp: the soak's fresh solve differed by up to 0.55).
import { beforeAll, describe, expect, it } from 'vitest';
import { makeActorCase, type ActorCase } from './actor-cases';
import { loadFacecapCase, type FacecapCase } from './facecap-ground-truth';
import type { GlissoirApi } from './glissoir-api';
import type { CurvesPayload, SolverRequests, SolverRequestType } from './protocol';
import { MirroredHelper, type HelperTransport } from './resolve-helper';
import { SolverService, type RequestContext } from './solver-service';
import { loadGlissoirNode } from './wasm-node';
import { seededRandom } from '../rig/seeded-random';

let api: GlissoirApi;
let facecap: FacecapCase;
let take: ActorCase;

beforeAll(async () => {
  api = await loadGlissoirNode();
  facecap = await loadFacecapCase();
  const p = facecap.points.frameCount;
  const forward = Array.from({ length: p }, (_, t) => t);
  take = makeActorCase(api, facecap, { identitySeed: 1, frames: [...forward, ...[...forward].reverse(), ...forward] });
});

/** Cancelled after `yields` pauses (a newer edit arriving while the re-solve runs); never with Infinity. */
const context = (yields = Infinity): RequestContext => {
  let left = yields;
  return { onProgress: () => {}, isCancelled: () => left < 0, yieldToMessages: async () => void left-- };
};

function inThread(service: SolverService): HelperTransport {
  let queue: Promise<unknown> = Promise.resolve();
  return {
    request<T extends SolverRequestType>(type: T, payload: SolverRequests[T]['request'], _transfer: Transferable[], signal: AbortSignal) {
      const answer = queue.then(() => service.handle(type, payload, { onProgress: () => {}, isCancelled: () => signal.aborted, yieldToMessages: async () => {} }));
      queue = answer.catch(() => undefined);
      return answer;
    },
  };
}

/** A worker as the app runs it: its service, and a helper worker given every request that changes the session. */
class Worker {
  private id = 0;
  readonly service = new SolverService(api, 0);
  readonly helper = new MirroredHelper(() => inThread(new SolverService(api, 0)));
  constructor() {
    this.service.attachHelper(this.helper);
  }
  request<T extends SolverRequestType>(type: T, payload: SolverRequests[T]['request'], ctx: RequestContext = context()): Promise<SolverRequests[T]['response']> {
    this.helper.mirror(++this.id, type, structuredClone(payload));
    return this.service.handle(type, payload, ctx);
  }
}

async function openWorker(): Promise<Worker> {
  const worker = new Worker();
  const pts = take.points;
  await worker.request('openRigSpace', { space: facecap.space });
  await worker.request('loadPerformance', { pointCount: pts.names.length, frameCount: pts.frameCount, positions: pts.positions, pointZone: pts.pointZone, zoneNames: pts.zoneNames });
  await worker.request('estimateNeutral', { method: 'actor' });
  await worker.request('solve', { settings: {}, chunkFrames: 250 });
  return worker;
}


const worst = (a: Float64Array, b: Float64Array) => a.reduce((m, v, i) => Math.max(m, Math.abs(v - b[i])), 0);

describe('the curves after a history of edits', () => {
  it('are those of a fresh worker given the same keys, bit for bit (seeded edits, cancelled re-solves, a crash)', async () => {
    const n = facecap.space.sliderNames.length, p = take.points.frameCount;
    const random = seededRandom(31);
    // The keys as the app's store holds them, and the curves it shows (each edit keys the curves on screen).
    const keys = new Map<number, Float64Array>();
    let worker = await openWorker();
    let shown: CurvesPayload = await worker.request('setCorrectionOptions', { mode: 'offset', threshold: 0.5, widthFrames: 10, radiusScale: 0.5 });
    const counts = { add: 0, rekey: 0, move: 0, remove: 0, cancelled: 0, twins: 0 };
    for (let edit = 0; edit < 40; edit++) {
      const frames = [...keys.keys()];
      const r = random();
      const valuesAt = (frame: number) => {
        const values = shown.curves.slice(frame * n, frame * n + n);
        values[Math.floor(random() * n)] = Math.round(random() * 100) / 100;
        return values;
      };
      if (frames.length < 3 || r < 0.4) {
        // Often at a frame that shows the same face as a key already set (the take repeats itself).
        const twin = frames.length > 0 && random() < 0.5;
        const from = twin ? frames[Math.floor(random() * frames.length)] : Math.floor(random() * p);
        const frame = twin ? (from < 335 ? 669 - from : from < 670 ? 669 - from : from - 670) : from;
        if (twin) counts.twins++;
        if (frame < 0 || frame >= p) continue;
        const values = valuesAt(frame);
        keys.set(frame, values);
        shown = await worker.request('setCorrection', { frame, values });
        counts.add++;
      } else if (r < 0.55) {
        const frame = frames[Math.floor(random() * frames.length)];
        const values = valuesAt(frame);
        keys.set(frame, values);
        shown = await worker.request('setCorrection', { frame, values });
        counts.rekey++;
      } else if (r < 0.75) {
        const from = frames[Math.floor(random() * frames.length)];
        const to = Math.max(0, Math.min(p - 1, from + Math.round((random() - 0.5) * 200)));
        if (keys.has(to)) continue;
        const values = keys.get(from)!;
        keys.delete(from);
        keys.set(to, values);
        await worker.request('removeCorrection', { frame: from });
        shown = await worker.request('setCorrection', { frame: to, values });
        counts.move++;
      } else {
        const frame = frames[Math.floor(random() * frames.length)];
        keys.delete(frame);
        shown = await worker.request('removeCorrection', { frame });
        counts.remove++;
      }
      // The keys teach and the take is re-solved; most often the next edit cancels that after a few chunks.
      const cancelAfter = random() < 0.7 ? Math.floor(random() * 4) : Infinity;
      const taught = await worker.request('teach', { mode: 'points', chunkFrames: 250 }, context(cancelAfter));
      if (taught.cancelled) counts.cancelled++;
      else shown = taught;
      if (edit === 20) {
        // The worker crashes: a new one solves again and is given the keys in frame order, then teaches.
        worker = await openWorker();
        await worker.request('setCorrectionOptions', { mode: 'offset', threshold: 0.5, widthFrames: 10, radiusScale: 0.5 });
        for (const frame of [...keys.keys()].sort((a, b) => a - b)) shown = await worker.request('setCorrection', { frame, values: keys.get(frame)! });
        shown = await worker.request('teach', { mode: 'points', chunkFrames: 250 });
      }
    }
    const soaked = await worker.request('teach', { mode: 'points', chunkFrames: 250 });
    const fresh = await openWorker();
    await fresh.request('setCorrectionOptions', { mode: 'offset', threshold: 0.5, widthFrames: 10, radiusScale: 0.5 });
    for (const frame of [...keys.keys()].sort((a, b) => a - b)) await fresh.request('setCorrection', { frame, values: keys.get(frame)! });
    const again = await fresh.request('teach', { mode: 'points', chunkFrames: 250 });
    console.log(
      `edit history: 40 edits (${Object.entries(counts).map(([k, v]) => `${k} ${v}`).join(', ')}), ${keys.size} keys at the end; ` +
        `fresh against soaked: automatic ${worst(again.automatic, soaked.automatic).toExponential(2)}, blended ${worst(again.curves, soaked.curves).toExponential(2)}`,
    );
    expect(counts.cancelled).toBeGreaterThan(5);
    expect(counts.twins).toBeGreaterThan(2);
    expect(Array.from(again.automatic)).toEqual(Array.from(soaked.automatic));
    expect(Array.from(again.curves)).toEqual(Array.from(soaked.curves));
  }, 300_000);
});
