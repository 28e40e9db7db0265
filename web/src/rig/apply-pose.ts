// Writes a pose (rig-pose.ts) into the rig's three.js scene, so three.js shows the TRUE rig (its own morphs and
// skinning on the GPU) for exactly the pose the CPU evaluator computes. Called by the viewer before each frame.
import type * as THREE from 'three';
import type { Rig } from './rig-model';
import { POSE_STRIDE, type RigPose } from './rig-pose';

export function applyPoseToScene(rig: Rig, pose: RigPose): void {
  rig.nodes.forEach((node, i) => {
    const o = POSE_STRIDE * i;
    const object = node.object;
    object.position.fromArray(pose.local, o);
    object.quaternion.fromArray(pose.local, o + 3);
    object.scale.fromArray(pose.local, o + 7);
  });
  for (const primitive of rig.primitives) {
    const influences = (primitive.object as THREE.Mesh).morphTargetInfluences;
    if (!influences) continue;
    const weights = pose.weights[primitive.mesh];
    for (let t = 0; t < influences.length; t++) influences[t] = weights[t] ?? 0;
  }
}
