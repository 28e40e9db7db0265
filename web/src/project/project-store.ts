// What the project bar shows (framework-free zustand): the last project message (saved, opened, restored, or why a
// file was refused) and the autosave state.
import { createStore } from 'zustand/vanilla';

export interface ProjectMessage {
  kind: 'info' | 'error';
  text: string;
}

export interface ProjectState {
  message: ProjectMessage | null;
  autosave: { state: 'off' } | { state: 'restoring' } | { state: 'saved'; at: string } | { state: 'error'; message: string; unsaved?: string[] } | { state: 'idle' };
  setMessage(message: ProjectMessage | null): void;
  setAutosave(autosave: ProjectState['autosave']): void;
}

export const projectStore = createStore<ProjectState>()((set) => ({
  message: null,
  autosave: { state: 'off' },
  setMessage: (message) => set({ message }),
  setAutosave: (autosave) => set({ autosave }),
}));
