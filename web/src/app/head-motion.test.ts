import { describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { facecapRecordedHead, facecapTakeCurves, readShared } from '../export/test-fixtures';
import { buildRig } from '../rig/build-rig';
import { loadGltf } from '../rig/load-gltf';
import { poseFromSliders, POSE_STRIDE, resolveOverrides } from '../rig/rig-pose';
import { headMotionNode, headMotionOverrides } from './head-motion';

describe('the head rotation in the viewer', () => {
  it('turns facecap’s grp_transform by each frame’s head rotation, in world axes; nothing without one', async () => {
    const rig = buildRig((await loadGltf(readShared('facecap.glb'), 'facecap.glb')).gltf, 'facecap.glb');
    const found = headMotionNode(rig)!;
    expect(rig.nodes[found.node].name).toBe('grp_transform');
    const curves = { ...facecapTakeCurves(), head: facecapRecordedHead() };
    const frame = 120;
    const overrides = headMotionOverrides(rig, curves, frame)!;
    const pose = poseFromSliders(rig, new Float64Array(rig.sliders.length), resolveOverrides(rig, overrides));
    // The node's turn from its rest rotation, seen in world axes, is the curves' rotation at that frame.
    const local = new THREE.Quaternion().fromArray(pose.local, POSE_STRIDE * found.node + 3);
    const rest = new THREE.Quaternion(...rig.nodes[found.node].restRotation);
    const parent = new THREE.Quaternion();
    for (let at = rig.nodes[found.node].parent; at >= 0; at = rig.nodes[at].parent) parent.premultiply(new THREE.Quaternion(...rig.nodes[at].restRotation));
    const world = parent.clone().multiply(local).multiply(rest.clone().invert()).multiply(parent.clone().invert());
    const expected = new THREE.Quaternion().fromArray(curves.head, 4 * frame);
    world.toArray().forEach((c, k) => expect(c).toBeCloseTo(expected.toArray()[k], 6));
    expect(expected.angleTo(new THREE.Quaternion())).toBeGreaterThan(0.01);
    expect(headMotionOverrides(rig, { ...curves, head: undefined }, frame)).toBeNull();
    expect(headMotionOverrides(rig, curves, curves.frameCount)).toBeNull();
  });
});
