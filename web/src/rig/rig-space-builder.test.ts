// Item 5: the RigMorph space in the solver's flat form, and the additive model's error (eq. 3.5) against the true
// rig for 100 random slider vectors per rig: exact for morph-only rigs; for the bone rig it falls as states are added.
import { beforeAll, describe, expect, it } from 'vitest';
import { sliderRange } from '../domain/rig-space';
import { additivePositions, pointErrors } from './additive-model';
import { linearisationError } from './linearisation-error';
import type { LoadedRig } from './load-rig';
import { allVertexRefs, RigEvaluator } from './rig-evaluator';
import { restSliderValues } from './rig-model';
import { buildRigSpace, sampledStates } from './rig-space-builder';
import { loadDemoRig } from './testing/shared-rigs';

describe('sampledStates', () => {
  it('splits every segment evenly and keeps the declared states', () => {
    expect(sampledStates([0, 1], 0)).toEqual([0, 1]);
    expect(sampledStates([0, 0.5, 1], 1)).toEqual([0, 0.25, 0.5, 0.75, 1]);
    expect(sampledStates([-1, 0, 1], 3)).toEqual([-1, -0.75, -0.5, -0.25, 0, 0.25, 0.5, 0.75, 1]);
  });
});

describe('RigMorph space of facecap', () => {
  let loaded: LoadedRig;
  beforeAll(async () => {
    loaded = await loadDemoRig('facecap');
  });

  it('has 52 sliders with states 0 and 1, A of 3K per state, and the neutral face', () => {
    const { rig } = loaded;
    const refs = allVertexRefs(rig).filter((r) => r.mesh === rig.meshes[rig.primitives.find((p) => p.morphDeltas.length)!.mesh].key);
    const space = buildRigSpace(rig, refs.slice(0, 300));
    expect(space.sliderNames).toHaveLength(52);
    expect(space.sliderNames[24]).toBe('jawOpen');
    expect(space.pointCount).toBe(300);
    expect(Array.from(space.stateOffsets.slice(0, 3))).toEqual([0, 2, 4]);
    expect(space.stateValues.length).toBe(104);
    expect(space.statePositions.length).toBe(104 * 900);
    expect(space.neutral.length).toBe(900);
    expect(sliderRange(space, 24)).toEqual([0, 1]);
    // state 0 of jawOpen is the neutral; state 1 is the rig with jawOpen = 1
    const jaw = space.stateOffsets[24];
    expect(Array.from(space.statePositions.subarray(jaw * 900, jaw * 900 + 900))).toEqual(Array.from(space.neutral));
    const values = restSliderValues(rig);
    values[24] = 1;
    const truth = new RigEvaluator(rig, refs.slice(0, 300)).positions(values);
    expect(pointErrors(space.statePositions.subarray((jaw + 1) * 900, (jaw + 2) * 900), truth).max).toBe(0);
    expect(pointErrors(truth, space.neutral).max).toBeGreaterThan(0.1);
  });
});

describe.each(['facecap', 'rocketboxFacial'] as const)('additive model on the morph-only rig %s', (id) => {
  it('is exact for 100 random slider vectors', async () => {
    const { rig } = await loadDemoRig(id);
    const result = linearisationError(rig, allVertexRefs(rig), { trials: 100, seed: 7 });
    expect(result.trials).toBe(100);
    expect(result.faceSize).toBeGreaterThan(0);
    expect(result.max).toBeLessThan(1e-6 * result.faceSize);
    expect(result.meanMotion).toBeGreaterThan(1e-3 * result.faceSize);
  });
});

describe('additive model on the bone rig', () => {
  it('errs where joints rotate, less and less as states are added', async () => {
    const { rig } = await loadDemoRig('rocketboxBones');
    const refs = allVertexRefs(rig);
    const errors = [0, 1, 3].map((extra) => linearisationError(rig, refs, { trials: 100, seed: 7, statesPerSegment: extra }));
    expect(errors[0].rms).toBeGreaterThan(0);
    expect(errors[1].rms).toBeLessThan(errors[0].rms);
    expect(errors[2].rms).toBeLessThan(errors[1].rms);
    // a single slider is exact at its states
    const space = buildRigSpace(rig, refs);
    const jaw = space.sliderNames.indexOf('jawOpen');
    const values = Float64Array.from(space.restValues);
    values[jaw] = 0.5;
    const s = restSliderValues(rig);
    s[rig.sliders.findIndex((x) => x.name === 'jawOpen')] = 0.5;
    expect(pointErrors(additivePositions(space, values), new RigEvaluator(rig, refs).positions(s)).max).toBeLessThan(1e-12);
  });
});
