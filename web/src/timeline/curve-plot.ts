// Draws the timeline's canvas: the selected sliders' curves (the automatic solve dashed where a correction changed
// it), the correction keys and the frames each one influences, the per-frame error strip and the playhead. Plain
// Canvas 2D, no React: the component redraws on a store change, the playhead redraws on a clock tick (over cached
// layers, CurvePlotRenderer).
import type { SliderCurves } from '../export/slider-curves';
import { sliderColour } from './curve-colours';
import { binLevels, binRejected, levelColour } from './error-strip';
import { tickStep, viewMapping, type ViewRange } from './view-range';

/** A slider's curve colour, by its index in the rig: the same slider keeps its colour whatever else is shown. */
export const curveColour = sliderColour;

export interface PlotLayout {
  width: number;
  height: number;
  /** Rows from the top: curves, then the key track, then the error strip, then the frame ruler. */
  curvesHeight: number;
  keysHeight: number;
  errorHeight: number;
  rulerHeight: number;
}

export function plotLayout(width: number, height: number): PlotLayout {
  const rulerHeight = 14;
  const errorHeight = 14;
  const keysHeight = 14;
  return { width, height, curvesHeight: Math.max(20, height - rulerHeight - errorHeight - keysHeight), keysHeight, errorHeight, rulerHeight };
}

/** Which row a canvas y falls in. */
export function rowAt(layout: PlotLayout, y: number): 'curves' | 'keys' | 'error' | 'ruler' {
  if (y < layout.curvesHeight) return 'curves';
  if (y < layout.curvesHeight + layout.keysHeight) return 'keys';
  if (y < layout.curvesHeight + layout.keysHeight + layout.errorHeight) return 'error';
  return 'ruler';
}

/** The error strip's mark of a frame with rejected points (magenta: apart from the strip's green-to-red ramp). */
export const REJECTED_COLOUR = '#ff4fd8';

export interface PlotContent {
  view: ViewRange;
  curves: SliderCurves | null;
  solved: SliderCurves | null;
  /** Indices into curves.sliderNames, drawn in CURVE_COLOURS order. */
  sliders: number[];
  errorLevels: Float32Array | null;
  /** Per frame, the points the robust weights rejected: a mark on top of the error strip where any were. */
  rejected?: Int32Array | null;
  keyFrames: number[];
  /** Influence runs per key ([first, last] frames), drawn as bands in the key track. */
  influence: [number, number][][];
  mask: Float32Array | null;
  /** How much the last correction edit moved each frame (max over sliders), drawn as bars in the key track. */
  moved?: Float32Array | null;
  /** Frames [first, last] marked as the actor's neutral ("neutral here"), shaded behind the curves. */
  neutralFrames?: [number, number] | null;
  /** The slider under the pointer (an index into curves.sliderNames): drawn bold, the others dimmed. */
  hovered?: number | null;
  /** A key being dragged in time: drawn at `to`, its old place hollow. */
  keyDrag?: { from: number; to: number } | null;
  frame: number;
}

/** The curve nearest the pointer (within `tolerance` px) at the pointer's frame: slider index, frame, value. */
export function curveAt(content: Omit<PlotContent, 'frame'>, layout: PlotLayout, x: number, y: number, tolerance = 6): { slider: number; frame: number; value: number } | null {
  if (!content.curves || rowAt(layout, y) !== 'curves') return null;
  const m = viewMapping(content.view, layout.width, layout.curvesHeight);
  const frame = Math.round(m.xToFrame(x));
  const curves = content.curves;
  if (frame < 0 || frame >= curves.frameCount) return null;
  const n = curves.sliderNames.length;
  let best: { slider: number; frame: number; value: number } | null = null;
  let bestDistance = tolerance;
  for (const j of content.sliders) {
    const value = curves.values[frame * n + j];
    const d = Math.abs(m.valueToY(value) - y);
    if (d <= bestDistance) {
      bestDistance = d;
      best = { slider: j, frame, value };
    }
  }
  return best;
}

/** The key whose diamond is under x in the key track (within 7 px), or null. */
export function keyAt(content: Pick<PlotContent, 'view' | 'keyFrames'>, layout: PlotLayout, x: number, y: number): number | null {
  if (rowAt(layout, y) !== 'keys') return null;
  const m = viewMapping(content.view, layout.width, 1);
  let best: number | null = null;
  let bestDistance = 7;
  for (const f of content.keyFrames) {
    const d = Math.abs(m.frameToX(f) - x);
    if (d <= bestDistance) {
      bestDistance = d;
      best = f;
    }
  }
  return best;
}

function drawCurve(ctx: CanvasRenderingContext2D, curves: SliderCurves, j: number, view: ViewRange, layout: PlotLayout): void {
  const m = viewMapping(view, layout.width, layout.curvesHeight);
  const n = curves.sliderNames.length;
  const first = Math.max(0, Math.floor(view.frameStart));
  const last = Math.min(curves.frameCount - 1, Math.ceil(view.frameEnd));
  // More frames than pixels: draw each pixel column's min–max so spikes survive zooming out.
  const perPixel = (last - first) / layout.width;
  ctx.beginPath();
  if (perPixel > 2) {
    for (let x = 0; x < layout.width; x++) {
      const f0 = Math.max(first, Math.floor(m.xToFrame(x)));
      const f1 = Math.min(last, Math.floor(m.xToFrame(x + 1)));
      let lo = Infinity;
      let hi = -Infinity;
      for (let t = f0; t <= f1; t++) {
        const v = curves.values[t * n + j];
        if (v < lo) lo = v;
        if (v > hi) hi = v;
      }
      if (!Number.isFinite(lo)) continue;
      ctx.moveTo(x + 0.5, m.valueToY(hi));
      ctx.lineTo(x + 0.5, m.valueToY(lo) + 0.5);
    }
  } else {
    for (let t = first; t <= last; t++) {
      const x = m.frameToX(t);
      const y = m.valueToY(curves.values[t * n + j]);
      if (t === first) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    }
  }
  ctx.stroke();
}

/**
 * What the timeline's canvas was last drawn with, counted as it is drawn (the test hook reads it, and what the
 * layers hold with plotLayerPixels): the corrected curves, the automatic ones dashed under them, the key diamonds,
 * the keys' reach runs, the mask's and the last edit's columns.
 */
export interface PlotDrawn {
  curves: number;
  solved: number;
  keys: number;
  reach: number;
  mask: number;
  /** The last edit's bars (columns). */
  moved: number;
}
const nothingDrawn = (): PlotDrawn => ({ curves: 0, solved: 0, keys: 0, reach: 0, mask: 0, moved: 0 });
export const plotDrawn: PlotDrawn = nothingDrawn();

/** The canvas cleared (nothing to plot: no take, or the view gone): nothing of an earlier take or rig stays on it. */
export function clearPlot(canvas: HTMLCanvasElement): void {
  // Cleared and drawn on (a clear that no drawing follows may not show: CachedLayer.update).
  const ctx = canvas.getContext('2d')!;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  ctx.fillStyle = '#16191e';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  Object.assign(plotDrawn, nothingDrawn());
  shownRenderer = null;
}

/** The automatic solve's curves, faint and dashed: drawn under the corrected ones so a correction's effect shows. */
function drawSolvedCurves(ctx: CanvasRenderingContext2D, layout: PlotLayout, content: Omit<PlotContent, 'frame'>): number {
  if (!content.solved || !content.curves || content.solved === content.curves) return 0;
  const solved = content.solved;
  ctx.globalAlpha = 0.45;
  ctx.setLineDash([4, 3]);
  ctx.lineWidth = 1;
  for (const j of content.sliders) {
    ctx.strokeStyle = curveColour(j);
    drawCurve(ctx, solved, j, content.view, layout);
  }
  ctx.setLineDash([]);
  ctx.globalAlpha = 1;
  return content.sliders.length;
}

/**
 * What changes only with the view, the size, a solve's residuals or the neutral frames: the background and grid,
 * the marked neutral band, the key track's and the error strip's backgrounds, the error strip, the frame ruler. A
 * key edit leaves it as drawn (issue 31 item 11: redrawing the 1,000-column error strip with every key was a good
 * part of a key's redraw).
 */
function drawFrameLayer(ctx: CanvasRenderingContext2D, layout: PlotLayout, content: Omit<PlotContent, 'frame'>): void {
  const { view } = content;
  const { width, curvesHeight, keysHeight, errorHeight, rulerHeight } = layout;
  const m = viewMapping(view, width, curvesHeight);
  ctx.clearRect(0, 0, width, layout.height);
  ctx.fillStyle = '#16191e';
  ctx.fillRect(0, 0, width, curvesHeight);

  // Grid: value lines and frame ticks.
  ctx.font = '10px system-ui, sans-serif';
  ctx.strokeStyle = '#2d333c';
  ctx.fillStyle = '#8a94a2';
  ctx.lineWidth = 1;
  const vStep = tickStep(view.valueMax - view.valueMin, 4);
  for (let v = Math.ceil(view.valueMin / vStep) * vStep; v <= view.valueMax; v += vStep) {
    const y = Math.round(m.valueToY(v)) + 0.5;
    ctx.beginPath();
    ctx.moveTo(0, y);
    ctx.lineTo(width, y);
    ctx.stroke();
    ctx.fillText(Number(v.toFixed(6)).toString(), 3, y - 2);
  }
  const fStep = Math.max(1, tickStep(view.frameEnd - view.frameStart, width / 90));
  const rulerTop = curvesHeight + keysHeight + errorHeight;
  for (let f = Math.ceil(view.frameStart / fStep) * fStep; f <= view.frameEnd; f += fStep) {
    const x = Math.round(m.frameToX(f)) + 0.5;
    ctx.beginPath();
    ctx.moveTo(x, 0);
    ctx.lineTo(x, curvesHeight);
    ctx.stroke();
  }

  // The marked neutral frames: a faint band behind the curves, labelled.
  if (content.neutralFrames) {
    const [a, b] = content.neutralFrames;
    const x0 = m.frameToX(a - 0.5);
    const x1 = m.frameToX(b + 0.5);
    if (x1 >= 0 && x0 <= width) {
      ctx.fillStyle = 'rgba(143,209,143,0.14)';
      ctx.fillRect(x0, 0, Math.max(2, x1 - x0), curvesHeight);
      ctx.fillStyle = '#8fd18f';
      ctx.fillText('neutral', Math.max(0, x0) + 3, 11);
    }
  }

  ctx.fillStyle = '#1d2127';
  ctx.fillRect(0, curvesHeight, width, keysHeight);

  // Error strip: worst residual level per pixel column.
  const errorTop = curvesHeight + keysHeight;
  ctx.fillStyle = '#1d2127';
  ctx.fillRect(0, errorTop, width, errorHeight);
  if (content.errorLevels) {
    const bins = binLevels(content.errorLevels, view.frameStart, view.frameEnd, Math.max(1, Math.floor(width)));
    for (let x = 0; x < bins.length; x++) {
      ctx.fillStyle = levelColour(bins[x]);
      ctx.fillRect(x, errorTop + 1, 1, errorHeight - 2);
    }
  }
  if (content.rejected) {
    // A glitch the solve rejected: a magenta tick over the strip's top third (its colour is the fit's, not the glitch's).
    const bins = binRejected(content.rejected, view.frameStart, view.frameEnd, Math.max(1, Math.floor(width)));
    ctx.fillStyle = REJECTED_COLOUR;
    for (let x = 0; x < bins.length; x++) if (bins[x] > 0) ctx.fillRect(x, errorTop, 1, Math.ceil(errorHeight / 3));
  }
  ctx.fillStyle = '#16191e';
  ctx.fillRect(0, rulerTop, width, rulerHeight);
  ctx.fillStyle = '#8a94a2';
  for (let f = Math.ceil(view.frameStart / fStep) * fStep; f <= view.frameEnd; f += fStep) {
    ctx.fillText(String(f), Math.round(m.frameToX(f)) + 2, rulerTop + rulerHeight - 3);
  }
}

/** Columns of one colour as one path and one fill (a fillRect per column cost a draw call each). */
function fillColumns(ctx: CanvasRenderingContext2D, columns: { x: number; top: number; height: number }[]): void {
  if (columns.length === 0) return;
  const path = new Path2D();
  for (const c of columns) path.rect(c.x, c.top, 1, c.height);
  ctx.fill(path);
}

/**
 * What a key edit changes, over a transparent layer: the corrected curves, and in the key track the mask, the last
 * edit's bars, each key's influence and the diamonds.
 */
function drawEditLayer(ctx: CanvasRenderingContext2D, layout: PlotLayout, content: Omit<PlotContent, 'frame'>): Omit<PlotDrawn, 'solved'> {
  const { view } = content;
  const { width, curvesHeight, keysHeight } = layout;
  const m = viewMapping(view, width, curvesHeight);
  ctx.clearRect(0, 0, width, layout.height);
  const drawn = { curves: content.curves ? content.sliders.length : 0, keys: 0, reach: 0, mask: 0, moved: 0 };
  if (content.curves) {
    const curves = content.curves;
    const hovered = content.hovered ?? null;
    const shown = hovered !== null && content.sliders.includes(hovered);
    ctx.lineWidth = 1.5;
    for (const j of content.sliders) {
      if (shown && j === hovered) continue;
      ctx.globalAlpha = shown ? 0.3 : 1;
      ctx.strokeStyle = curveColour(j);
      drawCurve(ctx, curves, j, view, layout);
    }
    ctx.globalAlpha = 1;
    if (shown) {
      // The one under the pointer, on top and bold.
      ctx.lineWidth = 3;
      ctx.strokeStyle = curveColour(hovered);
      drawCurve(ctx, curves, hovered, view, layout);
    }
  }

  // Key track: the mask (how much of the correction each frame takes) as a band, then each key's influence runs
  // and its diamond.
  const keysTop = curvesHeight;
  if (content.mask) {
    const bins = binLevels(content.mask, view.frameStart, view.frameEnd, Math.max(1, Math.floor(width)));
    // Eight opacities, one path each: 0.25 + 0.6 level, the level rounded to eighths.
    const byLevel: { x: number; top: number; height: number }[][] = Array.from({ length: 9 }, () => []);
    for (let x = 0; x < bins.length; x++) {
      const level = bins[x];
      if (!(level > 0.001)) continue;
      byLevel[Math.round(Math.min(1, level) * 8)].push({ x, top: keysTop + keysHeight - 4, height: 4 });
    }
    ctx.fillStyle = '#6cb6ff';
    drawn.mask = byLevel.reduce((sum, columns) => sum + columns.length, 0);
    byLevel.forEach((columns, k) => {
      ctx.globalAlpha = 0.25 + (0.6 * k) / 8;
      fillColumns(ctx, columns);
    });
    ctx.globalAlpha = 1;
  }
  if (content.moved) {
    // The last edit's effect per frame: bar height = its largest slider change, full height at the largest one (at
    // least 0.05, so a tiny change stays a tiny bar).
    const bins = binLevels(content.moved, view.frameStart, view.frameEnd, Math.max(1, Math.floor(width)));
    let top = 0.05;
    for (const v of content.moved) top = Math.max(top, v);
    const columns: { x: number; top: number; height: number }[] = [];
    for (let x = 0; x < bins.length; x++) {
      const level = bins[x];
      if (!(level > 1e-6)) continue;
      const h = Math.max(1, Math.round((keysHeight - 4) * Math.min(1, level / top)));
      columns.push({ x, top: keysTop + keysHeight - 4 - h, height: h });
    }
    ctx.fillStyle = 'rgba(240,240,255,0.75)';
    drawn.moved = columns.length;
    fillColumns(ctx, columns);
  }
  content.influence.forEach((runs) => {
    ctx.fillStyle = 'rgba(224,160,80,0.35)';
    for (const [a, b] of runs) {
      const x0 = m.frameToX(a - 0.5);
      const x1 = m.frameToX(b + 0.5);
      if (x1 < 0 || x0 > width) continue;
      drawn.reach++;
      ctx.fillRect(x0, keysTop + 3, Math.max(1, x1 - x0), keysHeight - 8);
    }
  });
  const diamond = (f: number, fill: boolean) => {
    const x = m.frameToX(f);
    if (x < -6 || x > width + 6) return;
    drawn.keys++;
    const cy = keysTop + keysHeight / 2 - 1;
    ctx.beginPath();
    ctx.moveTo(x, cy - 5);
    ctx.lineTo(x + 5, cy);
    ctx.lineTo(x, cy + 5);
    ctx.lineTo(x - 5, cy);
    ctx.closePath();
    if (fill) ctx.fill();
    else ctx.stroke();
  };
  ctx.fillStyle = '#e0a050';
  ctx.strokeStyle = '#e0a050';
  ctx.lineWidth = 1;
  const drag = content.keyDrag ?? null;
  for (const f of content.keyFrames) diamond(f, !(drag && f === drag.from));
  if (drag) {
    ctx.fillStyle = '#ffffff';
    diamond(drag.to, true);
  }
  return drawn;
}

function drawPlayhead(ctx: CanvasRenderingContext2D, layout: PlotLayout, view: ViewRange, frame: number): void {
  const m = viewMapping(view, layout.width, layout.curvesHeight);
  const px = Math.round(m.frameToX(frame)) + 0.5;
  ctx.strokeStyle = '#ffffff';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(px, 0);
  ctx.lineTo(px, layout.curvesHeight + layout.keysHeight + layout.errorHeight);
  ctx.stroke();
}

/** An offscreen canvas holding one layer, redrawn only when what it was drawn from changed. */
class CachedLayer {
  canvas = document.createElement('canvas');
  private drawnFrom: unknown[] = [];

  /**
   * Redraws the layer (CSS-pixel size width × height at `dpr`) if `inputs` differ from the last ones. `paint` says
   * whether it drew anything: a layer left empty is a new canvas, since Chromium (156, SwiftShader) did not apply a
   * clearRect, nor a width reset, that no drawing followed — read back (drawImage, getImageData) the cleared layer
   * still had the old rig's dashed curves and the keys' reach, though nothing was drawn on it (e2e/replace-rig.spec.ts).
   */
  update(inputs: unknown[], width: number, height: number, dpr: number, paint: (ctx: CanvasRenderingContext2D) => boolean | void): boolean {
    if (inputs.length === this.drawnFrom.length && inputs.every((v, i) => v === this.drawnFrom[i])) return false;
    this.drawnFrom = inputs;
    // The backing store is kept at the same size (setting width or height reallocates and clears it).
    const w = Math.max(1, Math.floor(width * dpr));
    const h = Math.max(1, Math.floor(height * dpr));
    if (this.canvas.width !== w) this.canvas.width = w;
    if (this.canvas.height !== h) this.canvas.height = h;
    const ctx = this.canvas.getContext('2d')!;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, w, h);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    if (paint(ctx) === false) {
      // A new canvas: transparent for certain (only when the layer goes empty, never per key).
      this.canvas = document.createElement('canvas');
      this.canvas.width = w;
      this.canvas.height = h;
    }
    return true;
  }

  /** Pixels with any opacity in the layer (the test hook's check that an empty layer is empty). */
  opaquePixels(): number {
    const { width, height } = this.canvas;
    const data = this.canvas.getContext('2d')!.getImageData(0, 0, width, height).data;
    let n = 0;
    for (let i = 3; i < data.length; i += 4) if (data[i] > 0) n++;
    return n;
  }
}

/**
 * Draws the plot through two cached layers: the playhead moves every frame of playback and the automatic solve
 * changes only with a solve, so a clock tick copies the rest, and a correction's re-blend redraws only the
 * corrected curves over the automatic ones (a 5,000-frame take has 5,000 values per slider to bin per draw).
 */
/** The renderer that drew the timeline's canvas last (the test hook reads its layers). */
let shownRenderer: CurvePlotRenderer | null = null;

/** Pixels drawn in the last-drawn plot's curve layers: the automatic solve's and the edit's (corrected curves, keys). */
export function plotLayerPixels(): { solved: number; edit: number } {
  return shownRenderer ? shownRenderer.layerPixels() : { solved: 0, edit: 0 };
}

export class CurvePlotRenderer {
  private readonly frameLayer = new CachedLayer();
  private readonly solved = new CachedLayer();
  private readonly edit = new CachedLayer();
  private readonly base = new CachedLayer();
  /** What the cached layers hold (counted when each was last painted). */
  private solvedDrawn = 0;
  private editDrawn: Omit<PlotDrawn, 'solved'> = { curves: 0, keys: 0, reach: 0, mask: 0, moved: 0 };

  layerPixels(): { solved: number; edit: number } {
    return { solved: this.solved.opaquePixels(), edit: this.edit.opaquePixels() };
  }

  draw(ctx: CanvasRenderingContext2D, layout: PlotLayout, content: PlotContent, dpr: number): void {
    const { width, height, curvesHeight } = layout;
    const sliders = content.sliders.join(',');
    const view = [content.view.frameStart, content.view.frameEnd, content.view.valueMin, content.view.valueMax];
    const size = [width, height, dpr];
    const frameInputs = [...view, ...size, content.errorLevels, content.rejected ?? null, String(content.neutralFrames ?? '')];
    const solvedInputs = [...view, content.solved, content.curves === content.solved, sliders, width, curvesHeight, dpr];
    const drag = content.keyDrag ? `${content.keyDrag.from}>${content.keyDrag.to}` : '';
    const editInputs = [...view, ...size, sliders, content.curves, content.keyFrames.join(','), content.influence, content.mask, content.moved ?? null, content.hovered ?? null, drag];
    const changed = [
      this.frameLayer.update(frameInputs, width, height, dpr, (layer) => drawFrameLayer(layer, layout, content)),
      this.solved.update(solvedInputs, width, curvesHeight, dpr, (layer) => (this.solvedDrawn = drawSolvedCurves(layer, layout, content)) > 0),
      this.edit.update(editInputs, width, height, dpr, (layer) => {
        this.editDrawn = drawEditLayer(layer, layout, content);
        return Object.values(this.editDrawn).some((n) => n > 0);
      }),
    ].some(Boolean);
    if (changed) {
      // The three layers flattened once, so a clock tick copies one image and draws the playhead.
      this.base.update([...size, Symbol()], width, height, dpr, (layer) => {
        layer.drawImage(this.frameLayer.canvas, 0, 0, width, height);
        layer.drawImage(this.solved.canvas, 0, 0, width, curvesHeight);
        layer.drawImage(this.edit.canvas, 0, 0, width, height);
      });
    }
    ctx.clearRect(0, 0, width, height);
    ctx.drawImage(this.base.canvas, 0, 0, width, height);
    Object.assign(plotDrawn, this.editDrawn, { solved: this.solvedDrawn });
    shownRenderer = this;
    drawPlayhead(ctx, layout, content.view, content.frame);
  }
}
