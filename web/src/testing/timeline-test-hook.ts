// The timeline's part of window.__glissoir: numbers the Playwright tests assert on (frame, curves at a frame, keys,
// solve status, re-blend time), and a seek so a test can go to a frame without pixel hunting.
import { correctionsStore, type CorrectionsState } from '../store/corrections-store';
import { playbackClock, timelineStore } from '../store/timeline-store';
import { plotDrawn, plotLayerPixels, plotLayout } from '../timeline/curve-plot';
import { fitOverlayState } from '../timeline/fit-overlay-controller';
import { viewMapping } from '../timeline/view-range';

function valueOf(which: 'curves' | 'solved', slider: string, frame: number): number | null {
  const curves = timelineStore.getState()[which];
  if (!curves) return null;
  const j = curves.sliderNames.indexOf(slider);
  if (j < 0 || frame < 0 || frame >= curves.frameCount) return null;
  return curves.values[frame * curves.sliderNames.length + j];
}

/** Resolves once the corrections store reaches a state (at once if it is there): a wait on a state, no polling. */
function whenCorrections(done: (state: CorrectionsState) => boolean): Promise<void> {
  return new Promise((resolve) => {
    if (done(correctionsStore.getState())) return resolve();
    const stop = correctionsStore.subscribe((state) => {
      if (!done(state)) return;
      stop();
      resolve();
    });
  });
}

/** What `watchCurve` records: every value one curve point takes on the timeline, in order, until the next watch. */
let watched: { values: number[]; stop: () => void } | null = null;

export function timelineTestApi() {
  return {
    frame: () => playbackClock.frame,
    playing: () => playbackClock.playing,
    seek: (frame: number) => playbackClock.seek(frame),
    take: () => timelineStore.getState().take,
    view: () => timelineStore.getState().view,
    solve: () => timelineStore.getState().solve,
    sliderNames: () => timelineStore.getState().curves?.sliderNames ?? [],
    /** The shown (corrected) curve's value, and the automatic solve's. */
    curveValue: (slider: string, frame: number) => valueOf('curves', slider, frame),
    solvedValue: (slider: string, frame: number) => valueOf('solved', slider, frame),
    /** Every value of the shown curves (frame-major), for exact comparisons (undo restores them bit for bit). */
    curvesSnapshot: () => Array.from(timelineStore.getState().curves?.values ?? []),
    /** The error strip's per-frame fit residuals (rig units; NaN where a frame has none). */
    residuals: () => Array.from(timelineStore.getState().residuals ?? []),
    /** Largest |corrected − solved| over all sliders at each frame (0 where no correction reaches). */
    correctionDelta: () => {
      const { curves, solved } = timelineStore.getState();
      if (!curves || !solved || curves.values.length !== solved.values.length) return null;
      const n = curves.sliderNames.length;
      return Array.from({ length: curves.frameCount }, (_, t) => {
        let d = 0;
        for (let j = 0; j < n; j++) d = Math.max(d, Math.abs(curves.values[t * n + j] - solved.values[t * n + j]));
        return d;
      });
    },
    /** The fit overlay's last frame and per-point residuals (tracked vs fitted, rig units). */
    fitOverlay: () => ({ frame: fitOverlayState.frame, residuals: fitOverlayState.residuals ? Array.from(fitOverlayState.residuals) : null }),
    setShowPoints: (show: boolean) => timelineStore.getState().setShowPoints(show),
    keys: () => correctionsStore.getState().keys.map((k) => k.frame),
    lastBlendMs: () => correctionsStore.getState().lastBlendMs,
    lastSolverBlendMs: () => correctionsStore.getState().lastSolverBlendMs,
    lastApplyMs: () => correctionsStore.getState().lastApplyMs,
    lastBlendPath: () => correctionsStore.getState().lastBlendPath,
    lastRedrawMs: () => correctionsStore.getState().lastRedrawMs,
    /** Forgets the last redraw time, so that a test can wait for the next edit's. */
    clearRedrawMs: () => correctionsStore.getState().setRedrawMs(null),
    blendError: () => correctionsStore.getState().blendError,
    /**
     * True from a key edit until the curves shown are final: the worker's re-blend of it, then the take re-solved with
     * what the keys taught, are on the timeline (the shown curves include every key).
     */
    blendPending: () => correctionsStore.getState().blendPending || correctionsStore.getState().teachPending,
    /** Resolves once the worker's blend of every edit so far is on the timeline (the re-solve may still run). */
    whenBlendShown: () => whenCorrections((state) => !state.blendPending),
    /** Resolves once the curves shown are final (blendPending() false): the blend, then the re-solved take. */
    whenCurvesFinal: () => whenCorrections((state) => !state.blendPending && !state.teachPending),
    /** True while only the re-solve after the keys taught is pending (the instant blend is shown). */
    teachPending: () => correctionsStore.getState().teachPending,
    lastTeach: () => correctionsStore.getState().lastTeach,
    /** Per key, the frames its blend reaches, as [first, last] runs. */
    influence: () => correctionsStore.getState().influence,
    /** Per frame, how much the last edit moved the shown curves (max over sliders), as the key track draws it. */
    moved: () => Array.from(correctionsStore.getState().moved ?? []),
    /**
     * Records every value the shown curve of `slider` takes at `frame` from now on, the current one first: a test
     * sees states the timeline passes through between two of its own reads (e.g. curves shown without a key).
     */
    watchCurve: (slider: string, frame: number) => {
      watched?.stop();
      const values = [valueOf('curves', slider, frame) ?? NaN];
      const stop = timelineStore.subscribe((state, previous) => {
        if (state.curves !== previous.curves) values.push(valueOf('curves', slider, frame) ?? NaN);
      });
      watched = { values, stop };
    },
    watchedValues: () => watched?.values.slice() ?? [],
    /** Where a slider's curve is drawn at a frame, or a key's diamond (slider null), in page pixels. */
    canvasPoint: (slider: string | null, frame: number) => {
      const canvas = document.querySelector<HTMLCanvasElement>('[data-testid="timeline-canvas"]');
      const view = timelineStore.getState().view;
      if (!canvas || !view) return null;
      const rect = canvas.getBoundingClientRect();
      const layout = plotLayout(rect.width, rect.height);
      const m = viewMapping(view, rect.width, layout.curvesHeight);
      const x = rect.left + m.frameToX(frame);
      if (slider === null) return { x, y: rect.top + layout.curvesHeight + layout.keysHeight / 2 - 1 };
      const value = valueOf('curves', slider, frame);
      return value === null ? null : { x, y: rect.top + m.valueToY(value) };
    },
    /** What the curve editor's canvas shows now: curves, dashed automatic curves, key diamonds, reach runs, mask columns. */
    plotDrawn: () => ({ ...plotDrawn }),
    /** Pixels the curve editor's cached layers hold: the automatic solve's dashed curves, and the edit layer's. */
    plotLayerPixels: () => plotLayerPixels(),
    selected: () => timelineStore.getState().selected.slice(),
    /** A key at `frame`: the curves shown there with one slider set (the edit an artist makes with the panel and K). */
    keyAt: (frame: number, slider: string, value: number) => {
      const curves = timelineStore.getState().curves;
      if (!curves) throw new Error('keyAt: no curves');
      const n = curves.sliderNames.length;
      const values = curves.values.slice(frame * n, frame * n + n);
      const j = curves.sliderNames.indexOf(slider);
      if (j < 0) throw new Error(`keyAt: no slider ${slider}`);
      values[j] = value;
      correctionsStore.getState().setKey(frame, values);
    },
    moveKey: (from: number, to: number) => correctionsStore.getState().moveKey(from, to),
    removeKey: (frame: number) => correctionsStore.getState().removeKey(frame),
    /** Resolves when the solve running (or the next one) ends: done, cancelled or failed. No polling: a benchmark's
     * wait must not take the main thread from the page (Playwright's text polling cost seconds of it). */
    whenSolveEnds: () =>
      new Promise<string>((resolve) => {
        let seenRunning = timelineStore.getState().solve.state === 'running';
        const stop = timelineStore.subscribe((state) => {
          if (state.solve.state === 'running') seenRunning = true;
          else if (seenRunning && state.solve.state !== 'idle') {
            stop();
            resolve(state.solve.state);
          }
        });
      }),
    /** Every key with its values (frame order). */
    keyValues: () => correctionsStore.getState().keys.map((k) => ({ frame: k.frame, values: Array.from(k.values) })),
  };
}
