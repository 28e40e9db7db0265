// The sidecar NAME.rig.json: schema validation (through the generated standalone validator), checks against the
// rig, what rotate / translate / pivot mean, and renaming, zoning and hiding sliders.
import { readFileSync } from 'node:fs';
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { generateRigDefValidator, GENERATED_VALIDATOR } from './generate-rig-def-validator';
import { loadRig } from './load-rig';
import { findSlider, restSliderValues } from './rig-model';
import { parseRigDef } from './rig-def';
import { poseFromSliders, worldMatrices } from './rig-pose';
import { buildRigSpace } from './rig-space-builder';
import { allVertexRefs } from './rig-evaluator';
import { readArrayBuffer } from '../node/read-array-buffer';
import { DEMO_RIGS } from './testing/shared-rigs';

const BONES = () => readArrayBuffer(DEMO_RIGS.rocketboxBones.file);
const FACECAP = () => readArrayBuffer(DEMO_RIGS.facecap.file);
const def = (body: object) => JSON.stringify({ format: 'glissoir.rig', version: 1, ...body });
const slider = (name: string, joints: object) => ({ name, states: [{ value: 0 }, { value: 1, joints }] });

describe('rig.json validation', () => {
  it('the committed validator is generated from the current schema', () => {
    expect(readFileSync(GENERATED_VALIDATOR, 'utf8')).toBe(generateRigDefValidator());
  });

  it('accepts the demo sidecar', () => {
    const parsed = parseRigDef(readFileSync(DEMO_RIGS.rocketboxBones.sidecar, 'utf8'), 'demo.rig.json');
    expect(parsed.sliders!.length).toBe(37);
  });

  it.each([
    ['not json', '{', /x\.rig\.json: not valid JSON/],
    ['wrong format', JSON.stringify({ format: 'other', version: 1 }), /x\.rig\.json: \/format must be equal to constant/],
    ['unknown field', def({ slidres: [] }), /must NOT have additional properties \("slidres"\)/],
    ['one state', def({ sliders: [{ name: 'a', states: [{ value: 0 }] }] }), /\/sliders\/0\/states must NOT have fewer than 2 items/],
    ['rotate and rotation', def({ sliders: [slider('a', { 'Bip01 MJaw': { rotate: [1, 0, 0], rotation: [0, 0, 0, 1] } })] }), /\/sliders\/0\/states\/1\/joints\/Bip01 MJaw must NOT be valid/],
    ['short vector', def({ sliders: [slider('a', { 'Bip01 MJaw': { translate: [1, 0] } })] }), /\/sliders\/0\/states\/1\/joints\/Bip01 MJaw\/translate must NOT have fewer than 3 items/],
    ['empty name', def({ sliders: [{ name: ' ', states: [{ value: 0 }, { value: 1 }] }] }), /\/sliders\/0\/name must match pattern/],
  ])('names the field: %s', (_, text, message) => {
    expect(() => parseRigDef(text, 'x.rig.json')).toThrow(message);
  });

  it.each([
    ['an unknown joint', def({ sliders: [slider('a', { 'Bip01 Nope': { rotate: [1, 0, 0] } })] }), /s\.rig\.json: sliders\[0\] \("a"\): joint "Bip01 Nope" is not a node of rocketbox_Female_Adult_01\.glb/],
    ['an unknown target', def({ sliders: [{ name: 'a', states: [{ value: 0 }, { value: 1, morphs: { smile: 1 } }] }] }), /sliders\[0\] \("a"\): morph target "smile" is in no mesh/],
    ['decreasing states', def({ sliders: [{ name: 'a', states: [{ value: 1 }, { value: 0 }] }] }), /sliders\[0\] \("a"\)\.states\[1\]\.value: state values must increase \(1 then 0\)/],
    ['max off the last state', def({ sliders: [{ name: 'a', max: 2, states: [{ value: 0 }, { value: 1 }] }] }), /sliders\[0\] \("a"\)\.max: 2 must equal the last state's value 1/],
    ['rest off the states', def({ sliders: [{ name: 'a', rest: 0.5, states: [{ value: 0 }, { value: 1 }] }] }), /\.rest: 0\.5 is not one of the states \(0, 1\)/],
    ['a duplicate name', def({ sliders: [slider('a', {}), slider('a', {})] }), /sliders\[1\] \("a"\)\.name: a slider "a" already exists/],
    ['adjusting nothing', def({ adjust: { ghost: { hidden: true } } }), /adjust\["ghost"\]: no slider of that name/],
  ])('checks the sidecar against the rig: %s', async (_, text, message) => {
    await expect(loadRig(BONES(), 'rocketbox_Female_Adult_01.glb', { name: 's.rig.json', text })).rejects.toThrow(message);
  });
});

describe('rig.json meaning', () => {
  it('rotate turns the joint about the world axes; pivot swings it about a point; translate moves it in world units', async () => {
    const eye = [0.03, 1.6121, 0.0294];
    const text = def({
      sliders: [
        slider('jaw', { 'Bip01 MJaw': { rotate: [20, 0, 0] } }),
        slider('lid', { 'Bip01 LEyeBlinkTop': { rotate: [30, 0, 0], pivot: eye } }),
        slider('nose', { 'Bip01 MNose': { translate: [0, 0.01, 0] } }),
      ],
    });
    const { rig } = await loadRig(BONES(), 'rb.glb', { name: 's.rig.json', text });
    const node = (name: string) => rig.nodes.findIndex((n) => n.object.userData.name === name);
    const decompose = (world: Float64Array, i: number) => {
      const p = new THREE.Vector3();
      const q = new THREE.Quaternion();
      new THREE.Matrix4().fromArray(world, 16 * i).decompose(p, q, new THREE.Vector3());
      return { p, q };
    };
    // Compare rotations by what they do to the axes (angleTo's acos is ill-conditioned near 0).
    const sameRotation = (a: THREE.Quaternion, b: THREE.Quaternion) =>
      Math.max(...[new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1)].map((v) => v.clone().applyQuaternion(a).distanceTo(v.clone().applyQuaternion(b))));
    const rest = worldMatrices(rig, poseFromSliders(rig, restSliderValues(rig)));
    const posed = worldMatrices(rig, poseFromSliders(rig, Float64Array.of(1, 1, 1)));
    const d20 = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 0, 0), THREE.MathUtils.degToRad(20));
    const d30 = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 0, 0), THREE.MathUtils.degToRad(30));

    const jaw0 = decompose(rest, node('Bip01 MJaw'));
    const jaw1 = decompose(posed, node('Bip01 MJaw'));
    expect(sameRotation(jaw1.q, d20.clone().multiply(jaw0.q))).toBeLessThan(1e-7);
    expect(sameRotation(jaw1.q, jaw0.q)).toBeGreaterThan(0.3);
    expect(jaw1.p.distanceTo(jaw0.p)).toBeLessThan(1e-9);

    const lid0 = decompose(rest, node('Bip01 LEyeBlinkTop'));
    const lid1 = decompose(posed, node('Bip01 LEyeBlinkTop'));
    const c = new THREE.Vector3(...eye);
    expect(lid1.p.distanceTo(lid0.p.clone().sub(c).applyQuaternion(d30).add(c))).toBeLessThan(1e-9);
    expect(lid1.p.distanceTo(lid0.p)).toBeGreaterThan(0.003);
    expect(sameRotation(lid1.q, d30.clone().multiply(lid0.q))).toBeLessThan(1e-7);

    const nose0 = decompose(rest, node('Bip01 MNose'));
    const nose1 = decompose(posed, node('Bip01 MNose'));
    expect(nose1.p.clone().sub(nose0.p).distanceTo(new THREE.Vector3(0, 0.01, 0))).toBeLessThan(1e-9);
  });

  it('renames, zones and hides morph sliders; hidden sliders stay out of the RigSpace', async () => {
    const text = def({ adjust: { jawOpen: { rename: 'mouthOpen', zone: 'lowerFace' }, tongueOut: { hidden: true } } });
    const { rig } = await loadRig(FACECAP(), 'facecap.glb', { name: 'facecap.rig.json', text });
    const open = rig.sliders[findSlider(rig, 'mouthOpen')];
    expect(open.zone).toBe('lowerFace');
    expect(findSlider(rig, 'jawOpen')).toBe(-1);
    expect(rig.sliders[findSlider(rig, 'tongueOut')].hidden).toBe(true);
    const space = buildRigSpace(rig, allVertexRefs(rig).slice(0, 10));
    expect(space.sliderNames).toHaveLength(51);
    expect(space.sliderNames).toContain('mouthOpen');
    expect(space.sliderNames).not.toContain('tongueOut');
  });

  it('morphSliders: false keeps only the declared sliders', async () => {
    const text = def({ morphSliders: false, sliders: [{ name: 'smile', states: [{ value: 0 }, { value: 1, morphs: { mouthSmile_L: 1, mouthSmile_R: 1 } }] }] });
    const { rig } = await loadRig(FACECAP(), 'facecap.glb', { name: 'facecap.rig.json', text });
    expect(rig.sliders.map((s) => s.name)).toEqual(['smile']);
    expect(rig.sliders[0].morphs).toHaveLength(2);
  });
});
