// The curve view's window onto (frame, value) space and its mapping to pixels: zoom about a point and pan, in time
// and value independently, clamped so the view never leaves the take or collapses below a few frames.

export interface ViewRange {
  /** Frames shown: [frameStart, frameEnd] (fractional). */
  frameStart: number;
  frameEnd: number;
  /** Values shown: [valueMin, valueMax]. */
  valueMin: number;
  valueMax: number;
}

export interface ViewLimits {
  frameCount: number;
  /** The smallest number of frames the view may show. */
  minFrames: number;
  /** The smallest value span the view may show. */
  minValueSpan: number;
}

export const VIEW_LIMIT_DEFAULTS: Omit<ViewLimits, 'frameCount'> = { minFrames: 8, minValueSpan: 0.01 };

/** The whole take and the sliders' common value range, with a small margin. */
export function fullView(frameCount: number, valueMin = 0, valueMax = 1): ViewRange {
  const margin = (valueMax - valueMin) * 0.05 || 0.05;
  return { frameStart: 0, frameEnd: Math.max(1, frameCount - 1), valueMin: valueMin - margin, valueMax: valueMax + margin };
}

function clampFrames(view: ViewRange, limits: ViewLimits): ViewRange {
  const last = Math.max(1, limits.frameCount - 1);
  let span = Math.min(last, Math.max(Math.min(limits.minFrames, last), view.frameEnd - view.frameStart));
  let start = view.frameStart;
  if (start < 0) start = 0;
  if (start + span > last) start = last - span;
  if (start < 0) {
    start = 0;
    span = last;
  }
  return { ...view, frameStart: start, frameEnd: start + span };
}

function clampValues(view: ViewRange, limits: ViewLimits): ViewRange {
  const span = view.valueMax - view.valueMin;
  if (span >= limits.minValueSpan) return view;
  const mid = (view.valueMax + view.valueMin) / 2;
  return { ...view, valueMin: mid - limits.minValueSpan / 2, valueMax: mid + limits.minValueSpan / 2 };
}

/** Zooms time by `factor` (< 1 zooms in) keeping frame `aboutFrame` under the same pixel. */
export function zoomTime(view: ViewRange, factor: number, aboutFrame: number, limits: ViewLimits): ViewRange {
  const start = aboutFrame - (aboutFrame - view.frameStart) * factor;
  const end = aboutFrame + (view.frameEnd - aboutFrame) * factor;
  return clampFrames({ ...view, frameStart: start, frameEnd: end }, limits);
}

/** Zooms value by `factor` keeping `aboutValue` under the same pixel. */
export function zoomValue(view: ViewRange, factor: number, aboutValue: number, limits: ViewLimits): ViewRange {
  const min = aboutValue - (aboutValue - view.valueMin) * factor;
  const max = aboutValue + (view.valueMax - aboutValue) * factor;
  return clampValues({ ...view, valueMin: min, valueMax: max }, limits);
}

/** Pans by a number of frames and a value offset. */
export function pan(view: ViewRange, frames: number, value: number, limits: ViewLimits): ViewRange {
  return clampFrames(
    { frameStart: view.frameStart + frames, frameEnd: view.frameEnd + frames, valueMin: view.valueMin + value, valueMax: view.valueMax + value },
    limits,
  );
}

/** Pixel mapping for a plot of `width` × `height` pixels. */
export interface ViewMapping {
  frameToX(frame: number): number;
  xToFrame(x: number): number;
  valueToY(value: number): number;
  yToValue(y: number): number;
}

export function viewMapping(view: ViewRange, width: number, height: number): ViewMapping {
  const fx = width / (view.frameEnd - view.frameStart);
  const fy = height / (view.valueMax - view.valueMin);
  return {
    frameToX: (f) => (f - view.frameStart) * fx,
    xToFrame: (x) => view.frameStart + x / fx,
    valueToY: (v) => height - (v - view.valueMin) * fy,
    yToValue: (y) => view.valueMin + (height - y) / fy,
  };
}

/** A "nice" tick step (1, 2 or 5 × 10^k) so that about `target` ticks span `span`. */
export function tickStep(span: number, target: number): number {
  const raw = span / Math.max(1, target);
  const power = 10 ** Math.floor(Math.log10(raw));
  const scaled = raw / power;
  return (scaled <= 1 ? 1 : scaled <= 2 ? 2 : scaled <= 5 ? 5 : 10) * power;
}
