// The rig with its animation baked in: the rig's own GLB, byte for byte (meshes, skin, compression, textures), plus
// one glTF animation whose channels are the morph weights of every morphed mesh node and the local TRS of every joint
// a slider moves, sampled from the curves through the same slider → pose function the viewer uses (rig-pose.ts).
// Written by hand rather than with three's GLTFExporter: re-exporting would decompress meshopt geometry, lose
// KTX2 textures, and needs browser-only FileReader under Node. The images are the rig file's own bytes, so the baked
// GLB keeps every texture (PNG, JPEG, WebP, KTX2) even where the loader skipped them (under Node: gltf-prepare.ts).
//
// When the curves carry the actor's head rotation (SliderCurves.head), it is baked too, as the rotation of the head
// node (head-node.ts) about its own origin; the head's translation is not part of the curves.
//
// The rig's previous animations are dropped (a recorded take such as facecap's would fight the baked one), except
// "slider:NAME" clips, which define bone sliders and must survive a reload.
import { readGlb, writeGlb, type GltfJson } from '../rig/glb-container';
import type { Rig } from '../rig/rig-model';
import { poseFromSliders, POSE_STRIDE } from '../rig/rig-pose';
import { findHeadNode, headLocalRotation } from './head-node';
import { unionKeyFrames, type KeyReduction } from './key-reduction';
import { type SliderCurves, validateCurves } from './slider-curves';

export interface BakeOptions {
  /** Name of the baked animation. */
  clipName: string;
  /** Sample only at the reduced keys' frames (the union over the sliders of a channel), not at every frame. */
  reduction: KeyReduction | null;
}

export const BAKE_DEFAULTS: BakeOptions = { clipName: 'glissoir', reduction: null };

export interface BakedGlb {
  data: ArrayBuffer;
  /** glTF animation channels written, and samples per channel. */
  channels: number;
  samples: number;
  notes: string[];
}

type Obj = Record<string, unknown>;

// Accessor component type and bufferView alignment for float data (glTF 2.0 §3.6).
const FLOAT = 5126;

/** Maps each rig slider to its column in the curves (-1: not in the curves, held at rest). */
export function curveColumns(rig: Rig, curves: SliderCurves): Int32Array {
  const columnOf = new Map(curves.sliderNames.map((name, j) => [name, j]));
  const known = new Set(rig.sliders.map((s) => s.name));
  const unknown = curves.sliderNames.filter((name) => !known.has(name));
  if (unknown.length > 0) {
    throw new Error(`glb export: ${unknown.length} curve slider(s) are not sliders of ${rig.name}: ${unknown.slice(0, 5).join(', ')}`);
  }
  return Int32Array.from(rig.sliders, (s) => columnOf.get(s.name) ?? -1);
}

/** Rig slider values at frame t of the curves. */
export function rigValuesAt(rig: Rig, curves: SliderCurves, columns: Int32Array, frame: number, out: Float64Array): Float64Array {
  const n = curves.sliderNames.length;
  rig.sliders.forEach((s, i) => {
    const j = columns[i];
    out[i] = j < 0 ? s.rest : curves.values[frame * n + j];
  });
  return out;
}

export function bakeAnimationGlb(rigFile: ArrayBuffer, fileName: string, rig: Rig, curves: SliderCurves, options: Partial<BakeOptions> = {}): BakedGlb {
  const opts = { ...BAKE_DEFAULTS, ...options };
  validateCurves(curves, 'glb export');
  const parts = readGlb(rigFile, fileName);
  const json = parts.json as GltfJson & Obj;
  const notes: string[] = [];
  const columns = curveColumns(rig, curves);

  const frames = opts.reduction ? unionKeyFrames(opts.reduction.keys) : Int32Array.from({ length: curves.frameCount }, (_, t) => t);
  if (frames.length === 0) throw new Error('glb export: the curves have no frame');

  // What moves: joints named by a slider, and every glTF node instancing a mesh that a slider morphs.
  const jointNodes = [...new Set(rig.sliders.flatMap((s) => s.joints.map((c) => c.node)))].filter((n) => rig.nodes[n].gltfIndex >= 0);
  const morphedMeshes = [...new Set(rig.sliders.flatMap((s) => s.morphs.map((c) => c.mesh)))];
  const gltfNodes = (json.nodes as Obj[] | undefined) ?? [];
  const morphTargets = morphedMeshes.flatMap((m) =>
    gltfNodes.flatMap((node, index) => (node.mesh === rig.meshes[m].gltfIndex ? [{ mesh: m, node: index }] : [])),
  );

  // Sample every channel at the chosen frames.
  const count = frames.length;
  const translations = jointNodes.map(() => new Float32Array(3 * count));
  const rotations = jointNodes.map(() => new Float32Array(4 * count));
  const scales = jointNodes.map(() => new Float32Array(3 * count));
  const weights = morphTargets.map((t) => new Float32Array(rig.meshes[t.mesh].targetNames.length * count));
  const values = new Float64Array(rig.sliders.length);
  frames.forEach((frame, k) => {
    const pose = poseFromSliders(rig, rigValuesAt(rig, curves, columns, frame, values));
    jointNodes.forEach((node, c) => {
      const at = POSE_STRIDE * node;
      translations[c].set(pose.local.subarray(at, at + 3), 3 * k);
      const q = pose.local.subarray(at + 3, at + 7);
      // Keep quaternions in one hemisphere from key to key so no interpolant takes the long way round.
      const prev = k > 0 ? rotations[c].subarray(4 * (k - 1), 4 * k) : null;
      const flip = prev && prev[0] * q[0] + prev[1] * q[1] + prev[2] * q[2] + prev[3] * q[3] < 0 ? -1 : 1;
      for (let a = 0; a < 4; a++) rotations[c][4 * k + a] = flip * q[a];
      scales[c].set(pose.local.subarray(at + 7, at + 10), 3 * k);
    });
    morphTargets.forEach((t, c) => weights[c].set(pose.weights[t.mesh], pose.weights[t.mesh].length * k));
  });
  const head = curves.head ? bakeHeadRotation(rig, curves.head, frames, jointNodes, notes) : null;

  // Append the data to the GLB's binary buffer (buffer 0), each block 4-byte aligned.
  const buffers = ((json.buffers as Obj[] | undefined) ?? []).slice();
  if (buffers.length > 0 && buffers[0].uri !== undefined) {
    throw new Error(`glb export: ${fileName}'s first buffer is an external file (${String(buffers[0].uri)}); only self-contained GLBs can be baked`);
  }
  const oldBin = parts.bin ?? new Uint8Array(0);
  const blocks: Float32Array[] = [];
  let binLength = (oldBin.length + 3) & ~3;
  const bufferViews = ((json.bufferViews as Obj[] | undefined) ?? []).slice();
  const accessors = ((json.accessors as Obj[] | undefined) ?? []).slice();
  const addAccessor = (data: Float32Array, type: string, extra: Obj = {}): number => {
    bufferViews.push({ buffer: 0, byteOffset: binLength, byteLength: data.byteLength });
    blocks.push(data);
    binLength += (data.byteLength + 3) & ~3;
    accessors.push({ bufferView: bufferViews.length - 1, componentType: FLOAT, count: data.length / ({ SCALAR: 1, VEC3: 3, VEC4: 4 } as Record<string, number>)[type], type, ...extra });
    return accessors.length - 1;
  };

  const times = Float32Array.from(frames, (f) => f / curves.fps);
  const input = addAccessor(times, 'SCALAR', { min: [times[0]], max: [times[times.length - 1]] });
  const samplers: Obj[] = [];
  const channels: Obj[] = [];
  const addChannel = (node: number, path: string, output: number) => {
    samplers.push({ input, output, interpolation: 'LINEAR' });
    channels.push({ sampler: samplers.length - 1, target: { node, path } });
  };
  jointNodes.forEach((node, c) => {
    const gltfNode = rig.nodes[node].gltfIndex;
    addChannel(gltfNode, 'translation', addAccessor(translations[c], 'VEC3'));
    addChannel(gltfNode, 'rotation', addAccessor(rotations[c], 'VEC4'));
    addChannel(gltfNode, 'scale', addAccessor(scales[c], 'VEC3'));
  });
  if (head) addChannel(rig.nodes[head.node].gltfIndex, 'rotation', addAccessor(head.rotations, 'VEC4'));
  // Morph weights: one scalar output per target per key (glTF 2.0 §3.11, "weights" path).
  morphTargets.forEach((t, c) => addChannel(t.node, 'weights', addAccessor(weights[c], 'SCALAR')));
  if (channels.length === 0) throw new Error(`glb export: no slider of ${rig.name} drives a morph target or a joint`);

  const bin = new Uint8Array(binLength);
  bin.set(oldBin, 0);
  let at = (oldBin.length + 3) & ~3;
  for (const block of blocks) {
    bin.set(new Uint8Array(block.buffer, block.byteOffset, block.byteLength), at);
    at += (block.byteLength + 3) & ~3;
  }
  if (buffers.length === 0) buffers.push({ byteLength: binLength });
  else buffers[0] = { ...buffers[0], byteLength: binLength };

  const previous = (json.animations as Obj[] | undefined) ?? [];
  const kept = previous.filter((a) => typeof a.name === 'string' && a.name.startsWith('slider:'));
  if (previous.length > kept.length) {
    notes.push(`dropped ${previous.length - kept.length} animation(s) of the rig (${previous.filter((a) => !kept.includes(a)).map((a) => String(a.name ?? '?')).join(', ')})`);
  }
  const atRest = [...columns].filter((c) => c < 0).length;
  if (atRest > 0) notes.push(`${atRest} rig slider(s) absent from the curves are held at rest`);

  const out: Obj = {
    ...json,
    buffers,
    bufferViews,
    accessors,
    animations: [{ name: opts.clipName, samplers, channels }, ...kept],
    asset: { ...(json.asset ?? {}), version: '2.0', generator: `Glissoir glb export (from ${json.asset?.generator ?? 'unknown'})` },
  };
  return { data: writeGlb({ json: out as GltfJson, bin }), channels: channels.length, samples: count, notes };
}

/**
 * The head node's local rotation at each baked frame (head-node.ts headLocalRotation: the curves' head rotation
 * applied in world axes about the node's origin). Null, with a note, when the rig has no head node or a slider
 * already turns it.
 */
function bakeHeadRotation(rig: Rig, head: Float64Array, frames: Int32Array, jointNodes: number[], notes: string[]): { node: number; rotations: Float32Array } | null {
  const found = findHeadNode(rig);
  if (!found) {
    notes.push('head rotation not baked: no head joint, and no node holds every mesh');
    return null;
  }
  if (jointNodes.includes(found.node)) {
    notes.push(`head rotation not baked: sliders already turn ${found.reason}`);
    return null;
  }
  const rotations = new Float32Array(4 * frames.length);
  const q = new Float64Array(4);
  frames.forEach((frame, k) => {
    headLocalRotation(rig, found.node, head, frame, q);
    // One hemisphere from key to key, as for the joints.
    const flip = k > 0 && q[0] * rotations[4 * k - 4] + q[1] * rotations[4 * k - 3] + q[2] * rotations[4 * k - 2] + q[3] * rotations[4 * k - 1] < 0 ? -1 : 1;
    rotations.set([flip * q[0], flip * q[1], flip * q[2], flip * q[3]], 4 * k);
  });
  notes.push(`head rotation baked on ${found.reason} (about its origin; the curves carry no head translation)`);
  return { node: found.node, rotations };
}
