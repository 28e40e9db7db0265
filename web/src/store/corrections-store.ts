// Correction keyframes (thesis §3.4), framework-free: the keys the artist set (frame → slider values, in the curves'
// slider order), the blend settings, and an undo/redo history. Every edit is a named action that enters the
// history; the solve controller (timeline/solve-controller.ts) mirrors the keys into the solver worker, which blends
// them over the take, and writes the corrected curves into the timeline store.
import { createStore } from 'zustand/vanilla';
import { CORRECTION_MODES, DEFAULT_CORRECTION_MODE, DEFAULT_TEACH_MODE, TEACH_MODES, type CorrectionMode, type TeachMode, type TeachReport } from '../solver/glissoir-api';
import type { KeyInfluence } from '../solver/protocol';

/** Where the worker's teach-and-re-solve time went (protocol.ts TeachResponse.phases), milliseconds. */
export interface TeachPhases {
  teachMs: number;
  resolveMs: number;
  blendMs: number;
  residualsMs: number;
}

export interface CorrectionKey {
  frame: number;
  /** Slider values at the key, one per curves slider. */
  values: Float64Array;
}

export interface CorrectionSettings {
  /** 'offset': reached frames add the keys' corrections to their own solve; 'blend' (the thesis'): they take the keys' values. */
  mode: CorrectionMode;
  /** RBF activation a frame must reach (to some key) to be corrected, in (0, 1]. */
  threshold: number;
  /** Full width at half maximum of the Gaussian that smooths the mask, in frames (thesis: ten). */
  widthFrames: number;
  /** RBF width per key, as a multiple of the median distance from the key frame to all frames. */
  radiusScale: number;
  /** Whether and how the keys teach the solve the actor's face, after which the take is re-solved (core/teach.h). */
  teach: TeachMode;
}

/** The solver core's defaults (wasm/src/core/corrections.h); the mode is the CLI's too (DEFAULT_CORRECTION_MODE). */
export const CORRECTION_DEFAULTS: CorrectionSettings = { mode: DEFAULT_CORRECTION_MODE, threshold: 0.5, widthFrames: 10, radiusScale: 0.5, teach: DEFAULT_TEACH_MODE };
/** Files written before keys taught: their curves were made without it. */
export const RECORDED_TEACH_BEFORE_TEACHING: TeachMode = 'off';
/**
 * The mode of settings recorded before there was a choice (a project or curves file without one): the thesis' blend,
 * the only scheme then, so their keys blend as they were made.
 */
export const RECORDED_CORRECTION_MODE_BEFORE_MODES: CorrectionMode = 'blend';

/** Per key, the frames it pulls towards its values (activation ≥ threshold), as [first, last] runs (from the worker). */
export type { KeyInfluence } from '../solver/protocol';

interface Snapshot {
  label: string;
  keys: CorrectionKey[];
  settings: CorrectionSettings;
}

export interface CorrectionsState {
  keys: CorrectionKey[];
  settings: CorrectionSettings;
  influence: KeyInfluence[];
  /** Wall time of the last re-blend (worker round trip included), ms; null before any. */
  lastBlendMs: number | null;
  /** Of which the solver's own blend, ms. */
  lastSolverBlendMs: number | null;
  /** Of which putting the corrected curves on the timeline and the rig (main thread, synchronous part), ms. */
  lastApplyMs: number | null;
  /** Of the rest: the way to the worker (until it began the blend) and back (from its answer to the page's task). */
  lastBlendPath: { toWorkerMs: number; backMs: number } | null;
  /** From the edit to the curve editor's first draw of its re-blended curves, ms (redraw-timing.ts); null before any. */
  lastRedrawMs: number | null;
  blendError: string | null;
  /**
   * A key or settings edit is still being re-blended by the solver: the curves shown do not include it yet. Set in
   * the edit's own task (solve-controller.ts), cleared once the last re-blend is on the timeline (or has failed).
   */
  blendPending: boolean;
  /**
   * The keys are teaching the solve and the take is being re-solved (after the instant blend, which is shown
   * meanwhile); cleared once the re-solved take is on the timeline, or when there is nothing to teach.
   */
  teachPending: boolean;
  /** What the last teaching did, and how long the teach and re-solve took in the worker and end to end (ms). */
  lastTeach: (TeachReport & { solverMs: number; phases?: TeachPhases; helperUsed?: boolean; ms: number }) | null;
  /**
   * How much the last edit moved each frame: max over sliders of |curves after - curves before| (the instant blend,
   * then the re-solved take), shown in the key track. Null before any edit.
   */
  moved: Float32Array | null;
  past: Snapshot[];
  future: Snapshot[];

  /** Sets (or replaces) the key at a frame. */
  setKey(frame: number, values: ArrayLike<number>): void;
  removeKey(frame: number): void;
  /** Moves a key to another frame (replacing any key there). */
  moveKey(from: number, to: number): void;
  setSettings(settings: Partial<CorrectionSettings>): void;
  clearKeys(): void;
  /** Replaces the keys in one named edit (a partner's keys merged in: app/bundle-controller.ts). */
  replaceKeys(label: string, keys: CorrectionKey[]): void;
  undo(): void;
  redo(): void;
  /** Drops keys and history (a new take or a new solve of another take). */
  reset(): void;
  /**
   * Replaces keys and settings in one change, history dropped (curves opened from a file): never an empty key set
   * first, which the solver would re-blend and the timeline show between the two.
   */
  load(keys: CorrectionKey[], settings: CorrectionSettings): void;
  setBlendResult(result: { ms: number; solverMs: number; applyMs: number; influence: KeyInfluence[]; path?: { toWorkerMs: number; backMs: number } | null } | { error: string }): void;
  setRedrawMs(ms: number | null): void;
  setBlendPending(pending: boolean): void;
  setTeachPending(pending: boolean): void;
  /** What the keys taught, and the keys' reach as the re-solved take's blend computed it. */
  setTeachResult(result: (TeachReport & { solverMs: number; phases?: TeachPhases; helperUsed?: boolean; ms: number }) | { error: string }, influence?: KeyInfluence[]): void;
  setMoved(moved: Float32Array | null): void;
}

const byFrame = (a: CorrectionKey, b: CorrectionKey) => a.frame - b.frame;
const HISTORY_LIMIT = 200;

export const correctionsStore = createStore<CorrectionsState>()((set, get) => {
  /** Records the current state under `label`, then applies the change. */
  const commit = (label: string, next: Partial<Pick<CorrectionsState, 'keys' | 'settings'>>) => {
    const { keys, settings, past } = get();
    set({ ...next, past: [...past, { label, keys, settings }].slice(-HISTORY_LIMIT), future: [] });
  };
  return {
    keys: [],
    settings: { ...CORRECTION_DEFAULTS },
    influence: [],
    lastBlendMs: null,
    lastRedrawMs: null,
    lastSolverBlendMs: null,
    lastApplyMs: null,
    lastBlendPath: null,
    blendError: null,
    blendPending: false,
    teachPending: false,
    lastTeach: null,
    moved: null,
    past: [],
    future: [],

    setKey: (frame, values) => {
      if (!Number.isInteger(frame) || frame < 0) throw new Error(`correction key: frame must be a whole number ≥ 0, got ${frame}`);
      const key = { frame, values: Float64Array.from(values) };
      const exists = get().keys.some((k) => k.frame === frame);
      commit(exists ? `edit key at frame ${frame}` : `set key at frame ${frame}`, {
        keys: [...get().keys.filter((k) => k.frame !== frame), key].sort(byFrame),
      });
    },
    removeKey: (frame) => {
      if (!get().keys.some((k) => k.frame === frame)) return;
      commit(`delete key at frame ${frame}`, { keys: get().keys.filter((k) => k.frame !== frame) });
    },
    moveKey: (from, to) => {
      const key = get().keys.find((k) => k.frame === from);
      if (!key || from === to) return;
      commit(`move key from frame ${from} to ${to}`, {
        keys: [...get().keys.filter((k) => k.frame !== from && k.frame !== to), { frame: to, values: key.values }].sort(byFrame),
      });
    },
    setSettings: (partial) => {
      const settings = { ...get().settings, ...partial };
      if (!(settings.threshold > 0 && settings.threshold <= 1)) throw new Error(`corrections: threshold must be in (0, 1], got ${settings.threshold}`);
      if (!(settings.widthFrames >= 0)) throw new Error(`corrections: mask width must be ≥ 0 frames, got ${settings.widthFrames}`);
      if (!CORRECTION_MODES.includes(settings.mode)) throw new Error(`corrections: mode must be ${CORRECTION_MODES.join(' or ')}, got ${String(settings.mode)}`);
      if (!(settings.radiusScale > 0)) throw new Error(`corrections: RBF radius must be > 0, got ${settings.radiusScale}`);
      if (!TEACH_MODES.includes(settings.teach)) throw new Error(`corrections: teach must be ${TEACH_MODES.join(', ')}, got ${String(settings.teach)}`);
      commit('change correction settings', { settings });
    },
    clearKeys: () => {
      if (get().keys.length) commit('delete all keys', { keys: [] });
    },
    replaceKeys: (label, keys) => commit(label, { keys: [...keys].sort(byFrame) }),
    undo: () => {
      const { past, future, keys, settings } = get();
      const last = past[past.length - 1];
      if (!last) return;
      set({ keys: last.keys, settings: last.settings, past: past.slice(0, -1), future: [{ label: last.label, keys, settings }, ...future] });
    },
    redo: () => {
      const { past, future, keys, settings } = get();
      const next = future[0];
      if (!next) return;
      set({ keys: next.keys, settings: next.settings, past: [...past, { label: next.label, keys, settings }], future: future.slice(1) });
    },
    reset: () => set({ keys: [], settings: { ...CORRECTION_DEFAULTS }, influence: [], lastTeach: null, moved: null, lastBlendMs: null, lastSolverBlendMs: null, lastApplyMs: null, lastBlendPath: null, lastRedrawMs: null, blendError: null, past: [], future: [] }),
    load: (keys, settings) =>
      set({ keys: [...keys].sort(byFrame), settings: { ...settings }, influence: [], lastTeach: null, moved: null, lastBlendMs: null, lastSolverBlendMs: null, lastApplyMs: null, lastBlendPath: null, lastRedrawMs: null, blendError: null, past: [], future: [] }),
    setBlendResult: (result) =>
      'error' in result
        ? set({ blendError: result.error })
        : set({ lastBlendMs: result.ms, lastSolverBlendMs: result.solverMs, lastApplyMs: result.applyMs, lastBlendPath: result.path ?? null, influence: result.influence, blendError: null }),
    setRedrawMs: (ms) => set({ lastRedrawMs: ms }),
    setBlendPending: (blendPending) => {
      if (get().blendPending !== blendPending) set({ blendPending });
    },
    setTeachPending: (teachPending) => {
      if (get().teachPending !== teachPending) set({ teachPending });
    },
    setTeachResult: (result, influence) =>
      'error' in result ? set({ blendError: result.error }) : set({ lastTeach: result, blendError: null, ...(influence ? { influence } : {}) }),
    setMoved: (moved) => set({ moved }),
  };
});

/** The label of the edit that undo would revert, for the button's tooltip. */
export function undoLabel(state: CorrectionsState): string | null {
  return state.past.length ? state.past[state.past.length - 1].label : null;
}
