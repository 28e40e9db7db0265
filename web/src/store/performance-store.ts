// The loaded performance and the frame shown (framework-free zustand store). The Performance itself is held here
// by reference: it changes only when a file is loaded. The frame changes at human speed (the scrubber).
import { createStore } from 'zustand/vanilla';
import type { Performance } from '../domain/performance';

export type PerformanceStatus =
  | { state: 'none' }
  /** previous: the take on screen while the new file loads; it stays current until the new one is accepted. */
  | { state: 'loading'; name: string; previous: Performance | null }
  | { state: 'loaded'; performance: Performance }
  | { state: 'error'; message: string; previous: Performance | null };

export interface PerformanceState {
  status: PerformanceStatus;
  /** Index of the frame shown, 0 … frameCount − 1. */
  frame: number;
  setStatus(status: PerformanceStatus): void;
  setFrame(frame: number): void;
}

export const performanceStore = createStore<PerformanceState>()((set, get) => ({
  status: { state: 'none' },
  frame: 0,
  setStatus: (status) => set(status.state === 'loaded' ? { status, frame: 0 } : { status }),
  setFrame: (frame) => {
    const status = get().status;
    const count = status.state === 'loaded' ? status.performance.frameCount : 1;
    set({ frame: Math.max(0, Math.min(count - 1, Math.round(frame))) });
  },
}));

/**
 * The performance on screen: the loaded one, or the one kept while a new file loads and when it failed — a refused
 * file changes nothing (the take stays loaded, bound, solved and solvable).
 */
export function currentPerformance(state: PerformanceState): Performance | null {
  if (state.status.state === 'loaded') return state.status.performance;
  if (state.status.state === 'error' || state.status.state === 'loading') return state.status.previous;
  return null;
}
