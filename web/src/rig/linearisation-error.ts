// How far the additive model (eq. 3.5) on a RigMorph space is from the true rig, over random slider vectors: the
// number `glissoir rig` prints and the tests check (exact for morph targets, a linearisation for joints).
import type { VertexRef } from '../domain/correspondence';
import { additivePositions, pointErrors } from './additive-model';
import { RigEvaluator } from './rig-evaluator';
import { sliderMax, sliderMin, type Rig } from './rig-model';
import { buildRigSpace, spaceSliderIndices, type RigSpaceOptions } from './rig-space-builder';
import { seededRandom } from './seeded-random';

export interface LinearisationOptions extends RigSpaceOptions {
  trials?: number;
  seed?: number;
  /**
   * Move one random slider per trial (the others at rest) instead of all of them: isolates the error of a slider's
   * own curved path, which added states remove, from the interaction of sliders sharing a joint, which they cannot.
   */
  oneSliderAtATime?: boolean;
}

export interface LinearisationError {
  trials: number;
  /** States per slider used (total over the space). */
  states: number;
  /** RMS over trials and points of the distance true rig ↔ additive model, world units. */
  rms: number;
  /** Largest such distance. */
  max: number;
  /** Mean RMS motion of the points from the neutral face over the trials (for scale). */
  meanMotion: number;
  /** Diagonal of the points' neutral bounding box (for scale). */
  faceSize: number;
}

function diagonal(positions: Float64Array): number {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i++) {
    min[i % 3] = Math.min(min[i % 3], positions[i]);
    max[i % 3] = Math.max(max[i % 3], positions[i]);
  }
  return Math.hypot(max[0] - min[0], max[1] - min[1], max[2] - min[2]);
}

export function linearisationError(rig: Rig, refs: readonly VertexRef[], options: LinearisationOptions = {}): LinearisationError {
  const trials = options.trials ?? 100;
  const random = seededRandom(options.seed ?? 1);
  const space = buildRigSpace(rig, refs, options);
  const indices = spaceSliderIndices(rig, options);
  const evaluator = new RigEvaluator(rig, refs);
  let sum = 0;
  let max = 0;
  let motion = 0;
  const values = Float64Array.from(rig.sliders, (s) => s.rest);
  const truth = new Float64Array(3 * refs.length);
  for (let t = 0; t < trials; t++) {
    const moved = options.oneSliderAtATime ? [indices[Math.floor(random() * indices.length)]] : indices;
    values.set(Float64Array.from(rig.sliders, (s) => s.rest));
    for (const j of moved) {
      const s = rig.sliders[j];
      values[j] = sliderMin(s) + random() * (sliderMax(s) - sliderMin(s));
    }
    evaluator.positions(values, undefined, truth);
    const model = additivePositions(space, Float64Array.from(indices, (j) => values[j]));
    const e = pointErrors(truth, model);
    sum += e.rms * e.rms;
    max = Math.max(max, e.max);
    motion += pointErrors(truth, space.neutral).rms;
  }
  return {
    trials,
    states: space.stateValues.length,
    rms: Math.sqrt(sum / trials),
    max,
    meanMotion: motion / trials,
    faceSize: diagonal(space.neutral),
  };
}
