// `glissoir bench` (npm run bench): figures, not a timed test. Builds the thesis' 87 s take at 60 fps — 5,220
// frames — by tiling facecap's own 97-point take back and forth (web/src/solver/facecap-ground-truth.ts), with all
// 52 sliders, and runs side by side in one process: the fast method and the thesis' reference (Algorithms 1-2) in
// WASM under Node, then the same case in the native build (build/native/glissoir_bench, fed a binary copy of the
// case written under build/bench/). Prints one JSON object: frames/s, energies, ratios, peak memory; then the
// dense-points case (bench-tracked.ts, `bench --tracked` alone): 468 tracked points onto facecap and Rocketbox
// (`--take FILE`: a tracked take of one's own as well, untiled).
// `glissoir bench --batch` prints the batch figures instead (bench-batch.ts: takes per hour, cores vs one by one).
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { DEFAULT_NEUTRAL, DEFAULT_TEACH_MODE, REALIGN_MODES, SOLVE_DEFAULTS, type RealignMode, type NeutralMethod, NEUTRAL_METHODS } from '../solver/glissoir-api';
import { fastSolveSteps, resolveTake, runFastSolveStep } from '../solver/fast-solve-steps';
import { loadFacecapCase, REPO_ROOT, weightMae } from '../solver/facecap-ground-truth';
import type { RetargetPoints } from '../solver/retarget-input';
import type { SolverSession } from '../solver/glissoir-api';
import { setUpSession } from '../solver/solve-take';
import { loadGlissoirNode } from '../solver/wasm-node';
import { benchBundle } from './bench-bundle';
import type { RigSpace } from '../domain/rig-space';

export const BENCH_FRAMES = 5220;

/** The take tiled forward, backward, forward… to `frames` frames (no jump at the seams). */
export function tilePoints(points: RetargetPoints, frames: number): { points: RetargetPoints; sourceFrame: Int32Array } {
  const k3 = 3 * points.names.length;
  const p = points.frameCount;
  const positions = new Float32Array(k3 * frames);
  const sourceFrame = new Int32Array(frames);
  for (let t = 0; t < frames; t++) {
    const lap = Math.floor(t / p);
    const u = t % p;
    const src = lap % 2 === 0 ? u : p - 1 - u;
    sourceFrame[t] = src;
    positions.set(points.positions.subarray(src * k3, (src + 1) * k3), t * k3);
  }
  return { points: { ...points, positions, frameCount: frames }, sourceFrame };
}

/** The binary case build/native/glissoir_bench reads (layout: wasm/bench/glissoir_bench.cpp read_case). */
export function writeCase(path: string, space: RigSpace, points: RetargetPoints, settings: { neutral: number; realign: number; mode: number; referenceFrames: number; gamma: number; monotone: number }): void {
  const k = space.pointCount;
  const n = space.sliderNames.length;
  const states = space.stateValues.length;
  const zones = points.zoneNames.length;
  const parts: ArrayBufferView[] = [
    Int32Array.from([k, n, points.frameCount, zones, states]),
    Int32Array.from(space.stateOffsets),
    Float64Array.from(space.stateValues),
    Float64Array.from(space.statePositions),
    Float64Array.from(space.neutral),
    Float64Array.from(space.restValues),
    Int32Array.from(points.pointZone),
    new Float64Array(zones).fill(1),
    points.positions,
    Int32Array.from([settings.neutral, settings.realign, settings.mode, settings.referenceFrames]),
    Float64Array.from([settings.gamma]),
    Int32Array.from([settings.monotone]),
  ];
  writeFileSync(path, Buffer.concat(parts.map((a) => Buffer.from(a.buffer, a.byteOffset, a.byteLength))));
}

const round = (v: number, digits = 6) => Number(v.toPrecision(digits));
const median = (xs: number[]) => {
  const sorted = [...xs].sort((a, b) => a - b);
  const mid = sorted.length >> 1;
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
};

/**
 * The correction re-blend on a solved take, as an artist's key costs it: adding a key (jawOpen set to 1 on one
 * frame) then reading the blended curves, and moving it 10 frames on, `repeats` times each; milliseconds.
 */
export function measureCorrectionReblend(session: SolverSession, space: RigSpace, frames: number, repeats: number) {
  const from = Math.min(100, frames - 1);
  const to = Math.min(from + 10, frames - 1);
  const key = session.curves().filter((_, i) => i % frames === from);
  key[space.sliderNames.indexOf('jawOpen')] = 1;
  const addMs: number[] = [];
  const moveMs: number[] = [];
  for (let run = 0; run < repeats; run++) {
    const t0 = performance.now();
    session.setCorrection(from, key);
    session.blendedCurves();
    addMs.push(performance.now() - t0);
    const t1 = performance.now();
    session.removeCorrection(from);
    session.setCorrection(to, key);
    session.blendedCurves();
    moveMs.push(performance.now() - t1);
    session.removeCorrection(to);
  }
  return {
    frames,
    repeats,
    addKeyMedianMs: round(median(addMs), 4),
    moveKeyMedianMs: round(median(moveMs), 4),
    addKeyMs: addMs.map((ms) => round(ms, 4)),
    moveKeyMs: moveMs.map((ms) => round(ms, 4)),
  };
}

/**
 * Keys that teach on the solved default take (core/teach.h), as the worker runs them after each edit: a key with the
 * recorded values at a frame, then teach + the re-solve of the whole take; for 1, 2 and 3 keys (each timed), then
 * the keys removed one by one (each a teach from the same base). Seconds, and the weight MAE after each.
 */
export function measureTeaching(session: SolverSession, frames: number, recorded: Float64Array, n: number, smoothSweeps: number) {
  const keyFrames = [Math.min(40, frames - 1), Math.min(1500, frames - 1), Math.min(3300, frames - 1)];
  const mae = (curves: Float64Array) => round(weightMae(curves, recorded, n, frames), 4);
  const before = mae(session.curves());
  const teachOnce = () => {
    const t0 = performance.now();
    const report = session.teach(DEFAULT_TEACH_MODE);
    if (report.resolve) resolveTake(session, 250, smoothSweeps);
    return (performance.now() - t0) / 1000;
  };
  const seconds: number[] = [];
  const maeAfter: number[] = [];
  for (const t of keyFrames) {
    session.setCorrection(t, recorded.slice(t * n, (t + 1) * n));
    seconds.push(round(teachOnce(), 4));
    maeAfter.push(mae(session.blendedCurves().values));
  }
  const undoSeconds: number[] = [];
  for (const t of [...keyFrames].reverse()) {
    session.removeCorrection(t);
    undoSeconds.push(round(teachOnce(), 4));
  }
  return { mode: DEFAULT_TEACH_MODE, frames, keyFrames, maeBefore: before, maeAfterKeys: maeAfter, teachAndResolveSeconds: seconds, medianSeconds: round(median(seconds), 4), removeKeySeconds: undoSeconds, restoredExactly: mae(session.curves()) === before };
}

export async function benchCommand(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args,
    options: {
      frames: { type: 'string' },
      'reference-frames': { type: 'string' },
      neutral: { type: 'string' },
      'realign-mode': { type: 'string' },
      'exact-frames': { type: 'string' },
      'exact-iterations': { type: 'string' },
      'no-native': { type: 'boolean' },
      batch: { type: 'boolean' },
      bundle: { type: 'boolean' },
      tracked: { type: 'boolean' },
      live: { type: 'boolean' },
      take: { type: 'string' },
    },
    strict: true,
  });
  // Batch throughput is its own run (about a minute more): the default bench keeps to the solver's figures.
  if (values.batch) {
    const { benchBatch } = await import('./bench-batch');
    process.stdout.write(`${JSON.stringify({ batch: await benchBatch() }, null, 2)}\n`);
    return 0;
  }
  if (values.bundle) {
    process.stdout.write(`${JSON.stringify({ bundle: await benchBundle() })}\n`);
    return 0;
  }
  // The dense-points case alone (bench-tracked.ts: 468 tracked points onto facecap and Rocketbox, WASM and native).
  if (values.tracked) {
    const { benchTracked } = await import('./bench-tracked');
    process.stdout.write(`${JSON.stringify({ tracked468: await benchTracked(await loadGlissoirNode(), { native: !values['no-native'], take: values.take }) }, null, 2)}\n`);
    return 0;
  }
  // The live case alone (bench-live.ts: the streaming solve's time per frame, 468 points, facecap and Rocketbox).
  if (values.live) {
    const { benchLive } = await import('./bench-live');
    process.stdout.write(`${JSON.stringify({ live468: await benchLive(await loadGlissoirNode()) }, null, 2)}\n`);
    return 0;
  }
  const frames = values.frames ? Number(values.frames) : BENCH_FRAMES;
  if (!(Number.isInteger(frames) && frames > 0)) throw new Error(`--frames "${values.frames}": expected a positive integer`);
  const referenceFrames = values['reference-frames'] ? Number(values['reference-frames']) : Math.min(frames, 522);
  if (!(Number.isInteger(referenceFrames) && referenceFrames > 0)) throw new Error(`--reference-frames "${values['reference-frames']}": expected a positive integer`);
  const exactFrames = values['exact-frames'] ? Number(values['exact-frames']) : Math.min(frames, 100);
  const exactIterations = values['exact-iterations'] ? Number(values['exact-iterations']) : 100;
  if (!(Number.isInteger(exactFrames) && exactFrames > 0 && Number.isInteger(exactIterations) && exactIterations > 0))
    throw new Error('--exact-frames and --exact-iterations: expected positive integers');
  const neutral = (values.neutral ?? 'mean') as NeutralMethod;
  if (!NEUTRAL_METHODS.includes(neutral)) throw new Error(`--neutral "${neutral}": expected ${NEUTRAL_METHODS.join(' | ')}`);
  const realignMode = (values['realign-mode'] ?? 'global') as RealignMode;
  if (!REALIGN_MODES.includes(realignMode)) throw new Error(`--realign-mode "${realignMode}": expected ${REALIGN_MODES.join(' | ')}`);

  const api = await loadGlissoirNode();
  const facecap = await loadFacecapCase();
  const { points, sourceFrame } = tilePoints(facecap.points, frames);
  const n = facecap.space.sliderNames.length;
  const settings = { realign: 1, realignMode };

  // Fast, WASM, in chunks of 500 frames as the worker does; three runs on fresh sessions (the machine is shared:
  // the best is the figure, the median is reported beside it).
  const fastRuns: number[] = [];
  let fast = api.createSession();
  let neutralSeconds = 0;
  for (let run = 0; run < 3; run++) {
    if (run > 0) {
      fast.dispose();
      fast = api.createSession();
    }
    setUpSession(fast, facecap.space, points);
    const tn = performance.now();
    fast.estimateNeutral(neutral);
    neutralSeconds = (performance.now() - tn) / 1000;
    fast.setSolveSettings({ ...settings, method: 'fast' });
    const t0 = performance.now();
    for (let first = 0; first < frames; first += 500) fast.solveRange(first, Math.min(500, frames - first));
    fastRuns.push((performance.now() - t0) / 1000);
  }
  const fastSeconds = Math.min(...fastRuns);
  const fastMedian = [...fastRuns].sort((a, b) => a - b)[1];
  const fastSummary = fast.summary();
  const fastEnergies = fast.frameEnergies();
  const fastCurves = fast.curves();
  const heapMB = api.raw.HEAPU8.buffer.byteLength / 2 ** 20;
  const correctionReblend = measureCorrectionReblend(fast, facecap.space, frames, 7);
  fast.dispose();
  // Weight error against the recorded weights of each tiled frame's source.
  const recorded = new Float64Array(n * frames);
  for (let t = 0; t < frames; t++) for (let j = 0; j < n; j++) recorded[t * n + j] = facecap.weights[sourceFrame[t] * n + j];
  const subset = (e: Float64Array, count: number) => e.subarray(0, count).reduce((a, b) => a + b, 0);

  // The reference (Algorithms 1-2, gamma = 10 / Z), WASM, on the first frames: exactly as the thesis (capped: it
  // never meets its stopping rule here) and with the monotone guard (core/reference_solver.h).
  const runReference = (monotone: boolean, count: number, maxIterations: number) => {
    const ref = api.createSession();
    setUpSession(ref, facecap.space, points);
    ref.estimateNeutral(neutral);
    ref.setSolveSettings({ ...settings, method: 'reference', referenceMonotone: monotone, referenceMaxIterations: maxIterations });
    const t1 = performance.now();
    ref.referenceBegin(0, count);
    while (!ref.referenceIterate(10));
    const seconds = (performance.now() - t1) / 1000;
    const summary = ref.summary();
    const curves = ref.curves();
    ref.dispose();
    const fps = count / seconds;
    return {
      variant: monotone ? 'monotone guard' : 'exactly as the thesis',
      frames: count,
      subset: `the first ${count} of ${frames} frames: about ${Math.round(frames / fps)} s for all of them at this rate`,
      gamma: round(10 / count),
      maxIterations,
      stoppedBy: summary.iterations >= maxIterations ? 'the iteration cap (delta E never fell below gamma)' : 'gamma = 10 / Z',
      seconds: round(seconds),
      framesPerSecond: round(fps),
      iterations: summary.iterations,
      energyEvaluations: summary.energyEvaluations,
      energyFixed: round(summary.energyFixed),
      energyRealigned: round(summary.energyRealigned),
      weightMae: round(weightMae(curves, recorded, n, frames, count), 4),
      fastOnSameFrames: {
        energyFixed: round(subset(fastEnergies.fixed, count)),
        energyRealigned: round(subset(fastEnergies.realigned, count)),
        weightMae: round(weightMae(fastCurves, recorded, n, frames, count), 4),
      },
      fastSpeedRatio: round(fastFps / fps, 4),
    };
  };
  // Speed at equal energy: the reference (monotone) run past its stopping rule until its energy on its frames is
  // no higher than fast's on the same frames, or until the cap; the time it took is what "equal energy" costs.
  const runReferenceToEnergy = (count: number, maxIterations: number, maxSeconds: number) => {
    const target = subset(fastEnergies.realigned, count);
    const ref = api.createSession();
    setUpSession(ref, facecap.space, points);
    ref.estimateNeutral(neutral);
    ref.setSolveSettings({ ...settings, method: 'reference', referenceMonotone: true, gamma: 1e-300, referenceMaxIterations: maxIterations });
    const t1 = performance.now();
    ref.referenceBegin(0, count);
    let energy = Infinity;
    let iterations = 0;
    while (!ref.referenceIterate(1)) {
      iterations++;
      energy = ref.summary().energyRealigned;
      if (energy <= target || (performance.now() - t1) / 1000 > maxSeconds) break;
    }
    const seconds = (performance.now() - t1) / 1000;
    energy = ref.summary().energyRealigned;
    ref.dispose();
    const reached = energy <= target;
    const fps = count / seconds;
    return {
      variant: 'monotone guard, run until it reaches the fast energy on the same frames',
      frames: count,
      fastEnergyOnSameFrames: round(target),
      reached,
      iterations,
      seconds: round(seconds),
      energyRealigned: round(energy),
      framesPerSecond: round(fps),
      fastSpeedRatioAtEqualEnergy: `${reached ? '' : '>= '}${round(fastFps / fps, 4)}`,
      ...(reached ? {} : { note: `not reached within ${maxIterations} iterations / ${maxSeconds} s: the ratio is a lower bound` }),
    };
  };
  // Temporal smoothing (smoothness 0.5) on the same take: the causal pass alone, and with the two-sided sweeps
  // (fast-solve-steps.ts) the default adds; one run each, chunked as the worker does.
  const runSmoothing = (smoothSweeps: number) => {
    const session = api.createSession();
    setUpSession(session, facecap.space, points);
    session.estimateNeutral(neutral);
    const applied = session.setSolveSettings({ ...settings, method: 'fast', smooth: 0.5, smoothSweeps });
    const t0 = performance.now();
    for (const step of fastSolveSteps(frames, 500, session.smoothness(), applied.smoothSweeps)) runFastSolveStep(session, step);
    const seconds = (performance.now() - t0) / 1000;
    const curves = session.curves();
    session.dispose();
    return { smooth: 0.5, smoothSweeps, seconds: round(seconds), framesPerSecond: round(frames / seconds), weightMae: round(weightMae(curves, recorded, n, frames), 4) };
  };
  const smoothing = { causal: runSmoothing(0), twoSided: runSmoothing(SOLVE_DEFAULTS.smoothSweeps) };
  // The default of the app and the CLI (docs/solver.md): the actor neutral with its identity estimated (auto) on a
  // sample of the take, then the whole take, chunked as the worker does; best of three, identity included.
  const actorRuns: number[] = [];
  let teaching: ReturnType<typeof measureTeaching> | null = null;
  let actor: { summary: ReturnType<SolverSession['summary']>; curves: Float64Array; identity: ReturnType<SolverSession['estimateIdentity']> } | null = null;
  for (let run = 0; run < 3; run++) {
    const session = api.createSession();
    setUpSession(session, facecap.space, points);
    session.estimateNeutral(DEFAULT_NEUTRAL);
    const applied = session.setSolveSettings({ ...settings, method: 'fast' });
    const t0 = performance.now();
    const identity = session.estimateIdentity(applied.identity, applied.neutralFrames);
    for (const step of fastSolveSteps(frames, 500, session.smoothness(), applied.smoothSweeps)) runFastSolveStep(session, step);
    actorRuns.push((performance.now() - t0) / 1000);
    actor = { summary: session.summary(), curves: session.curves(), identity };
    if (run === 2) teaching = measureTeaching(session, frames, recorded, n, applied.smoothSweeps);
    session.dispose();
  }
  const actorSeconds = Math.min(...actorRuns);
  const actorDefault = {
    neutral: DEFAULT_NEUTRAL,
    identity: actor!.identity.mode,
    frames,
    seconds: round(actorSeconds),
    runs: actorRuns.map((s) => round(s, 4)),
    framesPerSecond: round(frames / actorSeconds),
    energyRealigned: round(actor!.summary.energyRealigned),
    weightMae: round(weightMae(actor!.curves, recorded, n, frames), 4),
    teaching,
  };
  const fastFps = frames / fastSeconds;
  const equalEnergy = runReferenceToEnergy(Math.min(frames, 100), 2000, 60);
  const reference = runReference(true, referenceFrames, 2000);
  const thesis = runReference(false, exactFrames, exactIterations);
  const wasm = {
    fast: {
      frames,
      seconds: round(fastSeconds),
      medianSeconds: round(fastMedian),
      runs: fastRuns.map((s) => round(s, 4)),
      framesPerSecond: round(fastFps),
      energyFixed: round(fastSummary.energyFixed),
      energyRealigned: round(fastSummary.energyRealigned),
      iterationsPerFrame: round(fastSummary.iterations / frames, 4),
      weightMae: round(weightMae(fastCurves, recorded, n, frames), 4),
    },
    reference,
    referenceExactThesis: thesis,
    referenceToFastEnergy: equalEnergy,
    correctionReblend,
    smoothing,
    actorDefault,
    neutralSeconds: round(neutralSeconds),
    heapMB: round(heapMB, 4),
  };
  const refFps = reference.framesPerSecond;

  let native: unknown = null;
  const nativeBin = join(REPO_ROOT, 'build', 'native', 'glissoir_bench');
  if (!values['no-native']) {
    if (!existsSync(nativeBin)) {
      native = { error: `${nativeBin} is missing: run "npm run bench" (it builds build/native first)` };
    } else {
      const dir = join(REPO_ROOT, 'build', 'bench');
      mkdirSync(dir, { recursive: true });
      const casePath = join(dir, `facecap-${frames}.bin`);
      writeCase(casePath, facecap.space, points, { neutral: NEUTRAL_METHODS.indexOf(neutral), realign: 1, mode: REALIGN_MODES.indexOf(realignMode), referenceFrames, gamma: 0, monotone: 1 });
      const run = spawnSync(nativeBin, [casePath], { encoding: 'utf8' });
      native = run.status === 0 ? JSON.parse(run.stdout) : { error: run.stderr.trim() || `exit ${run.status}` };
    }
  }
  // 468 tracked points onto facecap and Rocketbox (bench-tracked.ts), after the facecap case's native run.
  const { benchTracked } = await import('./bench-tracked');
  const tracked468 = await benchTracked(api, { native: !values['no-native'], take: values.take });
  // The same points streamed one frame at a time, as live mode solves them (bench-live.ts).
  const { benchLive } = await import('./bench-live');
  const live468 = await benchLive(api);
  const nativeFast = (native as { fast?: { framesPerSecond: number } } | null)?.fast;
  const nativeActor = (native as { actor?: { framesPerSecond: number } } | null)?.actor;
  const result = {
    case: {
      frames,
      points: points.names.length,
      sliders: n,
      source: `facecap-track-97.csv (${facecap.points.frameCount} frames, recorded weights and head motion) tiled back and forth`,
      neutral,
      realign: settings.realign,
      realignMode,
    },
    wasm,
    native,
    tracked468,
    live468,
    ratios: {
      fastOverReferenceSpeed: round(fastFps / refFps, 4),
      fastOverReferenceSpeedAtEqualEnergy: equalEnergy.fastSpeedRatioAtEqualEnergy,
      fastEnergyOverReferenceOnSameFrames: round(reference.fastOnSameFrames.energyRealigned / reference.energyRealigned, 4),
      fastEnergyOverExactThesisOnSameFrames: round(thesis.fastOnSameFrames.energyRealigned / thesis.energyRealigned, 4),
      wasmOverNativeTime: nativeFast ? round(nativeFast.framesPerSecond / fastFps, 4) : null,
      actorDefaultWasmOverNativeTime: nativeActor ? round(nativeActor.framesPerSecond / (frames / actorSeconds), 4) : null,
      actorDefaultOverThesisMeanTime: round(actorSeconds / fastSeconds, 4),
    },
    targets: {
      fastAtLeast100xReferenceAtEqualEnergy: fastFps / equalEnergy.framesPerSecond >= 100,
      fastEnergyNotAboveReference: reference.fastOnSameFrames.energyRealigned <= reference.energyRealigned,
      wholeTakeUnderOneSecondInWasm: fastSeconds < 1,
      wasmWithin1_5xNative: nativeFast ? nativeFast.framesPerSecond / fastFps <= 1.5 : null,
      actorDefaultUnderOneSecondInWasm: actorSeconds < 1,
      actorDefaultWasmWithin1_5xNative: nativeActor ? nativeActor.framesPerSecond / (frames / actorSeconds) <= 1.5 : null,
      tracked468RocketboxWithin3xFacecapWasm: tracked468.ratios.rocketboxOverFacecapWasm <= 3,
      take468RocketboxWithin3xFacecapWasm: 'take468' in tracked468 ? tracked468.take468.ratios.rocketboxOverFacecapWasm <= 3 : null,
    },
    peakMemoryMB: { nodeRss: round(process.memoryUsage().rss / 2 ** 20, 4), wasmHeap: round(heapMB, 4), native: (native as { peakRssMB?: number } | null)?.peakRssMB ?? null },
  };
  process.stdout.write(`${JSON.stringify(result, null, 2)}\n`);
  return 0;
}
