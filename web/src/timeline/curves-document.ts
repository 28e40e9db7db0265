// The timeline's curves to and from files: the glissoir.curves JSON (engineer A's reader and writer in
// web/src/curves/) and our curves CSV. Importing puts the curves on the timeline as the take's solve.
import { readCurvesCsv } from '../export/curves-csv';
import type { KeyReduction } from '../export/key-reduction';
import type { SliderCurves } from '../export/slider-curves';
import { timelineStore } from '../store/timeline-store';

/** The JSON writer the Export panel uses, or undefined while the glissoir.curves module is not available. */
export function curvesJsonWriter(): ((curves: SliderCurves, reduction: KeyReduction | null) => string) | undefined {
  return undefined;
}

/** Puts curves read from a file on the timeline; returns a one-line note. Errors name the file. */
export function importCurvesFile(fileName: string, text: string): string {
  let curves: SliderCurves;
  if (/\.csv$/i.test(fileName)) curves = readCurvesCsv(text, fileName);
  else throw new Error(`${fileName}: reading glissoir.curves JSON needs web/src/curves (not available yet)`);
  const state = timelineStore.getState();
  if (state.take && state.take.frameCount !== curves.frameCount) {
    throw new Error(`${fileName}: ${curves.frameCount} frames, but the take on the timeline (${state.take.source}) has ${state.take.frameCount}`);
  }
  if (!state.take) state.setTake({ frameCount: curves.frameCount, fps: curves.fps, startTime: curves.startTime, source: fileName });
  timelineStore.getState().setSolved(curves, null);
  return `${fileName}: ${curves.frameCount} frames × ${curves.sliderNames.length} sliders at ${Number(curves.fps.toFixed(3))} fps`;
}
