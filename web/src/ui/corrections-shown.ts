// The correction keys as the panels show them: the corrections store, except that a key edit reaches React together
// with its re-blend, not before it. A key edit posts its request to the worker inside the edit's own task
// (timeline/solve-controller.ts); React rendering the key at once (the key list, the workflow bar, the slider list,
// the curve editor's key track redrawn) and the frame that shows it kept the main thread busy while the worker
// blended, and the worker's reply waited behind that work: a third of the key-to-redraw time (issue 31 item 11,
// docs/corrections.md). Held, the edit renders once, in the reply's task, with its curves; the curve editor draws the
// key and its curves in that task from the store itself (CurveEditor.tsx). A reply that has not come after HOLD_MS
// (a worker busy with a solve's chunk) does not hold the panels longer. Form controls (the settings fields) read the
// store itself, never this view: what is typed shows at once.
//
// The rest of what a key changes on screen is held the same way, in the same publish: the undo button's label
// (`shownHistory`), the unkeyed cue the key takes away (`shownSliders`, read for `unkeyed` only: slider values read the
// store itself) and the curves the key brings into view (`shownTimeline`, read for `selected` only). With nothing
// on screen changed by the key, the frame after it is cheap — Chromium holds every other task after a key press,
// the worker's reply too, until that frame is produced, which style, layout, paint and commit of those few changes
// made 40-110 ms in software compositing under load (e2e/reblend-latency.spec.ts, GLISSOIR_TRACE_KEYS=1).
import type { StoreApi } from 'zustand';
import { correctionsStore, type CorrectionsState } from '../store/corrections-store';
import { historyStore } from '../project/edit-history';
import { slidersStore } from '../store/sliders-store';
import { timelineStore } from '../store/timeline-store';

/** How long a key edit waits for its re-blend before the panels show it anyway, ms. */
export const HOLD_MS = 250;

/** A read-only store (zustand's `useStore` takes it): what the panels show of a store. */
export type ShownStore<S> = Pick<StoreApi<S>, 'getState' | 'getInitialState' | 'subscribe'>;

interface Held {
  publish(): void;
}
const views: Held[] = [];
let holdStarted: number | null = null;
let timer: ReturnType<typeof setTimeout> | null = null;
let checkQueued = false;

function publish(): void {
  holdStarted = null;
  if (timer) clearTimeout(timer);
  timer = null;
  for (const view of views) view.publish();
}

/**
 * After the stores' listeners of this change ran (the edit's sync sets blendPending among them): hold while a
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

function queueCheck(): void {
  if (checkQueued) return;
  checkQueued = true;
  queueMicrotask(check);
}

/** What the panels show of `store`: its state, each change shown with the pending re-blend of a key edit (if any). */
function held<S>(store: StoreApi<S>): ShownStore<S> {
  let shown = store.getState();
  const listeners = new Set<(state: S, previous: S) => void>();
  views.push({
    publish() {
      const live = store.getState();
      if (live === shown) return;
      const previous = shown;
      shown = live;
      for (const listener of listeners) listener(live, previous);
    },
  });
  store.subscribe(queueCheck);
  return {
    getState: () => shown,
    getInitialState: () => store.getInitialState(),
    subscribe(listener) {
      listeners.add(listener);
      return () => void listeners.delete(listener);
    },
  };
}

// The corrections first: a publish shows the key before the other views' changes that follow from it.
export const shownCorrections: ShownStore<CorrectionsState> = held(correctionsStore);
export const shownHistory = held(historyStore);
export const shownSliders = held(slidersStore);
export const shownTimeline = held(timelineStore);
