import { useEffect, useMemo, useRef, useState } from 'react';
import { useStore } from 'zustand';
import { percentOfFace } from '../timeline/fit-words';
import { correctionsStore, type KeyInfluence } from '../store/corrections-store';
import { shownCorrections, shownTimeline } from './corrections-shown';
import { playbackClock, timelineStore } from '../store/timeline-store';
import { clearPlot, curveAt, curveColour, CurvePlotRenderer, keyAt, plotLayout, type PlotContent } from '../timeline/curve-plot';
import { noteCurvesDrawn } from '../timeline/redraw-timing';
import { errorStripData, rejectedSummary } from '../timeline/error-strip';
import { pan, viewMapping, zoomTime, zoomValue, VIEW_LIMIT_DEFAULTS, type ViewRange } from '../timeline/view-range';
import { identityOf } from './use-store-identity';

/** Each key's reach runs, one array per influence array (the layer cache compares them by identity). */
const runsCache = new WeakMap<KeyInfluence[], [number, number][][]>();
function runsOf(influence: KeyInfluence[]): [number, number][][] {
  let runs = runsCache.get(influence);
  if (!runs) runsCache.set(influence, (runs = influence.map((i) => i.runs)));
  return runs;
}

type Drag = { kind: 'scrub' } | { kind: 'pan'; x: number; y: number; view: ViewRange } | { kind: 'key'; from: number; to: number };

/**
 * The curve editor: the selected sliders over time on a canvas, with the correction keys and their influence, the
 * per-frame error strip and the playhead. Left drag scrubs; a key's diamond drags it to another frame; right or
 * middle drag (or Alt + drag) pans; the wheel zooms time about the pointer, Shift + wheel zooms value. The curve
 * under the pointer is named and drawn bold; a double-click on it shows it alone (again: all of them back).
 */
export function CurveEditor() {
  const wrap = useRef<HTMLDivElement>(null);
  const canvas = useRef<HTMLCanvasElement>(null);
  // The curves and the solve by identity, read from the store: no hook state or closure of this render holds them
  // (use-store-identity.ts), so the generation they replace is collectable.
  useStore(timelineStore, (s) => identityOf(s.curves));
  useStore(timelineStore, (s) => identityOf(s.solved));
  const curves = timelineStore.getState().curves;
  const solved = timelineStore.getState().solved;
  const sliderNames = curves?.sliderNames ?? null;
  const residuals = useStore(timelineStore, (s) => s.residuals);
  const rejected = useStore(timelineStore, (s) => s.rejected);
  const rejectedCount = useMemo(() => (rejected ? rejectedSummary(rejected) : null), [rejected]);
  const mask = useStore(timelineStore, (s) => s.correctionMask);
  // The curves a key brings into view render with its re-blend (corrections-shown.ts); the draw in the reply's task
  // below takes them from the store itself.
  const selected = useStore(shownTimeline, (s) => s.selected);
  const view = useStore(timelineStore, (s) => s.view);
  const take = useStore(timelineStore, (s) => s.take);
  // Rendered with the edit's re-blend (corrections-shown.ts), drawn from the store itself: a key dragged to another
  // frame stays there, never back at its old frame while the worker blends.
  useStore(shownCorrections, (s) => s.keys);
  const keys = correctionsStore.getState().keys;
  const influence = useStore(shownCorrections, (s) => s.influence);
  const moved = useStore(shownCorrections, (s) => s.moved);
  const neutralFrames = useStore(timelineStore, (s) => (s.solveSettings.neutral === 'actor' ? s.solveSettings.neutralFrames : null));
  const [size, setSize] = useState({ width: 0, height: 0 });
  const error = useMemo(() => (residuals ? errorStripData(residuals) : null), [residuals]);
  const face = useStore(timelineStore, (s) => (s.solve.state === 'done' ? (s.solve.summary.faceWidth ?? 0) : 0));
  const [hover, setHover] = useState<{ slider: number; frame: number; value: number; x: number; y: number } | null>(null);
  const [keyDrag, setKeyDrag] = useState<{ from: number; to: number } | null>(null);

  const renderer = useRef<CurvePlotRenderer | null>(null);
  // One per take: its cached layers belong to that take's curves.
  const rendererTake = useRef<typeof take>(null);
  if (!renderer.current || rendererTake.current !== take) {
    renderer.current = new CurvePlotRenderer();
    rendererTake.current = take;
  }
  const influenceRuns = runsOf(influence);
  const content = useRef<Omit<PlotContent, 'frame'> | null>(null);
  content.current = view
    ? {
        view,
        curves,
        solved,
        sliders: sliderNames ? selected.map((name) => sliderNames.indexOf(name)).filter((j) => j >= 0) : [],
        errorLevels: error?.levels ?? null,
        rejected,
        keyFrames: keys.map((k) => k.frame),
        influence: influenceRuns,
        mask,
        moved,
        neutralFrames,
        hovered: hover?.slider ?? null,
        keyDrag,
      }
    : null;

  const draw = () => {
    const c = canvas.current;
    const ctx = c?.getContext('2d');
    if (!c || !ctx || size.width === 0) return;
    // Nothing to plot (no view): nothing of what was plotted before stays on the canvas.
    if (!content.current) return clearPlot(c);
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
  // A key's re-blend lands in the store: drawn at once, in the reply's own task, not after React's render (a task
  // later, behind whatever the main thread does meanwhile: about 30 ms of a key's redraw, issue 31 item 11), with the
  // keys and their reach as they are now (the panels render the edit with its re-blend: corrections-shown.ts). The
  // render that follows draws the same again from its cached layers.
  useEffect(
    () =>
      timelineStore.subscribe((state, previous) => {
        if (!content.current || (state.curves === previous.curves && state.correctionMask === previous.correctionMask)) return;
        const live = correctionsStore.getState();
        const names = state.curves?.sliderNames;
        const sliders = names ? state.selected.map((name) => names.indexOf(name)).filter((j) => j >= 0) : content.current.sliders;
        content.current = { ...content.current, curves: state.curves, solved: state.solved, sliders, mask: state.correctionMask, keyFrames: live.keys.map((k) => k.frame), influence: runsOf(live.influence), moved: live.moved };
        drawRef.current();
      }),
    [],
  );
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
  const local = (event: React.PointerEvent | React.MouseEvent) => {
    const rect = canvas.current!.getBoundingClientRect();
    return { x: event.clientX - rect.left, y: event.clientY - rect.top, layout: plotLayout(rect.width, rect.height) };
  };
  const onPointerDown = (event: React.PointerEvent<HTMLCanvasElement>) => {
    if (!view || !content.current) return;
    event.currentTarget.setPointerCapture(event.pointerId);
    const { x, y, layout } = local(event);
    const key = event.button === 0 && !event.altKey ? keyAt(content.current, layout, x, y) : null;
    if (key !== null) {
      drag.current = { kind: 'key', from: key, to: key };
      setKeyDrag({ from: key, to: key });
    } else if (event.button === 1 || event.button === 2 || event.altKey) {
      drag.current = { kind: 'pan', x: event.clientX, y: event.clientY, view };
    } else {
      drag.current = { kind: 'scrub' };
      playbackClock.pause();
      playbackClock.seek(frameAt(event));
    }
  };
  const onPointerMove = (event: React.PointerEvent<HTMLCanvasElement>) => {
    const d = drag.current;
    if (!view) return;
    if (!d) {
      // Hovering: name the curve under the pointer.
      const { x, y, layout } = local(event);
      const hit = content.current ? curveAt(content.current, layout, x, y) : null;
      setHover(hit ? { ...hit, x, y } : null);
      return;
    }
    if (d.kind === 'scrub') {
      playbackClock.seek(frameAt(event));
      return;
    }
    if (d.kind === 'key') {
      const to = Math.max(0, Math.min(limits.frameCount - 1, Math.round(frameAt(event))));
      if (to !== d.to) {
        d.to = to;
        setKeyDrag({ from: d.from, to });
      }
      return;
    }
    const rect = canvas.current!.getBoundingClientRect();
    const layout = plotLayout(rect.width, rect.height);
    const framesPerPixel = (d.view.frameEnd - d.view.frameStart) / rect.width;
    const valuesPerPixel = (d.view.valueMax - d.view.valueMin) / layout.curvesHeight;
    timelineStore.getState().setView(pan(d.view, -(event.clientX - d.x) * framesPerPixel, (event.clientY - d.y) * valuesPerPixel, limits));
  };
  const onPointerUp = () => {
    const d = drag.current;
    drag.current = null;
    if (d?.kind !== 'key') return;
    setKeyDrag(null);
    // A key dropped on another frame moves there (one undoable edit); on another key, it replaces it.
    if (d.to !== d.from) correctionsStore.getState().moveKey(d.from, d.to);
  };
  const onDoubleClick = (event: React.MouseEvent<HTMLCanvasElement>) => {
    if (!view || !content.current) return;
    const { x, y, layout } = local(event);
    // On a key diamond: jump exactly to it. On a curve: show it alone, or all of them again.
    const key = keyAt(content.current, layout, x, y);
    if (key !== null) return playbackClock.seek(key);
    const hit = curveAt(content.current, layout, x, y);
    const names = timelineStore.getState().curves?.sliderNames;
    if (hit && names) timelineStore.getState().toggleSolo(names[hit.slider]);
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
        onPointerLeave={() => setHover(null)}
        onDoubleClick={onDoubleClick}
        onContextMenu={(e) => e.preventDefault()}
        aria-label="Slider curves, correction keys and per-frame fit error"
      />
      {hover && curves && (
        <span className="curve-hover" data-testid="curve-hover" style={{ left: hover.x + 12, top: Math.max(0, hover.y - 22), borderColor: curveColour(hover.slider) }}>
          {curves.sliderNames[hover.slider]} {hover.value.toFixed(3)} · frame {hover.frame}
        </span>
      )}
      {keyDrag && keyDrag.to !== keyDrag.from && (
        <span className="curve-hover" data-testid="key-drag">
          move key {keyDrag.from} → {keyDrag.to}
        </span>
      )}
      {error && (
        <span className="curve-legend" data-testid="error-legend">
          {face > 0
            ? `fit error, % of the face width: median ${percentOfFace(error.median, face)}, worst ${percentOfFace(error.max, face)}`
            : `fit error (rig units): median ${error.median.toPrecision(3)}, worst ${error.max.toPrecision(3)}`}
          {rejectedCount && rejectedCount.points > 0 && (
            <span className="rejected-legend" data-testid="rejected-legend">
              {` · ${rejectedCount.points} glitched point${rejectedCount.points === 1 ? '' : 's'} rejected in ${rejectedCount.frames} frame${rejectedCount.frames === 1 ? '' : 's'} (magenta)`}
            </span>
          )}
        </span>
      )}
    </div>
  );
}

/**
 * What the rows under the curves mean, in the transport row above them: over the key row it hid the keys at its
 * right end (issue 31 item 8: about 45% of the row at 1280 px).
 */
export function TrackLegend() {
  const keys = useStore(shownCorrections, (s) => s.keys.length);
  const error = useStore(timelineStore, (s) => s.residuals !== null);
  if (!keys && !error) return <span className="spacer" />;
  const text = `key, frames it reaches, moved by the last edit${error ? '; below: fit error per frame, green (good) to red (worst)' : ''}`;
  return (
    <span className="track-legend" data-testid="track-legend" title={`The rows under the curves: ${text}`}>
      <span className="legend-part">
        <span className="legend-key">◆</span> key <span className="legend-reach">▬</span> frames it reaches <span className="legend-moved">▮</span> moved by the last edit
      </span>
      {error && <span className="legend-part legend-error"> · below: fit error, green (good) to red (worst)</span>}
    </span>
  );
}

/** The sliders the curve editor draws: search and tick; ticked ones carry their curve colour. */
export function CurveSliderList() {
  // The slider names only, and the solve by identity (use-store-identity.ts): nothing here holds the curves.
  const sliderNames = useStore(timelineStore, (s) => s.curves?.sliderNames ?? null);
  const selected = useStore(shownTimeline, (s) => s.selected);  // with a key's re-blend (corrections-shown.ts)
  const soloed = useStore(shownTimeline, (s) => (s.soloRestore && s.selected.length === 1 ? s.selected[0] : null));
  const solvedId = useStore(timelineStore, (s) => identityOf(s.untaught ?? s.solved));
  const keys = useStore(shownCorrections, (s) => s.keys);
  // The sliders the keys are about: at a key's frame, those it sets furthest from the automatic solve before keys
  // taught it (at least a quarter of that key's largest change, and 0.02); a key also nudges sliders it does not mean
  // to change. Not the taught re-solve: it moves toward the keys and explains the taught face with other sliders (a
  // jaw key on the demo take re-solved mouthShrugLower 0.34 away from the key at its frame, the jaw 0.86).
  const keyed = useMemo(() => {
    const solved = timelineStore.getState().untaught ?? timelineStore.getState().solved;
    if (!solved) return [];
    const n = solved.sliderNames.length;
    const chosen = new Set<number>();
    for (const k of keys) {
      if (k.frame >= solved.frameCount) continue;
      const diff = Array.from({ length: n }, (_, j) => Math.abs(k.values[j] - solved.values[k.frame * n + j]));
      const floor = Math.max(0.02, 0.25 * Math.max(...diff));
      diff.forEach((d, j) => d >= floor && chosen.add(j));
    }
    return solved.sliderNames.filter((_, j) => chosen.has(j));
  }, [solvedId, keys]);
  const [query, setQuery] = useState('');
  if (!sliderNames) return <div className="timeline-sliders muted">no curves yet</div>;
  const needle = query.trim().toLowerCase();
  const names = sliderNames.filter((n) => !needle || n.toLowerCase().includes(needle));
  const ordered = [...names.filter((n) => selected.includes(n)), ...names.filter((n) => !selected.includes(n))];
  return (
    <div className="timeline-sliders" data-testid="curve-sliders">
      <div className="slider-list-tools">
        <input type="search" placeholder="sliders…" value={query} onChange={(e) => setQuery(e.target.value)} />
        <button type="button" disabled={keyed.length === 0} onClick={() => timelineStore.getState().setSelected(keyed)} title="Show the sliders the correction keys change" data-testid="show-keyed">
          keyed
        </button>
      </div>
      {ordered.map((name) => {
        const shown = selected.includes(name);
        return (
          <div key={name} className="slider-row">
            <label>
              <input type="checkbox" checked={shown} onChange={() => timelineStore.getState().toggleSelected(name)} />
              <span className="swatch" style={{ background: shown ? curveColour(sliderNames.indexOf(name)) : 'transparent' }} />
              {name}
            </label>
            <button
              type="button"
              className={soloed === name ? 'solo primary' : 'solo'}
              aria-pressed={soloed === name}
              onClick={() => timelineStore.getState().toggleSolo(name)}
              title={soloed === name ? 'Show the other curves again' : `Show ${name} alone`}
              data-testid={`solo-${name}`}
            >
              S
            </button>
          </div>
        );
      })}
    </div>
  );
}
