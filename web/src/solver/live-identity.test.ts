// The live solve's rolling identity (core/session.h stream_begin, docs/tracking.md "Live"), with known truth:
// facecap's recorded take as another actor (actor-cases.ts: an identity field, 0.5 mm of tracking noise, 3% of the
// points missing), streamed frame by frame through live mode's path (live-solve.ts: the capture, then liveFrame),
// the capture being the take's first frames, whatever the face did there (the live mode's "first frames" identity:
// no neutral was captured). Against the truth: the weight MAE and jawOpen's mean and correlation, live with the
// rolling identity, live with the capture's identity throughout (what live mode did before), and the offline solve
// of the same frames (the app's default, no neutral marked), printed side by side.
import { beforeAll, describe, expect, it } from 'vitest';
import { makeActorCase, type ActorCase } from './actor-cases';
import { loadFacecapCase, type FacecapCase } from './facecap-ground-truth';
import type { GlissoirApi } from './glissoir-api';
import { beginLiveSolve, liveFrame, type LiveIdentity } from './live-solve';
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

  /** The case's frames after the capture streamed one at a time: frame-major curves, and the ms per frame. */
  function stream(c: ActorCase, capture: number, identity: LiveIdentity) {
    const k = c.points.names.length, n = facecap.space.sliderNames.length;
    const p = c.points.frameCount;
    const session = api.createSession();
    try {
      beginLiveSolve(session, facecap.space, { pointCount: k, positions: c.points.positions.slice(0, capture * 3 * k), frameCount: capture, pointZone: c.points.pointZone, zoneNames: c.points.zoneNames, camera: false }, false, identity);
      const curves = new Float64Array(p * n);
      const times: number[] = [];
      let updates = 0;
      for (let t = capture; t < p; t++) {
        const s = performance.now();
        const r = liveFrame(session, c.points.positions.subarray(t * 3 * k, (t + 1) * 3 * k));
        times.push(performance.now() - s);
        curves.set(r.sliders, t * n);
        updates = r.identityUpdates;
      }
      times.sort((x, y) => x - y);
      return { curves, updates, medianMs: times[times.length >> 1], meanMs: times.reduce((s, v) => s + v, 0) / times.length, maxMs: times[times.length - 1] };
    } finally {
      session.dispose();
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
    { name: 'every 30th frame looped, a 5-frame capture', start: 90, step: 30, count: 60, capture: 5 },
    // A laptop's: every frame, once round the take from frame 300, a second's capture.
    { name: 'every frame, a 30-frame capture', start: 300, step: 1, count: 335, capture: 30 },
  ];
  for (const { name, start, step, count, capture } of cases)
    it(`follows the truth as the offline solve does (${name})`, () => {
      const p0 = facecap.points.frameCount;
      const frames = Array.from({ length: count }, (_, i) => (start + i * step) % p0);
      const c = makeActorCase(api, facecap, { identitySeed: 3, noise: 0.0035, missing: 0.03, frames, seed: 5 });
      const p = c.points.frameCount;
      const rolling = stream(c, capture, 'rolling');
      const first = stream(c, capture, 'capture');
      const off = offline(c);
      const truthJaw = score(c.weights, c.weights, capture, p).jawMean;
      const s = { rolling: score(rolling.curves, c.weights, capture, p), capture: score(first.curves, c.weights, capture, p), offline: score(off, c.weights, capture, p) };
      const f = (x: Scores) => `MAE ${x.mae.toFixed(4)}, jawOpen mean ${x.jawMean.toFixed(3)} r ${x.jawR.toFixed(2)}, eyeBlink_L r ${x.blinkR.toFixed(2)}`;
      console.log(
        `live identity, facecap as another actor, ${name} (${p - capture} frames streamed; truth jawOpen mean ${truthJaw.toFixed(3)}):\n` +
          `  rolling: ${f(s.rolling)} (${rolling.updates} re-estimates; ms a frame median ${rolling.medianMs.toFixed(2)}, mean ${rolling.meanMs.toFixed(2)}, worst ${rolling.maxMs.toFixed(0)})\n` +
          `  capture: ${f(s.capture)} (ms a frame median ${first.medianMs.toFixed(2)}, mean ${first.meanMs.toFixed(2)}, worst ${first.maxMs.toFixed(0)})\n` +
          `  offline: ${f(s.offline)}`,
      );
      expect(rolling.updates).toBeGreaterThan(0);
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
    const run = (identity: LiveIdentity) => {
      const session = api.createSession();
      try {
        beginLiveSolve(session, facecap.space, { pointCount: k, positions: c.points.positions.slice(0, lead * 3 * k), frameCount: lead, pointZone: c.points.pointZone, zoneNames: c.points.zoneNames, camera: false }, true, identity);
        const out: number[] = [];
        let updates = 0;
        for (let t = lead; t < c.points.frameCount; t++) {
          const r = liveFrame(session, c.points.positions.subarray(t * 3 * k, (t + 1) * 3 * k));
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
});
