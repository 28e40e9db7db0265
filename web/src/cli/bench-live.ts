// The bench's live case (`glissoir bench`, `bench --live` alone; issue 29 item 6): the streaming solve's time per
// frame, 468 tracked points (bench-tracked.ts's real Face Mesh take, tiled to TRACKED_FRAMES frames) onto facecap and
// onto Rocketbox through their shipped maps, as live mode runs it (solver/live-solve.ts: the first 30 frames as the
// capture, then one frame at a time, causally, with the directional model's filter refitted every 30 frames and the
// rolling identity re-estimated on the stream's frames off the frame path, in a worker thread, as live mode's helper
// worker runs it). Per frame: the median, the 95th percentile and the worst (a refit's frame), in WASM under Node;
// the target is 2 ms. Beside it, in the same run, the re-estimates inside the frame (the method before: those frames
// wait for them), the stream with the capture's identity throughout, and the off-path stream on the path before warm
// re-solves (`beforeWarmResolve`: the inline stream with the anchored solve's robust weights from 1; inline, so that
// its sliders compare with the inline stream's frame for frame, no thread's timing between them). cpuMean: the mean CPU time a frame (on
// a loaded machine the wall time is mostly waiting).
import { beginLiveSolve, LiveStream, type LiveReestimateRecord } from '../solver/live-solve';
import { betweenFrames, NodeLiveEstimator } from '../solver/live-estimator-node';
import type { GlissoirApi } from '../solver/glissoir-api';
import { RIGS, TRACKED_FRAMES, trackedCase } from './bench-tracked';

const CAPTURE = 30;
const round = (v: number, digits = 4) => Number(v.toPrecision(digits));
const quantile = (sorted: number[], q: number) => sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];

export async function benchLive(api: GlissoirApi, options: { frames?: number; runs?: number } = {}) {
  const frames = options.frames ?? TRACKED_FRAMES;
  const runs = options.runs ?? 3;
  const out: Record<string, unknown> = {};
  for (const { rig, file, map } of RIGS) {
    const c = await trackedCase(file, map, CAPTURE + frames);
    const k = c.space.pointCount;
    type Run = { times: number[]; beginMs: number; filteredFrom: number; updates: number; updateMs: number[]; reestimates: LiveReestimateRecord[]; threadMs: number[]; sliders: Float64Array[]; cpuMs: number };
    // 'before': the inline stream on the path before warm re-solves (setWarmResolve(false)), in the same runs.
    type Mode = 'offPath' | 'inline' | 'capture' | 'before';
    const best: Partial<Record<Mode, Run>> = {};
    const capture = { pointCount: k, positions: c.points.positions.slice(0, CAPTURE * 3 * k), frameCount: CAPTURE, pointZone: c.points.pointZone, zoneNames: c.points.zoneNames };
    for (let run = 0; run < runs; run++)
      for (const mode of ['offPath', 'inline', 'capture', 'before'] as const) {
        const session = api.createSession();
        const estimator = mode === 'offPath' ? new NodeLiveEstimator(c.space, capture, false) : null;
        try {
          const t0 = performance.now();
          session.setRigSpace(c.space);
          session.setWarmResolve(mode !== 'before');
          beginLiveSolve(session, c.space, capture, false, mode === 'capture' ? 'capture' : 'rolling', mode === 'inline' || mode === 'before' ? 'inline' : 'offPath');
          const beginMs = performance.now() - t0;
          const stream = new LiveStream(session, estimator);
          const times: number[] = [];
          const updateMs: number[] = [];
          const sliders: Float64Array[] = [];
          let filteredFrom = -1, updates = 0;
          const cpu0 = process.cpuUsage();
          for (let t = 0; t < frames; t++) {
            const at = (CAPTURE + t) * 3 * k;
            const frame = c.points.positions.subarray(at, at + 3 * k);
            const s = performance.now();
            const r = stream.frame(frame);
            times.push(performance.now() - s);
            sliders.push(r.sliders.slice());
            if (r.filtered && filteredFrom < 0) filteredFrom = t;
            if (r.identityUpdates > updates) updateMs.push(times[times.length - 1]);
            updates = r.identityUpdates;
            if (estimator) await betweenFrames();
          }
          const cpu = process.cpuUsage(cpu0);
          const cpuMs = (cpu.user + cpu.system) / 1000 / frames;  // the mean CPU time a frame: the load's waits left out
          const median = (x: number[]) => [...x].sort((a, b) => a - b)[x.length >> 1];
          const was = best[mode];
          if (!was || median(times) < median(was.times)) best[mode] = { times, beginMs, filteredFrom, updates, updateMs, reestimates: stream.reestimates, threadMs: estimator?.threadMilliseconds ?? [], sliders, cpuMs };
          await stream.settled();
        } finally {
          session.dispose();
          await estimator?.dispose();
        }
      }
    const figures = (r: Run) => {
      const sorted = [...r.times].sort((a, b) => a - b);
      return { median: round(quantile(sorted, 0.5)), p95: round(quantile(sorted, 0.95)), max: round(sorted[sorted.length - 1]), mean: round(sorted.reduce((s, v) => s + v, 0) / sorted.length), cpuMean: round(r.cpuMs) };
    };
    const rolling = best.offPath!, inline = best.inline!, fixed = best.capture!;
    const before = best.before!;
    let maxSliderChange = 0;
    inline.sliders.forEach((v, t) => v.forEach((x, j) => (maxSliderChange = Math.max(maxSliderChange, Math.abs(x - before.sliders[t][j])))));
    const withRolling = figures(rolling), withInline = figures(inline), withCapture = figures(fixed);
    out[rig] = {
      sliders: c.space.sliderNames.length,
      points: k,
      msPerFrame: withRolling,
      captureMs: round(rolling.beginMs),
      // The path before warm re-solves, the inline stream: its time a frame and how far its sliders are from inline's.
      beforeWarmResolve: { msPerFrame: figures(before), maxSliderChange: Number(maxSliderChange.toPrecision(3)) },
      filteredFromFrame: rolling.filteredFrom,
      rollingIdentity: {
        // Off the frame path: each re-estimate's request frame, the frame it was applied before (null: still in
        // flight when the stream ended), the frames answered meanwhile, and its time in the thread.
        offPath: rolling.reestimates.map((r, i) => ({ requestedAt: r.requestedAt, appliedAt: r.appliedAt, framesAnsweredMeanwhile: (r.appliedAt ?? frames) - r.requestedAt - 1, threadMs: rolling.threadMs[i] === undefined ? null : round(rolling.threadMs[i], 3) })),
        costPerFrameMs: round(withRolling.mean - withCapture.mean, 3),
        inlineMsPerFrame: withInline,
        inlineReestimates: inline.updates,
        inlineReestimateFrameMs: inline.updateMs.map((v) => round(v, 3)),
        captureIdentityMsPerFrame: withCapture,
      },
    };
  }
  return {
    case: {
      frames,
      capture: CAPTURE,
      source: 'bench-tracked.ts\'s 468-point Face Mesh take, tiled; live mode\'s solve (solver/live-solve.ts), WASM under Node, best median of 3 sessions; msPerFrame: the rolling identity re-estimated off the frame path in a worker thread (frames given back to back, the thread answered between them); rollingIdentity: each re-estimate off the path, the same stream with them inside the frame (inline, the method before) and with the capture\'s identity throughout (captureIdentityMsPerFrame); beforeWarmResolve: the inline stream with the anchored solve\'s robust weights from 1; the same run',
      target: 'median <= 2 ms a frame',
    },
    ...out,
  };
}
