// The bench's live case (`glissoir bench`, `bench --live` alone; issue 29 item 6): the streaming solve's time per
// frame, 468 tracked points (bench-tracked.ts's real Face Mesh take, tiled to TRACKED_FRAMES frames) onto facecap and
// onto Rocketbox through their shipped maps, as live mode runs it (solver/live-solve.ts: the first 30 frames as the
// capture, then one frame at a time, causally, with the directional model's filter refitted every 30 frames). Per
// frame: the median, the 95th percentile and the worst (a refit's frame), in WASM under Node; the target is 2 ms.
import { beginLiveSolve, liveFrame } from '../solver/live-solve';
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
    let best: { times: number[]; beginMs: number; filteredFrom: number } | null = null;
    for (let run = 0; run < runs; run++) {
      const session = api.createSession();
      try {
        const t0 = performance.now();
        session.setRigSpace(c.space);
        beginLiveSolve(session, c.space, { pointCount: k, positions: c.points.positions.slice(0, CAPTURE * 3 * k), frameCount: CAPTURE, pointZone: c.points.pointZone, zoneNames: c.points.zoneNames }, false);
        const beginMs = performance.now() - t0;
        const times: number[] = [];
        let filteredFrom = -1;
        for (let t = 0; t < frames; t++) {
          const at = (CAPTURE + t) * 3 * k;
          const frame = c.points.positions.subarray(at, at + 3 * k);
          const s = performance.now();
          const r = liveFrame(session, frame);
          times.push(performance.now() - s);
          if (r.filtered && filteredFrom < 0) filteredFrom = t;
        }
        const median = [...times].sort((a, b) => a - b)[times.length >> 1];
        if (!best || median < [...best.times].sort((a, b) => a - b)[best.times.length >> 1]) best = { times, beginMs, filteredFrom };
      } finally {
        session.dispose();
      }
    }
    const sorted = [...best!.times].sort((a, b) => a - b);
    out[rig] = {
      sliders: c.space.sliderNames.length,
      points: k,
      msPerFrame: { median: round(quantile(sorted, 0.5)), p95: round(quantile(sorted, 0.95)), max: round(sorted[sorted.length - 1]), mean: round(sorted.reduce((s, v) => s + v, 0) / sorted.length) },
      captureMs: round(best!.beginMs),
      filteredFromFrame: best!.filteredFrom,
    };
  }
  return {
    case: {
      frames,
      capture: CAPTURE,
      source: 'bench-tracked.ts\'s 468-point Face Mesh take, tiled; live mode\'s solve (solver/live-solve.ts), WASM under Node, best median of 3 sessions',
      target: 'median <= 2 ms a frame',
    },
    ...out,
  };
}
