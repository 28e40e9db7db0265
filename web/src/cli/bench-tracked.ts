// The bench's dense-points case (`glissoir bench`, `bench --tracked` alone): a real MediaPipe Face Mesh take, 468
// points per frame (web/src/tracking/fixtures/single_face.mediapipe.json, 72 frames tracked from
// ../shared/data/video/single_face.mp4 by the app's tracker), tiled back and forth to TRACKED_FRAMES frames, solved
// with the CLI's defaults (actor neutral, identity auto, automatic smoothing, the directional model and its sweeps)
// onto facecap (52 morph sliders) and onto Rocketbox (37 bone sliders, several with inner states), each through its
// shipped 468-point map; in WASM under Node and natively (build/native/glissoir_bench --default, fed a binary copy of
// each case). The figure is the time per frame, identity estimation included, and Rocketbox's over facecap's (issue
// 27: within 3x). Each run solves each case twice, alternating: the default and the path before warm re-solves
// (`beforeWarmResolve`: a sweep's frame from the frame before's pose and robust weights 1; docs/solver.md "The
// dense-points regression"), with the CPU time beside the wall time and the largest slider difference between the
// two. With `--take FILE` (a tracked take, e.g. build/tracked/*.mediapipe.json from `glissoir track`), that
// take untiled as well, the two rigs side by side in the same run (`take468`).
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { basename, join } from 'node:path';
import { parseMap } from '../correspondence/map-io';
import { importPerformance } from '../performance/import-performance';
import { loadRig, sidecarNameFor } from '../rig/load-rig';
import { buildRigSpace } from '../rig/rig-space-builder';
import { readArrayBuffer } from '../node/read-array-buffer';
import { fastSolveSteps, runFastSolveStep } from '../solver/fast-solve-steps';
import { PUBLIC_RIGS, REPO_ROOT } from '../solver/facecap-ground-truth';
import { DEFAULT_NEUTRAL, NEUTRAL_METHODS, type GlissoirApi, type SolveSummary } from '../solver/glissoir-api';
import { retargetPoints } from '../solver/retarget-input';
import { prepareIdentity, setUpSession } from '../solver/solve-take';
import { tilePoints, writeCase } from './bench-command';

/** The length of issue 27's take (472 frames, 468 points): the fixture's 72 frames tiled back and forth. */
export const TRACKED_FRAMES = 472;
const FIXTURE = join(REPO_ROOT, 'web', 'src', 'tracking', 'fixtures', 'single_face.mediapipe.json');
export const RIGS = [
  { rig: 'facecap', file: 'facecap.glb', map: 'mediapipe468-facecap.map.json' },
  { rig: 'rocketbox', file: 'rocketbox_Female_Adult_01.glb', map: 'mediapipe468-rocketbox.map.json' },
] as const;

const round = (v: number, digits = 6) => Number(v.toPrecision(digits));

/** A rig's case: the take (the fixture by default) through the rig's shipped map, tiled to `frames` (0: as it is). */
export async function trackedCase(file: string, mapFile: string, frames: number, take = FIXTURE) {
  const path = join(PUBLIC_RIGS, file);
  const sidecar = sidecarNameFor(path);
  const { rig } = await loadRig(readArrayBuffer(path), file, existsSync(sidecar) ? { name: file.replace(/\.glb$/, '.rig.json'), text: readFileSync(sidecar, 'utf8') } : undefined);
  const map = parseMap(readFileSync(join(PUBLIC_RIGS, mapFile), 'utf8'), mapFile);
  const performance = importPerformance(readFileSync(take, 'utf8'), basename(take));
  const source = retargetPoints(performance, map, mapFile);
  const space = buildRigSpace(rig, source.vertices);
  return { space, points: frames > 0 ? tilePoints(source, frames).points : source, sourceFrames: source.frameCount };
}

/** The CLI's default solve of each rig's case, best of `runs` fresh sessions in WASM, then natively; with
 * `options.take`, that take (untiled) too, as `take468`. */
export async function benchTracked(api: GlissoirApi, options: { frames?: number; runs?: number; native?: boolean; take?: string } = {}) {
  const frames = options.frames ?? TRACKED_FRAMES;
  const tiled = await benchTake(api, FIXTURE, frames, options);
  const described = {
    case: {
      frames,
      points: 468,
      source: `single_face.mediapipe.json (${tiled.sourceFrames} frames, MediaPipe Face Mesh on single_face.mp4) tiled back and forth`,
      solve: 'the CLI defaults: actor neutral, identity auto, smoothing auto, the directional model and its sweeps; identity included',
    },
    ...tiled.figures,
  };
  if (!options.take) return described;
  if (!existsSync(options.take)) throw new Error(`--take ${options.take}: no such file (a tracked take, e.g. from "glissoir track")`);
  const real = await benchTake(api, options.take, 0, options);
  return {
    ...described,
    take468: {
      case: { take: options.take, frames: real.sourceFrames, solve: 'the CLI defaults, as glissoir solve runs them; identity included' },
      ...real.figures,
    },
  };
}

async function benchTake(api: GlissoirApi, take: string, tileTo: number, options: { runs?: number; native?: boolean }) {
  const runs = options.runs ?? 3;
  const nativeBin = join(REPO_ROOT, 'build', 'native', 'glissoir_bench');
  const out: Record<string, unknown> = {};
  const perFrame: Record<string, { wasm: number; native: number | null }> = {};
  const perFrameBefore: Record<string, { wasm: number; native: number | null }> = {};
  let sourceFrames = 0;
  let frames = tileTo;
  for (const { rig, file, map } of RIGS) {
    const c = await trackedCase(file, map, tileTo, take);
    sourceFrames = c.sourceFrames;
    frames = c.points.frameCount;
    // Each run solves the take twice, alternating: warm re-solves (the default: a sweep re-solves a frame from its
    // own pose and robust weights) and the path before them (setWarmResolve(false)), so both see the same moment.
    type Path = { times: number[]; cpu: number[]; best: { identitySeconds: number; summary: SolveSummary; smoothness: number; minVisibility: number } | null; curves: Float64Array | null };
    const paths: Record<'warm' | 'before', Path> = { warm: { times: [], cpu: [], best: null, curves: null }, before: { times: [], cpu: [], best: null, curves: null } };
    for (let run = 0; run < runs; run++)
      for (const name of ['warm', 'before'] as const) {
        const path = paths[name];
        const session = api.createSession();
        try {
          setUpSession(session, c.space, c.points);
          session.setWarmResolve(name === 'warm');
          const t0 = performance.now(), cpu0 = process.cpuUsage();
          session.estimateNeutral(DEFAULT_NEUTRAL);
          const settings = session.setSolveSettings({});
          const identity = prepareIdentity(session, DEFAULT_NEUTRAL, settings);
          const t1 = performance.now();
          for (const step of fastSolveSteps(frames, 500, session.smoothness(), settings.smoothSweeps)) runFastSolveStep(session, step);
          const seconds = (performance.now() - t0) / 1000;
          path.times.push(seconds);
          // CPU time (user + system, microseconds): on a loaded machine the wall time is mostly waiting.
          const cpu = process.cpuUsage(cpu0);
          path.cpu.push((cpu.user + cpu.system) / 1e6);
          if (seconds <= Math.min(...path.times)) path.best = { identitySeconds: (t1 - t0) / 1000, summary: session.summary(), smoothness: session.smoothness(), minVisibility: identity?.minVisibility ?? 0 };
          if (!path.curves) path.curves = session.curves();
        } finally {
          session.dispose();
        }
      }
    const { times, best } = paths.warm;
    const before = paths.before;
    let maxSliderChange = 0;
    for (let i = 0; i < paths.warm.curves!.length; i++) maxSliderChange = Math.max(maxSliderChange, Math.abs(paths.warm.curves![i] - before.curves![i]));
    const seconds = Math.min(...times);
    let native: Record<string, number> | { error: string } | null = null;
    let nativeBefore: Record<string, number> | null = null;
    if (options.native !== false) {
      if (!existsSync(nativeBin)) native = { error: `${nativeBin} is missing: run "npm run bench" (it builds build/native first)` };
      else {
        const dir = join(REPO_ROOT, 'build', 'bench');
        mkdirSync(dir, { recursive: true });
        const casePath = join(dir, `${tileTo > 0 ? 'tracked468' : basename(take).replace(/\..*$/, '')}-${rig}-${frames}.bin`);
        writeCase(casePath, c.space, c.points, { neutral: NEUTRAL_METHODS.indexOf(DEFAULT_NEUTRAL), realign: 1, mode: 0, referenceFrames: 0, gamma: 0, monotone: 1 });
        const r = spawnSync(nativeBin, [casePath, '--default'], { encoding: 'utf8' });
        if (r.status === 0) {
          const parsed = JSON.parse(r.stdout);
          native = parsed.default;
          nativeBefore = { ...parsed.before, maxSliderChange: parsed.maxSliderChange };
        } else native = { error: r.stderr.trim() || `exit ${r.status}` };
      }
    }
    const nativeMs = native && 'msPerFrame' in native ? native.msPerFrame : null;
    const beforeSeconds = Math.min(...before.times);
    perFrame[rig] = { wasm: round((1000 * seconds) / frames, 4), native: nativeMs };
    perFrameBefore[rig] = { wasm: round((1000 * beforeSeconds) / frames, 4), native: nativeBefore ? nativeBefore.msPerFrame : null };
    out[rig] = {
      sliders: c.space.sliderNames.length,
      wasm: {
        seconds: round(seconds),
        runs: times.map((s) => round(s, 4)),
        msPerFrame: round((1000 * seconds) / frames, 4),
        cpuMsPerFrame: round((1000 * Math.min(...paths.warm.cpu)) / frames, 4),
        identitySeconds: round(best!.identitySeconds),
        // Gauss-Newton iterations of the pass and the sweeps (the identity's sample solves are not counted).
        iterationsPerFrame: round(best!.summary.iterations / frames, 4),
        energyRealigned: round(best!.summary.energyRealigned),
        smoothness: round(best!.smoothness, 4),
        minVisibility: round(best!.minVisibility, 4),
      },
      native,
      // The path before warm re-solves, in the same runs: its time, and how far its solve is from the default's.
      beforeWarmResolve: {
        wasm: {
          seconds: round(beforeSeconds),
          runs: before.times.map((v) => round(v, 4)),
          msPerFrame: round((1000 * beforeSeconds) / frames, 4),
          cpuMsPerFrame: round((1000 * Math.min(...before.cpu)) / frames, 4),
          iterationsPerFrame: round(before.best!.summary.iterations / frames, 4),
          energyRealigned: round(before.best!.summary.energyRealigned),
          maxSliderChange: Number(maxSliderChange.toPrecision(3)),
        },
        native: nativeBefore,
      },
    };
  }
  return {
    sourceFrames,
    figures: {
      ...out,
      msPerFrame: perFrame,
      msPerFrameBeforeWarmResolve: perFrameBefore,
      ratios: {
        rocketboxOverFacecapWasm: round(perFrame.rocketbox.wasm / perFrame.facecap.wasm, 4),
        rocketboxOverFacecapNative: perFrame.rocketbox.native && perFrame.facecap.native ? round(perFrame.rocketbox.native / perFrame.facecap.native, 4) : null,
      },
    },
  };
}
