// Live mode's state (framework-free zustand store, issue 29): the camera, what the live loop is doing, its figures
// (frames/s, latency camera frame → rig drawn, the solve's time), the neutral capture, the recording, and a
// recording a reload or crash interrupted. The per-frame values never go through it (the sliders store and the
// live stage's canvas take those); the figures are refreshed a few times a second.
import { createStore } from 'zustand/vanilla';

export type LivePhase = 'off' | 'starting' | 'capturing' | 'live' | 'error';

export interface LiveFigures {
  /** Frames tracked per second over the last few seconds. */
  trackFps: number;
  /** Camera frame → rig drawn, milliseconds: the last one and the median of the last few seconds. */
  latencyMs: number;
  latencyMedianMs: number;
  /** Face Mesh's time on a frame, and the worker's streaming solve's, milliseconds (medians). */
  trackMs: number;
  solveMs: number;
  framesTracked: number;
  framesSolved: number;
  framesWithoutFace: number;
  /** Solved with the directional model's forward filter (core/temporal.h T10). */
  filtered: boolean;
}

export const NO_FIGURES: LiveFigures = { trackFps: 0, latencyMs: 0, latencyMedianMs: 0, trackMs: 0, solveMs: 0, framesTracked: 0, framesSolved: 0, framesWithoutFace: 0, filtered: false };

export interface RecordingStatus {
  state: 'off' | 'recording' | 'saving';
  frames: number;
  seconds: number;
}

export interface LiveState {
  phase: LivePhase;
  /** What happened (an error names the camera's problem and the way back). */
  message: { kind: 'info' | 'error'; text: string } | null;
  cameras: { deviceId: string; label: string }[];
  deviceId: string | null;
  /** The camera's stream while live (the live stage shows it). */
  stream: MediaStream | null;
  /** Where the identity the live solve uses comes from: the stream's own frames as they come (the rolling identity,
   * from the first second's on), or a neutral capture. */
  identity: 'stream' | 'neutral' | null;
  /** A neutral capture in progress: frames so far of those it needs. */
  capture: { neutral: boolean; frames: number; needed: number } | null;
  figures: LiveFigures;
  recording: RecordingStatus;
  /** Recordings a reload or crash interrupted, offered back (project/recording-db.ts). */
  interrupted: { id: string; name: string; startedAt: number; frames: number; seconds: number }[];
  set(partial: Partial<Omit<LiveState, 'set'>>): void;
}

export const liveStore = createStore<LiveState>()((set) => ({
  phase: 'off',
  message: null,
  cameras: [],
  deviceId: null,
  stream: null,
  identity: null,
  capture: null,
  figures: NO_FIGURES,
  recording: { state: 'off', frames: 0, seconds: 0 },
  interrupted: [],
  set: (partial) => set(partial),
}));
