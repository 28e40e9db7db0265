// Counts what a loaded rig scene holds, for the side panel and the status bar.
import type * as THREE from 'three';
import type { RigSummary } from '../store/app-store';

export function summarizeRig(name: string, root: THREE.Object3D): RigSummary {
  let meshes = 0;
  let vertices = 0;
  let morphTargets = 0;
  const joints = new Set<string>();
  root.traverse((o) => {
    const mesh = o as THREE.SkinnedMesh;
    if (!mesh.isMesh) return;
    meshes++;
    vertices += mesh.geometry.getAttribute('position').count;
    morphTargets += mesh.morphTargetInfluences?.length ?? 0;
    if (mesh.isSkinnedMesh) for (const bone of mesh.skeleton.bones) joints.add(bone.uuid);
  });
  return { name, meshes, vertices, morphTargets, joints: joints.size };
}
