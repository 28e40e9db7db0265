// Counts what a loaded rig scene holds, for the side panel and the status bar.
import type * as THREE from 'three';
import type { RigSummary } from '../store/app-store';

export function summarizeRig(name: string, root: THREE.Object3D): RigSummary {
  let meshes = 0;
  let vertices = 0;
  // The primitives of one glTF mesh (three.js meshes under one group) share its targets: count each name once.
  const morphTargets = new Set<string>();
  const joints = new Set<string>();
  root.traverse((o) => {
    const mesh = o as THREE.SkinnedMesh;
    if (!mesh.isMesh) return;
    meshes++;
    vertices += mesh.geometry.getAttribute('position').count;
    const names = Object.entries(mesh.morphTargetDictionary ?? {});
    if (names.length > 0) for (const [name] of names) morphTargets.add(name);
    else for (let t = 0; t < (mesh.morphTargetInfluences?.length ?? 0); t++) morphTargets.add(`${mesh.parent?.uuid ?? mesh.uuid}#${t}`);
    if (mesh.isSkinnedMesh) for (const bone of mesh.skeleton.bones) joints.add(bone.uuid);
  });
  return { name, meshes, vertices, morphTargets: morphTargets.size, joints: joints.size };
}
