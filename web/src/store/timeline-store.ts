// The timeline's state, framework-free (zustand vanilla): the take being reviewed, its automatic and corrected
// curves, per-frame residuals, the sliders shown in the curve editor and its view. All of it changes at human speed
// (a solve, an edit, a zoom). The playhead does not live here: it is the PlaybackClock below, read by the render
// loop and by the few widgets that show the frame number (STYLE.md).
import { createStore } from 'zustand/vanilla';
import type { SliderCurves } from '../export/slider-curves';
import { PlaybackClock } from '../timeline/playback-clock';
import { fullView, type ViewRange } from '../timeline/view-range';
import type { SolvedFor } from '../timeline/solve-freshness';
import { defaultSelection } from '../timeline/curve-selection';

export const playbackClock = new PlaybackClock();

export interface TimelineTake {
  frameCount: number;
  fps: number;
  /** Time of frame 0 in seconds. */
  startTime: number;
  /** Where it came from (file name), for messages and exports. */
  source: string;
}

import { DEFAULT_NEUTRAL, SOLVE_DEFAULTS as SOLVER_DEFAULTS, type IdentityMode, type NeutralMethod, type ReportedIdentityMode, type RestFrames, type TemporalModelName } from '../solver/glissoir-api';
export type { IdentityMode, NeutralMethod };
export type SolveMethod = 'fast' | 'reference';

/** What the artist chooses before a solve (METHOD.md: neutral §3.3.1, realignment §3.3.2, optimiser). */
export interface SolveSettings {
  neutral: NeutralMethod;
  method: SolveMethod;
  /** Realign every N iterations (0: never). */
  realignEvery: number;
  /** Temporal smoothing weight (fast optimiser only, dimensionless, ≥ 0), or 'auto': from the tracking noise the
   * actor neutral's identity estimation measures (none on a clean take; core/identity.h). */
  smoothness: number | 'auto';
  /** How the smoothing weighs the change between frames (core/temporal.h): 'directional' (the default), 'coupled', or
   * 'global', the thesis' one weight for every slider. */
  temporal: TemporalModelName;
  /** Rounds of neutral refinement after the first solve, each followed by a new solve (fast only; beyond the thesis). */
  refineNeutral: number;
  /** Weight of each zone's points in the energy, by zone id (1 when absent). */
  zoneWeights: Record<string, number>;
  /** With the 'actor' neutral: how the actor's identity is estimated (core/identity.h). */
  identity: IdentityMode;
  /** Frames [first, last] the artist marked as the actor's neutral ("neutral here"), or null. */
  neutralFrames: [number, number] | null;
}

// Realign every iteration: the thesis found 1 best on sparse tracking (METHOD.md). The neutral, the identity mode
// and the smoothing ('auto') are the solver's own defaults (glissoir-api.ts), shared with the CLI.
export const SOLVE_DEFAULTS: SolveSettings = {
  neutral: DEFAULT_NEUTRAL,
  method: 'fast',
  realignEvery: 1,
  smoothness: SOLVER_DEFAULTS.smooth,
  temporal: SOLVER_DEFAULTS.temporal,
  refineNeutral: 0,
  zoneWeights: {},
  identity: SOLVER_DEFAULTS.identity,
  neutralFrames: null,
};

export interface SolveSummary {
  method: SolveMethod;
  frames: number;
  seconds: number;
  framesPerSecond: number;
  /** Energy against the fixed target and against the realigned one (METHOD.md: report both). */
  energyFixed: number;
  energyRealigned: number;
  iterations: number;
  /**
   * With the 'actor' neutral: the identity mode that ran, the offset's RMS and what the model still misses of the
   * actor (rig units, per coordinate), and the visibility threshold the solve applied (share of the face's radius).
   */
  identity?: { mode: ReportedIdentityMode; offsetRms: number; mismatch?: number; minVisibility?: number; restFrames?: RestFrames[] };
  /** The temporal smoothness solved with (the setting, or what 'auto' chose). */
  smoothness?: number;
  /** Sliders this map barely sees (regularised toward rest), by name. */
  unseenSliders?: string[];
  /** The rig's slider count, and the map's bound and total points: whether the points bound can see the rig. */
  sliderCount?: number;
  points?: { bound: number; total: number };
  /** The face's width in rig units (fit-words.ts): distances are shown as a share of it. */
  faceWidth?: number;
  /** Where the worker's time went (SolveResponse.phases). */
  phases?: { identityMs: number; passesMs: number; readoutMs: number; progressReports: number };
}

export type SolveStatus =
  | { state: 'idle' }
  | { state: 'running'; done: number; total: number; framesPerSecond: number; phase: string; unit?: 'frames' | 'iterations' }
  | { state: 'done'; summary: SolveSummary }
  | { state: 'cancelled' }
  | { state: 'error'; message: string };

export interface TimelineState {
  take: TimelineTake | null;
  /** The automatic solve, before corrections. */
  solved: SliderCurves | null;
  /** The automatic solve before keys taught it (the one setSolved gave; setTaught keeps it): what the keys were set
   * against, so the curve editor's "keyed" names the sliders a key changes, not those the re-solve moved. */
  untaught: SliderCurves | null;
  /** What `solved` was solved for (timeline/solve-freshness.ts): a change since makes the curves out of date. */
  solvedFor: SolvedFor | null;
  /** What is shown, played and exported: the solve with the correction keys blended in. */
  curves: SliderCurves | null;
  /** Per-frame fit residual (RMS distance between target and fitted rig points), P values. */
  residuals: Float32Array | null;
  /** Per frame, the tracked points the solve's robust weights rejected (a glitch), P values; marked on the error strip. */
  rejected: Int32Array | null;
  /** Per-frame correction mask in [0, 1] (how much of the corrected blend each frame takes), P values. */
  correctionMask: Float32Array | null;
  /** Sliders drawn in the curve editor, by name. */
  selected: string[];
  /** While one curve is soloed: the selection to bring back when the solo ends. */
  soloRestore: string[] | null;
  view: ViewRange | null;
  /** Show the tracked points and the fitted rig points in the viewer. */
  showPoints: boolean;
  /** Colour the current frame's points by their residual. */
  showResiduals: boolean;
  solveSettings: SolveSettings;
  solve: SolveStatus;

  setSolveSettings(settings: Partial<SolveSettings>): void;
  setSolveStatus(status: SolveStatus): void;
  setTake(take: TimelineTake | null): void;
  /**
   * New automatic curves, solved for `solvedFor` (null: not known, never shown as out of date). `unseen`: the sliders
   * the map cannot see, left out of the default selection (timeline/curve-selection.ts). `rejected`: per frame, the
   * points the robust weights rejected (the error strip marks them).
   */
  setSolved(solved: SliderCurves, residuals: Float32Array | null, solvedFor?: SolvedFor | null, unseen?: readonly string[], rejected?: Int32Array | null): void;
  setCorrected(curves: SliderCurves, mask: Float32Array | null): void;
  /** The take re-solved after keys taught it: new automatic curves, their residuals and blend; view and selection kept. */
  setTaught(solved: SliderCurves, residuals: Float32Array | null, curves: SliderCurves, mask: Float32Array | null, rejected?: Int32Array | null): void;
  setSelected(names: string[]): void;
  toggleSelected(name: string): void;
  /** Shows that one curve alone; soloing it again (or another toggle) brings the selection back. */
  toggleSolo(name: string): void;
  setView(view: ViewRange): void;
  resetView(): void;
  setShowPoints(show: boolean): void;
  setShowResiduals(show: boolean): void;
  clear(): void;
}

function viewFor(curves: SliderCurves): ViewRange {
  const lo = Math.min(...curves.ranges.map((r) => r[0]));
  const hi = Math.max(...curves.ranges.map((r) => r[1]));
  return fullView(curves.frameCount, Number.isFinite(lo) ? lo : 0, Number.isFinite(hi) ? hi : 1);
}

export const timelineStore = createStore<TimelineState>()((set, get) => ({
  take: null,
  solved: null,
  untaught: null,
  solvedFor: null,
  curves: null,
  residuals: null,
  rejected: null,
  correctionMask: null,
  selected: [],
  soloRestore: null,
  view: null,
  showPoints: false,
  showResiduals: true,
  solveSettings: { ...SOLVE_DEFAULTS },
  solve: { state: 'idle' },

  setSolveSettings: (settings) => set({ solveSettings: { ...get().solveSettings, ...settings } }),
  setSolveStatus: (solve) => set({ solve }),
  setTake: (take) => {
    // Neutral frames marked on one take mean nothing on another (and may lie past its end).
    const settings = get().solveSettings;
    const solveSettings = settings.neutralFrames ? { ...settings, neutralFrames: null } : settings;
    // The last solve's summary is another take's: a new take has none (the solve panel says so, not old figures).
    const solve = get().solve.state === 'running' ? get().solve : { state: 'idle' as const };
    set({ take, solved: null, untaught: null, solvedFor: null, curves: null, residuals: null, rejected: null, correctionMask: null, view: take ? fullView(take.frameCount) : null, solveSettings, solve });
    if (take) playbackClock.setTake(take.frameCount, take.fps);
  },
  setSolved: (solved, residuals, solvedFor = null, unseen = [], rejected = null) => {
    const keepSelection = get().selected.filter((name) => solved.sliderNames.includes(name));
    set({
      solved,
      untaught: solved,
      solvedFor,
      curves: solved,
      residuals,
      rejected,
      correctionMask: null,
      selected: keepSelection.length ? keepSelection : defaultSelection(solved, unseen),
      view: get().curves && get().view ? get().view : viewFor(solved),
    });
    playbackClock.setTake(solved.frameCount, solved.fps);
  },
  setCorrected: (curves, mask) => set({ curves, correctionMask: mask }),
  setTaught: (solved, residuals, curves, mask, rejected = null) => set({ solved, residuals, rejected, curves, correctionMask: mask }),
  setSelected: (selected) => set({ selected, soloRestore: null }),
  toggleSelected: (name) => {
    const selected = get().selected;
    set({ selected: selected.includes(name) ? selected.filter((s) => s !== name) : [...selected, name], soloRestore: null });
  },
  toggleSolo: (name) => {
    const { selected, soloRestore } = get();
    if (soloRestore && selected.length === 1 && selected[0] === name) set({ selected: soloRestore, soloRestore: null });
    else set({ selected: [name], soloRestore: soloRestore ?? selected });
  },
  setView: (view) => set({ view }),
  resetView: () => {
    const { curves, take } = get();
    if (curves) set({ view: viewFor(curves) });
    else if (take) set({ view: fullView(take.frameCount) });
  },
  setShowPoints: (showPoints) => set({ showPoints }),
  setShowResiduals: (showResiduals) => set({ showResiduals }),
  clear: () => set({ take: null, solved: null, untaught: null, solvedFor: null, curves: null, residuals: null, rejected: null, correctionMask: null, selected: [], view: null }),
}));
