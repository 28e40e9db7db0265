// Between a glissoir.curves document and the dense frame-major SliderCurves the exporters take
// (web/src/export/slider-curves.ts).
import type { SliderCurves } from '../export/slider-curves';
import type { CurvesDocument, SolveRecord } from './curves';

export function documentToSliderCurves(doc: CurvesDocument): SliderCurves {
  const n = doc.sliders.length;
  const values = new Float64Array(n * doc.frameCount);
  doc.sliders.forEach((s, j) => {
    for (let t = 0; t < doc.frameCount; t++) values[t * n + j] = s.values[t];
  });
  return {
    fps: doc.fps,
    startTime: doc.startTime,
    sliderNames: doc.sliders.map((s) => s.name),
    ranges: doc.sliders.map((s) => [s.min, s.max]),
    frameCount: doc.frameCount,
    values,
    ...(doc.head ? { head: doc.head } : {}),
  };
}

export function sliderCurvesToDocument(curves: SliderCurves, solve: SolveRecord = {}): CurvesDocument {
  const n = curves.sliderNames.length;
  return {
    fps: curves.fps,
    frameCount: curves.frameCount,
    startTime: curves.startTime,
    sliders: curves.sliderNames.map((name, j) => {
      const values = new Float64Array(curves.frameCount);
      for (let t = 0; t < curves.frameCount; t++) values[t] = curves.values[t * n + j];
      return { name, min: curves.ranges[j][0], max: curves.ranges[j][1], values };
    }),
    corrections: [],
    solve,
    ...(curves.head ? { head: curves.head } : {}),
  };
}
