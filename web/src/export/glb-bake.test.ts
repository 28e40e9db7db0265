import { describe, expect, it } from 'vitest';
import * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { loadGltf } from '../rig/load-gltf';
import { buildRig } from '../rig/build-rig';
import { poseFromSliders, POSE_STRIDE } from '../rig/rig-pose';
import { join } from 'node:path';
import { readGlb } from '../rig/glb-container';
import { readArrayBuffer } from '../node/read-array-buffer';
import { bakeAnimationGlb } from './glb-bake';
import { reduceKeys } from './key-reduction';
import type { SliderCurves } from './slider-curves';
import { facecapRecordedHead, facecapTakeCurves, readShared } from './test-fixtures';

/** The glTF node index behind each animated three.js object, through the loader's own associations. */
function nodeIndexOf(gltf: GLTF, track: THREE.KeyframeTrack): { node: number; property: string } {
  const dot = track.name.lastIndexOf('.');
  const objectName = track.name.slice(0, dot);
  let object: THREE.Object3D | undefined;
  gltf.scene.traverse((o) => {
    if (!object && (o.name === objectName || o.uuid === objectName)) object = o;
  });
  if (!object) throw new Error(`no object for track ${track.name}`);
  let holder: THREE.Object3D | null = object;
  while (holder && gltf.parser.associations.get(holder)?.nodes === undefined) holder = holder.parent;
  return { node: gltf.parser.associations.get(holder!)!.nodes!, property: track.name.slice(dot + 1) };
}

describe('baked GLB', () => {
  it('bakes facecap’s take into morph weights that GLTFLoader reads back with the same values', async () => {
    const file = readShared('facecap.glb');
    const rig = buildRig((await loadGltf(file, 'facecap.glb')).gltf, 'facecap.glb');
    const curves = facecapTakeCurves();
    const baked = bakeAnimationGlb(file, 'facecap.glb', rig, curves);
    expect(baked.samples).toBe(335);
    expect(baked.notes.join(' ')).toMatch(/dropped 4 animation/);

    const { gltf } = await loadGltf(baked.data, 'baked.glb');
    expect(gltf.animations.length).toBe(1);
    const clip = gltf.animations[0];
    expect(clip.name).toBe('glissoir');
    expect(clip.duration).toBeCloseTo(334 / 30, 5);
    const weightTracks = clip.tracks.filter((t) => t.name.endsWith('.morphTargetInfluences'));
    expect(weightTracks.length).toBeGreaterThan(0);
    const head = weightTracks.find((t) => nodeIndexOf(gltf, t).node === 2)!;
    expect(head.times.length).toBe(335);
    // 52 weights per key, in the mesh's target order, equal to the curves (float32 storage).
    const n = curves.sliderNames.length;
    const targetNames = rig.meshes[2].targetNames;
    let worst = 0;
    for (let t = 0; t < 335; t++) {
      for (let k = 0; k < 52; k++) {
        const j = curves.sliderNames.indexOf(targetNames[k]);
        worst = Math.max(worst, Math.abs(head.values[t * 52 + k] - curves.values[t * n + j]));
      }
    }
    expect(worst).toBeLessThan(1e-6);
    // The baked file loads and rebuilds as the same rig.
    expect(buildRig(gltf, 'baked.glb').sliders.map((s) => s.name)).toEqual(rig.sliders.map((s) => s.name));
  });

  it('bakes at the reduced keys only, and stays within the tolerance when three.js interpolates', async () => {
    const file = readShared('facecap.glb');
    const rig = buildRig((await loadGltf(file, 'facecap.glb')).gltf, 'facecap.glb');
    const curves = facecapTakeCurves();
    const reduction = reduceKeys(curves, 0.01);
    const baked = bakeAnimationGlb(file, 'facecap.glb', rig, curves, { reduction });
    expect(baked.samples).toBeLessThan(335);
    const { gltf } = await loadGltf(baked.data, 'baked.glb');
    const head = gltf.animations[0].tracks.find((t) => t.name.endsWith('.morphTargetInfluences') && nodeIndexOf(gltf, t).node === 2)!;
    const interpolant = new THREE.LinearInterpolant(head.times, head.values, head.getValueSize(), new Float32Array(head.getValueSize()));
    const n = curves.sliderNames.length;
    const targetNames = rig.meshes[2].targetNames;
    let worst = 0;
    for (let t = 0; t < 335; t++) {
      const sample = interpolant.evaluate(t / 30);
      for (let k = 0; k < 52; k++) worst = Math.max(worst, Math.abs(sample[k] - curves.values[t * n + curves.sliderNames.indexOf(targetNames[k])]));
    }
    expect(worst).toBeLessThanOrEqual(0.01 + 1e-6);
  });

  it('bakes joint TRS for a bone slider of the Rocketbox rig, read back equal to the rig pose', async () => {
    const file = readShared('rocketbox_Female_Adult_01.glb');
    const rig = buildRig((await loadGltf(file, 'rocketbox.glb')).gltf, 'rocketbox.glb');
    // A jaw slider like a sidecar would define: Bip01 MJaw turns 20° about its local Z from 0 to 1.
    const jaw = rig.nodes.findIndex((node) => node.name === 'Bip01_MJaw');
    expect(jaw).toBeGreaterThan(0);
    const rest = rig.nodes[jaw];
    const open = new THREE.Quaternion(...rest.restRotation).multiply(new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 0, 1), (20 * Math.PI) / 180));
    rig.sliders.push({
      name: 'jawOpen', zone: 'jaw', hidden: false, states: [0, 1], rest: 0, morphs: [], source: 'sidecar',
      joints: [{ node: jaw, translation: Float64Array.of(...rest.restTranslation, ...rest.restTranslation), rotation: Float64Array.of(...rest.restRotation, open.x, open.y, open.z, open.w), scale: Float64Array.of(...rest.restScale, ...rest.restScale) }],
    });
    const frameCount = 50;
    const values = Float64Array.from({ length: frameCount }, (_, t) => 0.5 - 0.5 * Math.cos((2 * Math.PI * t) / 49));
    const curves: SliderCurves = { fps: 25, startTime: 0, sliderNames: ['jawOpen'], ranges: [[0, 1]], frameCount, values };
    const baked = bakeAnimationGlb(file, 'rocketbox.glb', rig, curves);
    expect(baked.channels).toBe(3);
    const { gltf } = await loadGltf(baked.data, 'baked.glb');
    const rotation = gltf.animations[0].tracks.find((t) => t.name.endsWith('.quaternion'))!;
    expect(nodeIndexOf(gltf, rotation).node).toBe(rest.gltfIndex);
    let worst = 0;
    for (let t = 0; t < frameCount; t++) {
      const pose = poseFromSliders(rig, [values[t]]);
      const q = pose.local.subarray(POSE_STRIDE * jaw + 3, POSE_STRIDE * jaw + 7);
      const dot = q[0] * rotation.values[4 * t] + q[1] * rotation.values[4 * t + 1] + q[2] * rotation.values[4 * t + 2] + q[3] * rotation.values[4 * t + 3];
      worst = Math.max(worst, 1 - Math.abs(dot));
    }
    expect(worst).toBeLessThan(1e-6);
    // The jaw really turns: 20° at the peak.
    const peak = new THREE.Quaternion().fromArray(rotation.values, 4 * 24);
    expect((new THREE.Quaternion(...rest.restRotation).angleTo(peak) * 180) / Math.PI).toBeCloseTo(20, 1);
  });

  /** Per frame, the angle (radians) between the baked node's world rotation relative to its rest and the curves' head. */
  function headError(gltf: GLTF, gltfNode: number, head: Float64Array, frameCount: number): number {
    const track = gltf.animations[0].tracks.find((t) => t.name.endsWith('.quaternion') && nodeIndexOf(gltf, t).node === gltfNode);
    if (!track) throw new Error(`no rotation track on node ${gltfNode}`);
    let object: THREE.Object3D | undefined;
    gltf.scene.traverse((o) => {
      if (gltf.parser.associations.get(o)?.nodes === gltfNode) object = o;
    });
    gltf.scene.updateMatrixWorld(true);
    const rest = object!.getWorldQuaternion(new THREE.Quaternion());
    let worst = 0;
    for (let t = 0; t < frameCount; t++) {
      object!.quaternion.fromArray(track.values, 4 * t);
      gltf.scene.updateMatrixWorld(true);
      const turned = object!.getWorldQuaternion(new THREE.Quaternion()).multiply(rest.clone().invert());
      // The angle of the relative rotation, from its vector part: acos of a dot product near 1 (angleTo) cannot
      // resolve float32 storage (1e-7 in the dot is 5e-4 rad).
      const r = turned.invert().multiply(new THREE.Quaternion().fromArray(head, 4 * t));
      worst = Math.max(worst, 2 * Math.atan2(Math.hypot(r.x, r.y, r.z), Math.abs(r.w)));
    }
    return worst;
  }

  it('bakes the head rotation the curves carry: facecap turns grp_transform (every mesh), by the recorded head motion', async () => {
    const file = readShared('facecap.glb');
    const rig = buildRig((await loadGltf(file, 'facecap.glb')).gltf, 'facecap.glb');
    const curves = { ...facecapTakeCurves(), head: facecapRecordedHead() };
    const baked = bakeAnimationGlb(file, 'facecap.glb', rig, curves);
    expect(baked.notes.join(' ')).toMatch(/head rotation baked on "grp_transform"/);
    const { gltf } = await loadGltf(baked.data, 'baked.glb');
    const node = rig.nodes.find((n) => n.name === 'grp_transform')!.gltfIndex;
    expect(headError(gltf, node, curves.head, curves.frameCount)).toBeLessThan(1e-5);
  });

  it('bakes the head rotation on the head joint of a skinned rig (Rocketbox: Bip01 Head)', async () => {
    const file = readShared('rocketbox_Female_Adult_01.glb');
    const rig = buildRig((await loadGltf(file, 'rocketbox.glb')).gltf, 'rocketbox.glb');
    // Without its sidecar the rig has no slider: one for the jaw, as a sidecar would define it, held shut.
    const jaw = rig.nodes.findIndex((node) => node.name === 'Bip01_MJaw');
    const rest = rig.nodes[jaw];
    const twice = (v: readonly number[]) => Float64Array.of(...v, ...v);
    rig.sliders.push({ name: 'jawOpen', zone: 'jaw', hidden: false, states: [0, 1], rest: 0, morphs: [], source: 'sidecar', joints: [{ node: jaw, translation: twice(rest.restTranslation), rotation: twice(rest.restRotation), scale: twice(rest.restScale) }] });
    const frameCount = 20;
    // A nod and a turn: up to 12° about a tilted axis.
    const head = new Float64Array(4 * frameCount);
    for (let t = 0; t < frameCount; t++) {
      new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0.3, 1, 0.2).normalize(), (12 * Math.PI) / 180 * Math.sin(t / 3)).toArray(head, 4 * t);
    }
    const names = rig.sliders.map((sl) => sl.name);
    const curves: SliderCurves = {
      fps: 30, startTime: 0, sliderNames: names, ranges: rig.sliders.map((sl) => [sl.states[0], sl.states[sl.states.length - 1]]),
      frameCount, values: Float64Array.from({ length: frameCount * names.length }, (_, i) => rig.sliders[i % names.length].rest), head,
    };
    const baked = bakeAnimationGlb(file, 'rocketbox.glb', rig, curves);
    expect(baked.notes.join(' ')).toMatch(/head rotation baked on the head joint "Bip01[ _]Head"/);
    const { gltf } = await loadGltf(baked.data, 'baked.glb');
    const node = rig.nodes.find((n) => /Bip01[ _]Head$/.test(n.name))!.gltfIndex;
    expect(headError(gltf, node, head, frameCount)).toBeLessThan(1e-5);
  });

  // The bake copies the rig's own bytes (issue 30 item 2): whatever the loader could or could not decode — under Node
  // it skips every texture — the baked file has the rig's images, textures, samplers and materials, byte for byte.
  it.each([
    ['facecap.glb (KTX2)', join(__dirname, '..', '..', '..', 'public', 'rigs', 'facecap.glb')],
    ['facecap-png.glb', join(__dirname, '..', 'rig', 'fixtures', 'facecap-png.glb')],
    ['facecap-jpeg.glb', join(__dirname, '..', 'rig', 'fixtures', 'facecap-jpeg.glb')],
  ])('keeps the textures of %s: the same images, byte for byte, and the same materials', async (_, path) => {
    const file = readArrayBuffer(path);
    const loaded = await loadGltf(file, 'rig.glb');
    expect(loaded.notes.join(' ')).toMatch(/skipped 1 texture image/);
    const rig = buildRig(loaded.gltf, 'rig.glb');
    const baked = bakeAnimationGlb(file, 'rig.glb', rig, facecapTakeCurves());
    const imageBytes = (glb: ArrayBuffer) => {
      const { json, bin } = readGlb(glb, 'rig.glb');
      const views = json.bufferViews as { byteOffset?: number; byteLength: number }[];
      return {
        json: { images: json.images, textures: json.textures, samplers: json.samplers, materials: json.materials, used: json.extensionsUsed, required: json.extensionsRequired },
        bytes: (json.images as { bufferView: number }[]).map((i) => Buffer.from(bin!.subarray(views[i.bufferView].byteOffset ?? 0, (views[i.bufferView].byteOffset ?? 0) + views[i.bufferView].byteLength)).toString('base64')),
      };
    };
    const before = imageBytes(file);
    const after = imageBytes(baked.data);
    expect(before.bytes).toHaveLength(1);
    expect(after).toEqual(before);
  });

  it('names curve sliders the rig does not have', async () => {
    const file = readShared('facecap.glb');
    const rig = buildRig((await loadGltf(file, 'facecap.glb')).gltf, 'facecap.glb');
    const curves: SliderCurves = { fps: 30, startTime: 0, sliderNames: ['AK_25_JawOpen'], ranges: [[0, 1]], frameCount: 1, values: new Float64Array(1) };
    expect(() => bakeAnimationGlb(file, 'facecap.glb', rig, curves)).toThrow(/not sliders of facecap\.glb: AK_25_JawOpen/);
  });
});
