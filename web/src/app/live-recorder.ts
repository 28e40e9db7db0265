// Recording in live mode (issue 29 item 2): R (or the Record button) starts and stops it. The recording's video holds
// the camera frames the tracker saw, each drawn into a canvas whose stream MediaRecorder encodes (one video frame per
// tracked frame: take frame i is video frame i, tracking/recording-take.ts), and each frame's points as tracked (the
// refined landmarks in the tracker's default mode, else the face geometry) are kept with it. Both go to IndexedDB as they come (project/recording-db.ts: the video's chunks every second, the points
// every few frames), so a reload or a crash keeps what was recorded; the next load offers it back. Stopped, the
// recording opens as a take with its reference video, locked frame for frame (the WebM's frame times,
// video/webm-frames.ts), ready for the full offline solve, corrections and export. Browser only.
import { addChunk, addFrames, beginRecording, deleteRecording, listRecordings, loadRecording, type RecordedFrame, type RecordingMeta, type StoredRecording } from '../project/recording-db';
import { liveStore, type RecordingStatus } from '../store/live-store';
import { videoStore } from '../store/video-store';
import { recordingTake } from '../tracking/recording-take';
import { readWebmFrameTable } from '../video/webm-frames';
import { projectController } from './project-controller';
import { openVideoBytes } from './video-controller';

/** The video's chunk length (MediaRecorder's timeslice): what a crash can lose of the video at most. */
const CHUNK_MS = 1000;
/** Points are written every this many frames (and when the recording stops). */
const FRAMES_PER_WRITE = 5;

function recordingMime(): string {
  for (const type of ['video/webm;codecs=vp8', 'video/webm;codecs=vp9', 'video/webm'])
    if (typeof MediaRecorder !== 'undefined' && MediaRecorder.isTypeSupported(type)) return type;
  throw new Error('this browser cannot record video (no MediaRecorder for WebM)');
}

const stamp = (d: Date) => d.toISOString().replace(/[:]/g, '-').replace(/\..*$/, '');

export class LiveRecorder {
  private readonly canvas = document.createElement('canvas');
  private recorder: MediaRecorder | null = null;
  private track: CanvasCaptureMediaStreamTrack | null = null;
  private meta: RecordingMeta | null = null;
  private chunks: Blob[] = [];
  private writes: Promise<void> = Promise.resolve();
  private times: number[] = [];
  private frames: RecordedFrame[] = [];
  private unwritten: RecordedFrame[] = [];
  private first = 0;
  private failure: Error | null = null;

  constructor(
    private readonly width: number,
    private readonly height: number,
  ) {
    this.canvas.width = width;
    this.canvas.height = height;
  }

  async start(): Promise<void> {
    const mimeType = recordingMime();
    const stream = this.canvas.captureStream(0);
    this.track = stream.getVideoTracks()[0] as CanvasCaptureMediaStreamTrack;
    const now = new Date();
    this.meta = { id: `live-${now.getTime()}`, startedAt: now.getTime(), name: `live-${stamp(now)}`, width: this.width, height: this.height, mimeType };
    await beginRecording(this.meta);
    const recorder = new MediaRecorder(stream, { mimeType, videoBitsPerSecond: 4_000_000 });
    let seq = 0;
    const id = this.meta.id;
    recorder.ondataavailable = (event) => {
      if (!event.data.size) return;
      this.chunks.push(event.data);
      const n = seq++;
      this.chain(() => addChunk(id, n, event.data));
    };
    recorder.start(CHUNK_MS);
    this.recorder = recorder;
    liveStore.getState().set({ recording: this.status(), message: { kind: 'info', text: `recording ${this.meta.name}… (R stops it)` } });
  }

  private chain(write: () => Promise<void>): void {
    this.writes = this.writes.then(write).catch((error: Error) => {
      this.failure ??= error;
    });
  }

  /** Draws a camera frame into the recording (before it goes to the tracker); its index in the recording. */
  draw(bitmap: ImageBitmap): number {
    const context = this.canvas.getContext('2d');
    if (!context || !this.track) return -1;
    context.drawImage(bitmap, 0, 0, this.width, this.height);
    this.track.requestFrame();
    const now = performance.now();
    if (this.times.length === 0) this.first = now;
    this.times.push((now - this.first) / 1000);
    return this.times.length - 1;
  }

  /** That frame's points as tracked (the refined landmarks, or the face geometry; null without a face). */
  addFrame(index: number, mesh: Float32Array | null, pose: Float32Array | null, landmarks: Float32Array | null = null, camera: RecordedFrame['camera'] = null): void {
    if (!this.meta || index >= this.times.length) return;
    const copy = (a: Float32Array | null) => (a ? Float32Array.from(a) : null);
    const frame: RecordedFrame = { index, time: this.times[index], mesh: copy(mesh), pose: copy(pose), landmarks: copy(landmarks), camera };
    this.frames.push(frame);
    this.unwritten.push(frame);
    if (this.unwritten.length >= FRAMES_PER_WRITE) this.flushFrames();
  }

  private flushFrames(): void {
    if (!this.meta || !this.unwritten.length) return;
    const batch = this.unwritten;
    this.unwritten = [];
    const id = this.meta.id;
    this.chain(() => addFrames(id, batch));
  }

  status(): RecordingStatus {
    return { state: this.recorder ? 'recording' : 'off', frames: this.times.length, seconds: this.times.length ? this.times[this.times.length - 1] : 0 };
  }

  /** Stops, waits for the last chunk and the writes, and opens the recording as a take with its video. */
  async finish(): Promise<boolean> {
    const recorder = this.recorder;
    const meta = this.meta;
    this.recorder = null;
    if (!recorder || !meta) return false;
    liveStore.getState().set({ recording: { ...this.status(), state: 'saving' } });
    await new Promise<void>((resolve) => {
      recorder.addEventListener('stop', () => resolve(), { once: true });
      recorder.stop();
    });
    this.flushFrames();
    await this.writes;
    this.track?.stop();
    liveStore.getState().set({ recording: { state: 'off', frames: 0, seconds: 0 } });
    if (this.failure) liveStore.getState().set({ message: { kind: 'error', text: `recording: it could not all be kept in the browser's storage (${this.failure.message}); opening what was recorded` } });
    return openRecording({ meta, chunks: this.chunks, frames: this.frames });
  }
}

/** A recording (finished, or interrupted and restored) as a take with its reference video; deleted once it landed. */
export async function openRecording(stored: StoredRecording): Promise<boolean> {
  const { meta } = stored;
  const say = (kind: 'info' | 'error', text: string) => liveStore.getState().set({ message: { kind, text } });
  const bytes = await new Blob(stored.chunks, { type: meta.mimeType.split(';')[0] }).arrayBuffer();
  const table = bytes.byteLength ? readWebmFrameTable(bytes) : null;
  if (!table) {
    say('error', `${meta.name}: its video holds no frame this app can read (${stored.chunks.length} chunk(s), ${bytes.byteLength} bytes); it is kept, nothing was opened`);
    return false;
  }
  const take = recordingTake(meta.name, meta.width, meta.height, table, stored.frames);
  const faces = take.frames - take.missing.reduce((n, [a, b]) => n + b - a + 1, 0);
  if (faces === 0) {
    say('error', `${meta.name}: no face in any of its ${take.frames} frames; it is kept, nothing was opened`);
    return false;
  }
  const file = new File([take.json], `${meta.name}.mediapipe.json`, { type: 'application/json' });
  const landed = await projectController.openPerformanceFile(file);
  if (!landed) {
    say('info', `${meta.name}: the take on screen was kept; the recording is kept too (Live: interrupted recordings)`);
    await refreshInterrupted();
    return false;
  }
  await openVideoBytes(bytes, `${meta.name}.webm`, 'video/webm', { fps: take.fps, offsetFrames: 0 });
  videoStore.getState().setSync({ fps: take.fps, offsetFrames: 0 });
  await deleteRecording(meta.id);
  await refreshInterrupted();
  say('info', `${meta.name}: ${take.frames} frames (${(table.times[table.times.length - 1] ?? 0).toFixed(1)} s, a face in ${faces}; ${take.points}) opened as a take with its video, frame for frame; Solve is next`);
  return true;
}

/** The recordings a reload or crash left, in the live store (offered back by the live panel). */
export async function refreshInterrupted(): Promise<void> {
  try {
    const metas = await listRecordings();
    const interrupted = await Promise.all(
      metas.map(async (m) => {
        const r = await loadRecording(m.id);
        const frames = r?.frames.length ?? 0;
        return { id: m.id, name: m.name, startedAt: m.startedAt, frames, seconds: frames ? r!.frames[frames - 1].time : 0 };
      }),
    );
    liveStore.getState().set({ interrupted });
  } catch {
    liveStore.getState().set({ interrupted: [] });
  }
}

export async function restoreRecording(id: string): Promise<boolean> {
  const stored = await loadRecording(id);
  if (!stored) return false;
  return openRecording(stored);
}

export async function discardRecording(id: string): Promise<void> {
  await deleteRecording(id);
  await refreshInterrupted();
}
