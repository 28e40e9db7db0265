// Which node of a rig carries the actor's head rotation when the curves are baked into a GLB (glb-bake.ts): the
// head joint of a skinned rig (a joint named "Head", as 3ds Max Biped's "Bip01 Head", Mixamo's "mixamorig:Head" or
// a plain "head"), or, for a rig without joints, the closest node that holds every mesh (facecap's grp_transform:
// head, eyes and teeth turn together). Rotated about its own origin: the neck joint, or the meshes' common parent.
import type { Rig } from '../rig/rig-model';

export interface HeadNode {
  /** Index in Rig.nodes. */
  node: number;
  /** How it was chosen, for the export's notes. */
  reason: string;
}

const HEAD_JOINT = /(^|[^a-z])head$/i;

export function findHeadNode(rig: Rig): HeadNode | null {
  const joint = rig.jointNodes.find((n) => HEAD_JOINT.test(rig.nodes[n].name.trim()) && rig.nodes[n].gltfIndex >= 0);
  if (joint !== undefined) return { node: joint, reason: `the head joint "${rig.nodes[joint].name}"` };
  if (rig.jointNodes.length > 0 || rig.primitives.length === 0) return null;
  // The deepest node that is an ancestor of (or is) every mesh's node, and is a glTF node (three.js adds others).
  const chain = (n: number) => {
    const up: number[] = [];
    for (let at = n; at >= 0; at = rig.nodes[at].parent) up.unshift(at);
    return up;
  };
  const chains = rig.primitives.map((p) => chain(p.node));
  let common = -1;
  for (let depth = 0; chains.every((c) => depth < c.length && c[depth] === chains[0][depth]); depth++) common = chains[0][depth];
  while (common >= 0 && rig.nodes[common].gltfIndex < 0) common = rig.nodes[common].parent;
  if (common < 0) return null;
  return { node: common, reason: `"${rig.nodes[common].name}", the node holding every mesh` };
}

/** a b, quaternions x y z w. */
function multiply(a: ArrayLike<number>, b: ArrayLike<number>, out: Float64Array): Float64Array {
  const [ax, ay, az, aw] = [a[0], a[1], a[2], a[3]];
  const [bx, by, bz, bw] = [b[0], b[1], b[2], b[3]];
  out[0] = aw * bx + ax * bw + ay * bz - az * by;
  out[1] = aw * by - ax * bz + ay * bw + az * bx;
  out[2] = aw * bz + ax * by - ay * bx + az * bw;
  out[3] = aw * bw - ax * bx - ay * by - az * bz;
  return out;
}

/**
 * Turns the head node by the curves' head rotation (SliderCurves.head, rig space, relative to the neutral): for
 * `frame`, the node's local rotation L' = P⁻¹ q P L, the rotation q applied in world axes about the node's origin,
 * with P the parent's world rest rotation and L the node's rest rotation. The baked GLB (glb-bake.ts) and the
 * viewer (app/head-motion.ts) turn the head the same way.
 */
export function headLocalRotation(rig: Rig, node: number, head: ArrayLike<number>, frame: number, out = new Float64Array(4)): Float64Array {
  const parent = new Float64Array([0, 0, 0, 1]);
  for (let at = rig.nodes[node].parent; at >= 0; at = rig.nodes[at].parent) multiply(rig.nodes[at].restRotation, parent.slice(), parent);
  const inverse = [-parent[0], -parent[1], -parent[2], parent[3]];
  const q = [head[4 * frame], head[4 * frame + 1], head[4 * frame + 2], head[4 * frame + 3]];
  const t = new Float64Array(4);
  multiply(inverse, q, t);
  multiply(t.slice(), parent, t);
  return multiply(t, rig.nodes[node].restRotation, out);
}
