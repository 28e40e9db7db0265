// The solve and the correction keys through the solver worker (web/src/solver/protocol.ts): gathers the inputs, runs the
// solve with progress and cancel, puts the automatic and corrected curves and the per-frame residuals on the
// timeline, and mirrors every correction edit (set, delete, settings, undo) into the worker's session, which
// re-blends the whole take (thesis §3.4) and answers with the corrected curves.
import { appController } from '../app/app-controller';
import type { SliderCurves } from '../export/slider-curves';
import { sliderRange } from '../domain/rig-space';
import { identitySummary } from '../solver/glissoir-api';
import type { CurvesPayload, SolveResponse, TeachResponse } from '../solver/protocol';
import { appStore } from '../store/app-store';
import { correspondenceStore } from '../store/correspondence-store';
import { correctionsStore, type CorrectionSettings } from '../store/corrections-store';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { timelineStore, type SolveSettings } from '../store/timeline-store';
import { expectRedraw } from './redraw-timing';
import { faceWidth } from './fit-words';
import { fastSolvePass, referenceSolvePass } from './solve-progress';
import { memoryRefusal } from '../solver/memory-estimate';
import { solveZoneWeights } from '../solver/retarget-input';
import { gatherSolveInputs, type SolveInputs } from './solve-inputs';
import { solvedFor, staleReason, type SolvedFor } from './solve-freshness';

/** Why the Solve button is disabled, or null when a solve can start. */
export function solveReadiness(): string | null {
  const solver = appStore.getState().solver;
  if (solver.state === 'starting') return 'waiting for the solver to start';
  if (solver.state === 'error') return `the solver is unavailable: ${solver.message}`;
  if (!appController.rig) return 'load a rig';
  if (!currentPerformance(performanceStore.getState())) return 'load a performance';
  const map = correspondenceStore.getState().map;
  const bound = map ? map.points.filter((p) => p.vertex).length : 0;
  if (bound < 3) return `bind at least 3 tracked points to the rig (${bound} bound)`;
  // Said before anything is sent (issue 31 item 15): a take past the solver's memory would abort the worker.
  if (memoryCheck) return memoryRefusal(currentPerformance(performanceStore.getState())!.frameCount, bound, appController.rig.model.sliders.length);
  return null;
}

let memoryCheck = true;

/** Test hook (e2e/project.spec.ts): sends a take past the memory estimate anyway, to run the worker out for real. */
export function skipMemoryCheckForTest(skip: boolean): void {
  memoryCheck = !skip;
}

/** What a solve started now would be solved for. */
export function currentSolvedFor(): SolvedFor {
  return solvedFor(appController.rig, currentPerformance(performanceStore.getState()), correspondenceStore.getState().map, timelineStore.getState().solveSettings);
}

/**
 * Why the curves on the timeline are out of date ("the map changed since this solve"), or null when they are the
 * solve of the rig, take, map and settings on screen (or there are none): the workflow bar then offers Solve again.
 */
export function solveStaleness(): string | null {
  const { solved, solvedFor: was } = timelineStore.getState();
  return solved ? staleReason(was, currentSolvedFor()) : null;
}

interface Session {
  inputs: SolveInputs;
  /** The neutral estimation's result: the actor's neutral and the per-zone transforms (eq. 3.17). */
  neutral: { trackNeutral: Float64Array; transforms: Float64Array };
  /** The curves as the solver orders sliders, without values. */
  shape: Omit<SliderCurves, 'values'>;
  /** What the worker's session holds now; `taught`: its curves are the re-solve the keys it holds teach (false from
   * the first correction request sent until a teach of them comes back, so a teach a newer edit cancelled is run
   * again even when that edit brought the keys back to what the worker holds: an undo and redo in a row). */
  synced: { keys: Map<number, Float64Array>; settings: CorrectionSettings | null; taught: boolean };
  /** Keys teach only the fast solve. */
  method: SolveSettings['method'];
}

let session: Session | null = null;
let abort: AbortController | null = null;
/** The correction sync in flight, or null when the worker holds what the store holds. */
let syncing: Promise<void> | null = null;
/** Counts correction edits: a sync's results clear the pending flags only if no later edit came. */
let editCount = 0;
/** Cancels the teach-and-re-solve in flight: a newer edit makes it stale. */
let teachAbort: AbortController | null = null;

function toSolverSettings(s: SolveSettings) {
  return { method: s.method, realign: s.realignEvery, smooth: s.method === 'fast' ? s.smoothness : 0, temporal: s.temporal, identity: s.identity, neutralFrames: s.neutralFrames };
}

/** How much each frame moved between two curves: max over sliders of |after - before| (0 for a frame-count change). */
export function movedPerFrame(before: Float64Array | null, after: Float64Array, sliders: number): Float32Array {
  const frames = Math.floor(after.length / Math.max(1, sliders));
  const moved = new Float32Array(frames);
  if (!before || before.length !== after.length) return moved;
  for (let t = 0; t < frames; t++) {
    let m = 0;
    for (let j = 0; j < sliders; j++) m = Math.max(m, Math.abs(after[t * sliders + j] - before[t * sliders + j]));
    moved[t] = m;
  }
  return moved;
}

export async function startSolve(): Promise<void> {
  const problem = solveReadiness();
  const client = appController.solver;
  if (problem || !client) return;
  const store = timelineStore.getState();
  const settings = store.solveSettings;
  // Recorded as the solve starts: an edit made while it runs leaves its curves out of date.
  const solvingFor = currentSolvedFor();
  const map = correspondenceStore.getState().map!;
  let inputs: SolveInputs;
  try {
    inputs = gatherSolveInputs(appController.rig!.model, currentPerformance(performanceStore.getState())!, map);
  } catch (error) {
    store.setSolveStatus({ state: 'error', message: error instanceof Error ? error.message : String(error) });
    return;
  }
  abort = new AbortController();
  const running = (phase: string, done = 0, fps = 0) =>
    timelineStore.getState().setSolveStatus({ state: 'running', phase, done, total: inputs.frameCount, framesPerSecond: fps });
  try {
    running('opening the rig space');
    await client.request('openRigSpace', { space: inputs.space });
    const zoneWeights = solveZoneWeights({ zoneNames: inputs.zoneIds, zoneWeights: inputs.zoneWeights }, settings.zoneWeights);
    await client.request('loadPerformance', {
      pointCount: inputs.space.pointCount,
      frameCount: inputs.frameCount,
      positions: inputs.positions.slice(),
      pointZone: inputs.pointZone,
      zoneNames: inputs.zoneIds,
      zoneWeights,
      camera: inputs.camera,
    });
    running('finding the neutral');
    const neutral = await client.request('estimateNeutral', { method: settings.neutral });
    if (abort.signal.aborted) {
      // Cancel pressed while the rig space, the take or the neutral went to the worker: no solve to stop.
      timelineStore.getState().setSolveStatus({ state: 'cancelled' });
      return;
    }
    running('solving');
    const rounds = settings.method === 'fast' ? settings.refineNeutral : 0;
    const result: SolveResponse = await client.request(
      'solve',
      { settings: toSolverSettings(settings), refineNeutral: rounds },
      [],
      (done, total, fps) =>
        timelineStore.getState().setSolveStatus({
          state: 'running',
          ...(settings.method === 'fast' ? fastSolvePass(done, total, inputs.frameCount, rounds) : { phase: referenceSolvePass(inputs.frameCount), done, total, unit: 'iterations' as const }),
          framesPerSecond: fps,
        }),
      abort.signal,
    );
    if (result.cancelled) {
      timelineStore.getState().setSolveStatus({ state: 'cancelled' });
      return;
    }
    const space = inputs.space;
    const performance_ = currentPerformance(performanceStore.getState())!;
    const shape = {
      fps: inputs.fps,
      startTime: performance_.times[0] ?? 0,
      sliderNames: space.sliderNames,
      ranges: space.sliderNames.map((_, j) => sliderRange(space, j)),
      frameCount: inputs.frameCount,
      head: result.head,
    };
    session = {
      inputs,
      // The neutral the curves were solved against: refined by the solve when asked (the fit overlay needs it).
      neutral: { trackNeutral: (result.neutral ?? neutral).trackNeutral, transforms: (result.neutral ?? neutral).transforms },
      shape,
      synced: { keys: new Map(), settings: null, taught: true },
      method: settings.method,
    };
    const solved: SliderCurves = { ...shape, values: result.automatic };
    // The error strip: each frame's fit residual (RMS distance per point to the aligned target), of the curves shown.
    timelineStore.getState().setSolved(solved, Float32Array.from(result.residuals), solvingFor, result.unseen.map((j) => space.sliderNames[j]), Int32Array.from(result.rejected));
    timelineStore.getState().setSolveStatus({
      state: 'done',
      summary: {
        method: settings.method,
        frames: inputs.frameCount,
        seconds: result.seconds,
        framesPerSecond: inputs.frameCount / Math.max(1e-9, result.seconds),
        energyFixed: result.summary.energyFixed,
        energyRealigned: result.summary.energyRealigned,
        iterations: result.summary.iterations,
        ...(result.identity ? { identity: identitySummary(result.identity) } : {}),
        unseenSliders: result.unseen.map((j) => space.sliderNames[j]),
        sliderCount: space.sliderNames.length,
        points: { bound: space.pointCount, total: map.points.length },
        smoothness: result.smoothness,
        faceWidth: faceWidth(inputs.space.neutral),
        ...(result.phases ? { phases: result.phases } : {}),
      },
    });
    // Keys set before this solve (same take) apply to the new solve too. Not an edit: the key track and the panel's
    // "last edit moved N frames" say nothing of it (after a solve with no keys they said "moved 0 frames").
    ++movedShown;
    correctionsStore.getState().setMoved(null);
    await syncCorrections(false);
  } catch (error) {
    timelineStore.getState().setSolveStatus({ state: 'error', message: error instanceof Error ? error.message : String(error) });
  } finally {
    abort = null;
  }
}

/** What the viewer's fit overlay needs from the last solve, or null before one (or after the take changed). */
export function fitContext(): { inputs: SolveInputs; neutral: Session['neutral'] } | null {
  return session && { inputs: session.inputs, neutral: session.neutral };
}

export function cancelSolve(): void {
  abort?.abort();
}

/**
 * The curves on the timeline no longer come from the last solve (curves opened from a file): its session must not
 * re-blend them. A reply still in flight is dropped (applyPayload), and keys wait for the next solve.
 */
export function forgetSolve(): void {
  session = null;
}

/**
 * The second half of an edit: the keys teach the solve and the worker re-solves the take (core/teach.h), while the
 * instant blend is already shown; then the re-solved take, its blend and its residuals replace it. With teaching
 * off it restores the untaught solve (exactly) and still returns the residuals of the blended curves. `before`: the
 * curves shown before the edit, against which the key track shows how much each frame moved.
 */
async function teachAfterEdit(before: Float64Array | null, started: number, edit: number, userEdit: boolean): Promise<void> {
  const client = appController.solver;
  if (!client || !session || session.method !== 'fast') {
    if (edit === editCount) correctionsStore.getState().setTeachPending(false);
    return;
  }
  const owner = session;
  // Nothing to teach and nothing taught before (a solve's first sync, a settings edit without keys): no re-solve.
  const { keys, lastTeach } = correctionsStore.getState();
  if (keys.length === 0 && (!lastTeach || lastTeach.keys === 0)) {
    owner.synced.taught = true;
    if (edit === editCount) correctionsStore.getState().setTeachPending(false);
    return;
  }
  teachAbort = new AbortController();
  const signal = teachAbort.signal;
  const result: TeachResponse = await client.request('teach', { mode: correctionsStore.getState().settings.teach }, [], undefined, signal);
  if (result.cancelled || signal.aborted || session !== owner) return;  // a newer edit (or solve) takes over
  // The keys the worker holds are those sent before this teach (a newer edit's requests wait behind its sync).
  owner.synced.taught = true;
  const solved: SliderCurves = { ...owner.shape, values: result.automatic, head: result.head };
  const curves: SliderCurves = { ...owner.shape, values: result.curves, head: result.head };
  // (The redraw figure stays the instant blend's: this second state is timed by lastTeach.)
  timelineStore.getState().setTaught(solved, Float32Array.from(result.residuals), curves, result.corrections > 0 ? Float32Array.from(result.mask) : null, Int32Array.from(result.rejected));
  if (userEdit) showMoved(before, result.curves, owner.shape.sliderNames.length, false);
  correctionsStore.getState().setTeachResult({ ...result.report, solverMs: result.seconds * 1000, phases: result.phases, helperUsed: result.helperUsed, ms: performance.now() - started }, result.influence);
  if (edit === editCount) correctionsStore.getState().setTeachPending(false);
}

/** `before`: the curves shown before the edit (the key track's bars), null when the blend is no edit (a solve's). */
function applyPayload(payload: CurvesPayload, started: number, before: Float64Array | null | undefined): void {
  if (!session) return;
  const received = performance.now();
  const curves: SliderCurves = { ...session.shape, values: payload.curves };
  const mask = new Float32Array(payload.mask);
  // The keys' reach goes in first: the curve editor draws the blend the moment the curves land (CurveEditor.tsx),
  // with it, so React's render after it finds its layers drawn.
  correctionsStore.setState({ influence: payload.influence });
  expectRedraw(curves, started);
  timelineStore.getState().setCorrected(curves, payload.corrections > 0 ? mask : null);
  const done = performance.now();
  // The way to the worker (the page's task that sent it, the message, the worker's queue) and back (the reply's
  // message and the page's queue until this task), from the worker's own clock on the shared epoch.
  const window_ = payload.workerWindow;
  const path = window_ ? { toWorkerMs: window_.startedAt - (performance.timeOrigin + started), backMs: performance.timeOrigin + received - window_.sentAt } : null;
  correctionsStore.getState().setBlendResult({ ms: done - started, solverMs: payload.blendMilliseconds, applyMs: done - received, influence: payload.influence, path });
  // How much each frame moved (the key track's bars): a pass over the whole take, after the curves are drawn.
  if (before !== undefined) showMoved(before, payload.curves, session.shape.sliderNames.length, true);
}

/** Counts what set the key track's bars last: a deferred pass a newer result overtook does not overwrite it. */
let movedShown = 0;

/** The key track's bars for an edit: now, or `later` (a task after this one, off the way from a key to its curves). */
function showMoved(before: Float64Array | null, after: Float64Array, sliders: number, later: boolean): void {
  const token = ++movedShown;
  const run = () => {
    if (token === movedShown) correctionsStore.getState().setMoved(movedPerFrame(before, after, sliders));
  };
  if (later) setTimeout(run, 0);
  else run();
}

/**
 * Brings the worker's corrections in line with the store (only what changed), then shows the blend. With nothing in
 * flight it starts at once, inside the edit's own task: the request is posted before React renders the edit, so the
 * worker re-blends while the main thread draws the new key (one sync at a time; later edits queue behind it).
 */
function syncCorrections(userEdit = true): Promise<void> {
  const edit = ++editCount;
  teachAbort?.abort();
  const run = async () => {
    const client = appController.solver;
    if (!client) return;
    if (!session) {
      // Curves restored from a project have no solver session behind them: keys are kept, blended after a solve.
      if (timelineStore.getState().curves && correctionsStore.getState().keys.length) {
        correctionsStore.getState().setBlendResult({ error: 'solve the take to blend the correction keys (the solver holds no session for these curves yet)' });
      }
      return;
    }
    // The take (or rig) may be replaced while a request is in flight: the session is then gone (or a new solve's),
    // and what comes back belongs to curves no longer on screen (it read `session.shape` of null: issue 31's review).
    const owner = session;
    const current = () => session === owner;
    const { keys, settings } = correctionsStore.getState();
    const synced = owner.synced;
    const started = performance.now();
    const before = timelineStore.getState().curves?.values ?? null;
    let last: CurvesPayload | null = null;
    try {
      if (synced.settings === null || JSON.stringify(synced.settings) !== JSON.stringify(settings)) {
        synced.taught = false;
        last = await client.request('setCorrectionOptions', { mode: settings.mode, threshold: settings.threshold, widthFrames: settings.widthFrames, radiusScale: settings.radiusScale });
        if (!current()) return;
        synced.settings = { ...settings };
      }
      for (const frame of [...synced.keys.keys()]) {
        if (!keys.some((k) => k.frame === frame)) {
          synced.taught = false;
          last = await client.request('removeCorrection', { frame });
          if (!current()) return;
          synced.keys.delete(frame);
        }
      }
      for (const key of keys) {
        const had = synced.keys.get(key.frame);
        if (had && had.every((v, j) => v === key.values[j])) continue;
        if (key.values.length !== owner.shape.sliderNames.length) {
          throw new Error(`correction key at frame ${key.frame}: ${key.values.length} values for ${owner.shape.sliderNames.length} sliders`);
        }
        synced.taught = false;
        last = await client.request('setCorrection', { frame: key.frame, values: key.values.slice() });
        if (!current()) return;
        synced.keys.set(key.frame, key.values);
      }
      if (!last) {
        // Nothing to send; but the worker's curves may be a re-solve a newer edit cancelled (this one, which undid
        // that edit's change): teach again, so the curves are those of these keys, whatever the edits before.
        if (edit !== editCount) return;  // a newer edit's sync follows, and teaches
        if (!synced.taught) await teachAfterEdit(before, started, edit, userEdit);
        else correctionsStore.getState().setTeachPending(false);
        return;
      }
      applyPayload(last, started, userEdit ? before : undefined);
      if (edit === editCount) correctionsStore.getState().setBlendPending(false);
      // A newer edit came while this blend was in flight: its sync follows and teaches; a teach started here would
      // not be cancelled (that edit cancelled the teach before) and would hold the newer edit back for a whole
      // re-solve (seconds on a long take).
      if (edit !== editCount) return;
      await teachAfterEdit(before, started, edit, userEdit);
    } catch (error) {
      correctionsStore.getState().setBlendResult({ error: error instanceof Error ? error.message : String(error) });
      if (edit === editCount) correctionsStore.getState().setTeachPending(false);
    }
  };
  correctionsStore.getState().setBlendPending(true);
  correctionsStore.getState().setTeachPending(true);
  const tracked: Promise<void> = (syncing ? syncing.then(run) : run()).finally(() => {
    if (syncing !== tracked) return;
    syncing = null;
    correctionsStore.getState().setBlendPending(false);
    correctionsStore.getState().setTeachPending(false);
  });
  syncing = tracked;
  return tracked;
}

/** Resolves once the worker's blend reflects every correction edit made so far (and the timeline shows it). */
export function correctionsSynced(): Promise<void> {
  return syncing ?? Promise.resolve();
}

let wired = false;

/** Mirrors correction edits into the worker from now on (idempotent). */
export function startCorrectionSync(): void {
  if (wired) return;
  wired = true;
  correctionsStore.subscribe((state, previous) => {
    if (state.keys !== previous.keys || state.settings !== previous.settings) void syncCorrections();
  });
  // A new take invalidates the session's solve.
  performanceStore.subscribe((state, previous) => {
    if (currentPerformance(state) !== currentPerformance(previous)) session = null;
  });
  // So does a new rig, and with it the curves and the keys: they are the old rig's sliders (issue 31 item 1).
  let rigShown = loadedRig(appStore.getState().rig);
  appStore.subscribe((state, previous) => {
    if (state.rig === previous.rig) return;
    const rig = loadedRig(state.rig);
    if (!rig || rig === rigShown) return;  // loading, refused, or the rig on screen kept (a declined replacement)
    const had = rigShown;
    rigShown = rig;
    if (had) forgetRigWork();
  });
}

function loadedRig(status: ReturnType<typeof appStore.getState>['rig']): object | null {
  return status.state === 'loaded' ? status.rig : null;
}

/**
 * Another rig landed: the solve, its curves and the correction keys are the old rig's (its slider names), so they go,
 * like a new take's (timeline-store setTake, timeline-controller): the session first, so that no reply or sync in
 * flight brings them back, then the curves (the solve is not done: the workflow bar offers Solve), then the keys.
 * Inside a replacement (project-controller replace()) this is part of its one undoable edit, which restores them.
 */
function forgetRigWork(): void {
  session = null;
  abort?.abort();
  teachAbort?.abort();
  const timeline = timelineStore.getState();
  if (timeline.solved || timeline.curves || timeline.solve.state !== 'idle') {
    timelineStore.setState({ solved: null, untaught: null, curves: null, residuals: null, rejected: null, correctionMask: null, solve: timeline.solve.state === 'running' ? timeline.solve : { state: 'idle' } });
  }
  correctionsStore.getState().reset();
}
