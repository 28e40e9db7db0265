// Keeps the viewer's fit overlay on the current frame while "tracked + fitted points" is on: fitted rig points from
// the shown curves (eq. 3.5), tracked points carried onto the rig (eq. 3.17) and, for display only, rigidly aligned
// to the fit (the worker's fitSimilarity, no scale) so the per-frame head motion the solve's realignment absorbs does
// not read as error; each tracked point coloured by its distance to its fitted point.
import { appController } from '../app/app-controller';
import { playbackClock, timelineStore } from '../store/timeline-store';
import { errorStripData } from './error-strip';
import { FitOverlay } from './fit-overlay';
import { evaluateRigSpace, fixedTarget, pointResiduals } from './fit-points';
import { fitContext } from './solve-controller';

let overlay: FitOverlay | null = null;
let busy = false;
let pending = false;
let wired = false;

/** Last frame drawn and its per-point residuals (for the test hook). */
export const fitOverlayState = { frame: -1, residuals: null as Float64Array | null };

function ensureOverlay(pointCount: number, neutral: Float64Array): FitOverlay | null {
  const viewer = appController.viewer;
  if (!viewer) return null;
  if (!overlay || overlay.pointCount !== pointCount) {
    overlay?.dispose();
    // Marker size from the extent of the rig points.
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i < neutral.length; i += 3) {
      lo = Math.min(lo, neutral[i]);
      hi = Math.max(hi, neutral[i]);
    }
    overlay = new FitOverlay(pointCount, Math.max(1e-4, (hi - lo) * 0.025));
  }
  if (overlay.object.parent !== viewer.overlay) viewer.overlay.add(overlay.object);
  return overlay;
}

async function refresh(): Promise<void> {
  const { showPoints, curves, residuals } = timelineStore.getState();
  const context = fitContext();
  if (!showPoints || !curves || !context) {
    // Hidden already (each key's new curves land here): no frame to draw. A frame drawn for nothing held the next
    // worker reply behind a software-WebGL draw (issue 31 item 11).
    if (overlay?.object.visible) {
      overlay.setVisible(false);
      appController.viewer?.requestRender();
    }
    return;
  }
  const { inputs, neutral } = context;
  const space = inputs.space;
  const layer = ensureOverlay(space.pointCount, space.neutral);
  const client = appController.solver;
  if (!layer || !client || curves.sliderNames.length !== space.sliderNames.length) return;
  const frame = playbackClock.frame;
  const n = curves.sliderNames.length;
  const fitted = evaluateRigSpace(space, curves.values.subarray(frame * n, (frame + 1) * n));
  const k3 = 3 * space.pointCount;
  const target = fixedTarget(space, { ...neutral, pointZone: inputs.pointZone }, inputs.positions.subarray(frame * k3, (frame + 1) * k3));
  const valid = [...Array(space.pointCount).keys()].filter((i) => !Number.isNaN(target[3 * i]));
  const pick = (from: Float64Array) => Float64Array.from(valid.flatMap((i) => [from[3 * i], from[3 * i + 1], from[3 * i + 2]]));
  const fit = valid.length >= 3 ? await client.request('fitSimilarity', { src: pick(target), dst: pick(fitted), allowScale: false }) : null;
  const aligned = new Float64Array(k3).fill(NaN);
  for (const i of valid) {
    const x = target[3 * i];
    const y = target[3 * i + 1];
    const z = target[3 * i + 2];
    for (let r = 0; r < 3; r++) {
      aligned[3 * i + r] = fit
        ? fit.scale * (fit.rotation[r] * x + fit.rotation[3 + r] * y + fit.rotation[6 + r] * z) + fit.translation[r]
        : target[3 * i + r];
    }
  }
  const perPoint = pointResiduals(aligned, fitted);
  const scale = residuals ? 1.5 * errorStripData(residuals).scale : Math.max(...perPoint.filter(Number.isFinite)) || 1;
  layer.update(aligned, fitted, Float32Array.from(perPoint, (r) => r / scale));
  layer.setVisible(true);
  appController.viewer?.requestRender();
  fitOverlayState.frame = frame;
  fitOverlayState.residuals = perPoint;
}

/** Redraws now, or once more after the redraw in flight (the latest frame wins). */
function schedule(): void {
  if (busy) {
    pending = true;
    return;
  }
  busy = true;
  void refresh()
    .catch((error: Error) => console.warn(`fit overlay: ${error.message}`))
    .finally(() => {
      busy = false;
      if (pending) {
        pending = false;
        schedule();
      }
    });
}

export function startFitOverlay(): void {
  if (wired) return;
  wired = true;
  playbackClock.subscribe(() => timelineStore.getState().showPoints && schedule());
  timelineStore.subscribe((state, previous) => {
    if (state.showPoints !== previous.showPoints || state.curves !== previous.curves) schedule();
  });
}
