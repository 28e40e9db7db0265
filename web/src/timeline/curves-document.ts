// The timeline's curves to and from files: the glissoir.curves JSON (the curves module's reader and writer in
// web/src/curves/: dense per-frame values, slider ranges, correction keys, solve settings and energies) and our
// curves CSV. Importing puts the curves on the timeline as the take's solve and lists the file's keys.
import type { CorrectionKeyRecord, SolveRecord } from '../curves/curves';
import { writeCurvesJson } from '../curves/curves-json';
import type { KeyReduction } from '../export/key-reduction';
import { readCurvesFile } from '../export/read-curves-file';
import type { SliderCurves } from '../export/slider-curves';
import { CORRECTION_MODES, SOLVE_DEFAULTS as SOLVER_DEFAULTS, TEACH_MODES, type CorrectionMode, type TeachMode } from '../solver/glissoir-api';
import { appStore } from '../store/app-store';
import { CORRECTION_DEFAULTS, RECORDED_CORRECTION_MODE_BEFORE_MODES, RECORDED_TEACH_BEFORE_TEACHING, correctionsStore, type CorrectionKey, type CorrectionSettings } from '../store/corrections-store';
import { timelineStore, type SolveSettings } from '../store/timeline-store';
import { rejectedSummary } from './error-strip';
import { currentSolvedFor, forgetSolve } from './solve-controller';

/** Correction keys by slider name, as the file stores them. */
export function keysToRecords(keys: CorrectionKey[], sliderNames: string[]): CorrectionKeyRecord[] {
  return keys.map((k) => ({ frame: k.frame, values: Object.fromEntries(sliderNames.map((name, j) => [name, k.values[j]])) }));
}

/** Records back to keys in the curves' slider order; a slider a record does not list keeps the curve's value. */
export function recordsToKeys(records: CorrectionKeyRecord[], curves: SliderCurves): CorrectionKey[] {
  const n = curves.sliderNames.length;
  return records.map((r) => ({
    frame: r.frame,
    values: Float64Array.from(curves.sliderNames, (name, j) => r.values[name] ?? curves.values[r.frame * n + j]),
  }));
}

function smoothSolvedWith(s: SolveSettings, solved: number | undefined): number {
  if (s.method !== 'fast') return 0;
  return solved ?? (s.smoothness === 'auto' ? 0 : s.smoothness);
}

/** The solve record of the file: the settings chosen and the energies reached. */
export function solveRecord(): SolveRecord {
  const { solveSettings: s, solve } = timelineStore.getState();
  const solver = appStore.getState().solver;
  const record: SolveRecord = {
    neutral: s.neutral,
    method: s.method,
    realign: s.realignEvery,
    // The smoothness solved with, as the CLI records it (smoothAuto: chosen from the tracking noise).
    smooth: smoothSolvedWith(s, solve.state === 'done' ? solve.summary.smoothness : undefined),
    ...(s.method === 'fast' && s.smoothness === 'auto' ? { smoothAuto: true } : {}),
    ...(s.method === 'fast' && s.refineNeutral > 0 ? { refineNeutral: s.refineNeutral } : {}),
    zoneWeights: s.zoneWeights,
    corrections: correctionsStore.getState().settings,
  };
  if ((record.smooth ?? 0) > 0) {
    record.smoothSweeps = SOLVER_DEFAULTS.smoothSweeps;
    record.temporal = s.temporal;
  }
  if (solve.state === 'done') {
    record.energyFixed = solve.summary.energyFixed;
    record.energyRealigned = solve.summary.energyRealigned;
    record.seconds = solve.summary.seconds;
    // The 'actor' neutral's identity and the sliders the map barely sees, named as the CLI's solve record names them.
    const identity = solve.summary.identity;
    if (identity) record.identity = { ...identity, asked: s.identity, ...(s.neutralFrames ? { neutralFrames: s.neutralFrames } : {}) };
    if (solve.summary.unseenSliders) record.unseenSliders = solve.summary.unseenSliders;
    // The points the robust weights rejected, as the CLI's record counts them (the app solves with the default).
    const { rejected } = timelineStore.getState();
    if (rejected) {
      const { points, frames } = rejectedSummary(rejected);
      record.robust = { on: SOLVER_DEFAULTS.robust, rejectedPoints: points, rejectedFrames: frames };
    }
  }
  if (solver.state === 'ready') record.solver = `glissoir ${solver.info.version}`;
  return record;
}

/** The JSON writer the Export panel uses: the shown curves, the keys and the solve record. */
export function curvesJsonWriter(): (curves: SliderCurves, reduction: KeyReduction | null) => string {
  return (curves, reduction) => writeCurvesJson(curves, reduction, keysToRecords(correctionsStore.getState().keys, curves.sliderNames), solveRecord());
}

function recordedMode(mode: unknown): CorrectionMode {
  if (mode === undefined) return RECORDED_CORRECTION_MODE_BEFORE_MODES;
  return CORRECTION_MODES.includes(mode as CorrectionMode) ? (mode as CorrectionMode) : CORRECTION_DEFAULTS.mode;
}

function recordedTeach(teach: unknown): TeachMode {
  if (teach === undefined) return RECORDED_TEACH_BEFORE_TEACHING;
  return TEACH_MODES.includes(teach as TeachMode) ? (teach as TeachMode) : CORRECTION_DEFAULTS.teach;
}

/** The blend settings the file's keys were made with (its solve record's `corrections`), the defaults if absent or unusable. */
export function recordedCorrectionSettings(solve: SolveRecord): CorrectionSettings {
  const c = solve.corrections as Partial<Record<keyof CorrectionSettings, unknown>> | undefined;
  const num = (v: unknown, fallback: number, ok: (x: number) => boolean) => (typeof v === 'number' && ok(v) ? v : fallback);
  return {
    // A record without a mode predates the choice: its keys were blended the thesis' way.
    // (The CLI's record has the key count in `corrections` and the mode in `correctionMode`.)
    mode: recordedMode(c?.mode ?? solve.correctionMode),
    threshold: num(c?.threshold, CORRECTION_DEFAULTS.threshold, (x) => x > 0 && x <= 1),
    widthFrames: num(c?.widthFrames, CORRECTION_DEFAULTS.widthFrames, (x) => x >= 0),
    radiusScale: num(c?.radiusScale, CORRECTION_DEFAULTS.radiusScale, (x) => x > 0),
    // A record without teach predates it (the CLI's record has it in `teach`).
    teach: recordedTeach(c?.teach ?? solve.teach),
  };
}

/**
 * Puts curves read from a file on the timeline, exactly as the file has them, with its keys; returns a one-line note.
 * Errors name the file. The solver's session holds the solve behind the previous curves, not the file's: it is
 * dropped first, so that no re-blend from it (one in flight, or one the new keys would start) replaces the file's
 * values. The keys and their settings arrive in one change (clearing them first showed the curves without the keys
 * until the solver's second reply); they blend again after the next solve.
 */
export function importCurvesFile(fileName: string, text: string): string {
  const { curves, corrections, solve } = readCurvesFile(fileName, text);
  const state = timelineStore.getState();
  if (state.take && state.take.frameCount !== curves.frameCount) {
    throw new Error(`${fileName}: ${curves.frameCount} frames, but the take on the timeline (${state.take.source}) has ${state.take.frameCount}`);
  }
  forgetSolve();
  if (!state.take) state.setTake({ frameCount: curves.frameCount, fps: curves.fps, startTime: curves.startTime, source: fileName });
  // Taken as the solve of what is on screen: a later change to it makes them out of date.
  timelineStore.getState().setSolved(curves, null, currentSolvedFor());
  correctionsStore.getState().load(recordsToKeys(corrections, curves), recordedCorrectionSettings(solve));
  const keyNote = corrections.length ? `, ${corrections.length} correction key(s)` : '';
  return `${fileName}: ${curves.frameCount} frames × ${curves.sliderNames.length} sliders at ${Number(curves.fps.toFixed(3))} fps${keyNote}`;
}
