// The app-wide undo/redo history over every edit a user makes to the project: correspondence bindings and zones,
// correction keys and their settings, solve settings. It sits on top of the stores' own local histories: each store
// still names its edits (correspondence "bind P36", corrections "set key at frame 40"); this module watches the
// stores, snapshots the editable state after each named change, and restores a snapshot — local histories included,
// so a panel's own Undo button stays consistent — without re-entering any history. Framework-free.
import { createStore } from 'zustand/vanilla';
import type { EditableMap } from '../correspondence/map-editor';
import { correctionsStore, type CorrectionsState } from '../store/corrections-store';
import { correspondenceStore, type CorrespondenceState } from '../store/correspondence-store';
import { timelineStore, type SolveSettings } from '../store/timeline-store';
import { neutralFramesLabel } from '../timeline/solve-notes';

export interface EditSnapshot {
  map: EditableMap | null;
  mapHistory: CorrespondenceState['history'];
  keys: CorrectionsState['keys'];
  correctionSettings: CorrectionsState['settings'];
  correctionsPast: CorrectionsState['past'];
  correctionsFuture: CorrectionsState['future'];
  solveSettings: SolveSettings;
}

/**
 * A change of the whole project (another take or rig opened over the user's work): undone and redone by restoring
 * the project as it was before and after it (project-controller.ts), not by a snapshot of the editable state.
 */
export interface ProjectSwap {
  undo(): Promise<void>;
  redo(): Promise<void>;
}

export interface HistoryEntry {
  label: string;
  swap?: ProjectSwap;
  before: EditSnapshot;
  after: EditSnapshot;
  /** When it was recorded (ms): quick repeats of the same setting (same mergeKey) merge into one entry. */
  at: number;
  mergeKey?: string;
}

export interface EditHistoryState {
  past: HistoryEntry[];
  future: HistoryEntry[];
}

const LIMIT = 300;
/** Repeated changes of one setting within this time (a slider drag) are one edit. */
const MERGE_MS = 1000;

export const historyStore = createStore<EditHistoryState>()(() => ({ past: [], future: [] }));

export function undoLabel(): string | null {
  const { past } = historyStore.getState();
  return past.length ? past[past.length - 1].label : null;
}

export function redoLabel(): string | null {
  return historyStore.getState().future[0]?.label ?? null;
}

function snapshot(): EditSnapshot {
  const c = correspondenceStore.getState();
  const k = correctionsStore.getState();
  return {
    map: c.map,
    mapHistory: c.history,
    keys: k.keys,
    correctionSettings: k.settings,
    correctionsPast: k.past,
    correctionsFuture: k.future,
    solveSettings: timelineStore.getState().solveSettings,
  };
}

let current: EditSnapshot = snapshot();
let applying = false;
/** A project swap in progress (being made, undone or redone): the stores' changes are its own, not edits. */
let swapping = 0;
let started = false;
const appliedListeners = new Set<(snap: EditSnapshot) => void>();

/** Called after undo/redo restored a snapshot (e.g. to recolour the point cloud's zones). */
export function onSnapshotApplied(listener: (snap: EditSnapshot) => void): () => void {
  appliedListeners.add(listener);
  return () => appliedListeners.delete(listener);
}

function record(label: string, mergeKey?: string): void {
  const after = snapshot();
  const { past } = historyStore.getState();
  const last = past[past.length - 1];
  const now = Date.now();
  if (mergeKey && last?.mergeKey === mergeKey && now - last.at < MERGE_MS) {
    historyStore.setState({ past: [...past.slice(0, -1), { ...last, label, after, at: now }], future: [] });
  } else {
    historyStore.setState({ past: [...past, { label, before: current, after, at: now, mergeKey }].slice(-LIMIT), future: [] });
  }
  current = after;
}

/** A change that is not an edit (a new take, a restored project): it becomes the new baseline. */
function rebase(clear: boolean): void {
  current = snapshot();
  if (clear) historyStore.setState({ past: [], future: [] });
}

const pointNames = (map: EditableMap | null) => map?.points.map((p) => p.name).join('\u0000') ?? null;

function mapChange(state: CorrespondenceState, previous: CorrespondenceState): void {
  if (state.map === previous.map) return;
  if (!state.map || !previous.map || pointNames(state.map) !== pointNames(previous.map)) return rebase(true);
  const grew = state.history.length > previous.history.length || (state.history.length > 0 && state.history[state.history.length - 1] !== previous.history[previous.history.length - 1] && state.history.length === previous.history.length);
  if (grew) return record(state.history[state.history.length - 1].label);
  if (state.history.length < previous.history.length) return record(`undo ${previous.history[previous.history.length - 1].label}`);
  rebase(false); // resetMap: a shipped or reloaded map replaces the fresh one
}

function correctionsChange(state: CorrectionsState, previous: CorrectionsState): void {
  if (state.keys === previous.keys && state.settings === previous.settings) return;
  if (state.past.length === 0 && state.future.length === 0) return rebase(false); // reset() for a new take
  if (state.past.length > previous.past.length || (state.past.length === previous.past.length && state.past.at(-1) !== previous.past.at(-1))) {
    const label = state.past[state.past.length - 1].label;
    if (state.future.length < previous.future.length) return record(`redo ${label}`);
    return record(label, label === 'change correction settings' ? 'corrections:settings' : undefined);
  }
  if (state.past.length < previous.past.length) return record(`undo ${previous.past[previous.past.length - 1].label}`);
  rebase(false);
}

function describeSettings(next: SolveSettings, previous: SolveSettings): [label: string, mergeKey: string | undefined] {
  const changed = (Object.keys(next) as (keyof SolveSettings)[]).filter((k) => JSON.stringify(next[k]) !== JSON.stringify(previous[k]));
  if (changed.length !== 1) return ['set solve settings', 'solve'];
  const k = changed[0];
  if (k === 'zoneWeights') return ['set zone weights', 'solve:zoneWeights'];
  if (k === 'neutralFrames') {
    const f = next.neutralFrames;
    // Button presses, each its own edit (no merging).
    return [f ? `mark ${neutralFramesLabel(f)}` : 'clear neutral frames', undefined];
  }
  return [`set ${k} to ${String(next[k])}`, `solve:${k}`];
}

/** Starts watching the stores (once). */
export function startEditHistory(): void {
  if (started) return;
  started = true;
  current = snapshot();
  correspondenceStore.subscribe((s, p) => {
    if (!applying && !swapping) mapChange(s, p);
  });
  correctionsStore.subscribe((s, p) => {
    if (!applying && !swapping) correctionsChange(s, p);
  });
  timelineStore.subscribe((s, p) => {
    if (applying || swapping || s.solveSettings === p.solveSettings) return;
    // A new take forgets its neutral frames (timeline-store setTake): not an edit.
    if (s.take !== p.take) return rebase(false);
    if (JSON.stringify(s.solveSettings) === JSON.stringify(p.solveSettings)) return rebase(false);
    record(...describeSettings(s.solveSettings, p.solveSettings));
  });
}

function apply(snap: EditSnapshot): void {
  applying = true;
  try {
    correspondenceStore.setState({ map: snap.map, history: snap.mapHistory });
    correctionsStore.setState({ keys: snap.keys, settings: snap.correctionSettings, past: snap.correctionsPast, future: snap.correctionsFuture });
    timelineStore.setState({ solveSettings: snap.solveSettings });
  } finally {
    applying = false;
  }
  current = snap;
  for (const listener of appliedListeners) listener(snap);
}

/**
 * Runs `change` (which replaces the take or the rig) as one undoable edit: the stores' changes while it runs are its
 * own, and when it returns a swap the entry is recorded with it (null: nothing was replaced, nothing recorded).
 */
export async function recordSwap(label: string, change: () => Promise<ProjectSwap | null>): Promise<boolean> {
  swapping++;
  let swap: ProjectSwap | null = null;
  try {
    swap = await change();
  } finally {
    swapping--;
    if (!swap) current = snapshot(); // refused or failed: whatever changed is no edit
  }
  if (!swap) return false;
  const after = snapshot();
  const { past } = historyStore.getState();
  historyStore.setState({ past: [...past, { label, swap, before: current, after, at: Date.now() }].slice(-LIMIT), future: [] });
  current = after;
  return true;
}

async function runSwap(entry: HistoryEntry, direction: 'undo' | 'redo'): Promise<void> {
  swapping++;
  try {
    await entry.swap![direction]();
  } finally {
    swapping--;
    current = snapshot();
    for (const listener of appliedListeners) listener(current);
  }
}

/** Whether a project swap is being made or undone (the app waits before the next one). */
export function swapInProgress(): boolean {
  return swapping > 0;
}

/**
 * Reverts the last edit; returns its label (null when there is nothing to undo) and, for a project swap, the
 * promise of its restore (done: the stores hold the project from before it).
 */
export function undo(): string | null {
  return undoStep().label;
}

export function undoStep(): { label: string | null; done: Promise<void> } {
  const { past, future } = historyStore.getState();
  const entry = past[past.length - 1];
  if (!entry || swapping) return { label: null, done: Promise.resolve() };
  historyStore.setState({ past: past.slice(0, -1), future: [entry, ...future] });
  if (entry.swap) return { label: entry.label, done: runSwap(entry, 'undo') };
  apply(entry.before);
  return { label: entry.label, done: Promise.resolve() };
}

export function redo(): string | null {
  return redoStep().label;
}

export function redoStep(): { label: string | null; done: Promise<void> } {
  const { past, future } = historyStore.getState();
  const entry = future[0];
  if (!entry || swapping) return { label: null, done: Promise.resolve() };
  historyStore.setState({ past: [...past, entry], future: future.slice(1) });
  if (entry.swap) return { label: entry.label, done: runSwap(entry, 'redo') };
  apply(entry.after);
  return { label: entry.label, done: Promise.resolve() };
}

/** A new project: the current state is the baseline, nothing to undo. */
export function clearHistory(): void {
  rebase(true);
}

/** Whether a key event is an undo (Ctrl/Cmd+Z) or redo (Ctrl/Cmd+Shift+Z, Ctrl+Y) shortcut. */
export function historyShortcut(event: Pick<KeyboardEvent, 'key' | 'ctrlKey' | 'metaKey' | 'shiftKey' | 'altKey'>): 'undo' | 'redo' | null {
  if (!(event.ctrlKey || event.metaKey) || event.altKey) return null;
  const key = event.key.toLowerCase();
  if (key === 'z') return event.shiftKey ? 'redo' : 'undo';
  if (key === 'y' && !event.shiftKey) return 'redo';
  return null;
}
