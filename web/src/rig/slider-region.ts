// Where a slider acts on the face: the rest positions of the vertices it moves most (at its extreme state). Used to
// aim tests and overlays at, e.g., the chin for jaw opening.
import { allVertexRefs, RigEvaluator } from './rig-evaluator';
import { restSliderValues, type Rig } from './rig-model';

/** World rest positions (3 per point) of the vertices that slider j moves by at least `fraction` of its largest move. */
export function sliderActionPoints(rig: Rig, j: number, fraction = 0.3): Float64Array {
  const evaluator = new RigEvaluator(rig, allVertexRefs(rig));
  const rest = restSliderValues(rig);
  const neutral = evaluator.positions(rest);
  const slider = rig.sliders[j];
  const extreme = Float64Array.from(rest);
  const last = slider.states[slider.states.length - 1];
  extreme[j] = last === slider.rest ? slider.states[0] : last;
  const moved = evaluator.positions(extreme);
  const distance = Array.from({ length: evaluator.count }, (_, i) =>
    Math.hypot(moved[3 * i] - neutral[3 * i], moved[3 * i + 1] - neutral[3 * i + 1], moved[3 * i + 2] - neutral[3 * i + 2]),
  );
  const max = Math.max(0, ...distance);
  if (max === 0) return new Float64Array(0);
  const keep = distance.flatMap((d, i) => (d >= fraction * max ? [i] : []));
  return Float64Array.from(keep.flatMap((i) => [neutral[3 * i], neutral[3 * i + 1], neutral[3 * i + 2]]));
}
