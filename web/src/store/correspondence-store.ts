// The correspondence editor's state (framework-free zustand store): the map being edited, with named edits kept
// for undo, the selected and hovered points, a pending auto-suggest proposal, and the last message.
import { createStore } from 'zustand/vanilla';
import type { Suggestion } from '../correspondence/auto-suggest';
import type { EditableMap } from '../correspondence/map-editor';

export interface EditorMessage {
  kind: 'info' | 'error';
  text: string;
  /** The technical detail, for the message's tooltip (the text says it for the user). */
  detail?: string;
}

export interface CorrespondenceState {
  map: EditableMap | null;
  /** Undo history: the maps before each named edit, most recent last. */
  history: { label: string; map: EditableMap }[];
  selected: string | null;
  hovered: string | null;
  suggestion: Suggestion | null;
  /** Cloud placement: beside the rig, or over it (needs an alignment from the bound points). */
  placement: 'beside' | 'over';
  allLinks: boolean;
  message: EditorMessage | null;
  /**
   * Bind mode: a click on the rig binds the selected point (then the next one in picking order is selected). Off, a
   * click on the rig never changes the map (it starts an orbit, or nothing); Alt+click binds once either way.
   */
  bindMode: boolean;
  setBindMode(on: boolean): void;
  /** Replaces the map without history (a new performance or rig). */
  resetMap(map: EditableMap | null): void;
  /** A named edit: the previous map goes to the history. */
  editMap(label: string, map: EditableMap): void;
  undo(): void;
  select(name: string | null): void;
  hover(name: string | null): void;
  setSuggestion(suggestion: Suggestion | null): void;
  setPlacement(placement: 'beside' | 'over'): void;
  setAllLinks(allLinks: boolean): void;
  setMessage(message: EditorMessage | null): void;
}

const HISTORY_LIMIT = 100;

export const correspondenceStore = createStore<CorrespondenceState>()((set, get) => ({
  map: null,
  history: [],
  selected: null,
  hovered: null,
  suggestion: null,
  placement: 'beside',
  allLinks: false,
  message: null,
  bindMode: false,
  setBindMode: (bindMode) => {
    if (get().bindMode !== bindMode) set({ bindMode });
  },
  resetMap: (map) => set({ map, history: [], selected: null, hovered: null, suggestion: null, bindMode: false }),
  editMap: (label, map) => {
    const { map: previous, history } = get();
    set({ map, history: previous ? [...history, { label, map: previous }].slice(-HISTORY_LIMIT) : history });
  },
  undo: () => {
    const { history } = get();
    const last = history[history.length - 1];
    if (last) set({ map: last.map, history: history.slice(0, -1), message: { kind: 'info', text: `undid: ${last.label}` } });
  },
  select: (selected) => set({ selected }),
  hover: (hovered) => set({ hovered }),
  setSuggestion: (suggestion) => set({ suggestion }),
  setPlacement: (placement) => set({ placement }),
  setAllLinks: (allLinks) => set({ allLinks }),
  setMessage: (message) => set({ message }),
}));
