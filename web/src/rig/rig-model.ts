// The Rig: a loaded glTF face rig reduced to plain arrays the CPU evaluator reads (node hierarchy with rest TRS,
// primitives with positions, morph deltas and skin, sliders with their states). Built once per load by build-rig.ts;
// the three.js objects are kept alongside only so the viewer can be posed with the very same pose (apply-pose.ts).
import type * as THREE from 'three';

/** One node of the scene graph as three.js built it (glTF nodes, plus the scene root and primitive groups). */
export interface RigNode {
  /** glTF node index, or -1 for objects three.js adds (scene root, multi-primitive group). */
  gltfIndex: number;
  name: string;
  /** Index of the parent in Rig.nodes (parents come first), -1 for the root. */
  parent: number;
  /** Rest local transform: translation (3), rotation quaternion x y z w (4), scale (3). */
  restTranslation: [number, number, number];
  restRotation: [number, number, number, number];
  restScale: [number, number, number];
  object: THREE.Object3D;
}

export interface RigSkin {
  /** Rig node index of each joint, in skin order. */
  joints: Int32Array;
  /** 16 column-major floats per joint: the inverse bind matrices three.js uses (Skeleton.boneInverses). */
  boneInverses: Float64Array;
  /** SkinnedMesh.bindMatrix / bindMatrixInverse (column-major), and whether the mesh is in "attached" mode. */
  bindMatrix: Float64Array;
  bindMatrixInverse: Float64Array;
  attached: boolean;
  /** 4 joint slots per vertex (indices into joints) and their weights, as three.js normalised them. */
  skinIndex: Uint16Array;
  skinWeight: Float32Array;
}

/** One glTF primitive (a three.js Mesh). */
export interface RigPrimitive {
  /** Index in Rig.meshes of the glTF mesh this primitive belongs to. */
  mesh: number;
  /** Primitive index inside the glTF mesh (VertexRef.primitive). */
  primitive: number;
  /** Rig node index of the three.js Mesh object. */
  node: number;
  vertexCount: number;
  /** Mesh-space rest positions, 3 per vertex (dequantised). */
  positions: Float64Array;
  /** Relative morph deltas (glTF morphs are relative), one 3V array per target of the glTF mesh. */
  morphDeltas: Float32Array[];
  skin: RigSkin | null;
  object: THREE.Mesh;
}

/** One glTF mesh: its name as VertexRef.mesh spells it, its morph targets and primitives. */
export interface RigMesh {
  gltfIndex: number;
  /** VertexRef.mesh: the glTF mesh name, or "#<index>" when missing or shared. */
  key: string;
  targetNames: string[];
  defaultWeights: Float64Array;
  /** Indices into Rig.primitives, in primitive order. */
  primitives: number[];
}

/** A joint channel of a slider: the joint's local TRS at each of the slider's states. */
export interface SliderJointChannel {
  node: number;
  /** 3 per state. */
  translation: Float64Array;
  /** 4 per state (x y z w). */
  rotation: Float64Array;
  /** 3 per state. */
  scale: Float64Array;
}

/** A morph channel of a slider: one target's weight at each of the slider's states. */
export interface SliderMorphChannel {
  mesh: number;
  target: number;
  weights: Float64Array;
}

export interface RigSlider {
  name: string;
  /** Slider group shown in the UI (brows, eyes, jaw, mouth, cheeks, nose, tongue, other, or the rig's own). */
  zone: string;
  hidden: boolean;
  /** State values B, strictly increasing; min is the first, max the last. */
  states: number[];
  rest: number;
  joints: SliderJointChannel[];
  morphs: SliderMorphChannel[];
  /** Where the slider came from: morph target, "slider:" clip or sidecar. */
  source: 'morph' | 'clip' | 'sidecar';
}

export interface Rig {
  /** File name, for messages. */
  name: string;
  nodes: RigNode[];
  meshes: RigMesh[];
  primitives: RigPrimitive[];
  sliders: RigSlider[];
  /** Rig node indices of all joints of all skins (deduplicated). */
  jointNodes: number[];
  /** Notes from building the rig (what a sidecar renamed, clips read…). */
  notes: string[];
  /** The three.js scene root this rig was built from (Rig.nodes[0].object). */
  root: THREE.Object3D;
}

export function sliderMin(slider: RigSlider): number {
  return slider.states[0];
}

export function sliderMax(slider: RigSlider): number {
  return slider.states[slider.states.length - 1];
}

export function findSlider(rig: Rig, name: string): number {
  return rig.sliders.findIndex((s) => s.name === name);
}

/** Every slider at its rest value. */
export function restSliderValues(rig: Rig): Float64Array {
  return Float64Array.from(rig.sliders, (s) => s.rest);
}
