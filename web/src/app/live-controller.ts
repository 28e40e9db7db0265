// Live mode (issue 29 item 1, docs/tracking.md "Live"): a camera drives the rig on screen. Each camera frame (the
// <video> of the camera's stream, requestVideoFrameCallback) goes as an ImageBitmap to the live tracker (Face Mesh in
// the tracker document, tracking/live-tracker.ts); its points, in the solver's order (the map that binds Face Mesh's
// 468 points to this rig), go to the worker's streaming solve (solver/live-solve.ts: causal, the offline defaults);
// its sliders land in the sliders store and the head rotation on the head node, and the next draw of the rig closes
// the latency measured from the camera frame's capture. A frame that comes while the tracker is busy is dropped, so
// the rig is never more than one tracking behind. The first second of frames with a face gives the identity the
// stream starts with, re-estimated on the stream's frames as they come (live-solve.ts, the rolling identity);
// "Capture neutral" takes the next second as the actor's neutral ("Neutral here" offline), kept from then on. Face
// Mesh runs in the tracker's default mode, as on a video (DEFAULT_TRACKER_MODE, 'refined'): the refined landmarks,
// unprojected through a camera estimated as a take's (take-camera.ts) on the first capture's frames, then fixed for
// the session (causal: no later frame changes it); a recording's take holds the same landmarks through the same
// camera, so its offline solve sees the points the live solve saw.
// Live mode leaves the take, the curves and the map as they were: leaving it puts the sliders back.
import type { CorrespondenceMap } from '../domain/correspondence';
import type { RigSpace } from '../domain/rig-space';
import { parseMap } from '../correspondence/map-io';
import type { StreamFrameResult } from '../solver/glissoir-api';
import { LIVE_MIN_CAPTURE_FRAMES } from '../solver/live-solve';
import { correspondenceStore } from '../store/correspondence-store';
import { liveStore, NO_FIGURES, type LiveFigures } from '../store/live-store';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { slidersStore } from '../store/sliders-store';
import { gatherSolveInputs } from '../timeline/solve-inputs';
import { holdTimelineForLive } from '../timeline/timeline-controller';
import { FACE_MESH_VERTICAL_FOV_DEGREES } from '../performance/read-mediapipe-json';
import { faceGeometryPoints, geometryPerformance, landmarkPerformance, landmarkPoints, meshIndices, solverPoints } from '../tracking/live-points';
import { LiveTracker } from '../tracking/live-tracker';
import { estimateTakeCamera } from '../tracking/take-camera';
import { DEFAULT_TRACKER_MODE, FACE_MESH_POINTS, type LiveTrackedFrame, type TrackerMode } from '../tracking/tracker-protocol';
import { appController } from './app-controller';
import { CameraError, listCameras, openCamera } from './camera';
import { focusKind } from './key-focus';
import { LiveRecorder } from './live-recorder';
import { LiveViewerPoints } from './live-viewer-points';
import { performanceController } from './performance-controller';

/** The capture the live solve starts from: at least this long, and LIVE_MIN_CAPTURE_FRAMES frames with a face. */
export const CAPTURE_SECONDS = 1;
/** The figures' window, and how often they are refreshed. */
const WINDOW_MS = 3000;
const FIGURES_EVERY_MS = 250;
/** Live frames kept for the test hook and the benchmark (their capture time and sliders). */
const HISTORY = 4000;

interface LiveInputs {
  space: RigSpace;
  /** For each solver point, its index among Face Mesh's 468. */
  indices: Int32Array;
  /** For each of the space's sliders, its index in the sliders store (-1: not a slider on screen). */
  sliderIndex: Int32Array;
}

export interface LiveHistoryFrame {
  index: number;
  captureTime: number;
  drawnAt: number | null;
  /** The frame's index in the recording being made, -1 when none. */
  recorded: number;
  /** The space's sliders (LiveController.sliderNames). */
  sliders: Float64Array;
  filtered: boolean;
  /** The rolling identity's re-estimates applied so far (run on the worker's live helper, off the frame path). */
  identityUpdates: number;
}

/** A frame tracked with a face: the face geometry (mode 'geometry') or the refined landmarks (mode 'refined'). */
interface LiveFace {
  mesh: Float32Array | null;
  pose: Float32Array | null;
  landmarks: Float32Array | null;
}

interface LiveSolveFrame {
  points: Float32Array;
  captureTime: number;
  index: number;
  recorded: number;
}

const median = (values: number[]) => {
  if (!values.length) return 0;
  const s = [...values].sort((a, b) => a - b);
  return s[s.length >> 1];
};

class LiveController {
  private stream: MediaStream | null = null;
  private video: HTMLVideoElement | null = null;
  private tracker: LiveTracker | null = null;
  private map: CorrespondenceMap | null = null;
  private inputs: LiveInputs | null = null;
  private run = 0;
  private frameIndex = 0;
  private grabbing = false;
  private capture: { neutral: boolean; start: number; frames: LiveFace[]; size: { width: number; height: number } } | null = null;
  /** The tracker's mode (a video's default), and the live camera's vertical field of view in mode 'refined':
   * estimated on the first capture's frames, then fixed (null before; the points shown meanwhile go through Face
   * Mesh's 63°). */
  readonly mode: TrackerMode = DEFAULT_TRACKER_MODE;
  camera: { verticalFovDegrees: number; from: string; frames: number } | null = null;
  private begun = false;
  private solving = false;
  private queued: LiveSolveFrame | null = null;
  private awaitingDraw: LiveHistoryFrame | null = null;
  private removeDrawHook: (() => void) | null = null;
  private stats = { tracked: [] as number[], trackMs: [] as number[], solveMs: [] as number[], latency: [] as { at: number; ms: number }[], lastLatency: 0, framesTracked: 0, framesSolved: 0, noFace: 0, filtered: false };
  private figuresAt = 0;
  private pointListeners = new Set<(points: Float32Array | null, width: number, height: number, verticalFovDegrees: number) => void>();
  readonly history: LiveHistoryFrame[] = [];
  sliderNames: string[] = [];
  recorder: LiveRecorder | null = null;
  /** The capture the live solve began on: solver points, frame-major (the test hook's, to replay a run in Node). */
  lastCapture: { positions: Float32Array; frameCount: number; pointNames: string[] } | null = null;
  /** The live points in the viewer, in place of the take's (live-viewer-points.ts). */
  viewerPoints: LiveViewerPoints | null = null;

  /** The live stage's overlay: the newest frame's 468 points (metres, the camera's space), null without a face, and
   * the vertical field of view of the camera they are in. */
  onPoints(listener: (points: Float32Array | null, width: number, height: number, verticalFovDegrees: number) => void): () => void {
    this.pointListeners.add(listener);
    return () => this.pointListeners.delete(listener);
  }

  /** Why live mode cannot start now, or null. */
  readiness(): string | null {
    if (!appController.rig) return 'load a rig first';
    if (!appController.solver) return 'the solver has not started';
    return null;
  }

  async start(deviceId: string | null = liveStore.getState().deviceId): Promise<boolean> {
    const phase = liveStore.getState().phase;
    if (phase === 'starting' || phase === 'capturing' || phase === 'live') return false;
    const problem = this.readiness();
    if (problem) {
      liveStore.getState().set({ phase: 'error', message: { kind: 'error', text: `Live mode cannot start: ${problem}.` } });
      return false;
    }
    const run = ++this.run;
    liveStore.getState().set({ phase: 'starting', message: { kind: 'info', text: 'opening the camera…' }, figures: NO_FIGURES, identity: null, capture: null });
    try {
      const map = await this.liveMap();
      const stream = await openCamera(deviceId);
      if (run !== this.run) {
        stream.getTracks().forEach((t) => t.stop());
        return false;
      }
      this.stream = stream;
      const video = document.createElement('video');
      video.muted = true;
      video.playsInline = true;
      video.srcObject = stream;
      this.video = video;
      await video.play();
      liveStore.getState().set({ stream, cameras: await listCameras().catch(() => []), deviceId: stream.getVideoTracks()[0]?.getSettings().deviceId ?? deviceId, message: { kind: 'info', text: 'loading the face tracker…' } });
      const { tracker } = await LiveTracker.open((error) => this.fail(run, error), this.mode);
      if (run !== this.run) {
        tracker.close();
        return false;
      }
      this.tracker = tracker;
      this.map = map;
      this.viewerPoints?.dispose();
      this.viewerPoints = new LiveViewerPoints(map);
      this.inputs = null;
      this.begun = false;
      this.camera = null;
      this.frameIndex = 0;
      this.history.length = 0;
      this.stats = { tracked: [], trackMs: [], solveMs: [], latency: [], lastLatency: 0, framesTracked: 0, framesSolved: 0, noFace: 0, filtered: false };
      holdTimelineForLive(true);
      this.removeDrawHook = appController.viewer?.onAfterRender((drawnAt) => this.drawn(drawnAt)) ?? null;
      window.addEventListener('keydown', this.onKey);
      this.beginCapture(false);
      this.watch(run);
      return true;
    } catch (error) {
      if (run === this.run) this.fail(run, error as Error);
      return false;
    }
  }

  /** The map that binds Face Mesh's points to the rig: the one on screen when it does (it binds the take on screen,
   * so only when that take is Face Mesh's: another layout's points may be named P0… too, OpenFace's 68 are), else
   * the shipped one. */
  private async liveMap(): Promise<CorrespondenceMap> {
    const current = correspondenceStore.getState().map;
    const bound = current?.points.filter((p) => p.vertex) ?? [];
    const faceMesh = currentPerformance(performanceStore.getState())?.layout === 'mediapipe-468';
    if (current && faceMesh && bound.length >= 3 && bound.every((p) => /^P\d+$/.test(p.name))) return current;
    const rig = appController.rig!.name;
    // The layout's map, not the demo take's own (the demo take's is OpenFace's: its P0… are not Face Mesh's).
    const file = await performanceController.layoutMapFor(rig, 'mediapipe-468');
    if (!file)
      throw new Error(`no map binds Face Mesh's 468 points to ${rig}: track a face video, bind its points to the rig (Correspondence), then start live mode`);
    const response = await fetch(`rigs/${file}`);
    if (!response.ok) throw new Error(`rigs/${file}: HTTP ${response.status}`);
    return parseMap(await response.text(), file);
  }

  private beginCapture(neutral: boolean): void {
    this.capture = { neutral, start: performance.now(), frames: [], size: { width: 0, height: 0 } };
    liveStore.getState().set({
      phase: this.begun ? 'live' : 'capturing',
      capture: { neutral, frames: 0, needed: LIVE_MIN_CAPTURE_FRAMES },
      message: { kind: 'info', text: neutral ? 'hold a neutral face…' : 'finding the face…' },
    });
  }

  /** "Capture neutral": the next second of frames is the actor's neutral, the identity the live solve uses. */
  captureNeutral(): void {
    const phase = liveStore.getState().phase;
    if (phase !== 'live' && phase !== 'capturing') return;
    this.beginCapture(true);
  }

  private watch(run: number): void {
    const video = this.video;
    if (!video) return;
    const onFrame = (now: number, metadata: VideoFrameCallbackMetadata) => {
      if (run !== this.run || !this.video) return;
      video.requestVideoFrameCallback(onFrame);
      if (this.grabbing || !this.tracker || this.tracker.busy) return; // dropped: the tracker is still on the last one
      const captured = (metadata as VideoFrameCallbackMetadata & { captureTime?: number }).captureTime;
      const captureTime = Number.isFinite(captured) && captured! > 0 && captured! <= performance.now() ? captured! : now;
      this.grabbing = true;
      void this.grab(run, video, captureTime).finally(() => (this.grabbing = false));
    };
    video.requestVideoFrameCallback(onFrame);
  }

  private async grab(run: number, video: HTMLVideoElement, captureTime: number): Promise<void> {
    const bitmap = await createImageBitmap(video);
    if (run !== this.run || !this.tracker) return bitmap.close();
    const index = this.frameIndex++;
    const recorded = this.recorder?.draw(bitmap) ?? -1;
    let frame;
    try {
      frame = await this.tracker.track(index, bitmap);
    } catch (error) {
      if (run === this.run) this.fail(run, error as Error);
      return;
    }
    if (run !== this.run) return;
    this.tracked(run, frame, captureTime, index, recorded);
  }

  /** The vertical field of view a frame's points are in: the live camera's (Face Mesh's 63° for the face geometry,
   * and for the refined landmarks until the first capture has estimated it). */
  private fov(): number {
    return this.mode === 'refined' && this.camera ? this.camera.verticalFovDegrees : FACE_MESH_VERTICAL_FOV_DEGREES;
  }

  private tracked(run: number, frame: LiveTrackedFrame, captureTime: number, index: number, recorded: number): void {
    const { mesh, pose, landmarks, width, height } = frame;
    const now = performance.now();
    this.stats.framesTracked++;
    this.stats.tracked.push(now);
    this.stats.trackMs.push(frame.trackMilliseconds);
    const camera = this.camera ? { verticalFovDegrees: this.camera.verticalFovDegrees, from: `estimated on its first ${this.camera.frames} frames (${this.camera.from})` } : null;
    if (recorded >= 0) this.recorder?.addFrame(recorded, mesh, pose, landmarks, this.mode === 'refined' ? camera : null);
    const fov = this.fov();
    const face = this.mode === 'refined' ? landmarks !== null : mesh !== null && pose !== null;
    if (!face) {
      this.stats.noFace++;
      for (const l of this.pointListeners) l(null, width, height, fov);
      this.viewerPoints?.update(null);
      this.refreshFigures();
      return;
    }
    const points = new Float32Array(FACE_MESH_POINTS * 3);
    if (this.mode === 'refined') landmarkPoints(landmarks!, width, height, fov, points);
    else faceGeometryPoints(mesh!, pose!, points);
    for (const l of this.pointListeners) l(points, width, height, fov);
    this.viewerPoints?.update(points);
    const capture = this.capture;
    if (capture) {
      capture.frames.push({ mesh, pose, landmarks });
      capture.size = { width, height };
      liveStore.getState().set({ capture: { neutral: capture.neutral, frames: capture.frames.length, needed: LIVE_MIN_CAPTURE_FRAMES } });
      if (capture.frames.length >= LIVE_MIN_CAPTURE_FRAMES && now - capture.start >= CAPTURE_SECONDS * 1000) {
        this.capture = null;
        void this.beginSolve(run, capture.frames, capture.neutral, capture.size, (now - capture.start) / 1000);
      }
    }
    if (this.begun && this.inputs) this.solve(run, { points: solverPoints(points, this.inputs.indices), captureTime, index, recorded });
    this.refreshFigures();
  }

  private async beginSolve(run: number, frames: LiveFace[], neutral: boolean, size: { width: number; height: number }, seconds: number): Promise<void> {
    const rig = appController.rig;
    const client = appController.solver;
    if (!rig || !client || !this.map) return;
    try {
      const fps = frames.length / Math.max(1e-3, seconds);
      let performance_;
      if (this.mode === 'refined') {
        const landmarks = frames.map((f) => f.landmarks!);
        // The live camera, as a take's (take-camera.ts), on the first capture's frames; fixed from then on (a later
        // capture — a neutral held still — shows no head motion to tell the cameras apart).
        if (!this.camera) this.camera = { ...estimateTakeCamera(landmarks, size.width, size.height), frames: landmarks.length };
        performance_ = landmarkPerformance(landmarks, fps, size.width, size.height, this.camera.verticalFovDegrees, 'live capture');
      } else {
        performance_ = geometryPerformance(frames.map((f) => ({ mesh: f.mesh!, pose: f.pose! })), fps, size.width, size.height, 'live capture');
      }
      const inputs = gatherSolveInputs(rig.model, performance_, this.map);
      const names = slidersStore.getState().sliders.map((s) => s.name);
      const sliderIndex = Int32Array.from(inputs.space.sliderNames, (name) => names.indexOf(name));
      await client.request('liveBegin', {
        space: inputs.space,
        points: { pointCount: inputs.space.pointCount, positions: inputs.positions, frameCount: inputs.frameCount, pointZone: inputs.pointZone, zoneNames: inputs.zoneIds, zoneWeights: inputs.zoneWeights },
        neutral,
      });
      if (run !== this.run) return;
      this.inputs = { space: inputs.space, indices: meshIndices(inputs.pointNames), sliderIndex };
      this.lastCapture = { positions: inputs.positions, frameCount: inputs.frameCount, pointNames: inputs.pointNames };
      this.sliderNames = inputs.space.sliderNames;
      this.begun = true;
      liveStore.getState().set({
        phase: 'live',
        capture: null,
        identity: neutral ? 'neutral' : 'stream',
        message: { kind: 'info', text: neutral ? `neutral captured from ${frames.length} frames: the live solve uses this face` : `live: the identity from the first ${frames.length} frames, re-estimated on the frames as they come; hold a neutral face and press Capture neutral to set it${this.camera ? ` (the camera: ${this.camera.verticalFovDegrees}° vertical, estimated on the first ${this.camera.frames} frames)` : ''}` },
      });
    } catch (error) {
      if (run === this.run) this.fail(run, error as Error);
    }
  }

  private solve(run: number, frame: LiveSolveFrame): void {
    if (this.solving) {
      this.queued = frame; // the newest waits; an older one waiting is dropped
      return;
    }
    const client = appController.solver;
    if (!client) return;
    this.solving = true;
    client
      .request('liveFrame', { positions: frame.points })
      .then((result) => {
        if (run === this.run) this.apply(result, frame);
      })
      .catch((error: Error) => run === this.run && this.fail(run, error))
      .finally(() => {
        this.solving = false;
        const next = this.queued;
        this.queued = null;
        if (next && run === this.run) this.solve(run, next);
      });
  }

  private apply(result: StreamFrameResult & { solveMilliseconds: number }, frame: LiveSolveFrame): void {
    const inputs = this.inputs;
    if (!inputs) return;
    const values = Float64Array.from(slidersStore.getState().values);
    inputs.sliderIndex.forEach((i, j) => {
      if (i >= 0) values[i] = result.sliders[j];
    });
    slidersStore.getState().setValues(values);
    appController.setLiveHead(result.head);
    appController.viewer?.requestRender();
    this.stats.framesSolved++;
    this.stats.solveMs.push(result.solveMilliseconds);
    this.stats.filtered = result.filtered;
    const entry: LiveHistoryFrame = { index: frame.index, recorded: frame.recorded, captureTime: frame.captureTime, drawnAt: null, sliders: result.sliders, filtered: result.filtered, identityUpdates: result.identityUpdates };
    this.history.push(entry);
    if (this.history.length > HISTORY) this.history.shift();
    this.awaitingDraw = entry;
  }

  private drawn(drawnAt: number): void {
    const entry = this.awaitingDraw;
    if (!entry) return;
    this.awaitingDraw = null;
    entry.drawnAt = drawnAt;
    const ms = drawnAt - entry.captureTime;
    this.stats.lastLatency = ms;
    this.stats.latency.push({ at: drawnAt, ms });
  }

  private refreshFigures(): void {
    const now = performance.now();
    if (now - this.figuresAt < FIGURES_EVERY_MS) return;
    this.figuresAt = now;
    const s = this.stats;
    const since = now - WINDOW_MS;
    while (s.tracked.length && s.tracked[0] < since) s.tracked.shift();
    while (s.latency.length && s.latency[0].at < since) s.latency.shift();
    if (s.trackMs.length > 60) s.trackMs.splice(0, s.trackMs.length - 60);
    if (s.solveMs.length > 60) s.solveMs.splice(0, s.solveMs.length - 60);
    const span = s.tracked.length > 1 ? (s.tracked[s.tracked.length - 1] - s.tracked[0]) / 1000 : 0;
    const figures: LiveFigures = {
      trackFps: span > 0 ? (s.tracked.length - 1) / span : 0,
      latencyMs: s.lastLatency,
      latencyMedianMs: median(s.latency.map((l) => l.ms)),
      trackMs: median(s.trackMs),
      solveMs: median(s.solveMs),
      framesTracked: s.framesTracked,
      framesSolved: s.framesSolved,
      framesWithoutFace: s.noFace,
      filtered: s.filtered,
    };
    liveStore.getState().set({ figures, recording: this.recorder ? this.recorder.status() : liveStore.getState().recording });
  }

  private readonly onKey = (event: KeyboardEvent) => {
    if (event.ctrlKey || event.metaKey || event.altKey || focusKind(event.target) === 'text') return;
    if (event.key === 'r' || event.key === 'R') {
      event.preventDefault();
      void this.toggleRecording();
    }
  };

  /** R, or the Record button: starts a recording of the camera frames tracked and their points, or stops it and
   * opens it as a take with its video (live-recorder.ts). */
  async toggleRecording(): Promise<void> {
    const phase = liveStore.getState().phase;
    if (this.recorder) {
      const recorder = this.recorder;
      this.recorder = null;
      await recorder.finish();
      return;
    }
    if ((phase !== 'live' && phase !== 'capturing') || !this.video) return;
    const recorder = new LiveRecorder(this.video.videoWidth || 640, this.video.videoHeight || 480);
    try {
      await recorder.start();
      this.recorder = recorder;
    } catch (error) {
      liveStore.getState().set({ message: { kind: 'error', text: `recording: ${(error as Error).message}` } });
    }
  }

  private fail(run: number, error: Error): void {
    if (run !== this.run) return;
    const text = error instanceof CameraError ? error.message : `Live mode stopped: ${error.message}`;
    this.teardown();
    liveStore.getState().set({ phase: 'error', message: { kind: 'error', text: `${text} Your take, curves and keys are as they were.` } });
  }

  /** Leaves live mode (or its error): the camera off, the sliders back as before, a recording saved as a take. */
  async stop(): Promise<void> {
    if (this.recorder) await this.toggleRecording();
    this.teardown();
    liveStore.getState().set({ phase: 'off', message: null, capture: null });
  }

  private teardown(): void {
    this.run++;
    const recorder = this.recorder;
    this.recorder = null;
    if (recorder) void recorder.finish();
    this.tracker?.close();
    this.tracker = null;
    this.stream?.getTracks().forEach((t) => t.stop());
    this.stream = null;
    if (this.video) this.video.srcObject = null;
    this.video = null;
    this.capture = null;
    this.queued = null;
    this.awaitingDraw = null;
    this.removeDrawHook?.();
    this.removeDrawHook = null;
    window.removeEventListener('keydown', this.onKey);
    if (this.begun) void appController.solver?.request('liveEnd', {}).catch(() => {});
    this.begun = false;
    this.inputs = null;
    appController.setLiveHead(null);
    this.viewerPoints?.dispose();
    this.viewerPoints = null;
    holdTimelineForLive(false);
    for (const l of this.pointListeners) l(null, 0, 0, FACE_MESH_VERTICAL_FOV_DEGREES);
    liveStore.getState().set({ stream: null });
  }
}

export const liveController = new LiveController();
