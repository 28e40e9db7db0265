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
