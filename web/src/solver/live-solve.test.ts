// The streaming solve (issue 29, core/temporal.h T10-T11) on facecap's take as another actor, with tracking noise
// and missing points, the actor's neutral held for a second before the take (the "Capture neutral" frames): each
// frame solved as it arrives, causally, against the recorded weights and the offline solve of the same take.
import { beforeAll, describe, expect, it } from 'vitest';
import { makeActorCase } from './actor-cases';
import { loadFacecapCase, type FacecapCase } from './facecap-ground-truth';
import type { GlissoirApi } from './glissoir-api';
import { beginLiveSolve, liveFrame } from './live-solve';
import { solveTake } from './solve-take';
import { loadGlissoirNode } from './wasm-node';

const LEAD = 30;

describe('the live solve', () => {
  let api: GlissoirApi;
  let facecap: FacecapCase;
  beforeAll(async () => {
    api = await loadGlissoirNode();
    facecap = await loadFacecapCase();
  });

  function stream(positions: Float32Array, k: number, frames: number, capture: Float32Array, neutral = true) {
    const session = api.createSession();
    try {
      const begin = beginLiveSolve(session, facecap.space, { pointCount: k, positions: capture, frameCount: LEAD, pointZone: new Int32Array(k), zoneNames: ['face'], camera: false }, neutral, 'rolling', 'inline');
      const n = facecap.space.sliderNames.length;
      const curves = new Float64Array(frames * n);
      const filtered: boolean[] = [];
      const t0 = performance.now();
      for (let t = 0; t < frames; t++) {
        const r = liveFrame(session, positions.subarray(t * 3 * k, (t + 1) * 3 * k));
        curves.set(r.sliders, t * n);
        filtered.push(r.filtered);
      }
      return { begin, curves, filtered, msPerFrame: (performance.now() - t0) / frames };
    } finally {
      session.dispose();
    }
  }

  it('follows the recorded weights causally, near the offline solve, with the directional filter once fitted', () => {
    const c = makeActorCase(api, facecap, { identitySeed: 3, noise: 0.0035, missing: 0.03, leadingNeutral: LEAD, seed: 5 });
    const k = c.points.names.length;
    const n = facecap.space.sliderNames.length;
    const p = c.points.frameCount - LEAD;
    const capture = c.points.positions.slice(0, LEAD * 3 * k);
    const take = c.points.positions.slice(LEAD * 3 * k);
    const live = stream(take, k, p, capture);
    const truth = c.weights.slice(LEAD * n);
    const mae = (frameMajor: Float64Array) => {
      let sum = 0;
      for (let i = 0; i < p * n; i++) sum += Math.abs(frameMajor[i] - truth[i]);
      return sum / (p * n);
    };
    // The offline default on the same frames, the capture marked neutral ("Neutral here").
    const offline = solveTake(api, facecap.space, c.points, { neutral: 'actor', settings: { neutralFrames: [0, LEAD - 1] } });
    const offlineFrameMajor = new Float64Array(p * n);
    for (let t = 0; t < p; t++) for (let j = 0; j < n; j++) offlineFrameMajor[t * n + j] = offline.curves[j * c.points.frameCount + LEAD + t];
    const liveMae = mae(live.curves);
    const offlineMae = mae(offlineFrameMajor);
    const firstFiltered = live.filtered.indexOf(true);
    console.log(
      `live solve, facecap as another actor (${p} frames, 0.5 mm noise, 3% missing): weight MAE live ${liveMae.toFixed(4)}, offline ${offlineMae.toFixed(4)}; ` +
        `filtered from frame ${firstFiltered}; ${live.msPerFrame.toFixed(2)} ms a frame (Node WASM); identity ${live.begin.identity?.mode}, smoothness ${live.begin.smoothness.toFixed(3)}, robust scale ${live.begin.robustScale.toExponential(2)}`,
    );
    expect(live.begin.identity?.mode).toBeDefined();
    expect(live.begin.robustScale).toBeGreaterThan(0); // the robust points are on, as offline
    expect(firstFiltered).toBeGreaterThan(0);
    expect(firstFiltered).toBeLessThanOrEqual(31); // the first fit after 30 measured frames (kStreamMinFrames)
    expect(live.filtered.slice(firstFiltered).every(Boolean)).toBe(true);
    // Measured (2026-12-23): live 0.0858 against offline 0.0620 (the smoother and its sweeps see both sides).
    expect(liveMae).toBeLessThan(0.1);
    expect(liveMae).toBeLessThan(1.5 * offlineMae);
  });

  it('is causal: a frame’s sliders do not depend on the frames after it', () => {
    const c = makeActorCase(api, facecap, { identitySeed: 3, noise: 0.0035, leadingNeutral: LEAD, seed: 5 });
    const k = c.points.names.length;
    const capture = c.points.positions.slice(0, LEAD * 3 * k);
    const take = c.points.positions.slice(LEAD * 3 * k, (LEAD + 120) * 3 * k);
    const changed = take.slice();
    // From frame 80 on, another performance (the take's beginning again).
    for (let t = 80; t < 120; t++) changed.set(take.subarray((t - 80) * 3 * k, (t - 79) * 3 * k), t * 3 * k);
    const n = facecap.space.sliderNames.length;
    // With the captured neutral, and with the rolling identity (re-estimated on the frames so far only; here inside
    // the frame, the same identity as off the frame path handed back at once: live-identity.test.ts).
    for (const neutral of [true, false]) {
      const a = stream(take, k, 120, capture, neutral);
      const b = stream(changed, k, 120, capture, neutral);
      expect(Array.from(a.curves.subarray(0, 80 * n))).toEqual(Array.from(b.curves.subarray(0, 80 * n)));
      let differs = 0;
      for (let i = 80 * n; i < 120 * n; i++) differs = Math.max(differs, Math.abs(a.curves[i] - b.curves[i]));
      expect(differs).toBeGreaterThan(0.01);
    }
  });

  it('refuses a capture too short for the identity, naming it', () => {
    const session = api.createSession();
    try {
      session.setRigSpace(facecap.space);
      const k = facecap.space.pointCount;
      expect(() => beginLiveSolve(session, facecap.space, { pointCount: k, positions: facecap.points.positions.slice(0, 3 * 3 * k), frameCount: 3, pointZone: new Int32Array(k), zoneNames: ['face'], camera: false }, true)).toThrow(
        /the capture has 3 frame\(s\) with a face; it needs at least 5/,
      );
    } finally {
      session.dispose();
    }
  });
});
