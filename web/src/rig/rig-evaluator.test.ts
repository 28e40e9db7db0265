// Item 4: the CPU evaluator equals three.js's own posed vertices (Mesh/SkinnedMesh.getVertexPosition on the loaded
// scene, posed with the same slider values) to 1e-5 of the face's size, on the three demo rigs.
import * as THREE from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { faceBounds } from '../viewer/framing';
import { applyPoseToScene } from './apply-pose';
import type { LoadedRig } from './load-rig';
import { allVertexRefs, posedPositions, RigEvaluator } from './rig-evaluator';
import { sliderMax, sliderMin, type Rig } from './rig-model';
import { poseFromSliders, type NodeOverrides } from './rig-pose';
import { seededRandom } from './seeded-random';
import { DEMO_RIGS, loadDemoRig } from './testing/shared-rigs';

function randomSliders(rig: Rig, random: () => number): Float64Array {
  return Float64Array.from(rig.sliders, (s) => sliderMin(s) + random() * (sliderMax(s) - sliderMin(s)));
}

/** three.js's answer: pose the scene, then getVertexPosition (morphs + skinning) and the mesh's world matrix. */
function threePositions(rig: Rig, values: Float64Array, overrides?: NodeOverrides): Float64Array {
  applyPoseToScene(rig, poseFromSliders(rig, values, overrides));
  rig.root.updateMatrixWorld(true);
  const out: number[] = [];
  const v = new THREE.Vector3();
  for (const p of rig.primitives) {
    for (let i = 0; i < p.vertexCount; i++) {
      p.object.getVertexPosition(i, v).applyMatrix4(p.object.matrixWorld);
      out.push(v.x, v.y, v.z);
    }
  }
  return Float64Array.from(out);
}

function maxDistance(a: Float64Array, b: Float64Array): number {
  let max = 0;
  for (let i = 0; i < a.length; i += 3) max = Math.max(max, Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  return max;
}

describe.each(Object.keys(DEMO_RIGS) as (keyof typeof DEMO_RIGS)[])('CPU evaluator on %s', (id) => {
  let loaded: LoadedRig;
  let faceSize: number;
  beforeAll(async () => {
    loaded = await loadDemoRig(id);
    faceSize = faceBounds(loaded.rig.root).getSize(new THREE.Vector3()).length();
  });

  it('matches three.js for random slider vectors to 1e-5 of the face size', () => {
    const { rig } = loaded;
    const refs = allVertexRefs(rig);
    const evaluator = new RigEvaluator(rig, refs);
    const random = seededRandom(42);
    const neutral = evaluator.positions(randomSliders(rig, () => 0).map((_, j) => rig.sliders[j].rest));
    for (let trial = 0; trial < 4; trial++) {
      const values = randomSliders(rig, random);
      const ours = evaluator.positions(values);
      const theirs = threePositions(rig, values);
      expect(ours.length).toBe(theirs.length);
      expect(maxDistance(ours, theirs)).toBeLessThan(1e-5 * faceSize);
      // and the sliders really moved the face (a test that cannot pass on a frozen rig)
      expect(maxDistance(ours, neutral)).toBeGreaterThan(1e-3 * faceSize);
    }
  });
});

describe('node overrides', () => {
  it('moves facecap by its grp_transform like three.js does, and posedPositions agrees with RigEvaluator', async () => {
    const { rig } = await loadDemoRig('facecap');
    const refs = allVertexRefs(rig).filter((_, i) => i % 7 === 0);
    const values = Float64Array.from(rig.sliders, (_, j) => (j % 3) / 3);
    const rotation = new THREE.Quaternion().setFromEuler(new THREE.Euler(0.1, -0.15, 0.05)).toArray();
    const overrides: NodeOverrides = { grp_transform: { translation: [1.5, -2, 0.7], rotation } };
    const ours = posedPositions(rig, values, refs, overrides);
    const all = threePositions(rig, values, overrides);
    const index = allVertexRefs(rig).flatMap((_, i) => (i % 7 === 0 ? [i] : []));
    const theirs = Float64Array.from(index.flatMap((i) => [all[3 * i], all[3 * i + 1], all[3 * i + 2]]));
    expect(maxDistance(ours, theirs)).toBeLessThan(1e-5 * 2);
    const still = posedPositions(rig, values, refs);
    expect(maxDistance(ours, still)).toBeGreaterThan(0.1);
    expect(() => posedPositions(rig, values, refs, { noSuchNode: {} })).toThrow(/noSuchNode/);
  });

  it('names a bad vertex reference', async () => {
    const { rig } = await loadDemoRig('facecap');
    const values = Float64Array.from(rig.sliders, () => 0);
    expect(() => posedPositions(rig, values, [{ mesh: 'nope', primitive: 0, vertex: 0 }])).toThrow(/no mesh "nope"/);
    const key = rig.meshes[0].key;
    expect(() => posedPositions(rig, values, [{ mesh: key, primitive: 0, vertex: 1e7 }])).toThrow(/vertex 10000000 is out of range/);
  });
});
