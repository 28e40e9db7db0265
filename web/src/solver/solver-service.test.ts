// The worker's logic in Node: the typed protocol, a chunked solve with progress, and cancel between chunks.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadFacecapCase, type FacecapCase } from './facecap-ground-truth';
import { transferablesOf } from './protocol';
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
});
