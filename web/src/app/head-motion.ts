// The solved head rotation in the viewer (issue 31 item 4): the curves carry each frame's head rotation (the
// whole-face pose the solve's realignment removed, SliderCurves.head), which the GLB export bakes on the head node;
// the viewer turns the same node the same way at the timeline's frame (head-node.ts headLocalRotation), as a node
// override of the scene driver, so the true rig is shown with the actor's head motion. A toggle turns it off.
import { findHeadNode, headLocalRotation } from '../export/head-node';
import type { SliderCurves } from '../export/slider-curves';
import type { Rig } from '../rig/rig-model';
import type { NodeOverrides } from '../rig/rig-pose';

/**
 * The node the viewer turns with the head rotation, or null: none found (head-node.ts), or a slider already turns it
 * (its rotation is the slider's; glb-bake.ts leaves it too).
 */
export function headMotionNode(rig: Rig): { node: number; reason: string } | null {
  const found = findHeadNode(rig);
  if (!found || rig.sliders.some((s) => s.joints.some((j) => j.node === found.node))) return null;
  return found;
}

/** The node overrides that turn the head at `frame` by the curves' head rotation; null without one to show. */
export function headMotionOverrides(rig: Rig, curves: SliderCurves | null, frame: number): NodeOverrides | null {
  const head = curves?.head;
  const found = head ? headMotionNode(rig) : null;
  if (!head || !found || !(frame >= 0 && frame < head.length / 4)) return null;
  return { [`#${rig.nodes[found.node].gltfIndex}`]: { rotation: headLocalRotation(rig, found.node, head, Math.floor(frame)) } };
}
