import { useEffect, useMemo, useRef, useState } from 'react';
import { useStore } from 'zustand';
import { percentOfFace } from '../timeline/fit-words';
import { correctionsStore } from '../store/corrections-store';
import { playbackClock, timelineStore } from '../store/timeline-store';
import { CURVE_COLOURS, CurvePlotRenderer, plotLayout, rowAt, type PlotContent } from '../timeline/curve-plot';
import { noteCurvesDrawn } from '../timeline/redraw-timing';
import { errorStripData } from '../timeline/error-strip';
import { pan, viewMapping, zoomTime, zoomValue, VIEW_LIMIT_DEFAULTS, type ViewRange } from '../timeline/view-range';

type Drag = { kind: 'scrub' } | { kind: 'pan'; x: number; y: number; view: ViewRange };

/**
 * The curve editor: the selected sliders over time on a canvas, with the correction keys and their influence, the
 * per-frame error strip and the playhead. Left drag scrubs; right or middle drag (or Alt + drag) pans; the wheel
 * zooms time about the pointer, Shift + wheel zooms value.
 */
export function CurveEditor() {
  const wrap = useRef<HTMLDivElement>(null);
  const canvas = useRef<HTMLCanvasElement>(null);
  const curves = useStore(timelineStore, (s) => s.curves);
  const solved = useStore(timelineStore, (s) => s.solved);
  const residuals = useStore(timelineStore, (s) => s.residuals);
  const mask = useStore(timelineStore, (s) => s.correctionMask);
  const selected = useStore(timelineStore, (s) => s.selected);
  const view = useStore(timelineStore, (s) => s.view);
  const take = useStore(timelineStore, (s) => s.take);
  const keys = useStore(correctionsStore, (s) => s.keys);
  const influence = useStore(correctionsStore, (s) => s.influence);
  const moved = useStore(correctionsStore, (s) => s.moved);
  const neutralFrames = useStore(timelineStore, (s) => (s.solveSettings.neutral === 'actor' ? s.solveSettings.neutralFrames : null));
  const [size, setSize] = useState({ width: 0, height: 0 });
  const error = useMemo(() => (residuals ? errorStripData(residuals) : null), [residuals]);
  const face = useStore(timelineStore, (s) => (s.solve.state === 'done' ? (s.solve.summary.faceWidth ?? 0) : 0));

  const renderer = useRef<CurvePlotRenderer | null>(null);
  renderer.current ??= new CurvePlotRenderer(); // made once: it holds the plot's cached layers
  const influenceRuns = useMemo(() => influence.map((i) => i.runs), [influence]);
  const content = useRef<Omit<PlotContent, 'frame'> | null>(null);
  content.current = view
    ? {
        view,
        curves,
        solved,
        sliders: curves ? selected.map((name) => curves.sliderNames.indexOf(name)).filter((j) => j >= 0) : [],
        errorLevels: error?.levels ?? null,
        keyFrames: keys.map((k) => k.frame),
        influence: influenceRuns,
        mask,
        moved,
        neutralFrames,
      }
    : null;

  const draw = () => {
    const c = canvas.current;
    const ctx = c?.getContext('2d');
    if (!c || !ctx || !content.current || size.width === 0) return;
    const dpr = window.devicePixelRatio || 1;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    renderer.current!.draw(ctx, plotLayout(size.width, size.height), { ...content.current, frame: playbackClock.frame }, dpr);
    noteCurvesDrawn(content.current.curves);
  };
  const drawRef = useRef(draw);
  drawRef.current = draw;

  useEffect(() => {
    const element = wrap.current;
    if (!element) return;
    const observer = new ResizeObserver(() => {
      const rect = element.getBoundingClientRect();
      const dpr = window.devicePixelRatio || 1;
      if (canvas.current) {
        canvas.current.width = Math.max(1, Math.floor(rect.width * dpr));
        canvas.current.height = Math.max(1, Math.floor(rect.height * dpr));
      }
      setSize({ width: rect.width, height: rect.height });
    });
    observer.observe(element);
    return () => observer.disconnect();
  }, []);

  // The playhead moves without a React render: redraw on each clock tick.
  useEffect(() => playbackClock.subscribe(() => drawRef.current()), []);
  useEffect(draw);

  const limits = { frameCount: take?.frameCount ?? curves?.frameCount ?? 1, ...VIEW_LIMIT_DEFAULTS };
  const limitsRef = useRef(limits);
  limitsRef.current = limits;

  // Wheel zoom needs a non-passive listener to keep the page from scrolling.
  useEffect(() => {
    const c = canvas.current;
    if (!c) return;
    const onWheel = (event: WheelEvent) => {
      const current = timelineStore.getState().view;
      if (!current) return;
      event.preventDefault();
      const rect = c.getBoundingClientRect();
      const layout = plotLayout(rect.width, rect.height);
      const m = viewMapping(current, rect.width, layout.curvesHeight);
      const factor = Math.exp(event.deltaY * 0.0015);
      const next = event.shiftKey
        ? zoomValue(current, factor, m.yToValue(event.clientY - rect.top), limitsRef.current)
        : zoomTime(current, factor, m.xToFrame(event.clientX - rect.left), limitsRef.current);
      timelineStore.getState().setView(next);
    };
    c.addEventListener('wheel', onWheel, { passive: false });
    return () => c.removeEventListener('wheel', onWheel);
  }, []);

  const drag = useRef<Drag | null>(null);
  const frameAt = (event: React.PointerEvent) => {
    const rect = canvas.current!.getBoundingClientRect();
    return viewMapping(view!, rect.width, 1).xToFrame(event.clientX - rect.left);
  };
  const onPointerDown = (event: React.PointerEvent<HTMLCanvasElement>) => {
    if (!view) return;
    event.currentTarget.setPointerCapture(event.pointerId);
    if (event.button === 1 || event.button === 2 || event.altKey) {
      drag.current = { kind: 'pan', x: event.clientX, y: event.clientY, view };
    } else {
      drag.current = { kind: 'scrub' };
      playbackClock.pause();
      playbackClock.seek(frameAt(event));
    }
  };
  const onPointerMove = (event: React.PointerEvent<HTMLCanvasElement>) => {
    const d = drag.current;
    if (!d || !view) return;
    if (d.kind === 'scrub') {
      playbackClock.seek(frameAt(event));
      return;
    }
    const rect = canvas.current!.getBoundingClientRect();
    const layout = plotLayout(rect.width, rect.height);
    const framesPerPixel = (d.view.frameEnd - d.view.frameStart) / rect.width;
    const valuesPerPixel = (d.view.valueMax - d.view.valueMin) / layout.curvesHeight;
    timelineStore.getState().setView(pan(d.view, -(event.clientX - d.x) * framesPerPixel, (event.clientY - d.y) * valuesPerPixel, limits));
  };
  const onPointerUp = () => {
    drag.current = null;
  };
  const onDoubleClick = (event: React.MouseEvent<HTMLCanvasElement>) => {
    // Double-click on a key diamond jumps exactly to it.
    const rect = canvas.current!.getBoundingClientRect();
    if (!view || rowAt(plotLayout(rect.width, rect.height), event.clientY - rect.top) !== 'keys') return;
    const m = viewMapping(view, rect.width, 1);
    const near = keys.find((k) => Math.abs(m.frameToX(k.frame) - (event.clientX - rect.left)) < 7);
    if (near) playbackClock.seek(near.frame);
  };

  return (
    <div className="curve-canvas-wrap" ref={wrap}>
      <canvas
        ref={canvas}
        data-testid="timeline-canvas"
        onPointerDown={onPointerDown}
        onPointerMove={onPointerMove}
        onPointerUp={onPointerUp}
        onPointerCancel={onPointerUp}
        onDoubleClick={onDoubleClick}
        onContextMenu={(e) => e.preventDefault()}
        aria-label="Slider curves, correction keys and per-frame fit error"
      />
      {error && (
        <span className="curve-legend" data-testid="error-legend">
          {face > 0
            ? `fit error, % of the face width: median ${percentOfFace(error.median, face)}, worst ${percentOfFace(error.max, face)}`
            : `fit error (rig units): median ${error.median.toPrecision(3)}, worst ${error.max.toPrecision(3)}`}
        </span>
      )}
    </div>
  );
}

/** The sliders the curve editor draws: search and tick; ticked ones carry their curve colour. */
export function CurveSliderList() {
  const curves = useStore(timelineStore, (s) => s.curves);
  const selected = useStore(timelineStore, (s) => s.selected);
  const [query, setQuery] = useState('');
  if (!curves) return <div className="timeline-sliders muted">no curves yet</div>;
  const needle = query.trim().toLowerCase();
  const names = curves.sliderNames.filter((n) => !needle || n.toLowerCase().includes(needle));
  const ordered = [...names.filter((n) => selected.includes(n)), ...names.filter((n) => !selected.includes(n))];
  return (
    <div className="timeline-sliders" data-testid="curve-sliders">
      <input type="search" placeholder="sliders…" value={query} onChange={(e) => setQuery(e.target.value)} />
      {ordered.map((name) => {
        const i = selected.indexOf(name);
        return (
          <label key={name}>
            <input type="checkbox" checked={i >= 0} onChange={() => timelineStore.getState().toggleSelected(name)} />
            <span className="swatch" style={{ background: i >= 0 ? CURVE_COLOURS[i % CURVE_COLOURS.length] : 'transparent' }} />
            {name}
          </label>
        );
      })}
    </div>
  );
}
