// From slider values to a pose of the rig: every node's local TRS and every mesh's morph weights. This is what
// "the rig at S" means for the whole project: the viewer writes this pose into three.js (apply-pose.ts), the CPU
// evaluator skins with it (rig-evaluator.ts), the RigMorph space samples it (rig-space-builder.ts).
//
// One slider moves along its states: between two states its joints' rotations are slerped and translations, scales
// and morph weights interpolated linearly (clamped outside [min, max], as g in eq. 3.4). Several sliders combine as
// deltas from the rest pose: translation t0 + Σ(t_j − t0), rotation q0 · Π(q0⁻¹ q_j), scale s0 · Π(s_j / s0). A morph
// target driven by sliders weighs Σ_j w_j (a morph slider's value is its target's weight; the mesh's default weights,
// facecap's first performance frame for instance, are not the neutral face); a target no slider drives keeps its
// default weight. With one slider moved this is exactly its state pose.
import * as THREE from 'three';
import type { Rig } from './rig-model';

/** Replaces a node's local transform after the sliders (e.g. the recorded head motion on facecap's grp_transform). */
export interface NodeOverride {
  translation?: ArrayLike<number>;
  /** Quaternion x y z w. */
  rotation?: ArrayLike<number>;
  scale?: ArrayLike<number>;
}

/** Keyed by glTF node name, or "#<glTF node index>". */
export type NodeOverrides = Record<string, NodeOverride>;

export interface RigPose {
  /** 10 per rig node: translation (3), quaternion x y z w (4), scale (3). */
  local: Float64Array;
  /** Morph weights, one array per rig mesh. */
  weights: Float64Array[];
}

export const POSE_STRIDE = 10;

/** Finds where value v lies among increasing states: segment l and fraction a in [0, 1] (clamped outside). */
export function locateState(states: ArrayLike<number>, value: number): { l: number; a: number } {
  const last = states.length - 1;
  if (last === 0 || !(value > states[0])) return { l: 0, a: 0 };
  if (value >= states[last]) return { l: last - 1, a: 1 };
  let l = 0;
  while (value > states[l + 1]) l++;
  return { l, a: (value - states[l]) / (states[l + 1] - states[l]) };
}

export function restPose(rig: Rig): RigPose {
  const local = new Float64Array(POSE_STRIDE * rig.nodes.length);
  rig.nodes.forEach((node, i) => {
    local.set(node.restTranslation, POSE_STRIDE * i);
    local.set(node.restRotation, POSE_STRIDE * i + 3);
    local.set(node.restScale, POSE_STRIDE * i + 7);
  });
  const weights = rig.meshes.map((m) => Float64Array.from(m.defaultWeights));
  for (const slider of rig.sliders) for (const channel of slider.morphs) weights[channel.mesh][channel.target] = 0;
  return { local, weights };
}

const qRest = new THREE.Quaternion();
const qState = new THREE.Quaternion();
const qNext = new THREE.Quaternion();
const qAcc = new THREE.Quaternion();

/** Resolves override keys to rig node indices once; an unknown key is an error naming it. */
export function resolveOverrides(rig: Rig, overrides: NodeOverrides): [number, NodeOverride][] {
  return Object.entries(overrides).map(([key, override]) => {
    const byIndex = /^#(\d+)$/.exec(key);
    const node = byIndex
      ? rig.nodes.findIndex((n) => n.gltfIndex === Number(byIndex[1]))
      : rig.nodes.findIndex((n) => n.gltfIndex >= 0 && (n.name === key || n.object.userData.name === key));
    if (node < 0) throw new Error(`${rig.name}: node override "${key}" names no glTF node`);
    return [node, override];
  });
}

/** The pose of the rig for slider values (one per rig.sliders), then node overrides. */
export function poseFromSliders(rig: Rig, values: ArrayLike<number>, overrides?: NodeOverrides | [number, NodeOverride][]): RigPose {
  if (values.length !== rig.sliders.length) {
    throw new Error(`${rig.name}: ${values.length} slider values for ${rig.sliders.length} sliders`);
  }
  const pose = restPose(rig);
  const { local, weights } = pose;
  rig.sliders.forEach((slider, j) => {
    const value = values[j];
    const { l, a } = locateState(slider.states, value);
    for (const channel of slider.joints) {
      const o = POSE_STRIDE * channel.node;
      const rest = rig.nodes[channel.node];
      for (let c = 0; c < 3; c++) {
        const t = channel.translation[3 * l + c] * (1 - a) + channel.translation[3 * (l + 1) + c] * a;
        local[o + c] += t - rest.restTranslation[c];
        const s = channel.scale[3 * l + c] * (1 - a) + channel.scale[3 * (l + 1) + c] * a;
        local[o + 7 + c] *= s / rest.restScale[c];
      }
      qState.fromArray(channel.rotation, 4 * l);
      qNext.fromArray(channel.rotation, 4 * (l + 1));
      qState.slerp(qNext, a);
      qRest.fromArray(rest.restRotation).invert().multiply(qState); // q0⁻¹ q_j
      qAcc.fromArray(local, o + 3).multiply(qRest).normalize();
      qAcc.toArray(local as unknown as number[], o + 3);
    }
    for (const channel of slider.morphs) {
      const w = channel.weights[l] * (1 - a) + channel.weights[l + 1] * a;
      weights[channel.mesh][channel.target] += w;
    }
  });
  if (overrides) {
    const list = Array.isArray(overrides) ? overrides : resolveOverrides(rig, overrides);
    for (const [node, override] of list) {
      const o = POSE_STRIDE * node;
      if (override.translation) for (let c = 0; c < 3; c++) local[o + c] = override.translation[c];
      if (override.rotation) for (let c = 0; c < 4; c++) local[o + 3 + c] = override.rotation[c];
      if (override.scale) for (let c = 0; c < 3; c++) local[o + 7 + c] = override.scale[c];
    }
  }
  return pose;
}

const tmpPosition = new THREE.Vector3();
const tmpQuaternion = new THREE.Quaternion();
const tmpScale = new THREE.Vector3();
const tmpLocal = new THREE.Matrix4();
const tmpWorld = new THREE.Matrix4();
const tmpParent = new THREE.Matrix4();

/** World matrices of every node (16 column-major per node), as three.js's updateMatrixWorld computes them. */
export function worldMatrices(rig: Rig, pose: RigPose): Float64Array {
  const world = new Float64Array(16 * rig.nodes.length);
  rig.nodes.forEach((node, i) => {
    const o = POSE_STRIDE * i;
    tmpPosition.fromArray(pose.local, o);
    tmpQuaternion.fromArray(pose.local, o + 3);
    tmpScale.fromArray(pose.local, o + 7);
    tmpLocal.compose(tmpPosition, tmpQuaternion, tmpScale);
    if (node.parent >= 0) tmpWorld.multiplyMatrices(tmpParent.fromArray(world, 16 * node.parent), tmpLocal);
    else tmpWorld.copy(tmpLocal);
    world.set(tmpWorld.elements, 16 * i);
  });
  return world;
}
