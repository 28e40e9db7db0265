// The bench's live case (`glissoir bench`, `bench --live` alone; issue 29 item 6): the streaming solve's time per
// frame, 468 tracked points (bench-tracked.ts's real Face Mesh take, tiled to TRACKED_FRAMES frames) onto facecap and
// onto Rocketbox through their shipped maps, as live mode runs it (solver/live-solve.ts: the first 30 frames as the
// capture, then one frame at a time, causally, with the directional model's filter refitted every 30 frames and the
// rolling identity re-estimated on the stream's frames). Per frame: the median, the 95th percentile and the worst (a
// refit's or a re-estimate's frame), in WASM under Node; the target is 2 ms. Beside it, in the same run, the stream
// with the capture's identity throughout: the difference of the means is the rolling identity's cost a frame; and the
// rolling stream on the path before warm re-solves (`beforeWarmResolve`: the anchored solve's robust weights from 1).
// cpuMean: the mean CPU time a frame (on a loaded machine the wall time is mostly waiting).
import { beginLiveSolve, liveFrame, type LiveIdentity } from '../solver/live-solve';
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
    type Run = { times: number[]; beginMs: number; filteredFrom: number; updates: number; updateMs: number[]; sliders: Float64Array[]; cpuMs: number };
    // 'before': the rolling identity on the path before warm re-solves (setWarmResolve(false): the anchored solve
    // after the frame alone starts its robust weights at 1), in the same runs.
    const best: Partial<Record<LiveIdentity | 'before', Run>> = {};
    for (let run = 0; run < runs; run++)
      for (const variant of ['rolling', 'capture', 'before'] as const) {
        const identity: LiveIdentity = variant === 'capture' ? 'capture' : 'rolling';
        const session = api.createSession();
        try {
          const t0 = performance.now();
          session.setRigSpace(c.space);
          session.setWarmResolve(variant !== 'before');
          beginLiveSolve(session, c.space, { pointCount: k, positions: c.points.positions.slice(0, CAPTURE * 3 * k), frameCount: CAPTURE, pointZone: c.points.pointZone, zoneNames: c.points.zoneNames }, false, identity);
          const beginMs = performance.now() - t0;
          const times: number[] = [];
          const updateMs: number[] = [];
          const sliders: Float64Array[] = [];
          let filteredFrom = -1, updates = 0;
          const cpu0 = process.cpuUsage();
          for (let t = 0; t < frames; t++) {
            const at = (CAPTURE + t) * 3 * k;
            const frame = c.points.positions.subarray(at, at + 3 * k);
            const s = performance.now();
            const r = liveFrame(session, frame);
            times.push(performance.now() - s);
            sliders.push(r.sliders.slice());
            if (r.filtered && filteredFrom < 0) filteredFrom = t;
            if (r.identityUpdates > updates) updateMs.push(times[times.length - 1]);
            updates = r.identityUpdates;
          }
          const cpu = process.cpuUsage(cpu0);
          const cpuMs = (cpu.user + cpu.system) / 1000 / frames;  // the mean CPU time a frame: the load's waits left out
          const median = (x: number[]) => [...x].sort((a, b) => a - b)[x.length >> 1];
          const was = best[variant];
          if (!was || median(times) < median(was.times)) best[variant] = { times, beginMs, filteredFrom, updates, updateMs, sliders, cpuMs };
        } finally {
          session.dispose();
        }
      }
    const figures = (r: Run) => {
      const sorted = [...r.times].sort((a, b) => a - b);
      return { median: round(quantile(sorted, 0.5)), p95: round(quantile(sorted, 0.95)), max: round(sorted[sorted.length - 1]), mean: round(sorted.reduce((s, v) => s + v, 0) / sorted.length), cpuMean: round(r.cpuMs) };
    };
    const rolling = best.rolling!, fixed = best.capture!, before = best.before!;
    let maxSliderChange = 0;
    rolling.sliders.forEach((v, t) => v.forEach((x, j) => (maxSliderChange = Math.max(maxSliderChange, Math.abs(x - before.sliders[t][j])))));
    const withRolling = figures(rolling), withCapture = figures(fixed);
    out[rig] = {
      sliders: c.space.sliderNames.length,
      points: k,
      msPerFrame: withRolling,
      captureMs: round(rolling.beginMs),
      // The path before warm re-solves, the same stream: its time a frame and how far its sliders are from these.
      beforeWarmResolve: { msPerFrame: figures(before), maxSliderChange: Number(maxSliderChange.toPrecision(3)) },
      filteredFromFrame: rolling.filteredFrom,
      rollingIdentity: {
        reestimates: rolling.updates,
        reestimateMs: rolling.updateMs.map((v) => round(v, 3)),
        costPerFrameMs: round(withRolling.mean - withCapture.mean, 3),
        captureIdentityMsPerFrame: withCapture,
      },
    };
  }
  return {
    case: {
      frames,
      capture: CAPTURE,
      source: 'bench-tracked.ts\'s 468-point Face Mesh take, tiled; live mode\'s solve (solver/live-solve.ts), WASM under Node, best median of 3 sessions; rollingIdentity: its re-estimates, each one\'s frame, and the mean cost a frame against the capture\'s identity throughout (captureIdentityMsPerFrame, the same run)',
      target: 'median <= 2 ms a frame',
    },
    ...out,
  };
}
