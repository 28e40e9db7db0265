// The correction keys as the panels show them: the corrections store, except that a key edit reaches React together
// with its re-blend, not before it. A key edit posts its request to the worker inside the edit's own task
// (timeline/solve-controller.ts); React rendering the key at once (the key list, the workflow bar, the slider list,
// the curve editor's key track redrawn) and the frame that shows it kept the main thread busy while the worker
// blended, and the worker's reply waited behind that work: a third of the key-to-redraw time (issue 31 item 11,
// docs/corrections.md). Held, the edit renders once, in the reply's task, with its curves; the curve editor draws the
// key and its curves in that task from the store itself (CurveEditor.tsx). A reply that has not come after HOLD_MS
// (a worker busy with a solve's chunk) does not hold the panels longer. Form controls (the settings fields) read the
// store itself, never this view: what is typed shows at once.
import { correctionsStore, type CorrectionsState } from '../store/corrections-store';

/** How long a key edit waits for its re-blend before the panels show it anyway, ms. */
export const HOLD_MS = 250;

let shown: CorrectionsState = correctionsStore.getState();
const listeners = new Set<(state: CorrectionsState, previous: CorrectionsState) => void>();
let holdStarted: number | null = null;
let timer: ReturnType<typeof setTimeout> | null = null;
let checkQueued = false;

function publish(): void {
  holdStarted = null;
  if (timer) clearTimeout(timer);
  timer = null;
  const live = correctionsStore.getState();
  if (live === shown) return;
  const previous = shown;
  shown = live;
  for (const listener of listeners) listener(live, previous);
}

/**
 * After the store's listeners of this change ran (the edit's sync sets blendPending among them): hold while a
 * re-blend is pending, for at most HOLD_MS; otherwise show.
 */
function check(): void {
  checkQueued = false;
  const live = correctionsStore.getState();
  if (!live.blendPending) return publish();
  const now = performance.now();
  if (holdStarted === null) holdStarted = now;
  const left = HOLD_MS - (now - holdStarted);
  if (left <= 0) return publish();
  if (!timer) timer = setTimeout(publish, left);
}

correctionsStore.subscribe(() => {
  if (checkQueued) return;
  checkQueued = true;
  queueMicrotask(check);
});

/** A read-only store (zustand's `useStore` takes it) of what the panels show. */
export const shownCorrections = {
  getState: (): CorrectionsState => shown,
  getInitialState: (): CorrectionsState => correctionsStore.getInitialState(),
  subscribe(listener: (state: CorrectionsState, previous: CorrectionsState) => void): () => void {
    listeners.add(listener);
    return () => void listeners.delete(listener);
  },
};
