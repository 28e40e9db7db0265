// The notes that travel with a bundle (docs/bundle.md): what the studio asks of the partner and what the partner
// answers. Typed in the project panel, written into the next bundle saved, shown again when a bundle is opened.
// Framework-free zustand store.
import { createStore } from 'zustand/vanilla';

export interface BundleNotesState {
  notes: string;
  setNotes(notes: string): void;
}

export const bundleNotesStore = createStore<BundleNotesState>()((set) => ({
  notes: '',
  setNotes: (notes) => set({ notes }),
}));
