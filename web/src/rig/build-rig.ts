// Builds the Rig (rig-model.ts) from a three.js GLTF result: the node tree, the glTF meshes and primitives (mapped
// back to their glTF indices through gltf.parser.associations, so a VertexRef means the same vertex in every tool),
// skins, and the sliders: one per morph target name, one per "slider:NAME" animation clip, then the sidecar
// NAME.rig.json's sliders and adjustments (rig-def.ts).
import type * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { readSliderClips } from './slider-clips';
import type { Rig, RigMesh, RigNode, RigPrimitive, RigSkin, RigSlider } from './rig-model';
import { RigFileError } from './gltf-prepare';
import { applyRigDef, type RigDef } from './rig-def';
import { zoneForSliderName } from './slider-zones';

interface Association {
  nodes?: number;
  meshes?: number;
  primitives?: number;
}

interface GltfMeshDef {
  name?: string;
  extras?: { targetNames?: unknown };
  weights?: number[];
  primitives: unknown[];
}

function associationOf(gltf: GLTF, object: THREE.Object3D): Association {
  return (gltf.parser.associations.get(object) as Association | undefined) ?? {};
}

function collectNodes(gltf: GLTF): { nodes: RigNode[]; indexOf: Map<THREE.Object3D, number> } {
  const nodes: RigNode[] = [];
  const indexOf = new Map<THREE.Object3D, number>();
  gltf.scene.updateMatrixWorld(true);
  // traverse() visits a parent before its children, so parents always have smaller indices.
  gltf.scene.traverse((object) => {
    const association = associationOf(gltf, object);
    indexOf.set(object, nodes.length);
    nodes.push({
      gltfIndex: association.nodes ?? -1,
      name: object.name,
      parent: object.parent ? (indexOf.get(object.parent) ?? -1) : -1,
      restTranslation: [object.position.x, object.position.y, object.position.z],
      restRotation: [object.quaternion.x, object.quaternion.y, object.quaternion.z, object.quaternion.w],
      restScale: [object.scale.x, object.scale.y, object.scale.z],
      object,
    });
  });
  return { nodes, indexOf };
}

function meshKeys(defs: GltfMeshDef[]): string[] {
  const counts = new Map<string, number>();
  for (const def of defs) if (def.name) counts.set(def.name, (counts.get(def.name) ?? 0) + 1);
  return defs.map((def, i) => (def.name && counts.get(def.name) === 1 && !def.name.startsWith('#') ? def.name : `#${i}`));
}

function readSkin(mesh: THREE.SkinnedMesh, indexOf: Map<THREE.Object3D, number>, fileName: string): RigSkin {
  const bones = mesh.skeleton.bones;
  const joints = Int32Array.from(bones, (bone) => {
    const index = indexOf.get(bone);
    if (index === undefined) throw new RigFileError(`${fileName}: joint "${bone.name}" of mesh "${mesh.name}" is not in the scene`);
    return index;
  });
  const boneInverses = new Float64Array(16 * bones.length);
  mesh.skeleton.boneInverses.forEach((m, k) => boneInverses.set(m.elements, 16 * k));
  const skinIndexAttr = mesh.geometry.getAttribute('skinIndex');
  const skinWeightAttr = mesh.geometry.getAttribute('skinWeight');
  const count = skinIndexAttr.count;
  const skinIndex = new Uint16Array(4 * count);
  const skinWeight = new Float32Array(4 * count);
  for (let v = 0; v < count; v++) {
    for (let c = 0; c < 4; c++) {
      skinIndex[4 * v + c] = skinIndexAttr.getComponent(v, c);
      skinWeight[4 * v + c] = skinWeightAttr.getComponent(v, c);
    }
  }
  return {
    joints,
    boneInverses,
    bindMatrix: Float64Array.from(mesh.bindMatrix.elements),
    bindMatrixInverse: Float64Array.from(mesh.bindMatrixInverse.elements),
    attached: mesh.bindMode === 'attached',
    skinIndex,
    skinWeight,
  };
}

function readPrimitive(
  object: THREE.Mesh,
  meshIndex: number,
  primitive: number,
  node: number,
  indexOf: Map<THREE.Object3D, number>,
  fileName: string,
): RigPrimitive {
  const geometry = object.geometry;
  const position = geometry.getAttribute('position');
  const count = position.count;
  const positions = new Float64Array(3 * count);
  for (let v = 0; v < count; v++) {
    positions[3 * v] = position.getX(v);
    positions[3 * v + 1] = position.getY(v);
    positions[3 * v + 2] = position.getZ(v);
  }
  if (geometry.morphAttributes.position && !geometry.morphTargetsRelative) {
    throw new RigFileError(`${fileName}: mesh "${object.name}" has absolute morph targets; glTF morphs are relative`);
  }
  const morphDeltas = (geometry.morphAttributes.position ?? []).map((attribute) => {
    const delta = new Float32Array(3 * count);
    for (let v = 0; v < count; v++) {
      delta[3 * v] = attribute.getX(v);
      delta[3 * v + 1] = attribute.getY(v);
      delta[3 * v + 2] = attribute.getZ(v);
    }
    return delta;
  });
  const skinned = (object as THREE.SkinnedMesh).isSkinnedMesh ? readSkin(object as THREE.SkinnedMesh, indexOf, fileName) : null;
  return { mesh: meshIndex, primitive, node, vertexCount: count, positions, morphDeltas, skin: skinned, object };
}

function morphSliders(meshes: RigMesh[]): RigSlider[] {
  const byName = new Map<string, RigSlider>();
  meshes.forEach((mesh, m) => {
    mesh.targetNames.forEach((name, target) => {
      let slider = byName.get(name);
      if (!slider) {
        slider = { name, zone: zoneForSliderName(name), hidden: false, states: [0, 1], rest: 0, joints: [], morphs: [], source: 'morph' };
        byName.set(name, slider);
      }
      // One slider drives the same-named target of every mesh (a head and its lashes move together).
      slider.morphs.push({ mesh: m, target, weights: Float64Array.of(0, 1) });
    });
  });
  return [...byName.values()];
}

/** Builds the Rig from a loaded glTF, with an optional sidecar definition (NAME.rig.json). */
export function buildRig(gltf: GLTF, fileName: string, def?: RigDef, defName = 'rig.json'): Rig {
  const json = gltf.parser.json as { meshes?: GltfMeshDef[] };
  const meshDefs = json.meshes ?? [];
  const keys = meshKeys(meshDefs);
  const { nodes, indexOf } = collectNodes(gltf);
  const notes: string[] = [];

  const meshes: RigMesh[] = meshDefs.map((def, i) => {
    const names = Array.isArray(def.extras?.targetNames) ? (def.extras!.targetNames as unknown[]).map(String) : [];
    return { gltfIndex: i, key: keys[i], targetNames: names, defaultWeights: new Float64Array(0), primitives: [] };
  });

  const primitives: RigPrimitive[] = [];
  const seen = new Set<string>();
  for (const [object, index] of indexOf) {
    const mesh = object as THREE.Mesh;
    if (!mesh.isMesh) continue;
    const { meshes: meshIndex, primitives: primitive } = associationOf(gltf, object);
    if (meshIndex === undefined || primitive === undefined) continue;
    const id = `${meshIndex}/${primitive}`;
    if (seen.has(id)) {
      notes.push(`mesh ${keys[meshIndex]} is instanced more than once; vertex references address its first instance`);
      continue;
    }
    seen.add(id);
    primitives.push(readPrimitive(mesh, meshIndex, primitive, index, indexOf, fileName));
  }
  primitives.sort((a, b) => a.mesh - b.mesh || a.primitive - b.primitive);
  primitives.forEach((p, i) => meshes[p.mesh].primitives.push(i));

  for (const mesh of meshes) {
    const first = primitives[mesh.primitives[0]];
    const targetCount = first ? first.morphDeltas.length : 0;
    if (mesh.targetNames.length !== targetCount) {
      if (mesh.targetNames.length > 0) notes.push(`mesh ${mesh.key}: ${mesh.targetNames.length} target names for ${targetCount} targets; targets named by index`);
      mesh.targetNames = Array.from({ length: targetCount }, (_, t) => `${mesh.key}.target${t}`);
    }
    const influences = first?.object.morphTargetInfluences ?? [];
    mesh.defaultWeights = Float64Array.from({ length: targetCount }, (_, t) => influences[t] ?? 0);
  }

  if (primitives.length === 0) throw new RigFileError(`${fileName}: the file holds no mesh`);

  const jointNodes = [...new Set(primitives.flatMap((p) => (p.skin ? [...p.skin.joints] : [])))];
  const rig: Rig = { name: fileName, nodes, meshes, primitives, sliders: [], jointNodes, notes, root: gltf.scene };
  rig.sliders = [...morphSliders(meshes), ...readSliderClips(rig, gltf.animations, fileName)];
  if (def) applyRigDef(rig, def, defName);
  if (rig.sliders.length === 0) {
    if (rig.jointNodes.length === 0) throw new RigFileError(`${fileName}: neither morph targets nor a skin: nothing to drive`);
    notes.push('a skinned rig without sliders: add "slider:NAME" animation clips or a sidecar NAME.rig.json (docs/rigs.md)');
  }
  return rig;
}
