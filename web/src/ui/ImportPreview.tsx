import { useEffect, useRef } from 'react';
import { METRES_PER_UNIT, type LengthUnit, type SignedAxis } from '../performance/import-options';
import { previewView, type ImportPreview as Preview } from '../performance/import-preview';

const VIEW = { width: 150, height: 150 };

/**
 * The take's points under the answers being chosen, before it lands: from the front (x right, y up) and from the
 * side (the face looking right), the nearest points brightest, the top and front points named — so axes that would
 * tip the face over show at once.
 */
export function ImportPreview({ preview, up, forward, unit }: { preview: Preview; up: SignedAxis; forward: SignedAxis; unit: LengthUnit }) {
  const front = useRef<HTMLCanvasElement>(null);
  const side = useRef<HTMLCanvasElement>(null);
  const view = previewView(preview, up, forward, METRES_PER_UNIT[unit]);
  useEffect(() => {
    for (const [canvas, horizontal] of [[front.current, 0], [side.current, 2]] as const) {
      const g = canvas?.getContext('2d');
      if (!canvas || !g) continue;
      const ratio = window.devicePixelRatio || 1;
      canvas.width = VIEW.width * ratio;
      canvas.height = VIEW.height * ratio;
      g.setTransform(ratio, 0, 0, ratio, 0, 0);
      g.clearRect(0, 0, VIEW.width, VIEW.height);
      if (!view) continue;
      const n = preview.names.length;
      let reach = 1e-9;
      for (let i = 0; i < n * 3; i++) reach = Math.max(reach, Math.abs(view.points[i]));
      const scale = (0.45 * Math.min(VIEW.width, VIEW.height)) / reach;
      // Far points first, near ones over them; depth is +Z (toward the viewer) in front, -X (the far side) beside.
      const depth = (i: number) => (horizontal === 0 ? view.points[i * 3 + 2] : -view.points[i * 3]);
      const order = [...Array(n).keys()].sort((a, b) => depth(a) - depth(b));
      for (const i of order) {
        const light = Math.round(110 + 145 * Math.min(1, Math.max(0, 0.5 + depth(i) / (2 * reach))));
        g.fillStyle = `rgb(${light}, ${Math.round(light * 0.8)}, 90)`;
        g.fillRect(VIEW.width / 2 + view.points[i * 3 + horizontal] * scale - 1.5, VIEW.height / 2 - view.points[i * 3 + 1] * scale - 1.5, 3, 3);
      }
    }
  });
  return (
    <div className="import-preview" data-testid="import-preview" data-top={view?.top ?? ''} data-front={view?.front ?? ''}>
      <figure>
        <canvas ref={front} style={VIEW} aria-label="the points from the front" />
        <figcaption>front</figcaption>
      </figure>
      <figure>
        <canvas ref={side} style={VIEW} aria-label="the points from the side, the face looking right" />
        <figcaption>side (looking right)</figcaption>
      </figure>
      <p className="muted" data-testid="import-preview-text">
        {view
          ? `on top: ${view.top}; in front: ${view.front}; ${(view.heightMetres * 100).toFixed(1)} cm from the lowest point to the highest`
          : 'up and forward must be different axes'}
      </p>
    </div>
  );
}
