// How long an edit of the correction keys takes to reach the screen: from the edit being sent to the worker to the
// curve editor's first draw of the re-blended curves (thesis 3.4: a key must re-blend and redraw the take live).
// The solve controller opens the measure when it applies a blend; the curve editor closes it when it draws.
import type { SliderCurves } from '../export/slider-curves';
import { correctionsStore } from '../store/corrections-store';

let awaiting: { curves: SliderCurves; started: number } | null = null;

/** A blend's curves were put on the timeline; `started` is when the edit that caused it was sent (performance.now()). */
export function expectRedraw(curves: SliderCurves, started: number): void {
  awaiting = { curves, started };
}

/** The curve editor drew these curves: closes the measure when they are the awaited blend's. */
export function noteCurvesDrawn(curves: SliderCurves | null): void {
  if (!awaiting || curves !== awaiting.curves) return;
  const ms = performance.now() - awaiting.started;
  awaiting = null;
  correctionsStore.getState().setRedrawMs(ms);
}
