// Builds the thesis' RigMorph space (METHOD.md "RigMorph", eq. 3.4–3.5) from a rig and a vertex list: for each
// slider and each of its states, the positions of the vertices with only that slider at that state (A, states B),
// and Neutral_rig with every slider at rest. Optionally with extra states sampled on the true rig between the
// declared ones, which makes a bone slider's curved path more exact (states are where the model is exact).
import type { VertexRef } from '../domain/correspondence';
import type { RigSpace } from '../domain/rig-space';
import { restSliderValues, type Rig } from './rig-model';
import { RigEvaluator } from './rig-evaluator';

export interface RigSpaceOptions {
  /** Extra evenly spaced states inserted in every segment between two declared states (default 0). */
  statesPerSegment?: number;
  /** Include hidden sliders (default false: the solver sees what the UI shows). */
  includeHidden?: boolean;
}

/** The state values used for a slider: its declared states, each segment split into (extra + 1) equal parts. */
export function sampledStates(states: readonly number[], extra: number): number[] {
  const out: number[] = [states[0]];
  for (let l = 0; l + 1 < states.length; l++) {
    for (let k = 1; k <= extra + 1; k++) out.push(states[l] + ((states[l + 1] - states[l]) * k) / (extra + 1));
  }
  return out;
}

/** The sliders of the rig that a RigSpace built with these options holds, as indices into rig.sliders. */
export function spaceSliderIndices(rig: Rig, options: RigSpaceOptions = {}): number[] {
  return rig.sliders.flatMap((s, j) => (options.includeHidden || !s.hidden ? [j] : []));
}

export function buildRigSpace(rig: Rig, vertexRefs: readonly VertexRef[], options: RigSpaceOptions = {}): RigSpace {
  const evaluator = new RigEvaluator(rig, vertexRefs);
  const extra = options.statesPerSegment ?? 0;
  const indices = spaceSliderIndices(rig, options);
  const rest = restSliderValues(rig);
  const neutral = evaluator.positions(rest);
  const size = 3 * evaluator.count;

  const perSlider = indices.map((j) => sampledStates(rig.sliders[j].states, extra));
  const stateOffsets = new Int32Array(indices.length + 1);
  perSlider.forEach((states, n) => (stateOffsets[n + 1] = stateOffsets[n] + states.length));
  const total = stateOffsets[indices.length];
  const stateValues = new Float64Array(total);
  const statePositions = new Float64Array(total * size);
  const values = Float64Array.from(rest);
  indices.forEach((j, n) => {
    perSlider[n].forEach((value, l) => {
      const at = stateOffsets[n] + l;
      stateValues[at] = value;
      if (value === rig.sliders[j].rest) {
        statePositions.set(neutral, at * size);
        return;
      }
      values[j] = value;
      evaluator.positions(values, undefined, statePositions.subarray(at * size, (at + 1) * size));
    });
    values[j] = rest[j];
  });
  return {
    sliderNames: indices.map((j) => rig.sliders[j].name),
    pointCount: evaluator.count,
    stateOffsets,
    stateValues,
    statePositions,
    neutral,
    restValues: Float64Array.from(indices, (j) => rig.sliders[j].rest),
  };
}
