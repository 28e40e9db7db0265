// The worker's logic in Node: the typed protocol, a chunked solve with progress, and cancel between chunks.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadFacecapCase, type FacecapCase } from './facecap-ground-truth';
import { transferablesOf } from './protocol';
import { beginLiveSolve } from './live-solve';
import { SolverService } from './solver-service';
import { loadGlissoirNode } from './wasm-node';

let facecap: FacecapCase;
beforeAll(async () => {
  facecap = await loadFacecapCase();
});

async function openService() {
  const service = new SolverService(await loadGlissoirNode(), 0);
  const pts = facecap.points;
  await service.handle('openRigSpace', { space: facecap.space });
  await service.handle('loadPerformance', { pointCount: pts.names.length, frameCount: pts.frameCount, positions: pts.positions, pointZone: pts.pointZone, zoneNames: pts.zoneNames });
  await service.handle('estimateNeutral', { method: 'mean' });
  return service;
}

describe('SolverService', () => {
  it('solves in chunks with progress, then answers correction edits with re-blended curves', async () => {
    const service = await openService();
    const progress: number[] = [];
    const r = await service.handle('solve', { settings: {}, chunkFrames: 100 }, {
      onProgress: (done) => progress.push(done),
      isCancelled: () => false,
      yieldToMessages: async () => {},
    });
    expect(progress).toEqual([100, 200, 300, 335]);
    expect(r.cancelled).toBe(false);
    expect(r.summary.framesSolved).toBe(335);
    expect(r.curves.length).toBe(52 * 335);
    // Everything a response carries in typed arrays is transferable.
    expect(transferablesOf(r).length).toBeGreaterThanOrEqual(4);
    // The correction code warmed up after the solve left no key behind: the first blend is the solve itself.
    const none = await service.handle('setCorrectionOptions', { mode: 'offset', threshold: 0.5, widthFrames: 10, radiusScale: 0.5 });
    expect(none.corrections).toBe(0);
    expect(none.influence).toEqual([]);
    expect(Array.from(none.curves)).toEqual(Array.from(r.automatic));
    const key = new Float64Array(52).fill(0);
    const c = await service.handle('setCorrection', { frame: 10, values: key });
    expect(c.corrections).toBe(1);
    expect(Array.from(c.curves.subarray(10 * 52, 11 * 52))).toEqual(Array.from(key)); // frame-major: frame 10's sliders
    expect(c.influence.map((i) => i.frame)).toEqual([10]);
    await expect(service.handle('removeCorrection', { frame: 11 })).rejects.toThrow('corrections: no correction at frame 11');
    service.dispose();
  });

  it('with smoothing, counts the two-sided sweeps as passes over the take in its progress', async () => {
    const service = await openService();
    const progress: [number, number][] = [];
    const r = await service.handle('solve', { settings: { smooth: 0.5, smoothSweeps: 2 }, chunkFrames: 200 }, {
      onProgress: (done, total) => progress.push([done, total]),
      isCancelled: () => false,
      yieldToMessages: async () => {},
    });
    // The first pass in two chunks, the directional model's smoother (no frames counted), then a backward sweep (its
    // chunks last first) and a forward one.
    expect(progress).toEqual([200, 335, 335, 470, 670, 870, 1005].map((done) => [done, 1005]));
    expect(r.cancelled).toBe(false);
    expect(r.settings.smoothSweeps).toBe(2);
    service.dispose();
  });

  it('refines the neutral when asked: each round a new solve, closer to the recorded weights, and the neutral returned', async () => {
    const service = await openService();
    const frameMajorMae = (curves: Float64Array) => curves.reduce((sum, v, i) => sum + Math.abs(v - facecap.weights[i]), 0) / curves.length;
    const plain = await service.handle('solve', { settings: {} });
    const totals: number[] = [];
    const refined = await service.handle('solve', { settings: {}, refineNeutral: 2, chunkFrames: 400 }, {
      onProgress: (_done, total) => totals.push(total),
      isCancelled: () => false,
      yieldToMessages: async () => {},
    });
    expect(new Set(totals)).toEqual(new Set([3 * 335]));
    expect(plain.neutral).toBeUndefined();
    expect(refined.neutral!.trackNeutral).toHaveLength(3 * facecap.points.names.length);
    const [before, after] = [frameMajorMae(plain.automatic), frameMajorMae(refined.automatic)];
    console.log(`worker solve, weight MAE vs recorded: ${before.toFixed(4)}; neutral refined twice: ${after.toFixed(4)}`);
    expect(after).toBeLessThan(before);
    service.dispose();
  });

  it('stops between chunks when cancelled and says so', async () => {
    const service = await openService();
    let chunks = 0;
    const r = await service.handle('solve', { settings: {}, chunkFrames: 50 }, {
      onProgress: () => chunks++,
      isCancelled: () => chunks >= 2,
      yieldToMessages: async () => {},
    });
    expect(r.cancelled).toBe(true);
    expect(r.summary.framesSolved).toBe(100);
    service.dispose();
  });

  it('reports progress at most every interval, and always the end (each report is a frame the page draws)', async () => {
    const service = new SolverService(await loadGlissoirNode(), 1e9);
    const pts = facecap.points;
    await service.handle('openRigSpace', { space: facecap.space });
    await service.handle('loadPerformance', { pointCount: pts.names.length, frameCount: pts.frameCount, positions: pts.positions, pointZone: pts.pointZone, zoneNames: pts.zoneNames });
    await service.handle('estimateNeutral', { method: 'mean' });
    const progress: number[] = [];
    const r = await service.handle('solve', { settings: {}, chunkFrames: 100 }, { onProgress: (done) => progress.push(done), isCancelled: () => false, yieldToMessages: async () => {} });
    // Four chunks, two reports: the first chunk (the bar moves at once) and the last.
    expect(progress).toEqual([100, 335]);
    expect(r.phases?.progressReports).toBe(2);
    service.dispose();
  });

  it('refuses a solve before a rig space is open', async () => {
    const service = new SolverService(await loadGlissoirNode(), 0);
    await expect(service.handle('estimateNeutral', { method: 'mean' })).rejects.toThrow('solver: open a rig space first');
  });

  it('live: the rolling identity re-estimated on the live helper (liveEstimate), the same curves as inside the frame', async () => {
    const api = await loadGlissoirNode();
    const k = facecap.points.names.length, n = facecap.space.sliderNames.length, capture = 5;
    // Every 30th frame of the take from its open jaw (the e2e's rate, live-identity.test.ts), the capture its first 5.
    const frames = Array.from({ length: 45 }, (_, i) => (90 + i * 30) % facecap.points.frameCount);
    const at = (t: number) => facecap.points.positions.slice(frames[t] * 3 * k, (frames[t] + 1) * 3 * k);
    const captured = new Float32Array(capture * 3 * k);
    for (let t = 0; t < capture; t++) captured.set(at(t), t * 3 * k);
    const points = { pointCount: k, positions: captured, frameCount: capture, pointZone: facecap.points.pointZone, zoneNames: facecap.points.zoneNames, camera: false };
    const service = new SolverService(api, 0);
    const helper = new SolverService(api, 0);
    let estimates = 0;
    // The worker's wiring (solver.worker.ts) with the helper in this thread: its own liveBegin on a copy of the capture.
    service.attachLiveEstimator((space, p, neutral) => {
      const begun = Promise.resolve(helper.handle('liveBegin', structuredClone({ space, points: p, neutral })));
      return { estimate: (sample) => begun.then(() => helper.handle('liveEstimate', { sample })).then((r) => (estimates++, r.estimate)) };
    });
    await service.handle('liveBegin', { space: facecap.space, points, neutral: false });
    const live: number[] = [];
    let updates = 0;
    for (let t = capture; t < frames.length; t++) {
      const r = await service.handle('liveFrame', { positions: at(t) });
      live.push(...r.sliders);
      updates = r.identityUpdates;
      await new Promise((resolve) => setImmediate(resolve)); // the helper's answer comes in between frames
    }
    await service.handle('liveEnd', {});
    // Inside the frame, on a session of its own: the same curves.
    const session = api.createSession();
    const inline: number[] = [];
    try {
      beginLiveSolve(session, facecap.space, points, false, 'rolling', 'inline');
      for (let t = capture; t < frames.length; t++) inline.push(...session.streamFrame(at(t)).sliders);
    } finally {
      session.dispose();
    }
    // Requested at the stream's 10th, 20th and 40th frame with a face (the capture's 5 first), each back by the next.
    expect(estimates).toBe(3);
    expect(updates).toBe(3);
    expect(live).toHaveLength((frames.length - capture) * n);
    expect(live).toEqual(inline);
  });
});
