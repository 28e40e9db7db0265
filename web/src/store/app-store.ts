// The app's state, framework-free (zustand vanilla store) so that non-React code (viewer, test hook) can read and
// subscribe to it. Per-frame values never go through here: only what changes at human speed.
import { createStore } from 'zustand/vanilla';
import type { SolverInfo } from '../solver/protocol';

export type SolverStatus =
  | { state: 'starting' }
  | { state: 'ready'; info: SolverInfo }
  | { state: 'error'; message: string };

export interface RigSummary {
  name: string;
  meshes: number;
  vertices: number;
  morphTargets: number;
  joints: number;
}

export type RigStatus =
  | { state: 'none' }
  | { state: 'loading'; name: string }
  | { state: 'loaded'; rig: RigSummary; notes: string[] }
  | { state: 'error'; message: string; previous: RigSummary | null };

export interface AppState {
  solver: SolverStatus;
  rig: RigStatus;
  /** The 3D view's overlays (tracked points, bindings) shown over the rig, or hidden to see the face alone (P). */
  showViewerPoints: boolean;
  /** The viewer turns the head by the solved head rotation at the timeline's frame, when the curves carry one. */
  showHeadMotion: boolean;
  setSolver(status: SolverStatus): void;
  setRig(status: RigStatus): void;
  setShowViewerPoints(show: boolean): void;
  setShowHeadMotion(show: boolean): void;
}

export const appStore = createStore<AppState>()((set) => ({
  solver: { state: 'starting' },
  rig: { state: 'none' },
  showViewerPoints: true,
  showHeadMotion: true,
  setSolver: (solver) => set({ solver }),
  setRig: (rig) => set({ rig }),
  setShowViewerPoints: (showViewerPoints) => set({ showViewerPoints }),
  setShowHeadMotion: (showHeadMotion) => set({ showHeadMotion }),
}));
