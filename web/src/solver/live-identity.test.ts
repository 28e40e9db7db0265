// The live solve's rolling identity (core/session.h stream_begin, docs/tracking.md "Live"), with known truth:
// facecap's recorded take as another actor (actor-cases.ts: an identity field, 0.5 mm of tracking noise, 3% of the
// points missing), streamed frame by frame through live mode's path (live-solve.ts: the capture, then LiveStream),
// the capture being the take's first frames, whatever the face did there (the live mode's "first frames" identity:
// no neutral was captured). Against the truth: the weight MAE and jawOpen's mean and correlation, live with the
// rolling identity, live with the capture's identity throughout (what live mode did before), and the offline solve
// of the same frames (the app's default, no neutral marked), printed side by side. The re-estimates run off the
// frame path (live-solve.ts LiveStream): the same identity as estimated inside the frame (the method before), to the
// last digit when handed back at once, and within the tolerance below when it comes back from a worker thread some
// frames later; and the stream keeps answering frames while one is in flight.
import { beforeAll, describe, expect, it } from 'vitest';
import { makeActorCase, type ActorCase } from './actor-cases';
import { loadFacecapCase, type FacecapCase } from './facecap-ground-truth';
import type { GlissoirApi, SolverSession } from './glissoir-api';
import { beginLiveSolve, LiveStream, sameThreadEstimator, type LiveIdentityEstimator, type LiveIdentitySample, type LivePoints } from './live-solve';
import { betweenFrames, NodeLiveEstimator } from './live-estimator-node';
import { solveTake } from './solve-take';
import { correlation } from '../tracking/truth-score';
import { loadGlissoirNode } from './wasm-node';

interface Scores {
  mae: number;
  jawMean: number;
  jawR: number;
  blinkR: number;
}

describe('the live solve’s rolling identity', () => {
  let api: GlissoirApi;
  let facecap: FacecapCase;
  beforeAll(async () => {
    api = await loadGlissoirNode();
    facecap = await loadFacecapCase();
  });

  /** Frames [from, to) of a frame-major P x N array scored against the truth (same frames). */
  function score(curves: Float64Array, truth: Float64Array, from: number, to: number): Scores {
    const n = facecap.space.sliderNames.length;
    const jaw = facecap.space.sliderNames.indexOf('jawOpen');
    const blink = facecap.space.sliderNames.indexOf('eyeBlink_L');
    let sum = 0;
    const a: number[] = [], b: number[] = [], c: number[] = [], d: number[] = [];
    for (let t = from; t < to; t++) {
      for (let j = 0; j < n; j++) sum += Math.abs(curves[t * n + j] - truth[t * n + j]);
      a.push(curves[t * n + jaw]);
      b.push(truth[t * n + jaw]);
      c.push(curves[t * n + blink]);
      d.push(truth[t * n + blink]);
    }
    return { mae: sum / ((to - from) * n), jawMean: a.reduce((s, v) => s + v, 0) / a.length, jawR: correlation(a, b), blinkR: correlation(c, d) };
  }

  /** An estimator whose answers are held until the stream has answered `lag` more frames (released by the loop): a
   * re-estimate coming back as it would from the live helper at a given frame rate. */
  class LaggedEstimator implements LiveIdentityEstimator {
    private readonly gates: (() => void)[] = [];
    constructor(private readonly inner: LiveIdentityEstimator) {}
    estimate(sample: LiveIdentitySample): Promise<Float64Array> {
      let open!: () => void;
      const gate = new Promise<void>((resolve) => (open = resolve));
      this.gates.push(open);
      return Promise.all([this.inner.estimate(sample), gate]).then(([e]) => e);
    }
    release(): void {
      this.gates.shift()?.();
    }
  }

  type Mode = 'thread' | 'same' | 'inline' | 'capture';
  /**
   * The case's frames after the capture streamed one at a time: frame-major curves, and the ms per frame. thread: the
   * re-estimates in a worker thread (the live helper's way), each applied `lag` frames after its request (the loop
   * waits for it then: a state, not a time); same: estimated on a second session here and applied at the next frame;
   * inline: inside the frame that requests it (the method before); capture: the capture's identity throughout.
   */
  async function stream(c: ActorCase, capture: number, mode: Mode, lag = 0) {
    const k = c.points.names.length, n = facecap.space.sliderNames.length;
    const p = c.points.frameCount;
    const points: LivePoints = { pointCount: k, positions: c.points.positions.slice(0, capture * 3 * k), frameCount: capture, pointZone: c.points.pointZone, zoneNames: c.points.zoneNames, camera: false };
    const session = api.createSession();
    let helper: SolverSession | null = null;
    const thread = mode === 'thread' ? new NodeLiveEstimator(facecap.space, points, false) : null;
    try {
      beginLiveSolve(session, facecap.space, points, false, mode === 'capture' ? 'capture' : 'rolling', mode === 'inline' ? 'inline' : 'offPath');
      let estimator: LiveIdentityEstimator | null = null;
      if (mode === 'same') {
        helper = api.createSession();
        beginLiveSolve(helper, facecap.space, points, false);
        estimator = sameThreadEstimator(helper);
      }
      const lagged = thread ? new LaggedEstimator(thread) : null;
      const live = new LiveStream(session, lagged ?? estimator);
      const curves = new Float64Array(p * n);
      const times: number[] = [];
      let updates = 0;
      for (let t = capture; t < p; t++) {
        const s = performance.now();
        const r = live.frame(c.points.positions.subarray(t * 3 * k, (t + 1) * 3 * k));
        times.push(performance.now() - s);
        curves.set(r.sliders, t * n);
        updates = r.identityUpdates;
        const last = live.reestimates[live.reestimates.length - 1];
        if (lagged && last && last.appliedAt === null && t - capture - last.requestedAt >= lag) {
          lagged.release();
          await live.settled();
        }
        if (mode === 'same') await live.settled();
      }
      times.sort((x, y) => x - y);
      return { curves, updates, reestimates: live.reestimates, medianMs: times[times.length >> 1], meanMs: times.reduce((s, v) => s + v, 0) / times.length, maxMs: times[times.length - 1] };
    } finally {
      session.dispose();
      helper?.dispose();
      await thread?.dispose();
    }
  }

  function offline(c: ActorCase): Float64Array {
    const n = facecap.space.sliderNames.length, p = c.points.frameCount;
    const solved = solveTake(api, facecap.space, c.points, { neutral: 'actor', settings: {} });
    const out = new Float64Array(p * n);
    for (let t = 0; t < p; t++) for (let j = 0; j < n; j++) out[t * n + j] = solved.curves[j * p + t];
    return out;
  }

  // Live mode starts wherever the actor's face is: here the capture lands on the take's open jaw (frames 90-130 and
  // 300-335 open it to 0.8-1.0, the take's mean is 0.34), the case where the capture's identity absorbs the jaw.
  const cases = [
    // The e2e's: the fake camera loops the clip and this machine tracks about one frame a second of it, so the stream
    // is every 30th frame of the 30 fps take, looped (60 frames) from frame 90, the capture its first 5.
    // A re-estimate comes back from the live helper about 3 frames later at this rate (2-3 s on this loaded machine).
    { name: 'every 30th frame looped, a 5-frame capture', start: 90, step: 30, count: 60, capture: 5, lag: 3 },
    // A laptop's: every frame, once round the take from frame 300, a second's capture; a re-estimate back a third of
    // a second (10 frames) later (47-104 ms inside a frame in Node on an idle machine, 0.3-1.2 s in the thread on
    // this loaded one).
    { name: 'every frame, a 30-frame capture', start: 300, step: 1, count: 335, capture: 30, lag: 10 },
  ];
  for (const { name, start, step, count, capture, lag } of cases)
    it(`follows the truth as the offline solve does, re-estimating off the frame path (${name})`, async () => {
      const p0 = facecap.points.frameCount;
      const frames = Array.from({ length: count }, (_, i) => (start + i * step) % p0);
      const c = makeActorCase(api, facecap, { identitySeed: 3, noise: 0.0035, missing: 0.03, frames, seed: 5 });
      const p = c.points.frameCount;
      const rolling = await stream(c, capture, 'thread', lag);
      const same = await stream(c, capture, 'same');
      const inline = await stream(c, capture, 'inline');
      const first = await stream(c, capture, 'capture');
      const off = offline(c);
      const truthJaw = score(c.weights, c.weights, capture, p).jawMean;
      const s = { rolling: score(rolling.curves, c.weights, capture, p), inline: score(inline.curves, c.weights, capture, p), capture: score(first.curves, c.weights, capture, p), offline: score(off, c.weights, capture, p) };
      const f = (x: Scores) => `MAE ${x.mae.toFixed(4)}, jawOpen mean ${x.jawMean.toFixed(3)} r ${x.jawR.toFixed(2)}, eyeBlink_L r ${x.blinkR.toFixed(2)}`;
      const ms = (x: { medianMs: number; meanMs: number; maxMs: number }) => `ms a frame median ${x.medianMs.toFixed(2)}, mean ${x.meanMs.toFixed(2)}, worst ${x.maxMs.toFixed(1)}`;
      console.log(
        `live identity, facecap as another actor, ${name} (${p - capture} frames streamed; truth jawOpen mean ${truthJaw.toFixed(3)}):\n` +
          `  rolling, off the frame path (worker thread, back ${lag} frames later): ${f(s.rolling)} (${rolling.updates} re-estimates; ${ms(rolling)})\n` +
          `  rolling, inside the frame (before): ${f(s.inline)} (${inline.updates} re-estimates; ${ms(inline)})\n` +
          `  capture: ${f(s.capture)} (${ms(first)})\n` +
          `  offline: ${f(s.offline)}`,
      );
      // The same identity: handed back at once, the curves are the inline estimate's to the last digit.
      expect(same.updates).toBe(inline.updates);
      expect(Array.from(same.curves)).toEqual(Array.from(inline.curves));
      expect(rolling.updates).toBeGreaterThan(0);
      // Back some frames later: the frames meanwhile keep the identity before it, the MAE within 0.01 of the inline
      // estimate's (measured 2026-12-24: 0.0886 / 0.0885 at 3 frames, every 30th frame; every frame 0.0953 / 0.0903
      // at 10 frames, 0.1056 at 30).
      expect(Math.abs(s.rolling.mae - s.inline.mae)).toBeLessThan(0.01);
      // Near the offline solve of the same frames, where the capture's identity is not: measured (2026-12-24) every
      // frame from the open jaw: MAE rolling 0.090, capture 0.211, offline 0.075; jawOpen mean 0.240 / 0.014 / truth
      // 0.294. Every 30th frame: 0.089 / 0.088 / 0.083, jawOpen 0.326 / 0.307 / 0.344 (5 frames hold a closed jaw).
      expect(s.rolling.mae).toBeLessThan(1.3 * s.offline.mae);
      expect(Math.abs(s.rolling.jawMean - truthJaw)).toBeLessThan(0.1);
      expect(s.rolling.jawR).toBeGreaterThan(0.9);
    });

  it('keeps a captured neutral: no re-estimate, the same curves as with the capture’s identity', () => {
    const lead = 30;
    const c = makeActorCase(api, facecap, { identitySeed: 3, noise: 0.0035, missing: 0.03, leadingNeutral: lead, frames: Array.from({ length: 120 }, (_, i) => i), seed: 5 });
    const k = c.points.names.length;
    const run = (identity: 'rolling' | 'capture') => {
      const session = api.createSession();
      try {
        beginLiveSolve(session, facecap.space, { pointCount: k, positions: c.points.positions.slice(0, lead * 3 * k), frameCount: lead, pointZone: c.points.pointZone, zoneNames: c.points.zoneNames, camera: false }, true, identity);
        const out: number[] = [];
        let updates = 0;
        const live = new LiveStream(session, null);
        for (let t = lead; t < c.points.frameCount; t++) {
          const r = live.frame(c.points.positions.subarray(t * 3 * k, (t + 1) * 3 * k));
          expect(r.identityRequested).toBe(false);
          out.push(...r.sliders);
          updates = r.identityUpdates;
        }
        return { out, updates };
      } finally {
        session.dispose();
      }
    };
    const rolling = run('rolling');
    expect(rolling.updates).toBe(0);
    expect(rolling.out).toEqual(run('capture').out);
  });

  it('answers frames while a re-estimate is in flight in its worker thread: no frame waits for it', async () => {
    // The e2e's rate case, looped for as long as it takes: after each request the stream goes on answering frames
    // (the thread answers between them) until the estimate is back; the frames answered meanwhile are counted. An
    // estimate made inside a frame (or on this thread) would give none.
    const p0 = facecap.points.frameCount;
    const c = makeActorCase(api, facecap, { identitySeed: 3, noise: 0.0035, missing: 0.03, frames: Array.from({ length: 60 }, (_, i) => (90 + i * 30) % p0), seed: 5 });
    const k = c.points.names.length, capture = 5;
    const points: LivePoints = { pointCount: k, positions: c.points.positions.slice(0, capture * 3 * k), frameCount: capture, pointZone: c.points.pointZone, zoneNames: c.points.zoneNames, camera: false };
    const session = api.createSession();
    const thread = new NodeLiveEstimator(facecap.space, points, false);
    try {
      beginLiveSolve(session, facecap.space, points, false);
      const live = new LiveStream(session, thread);
      const times: number[] = [];
      let answered = 0;
      // Until three re-estimates came back (requested at the stream's 10th, 20th and 40th frames with a face).
      while (live.reestimates.filter((r) => r.appliedAt !== null).length < 3 && answered < 200_000) {
        const t = capture + (answered % (c.points.frameCount - capture));
        const s = performance.now();
        const r = live.frame(c.points.positions.subarray(t * 3 * k, (t + 1) * 3 * k));
        times.push(performance.now() - s);
        answered++;
        // A re-estimate is applied at a frame of its own, never inside the frame that requests it.
        if (r.identityRequested) expect(r.identityUpdates).toBe(live.reestimates.filter((x) => x.appliedAt !== null).length);
        await betweenFrames();
      }
      expect(live.reestimates.filter((r) => r.appliedAt !== null).length).toBe(3);
      const meanwhile = live.reestimates.slice(0, 3).map((r) => r.appliedAt! - r.requestedAt - 1);
      times.sort((x, y) => x - y);
      console.log(
        `live identity off the frame path: ${answered} frames answered; re-estimates requested at frames ${live.reestimates.map((r) => r.requestedAt).join(', ')}, ` +
          `${thread.threadMilliseconds.map((v) => v.toFixed(0)).join(' / ')} ms each in the thread, ${meanwhile.join(' / ')} frames answered meanwhile; ` +
          `ms a frame median ${times[times.length >> 1].toFixed(2)}, worst ${times[times.length - 1].toFixed(1)}`,
      );
      for (const m of meanwhile) expect(m).toBeGreaterThan(0);
    } finally {
      session.dispose();
      await thread.dispose();
    }
  });
});
