// The "slider:NAME" clip convention (docs/rigs.md): a rigger authors one action per control in Blender and exports
// glTF. The clip's keyframe times are the slider's states (values) and its keyed joint TRS and morph weights are the
// poses at those states. Joints and targets the clip does not key stay at rest.
import * as THREE from 'three';
import { RigFileError } from './gltf-prepare';
import type { Rig, RigSlider, SliderJointChannel, SliderMorphChannel } from './rig-model';
import { zoneForSliderName } from './slider-zones';

export const SLIDER_CLIP_PREFIX = 'slider:';

function nodeLookup(rig: Rig): Map<string, number> {
  const map = new Map<string, number>();
  rig.nodes.forEach((node, i) => {
    map.set(node.object.uuid, i);
    if (node.name && !map.has(node.name)) map.set(node.name, i);
  });
  return map;
}

function sample(track: THREE.KeyframeTrack, times: number[], size: number): Float64Array {
  // createInterpolant is set by setInterpolation() (and overridden for CUBICSPLINE by GLTFLoader); untyped in @types/three.
  const interpolant = (track as unknown as { createInterpolant(): THREE.Interpolant }).createInterpolant();
  const out = new Float64Array(times.length * size);
  times.forEach((t, s) => {
    const value = interpolant.evaluate(t) as ArrayLike<number>;
    for (let c = 0; c < size; c++) out[s * size + c] = value[c];
  });
  return out;
}

function constantChannel(rest: readonly number[], states: number): Float64Array {
  const out = new Float64Array(rest.length * states);
  for (let s = 0; s < states; s++) out.set(rest, s * rest.length);
  return out;
}

function sliderFromClip(rig: Rig, clip: THREE.AnimationClip, lookup: Map<string, number>, fileName: string): RigSlider {
  const name = clip.name.slice(SLIDER_CLIP_PREFIX.length).trim();
  const where = `${fileName}: animation "${clip.name}"`;
  if (!name) throw new RigFileError(`${where}: the slider has no name after "${SLIDER_CLIP_PREFIX}"`);
  const times = [...new Set(clip.tracks.flatMap((track) => [...track.times]))].sort((a, b) => a - b);
  if (times.length < 2) throw new RigFileError(`${where}: needs keyframes at two or more times (its states), has ${times.length}`);
  const joints = new Map<number, SliderJointChannel>();
  const morphs: SliderMorphChannel[] = [];
  for (const track of clip.tracks) {
    const { nodeName, propertyName } = THREE.PropertyBinding.parseTrackName(track.name);
    const nodeIndex = lookup.get(nodeName);
    if (nodeIndex === undefined) throw new RigFileError(`${where}: track "${track.name}" targets no node of the scene`);
    const node = rig.nodes[nodeIndex];
    if (propertyName === 'morphTargetInfluences') {
      const primitive = rig.primitives.find((p) => p.node === nodeIndex);
      if (!primitive) throw new RigFileError(`${where}: track "${track.name}" keys morph weights of a node without a mesh`);
      const size = track.getValueSize();
      const values = sample(track, times, size);
      // A multi-primitive mesh gets one track per primitive with the same weights: keep the first.
      if (morphs.some((m) => m.mesh === primitive.mesh)) continue;
      for (let target = 0; target < size; target++) {
        morphs.push({ mesh: primitive.mesh, target, weights: Float64Array.from(times, (_, s) => values[s * size + target]) });
      }
      continue;
    }
    let channel = joints.get(nodeIndex);
    if (!channel) {
      channel = {
        node: nodeIndex,
        translation: constantChannel(node.restTranslation, times.length),
        rotation: constantChannel(node.restRotation, times.length),
        scale: constantChannel(node.restScale, times.length),
      };
      joints.set(nodeIndex, channel);
    }
    if (propertyName === 'position') channel.translation = sample(track, times, 3);
    else if (propertyName === 'quaternion') channel.rotation = sample(track, times, 4);
    else if (propertyName === 'scale') channel.scale = sample(track, times, 3);
    else throw new RigFileError(`${where}: track "${track.name}" animates "${propertyName}", not a joint TRS or morph weights`);
  }
  // Targets the clip keys at weight 0 in every state add nothing: drop them (an exporter keys every target).
  const moving = morphs.filter((m) => m.weights.some((w) => w !== 0));
  const rest = times.includes(0) ? 0 : times[0];
  return { name, zone: zoneForSliderName(name), hidden: false, states: times, rest, joints: [...joints.values()], morphs: moving, source: 'clip' };
}

/** The sliders declared by "slider:NAME" clips, in clip order. */
export function readSliderClips(rig: Rig, clips: THREE.AnimationClip[], fileName: string): RigSlider[] {
  const lookup = nodeLookup(rig);
  return clips.filter((clip) => clip.name.startsWith(SLIDER_CLIP_PREFIX)).map((clip) => sliderFromClip(rig, clip, lookup, fileName));
}
