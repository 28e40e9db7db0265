// The face tracker's state (framework-free zustand store): what the tracker is doing, its progress, and what the
// last tracking found (frames without a face). The tracked take itself goes to the performance store like any take.
import { createStore } from 'zustand/vanilla';
import { DEFAULT_TRACKER_MODE, type TrackerMode } from '../tracking/tracker-protocol';

export type TrackingPhase = 'idle' | 'loading' | 'tracking' | 'done' | 'cancelled' | 'error';

export interface TrackingState {
  phase: TrackingPhase;
  frames: number;
  total: number;
  framesPerSecond: number;
  message: { kind: 'info' | 'error'; text: string } | null;
  /** The last tracked take, as the file it was imported from (to save it), and its video. */
  lastTake: { file: File; video: string; missing: [number, number][]; framesPerSecond: number } | null;
  /** Draw the take's points over the reference video (takes with a camera: Face Mesh geometry). */
  showPoints: boolean;
  /** How Face Mesh runs (tracker-protocol.ts TrackerMode): the refined landmarks or its face geometry. */
  mode: TrackerMode;
  set(partial: Partial<Omit<TrackingState, 'set'>>): void;
}

export const trackingStore = createStore<TrackingState>()((set) => ({
  phase: 'idle',
  frames: 0,
  total: 0,
  framesPerSecond: 0,
  message: null,
  lastTake: null,
  showPoints: true,
  mode: DEFAULT_TRACKER_MODE,
  set: (partial) => set(partial),
}));
