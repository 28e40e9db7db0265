// The app's side of live tracking (issue 29): the tracker document (tracker-page.ts: the app's origin and policy) in
// an iframe of its own, Face Mesh loaded once, then one camera frame at a time: each frame is an ImageBitmap
// transferred to the tracker, and the next is sent only once it answered, so a slow tracker drops frames instead of
// falling behind (the latency stays one frame's tracking). Browser only.
import { TRACKER_PAGE } from './tracker-page';
import { DEFAULT_TRACKER_MODE, type FromTracker, type LiveTrackedFrame, type ToTracker, type TrackerMode } from './tracker-protocol';

/** How long the tracker may take to load Face Mesh, and to answer one frame, before it counts as stuck. */
const LOAD_SECONDS = 60;
const FRAME_SECONDS = 30;

export class LiveTracker {
  private pending: { index: number; resolve: (f: LiveTrackedFrame) => void; reject: (e: Error) => void; timer: ReturnType<typeof setTimeout> } | null = null;
  private failure: Error | null = null;
  private readonly onMessage: (event: MessageEvent<FromTracker>) => void;

  private constructor(private readonly frame: HTMLIFrameElement, private readonly onFailure: (error: Error) => void) {
    this.onMessage = (event) => {
      if (event.source !== frame.contentWindow || event.origin !== location.origin) return;
      const message = event.data;
      if (message.type === 'live-frame' && this.pending?.index === message.index) {
        const { resolve, timer } = this.pending;
        clearTimeout(timer);
        this.pending = null;
        resolve(message);
      } else if (message.type === 'error') {
        this.fail(new Error(`face tracker: ${message.message}`));
      }
    };
    window.addEventListener('message', this.onMessage);
  }

  /** Opens the tracker and loads Face Mesh in the mode given (a video's default); rejects with what went wrong (a
   * build without the tracker, a failure). */
  static open(onFailure: (error: Error) => void, mode: TrackerMode = DEFAULT_TRACKER_MODE): Promise<{ tracker: LiveTracker; loadMilliseconds: number }> {
    const frame = document.createElement('iframe');
    frame.title = 'live face tracker';
    frame.className = 'tracker-frame';
    frame.setAttribute('aria-hidden', 'true');
    frame.src = new URL(TRACKER_PAGE, document.baseURI).href;
    const tracker = new LiveTracker(frame, onFailure);
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => done(new Error(`face tracker: Face Mesh did not load in ${LOAD_SECONDS} s`)), LOAD_SECONDS * 1000);
      const done = (error: Error | null, milliseconds = 0) => {
        clearTimeout(timer);
        window.removeEventListener('message', onReady);
        if (error) {
          tracker.close();
          reject(error);
        } else resolve({ tracker, loadMilliseconds: milliseconds });
      };
      const onReady = (event: MessageEvent<FromTracker>) => {
        if (event.source !== frame.contentWindow || event.origin !== location.origin) return;
        if (event.data.type === 'ready') tracker.send({ type: 'live-start', mode });
        else if (event.data.type === 'live-ready') done(null, event.data.milliseconds);
        else if (event.data.type === 'error') done(new Error(`face tracker: ${event.data.message}`));
      };
      window.addEventListener('message', onReady);
      document.body.append(frame);
    });
  }

  private send(message: ToTracker, transfer: Transferable[] = []): void {
    this.frame.contentWindow?.postMessage(message, location.origin, transfer);
  }

  /** Whether a frame is being tracked (the caller drops new camera frames meanwhile). */
  get busy(): boolean {
    return this.pending !== null;
  }

  /** Tracks one frame (the bitmap is transferred: unusable here afterwards). */
  track(index: number, bitmap: ImageBitmap): Promise<LiveTrackedFrame> {
    if (this.failure) {
      bitmap.close();
      return Promise.reject(this.failure);
    }
    if (this.pending) {
      bitmap.close();
      return Promise.reject(new Error('face tracker: a frame is already being tracked'));
    }
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => this.fail(new Error(`face tracker: no answer for ${FRAME_SECONDS} s on camera frame ${index}`)), FRAME_SECONDS * 1000);
      this.pending = { index, resolve, reject, timer };
      this.send({ type: 'live-frame', index, frame: bitmap }, [bitmap]);
    });
  }

  private fail(error: Error): void {
    if (this.failure) return;
    this.failure = error;
    if (this.pending) {
      clearTimeout(this.pending.timer);
      this.pending.reject(error);
      this.pending = null;
    }
    this.onFailure(error);
  }

  close(): void {
    this.send({ type: 'live-stop' });
    window.removeEventListener('message', this.onMessage);
    if (this.pending) {
      clearTimeout(this.pending.timer);
      this.pending.reject(new Error('live tracking stopped'));
      this.pending = null;
    }
    this.frame.remove();
  }
}
