// Where the face is in a loaded rig, so the camera can frame it: the meshes that carry morph targets (a blendshape
// face), else the vertices weighted to head/facial joints of a skinned body, else the whole scene.
import * as THREE from 'three';

const FACE_JOINT = /(head|jaw|eye|brow|lip|mouth|nose|cheek)/i;
// Facial joints proper (not the whole head): a Biped's Head joint also weights the neck and collar, so framing on it
// shows the shoulders; these frame the face itself.
const FACIAL_JOINT = /(jaw|eye|brow|lip|mouth|nose|cheek)/i;

function morphMeshes(root: THREE.Object3D): THREE.Mesh[] {
  const meshes: THREE.Mesh[] = [];
  root.traverse((o) => {
    const mesh = o as THREE.Mesh;
    if (mesh.isMesh && mesh.morphTargetInfluences && mesh.morphTargetInfluences.length > 0) meshes.push(mesh);
  });
  return meshes;
}

const scratch = new THREE.Vector3();

function skinnedFaceBox(root: THREE.Object3D): THREE.Box3 | null {
  return skinnedBoxForJoints(root, FACIAL_JOINT) ?? skinnedBoxForJoints(root, FACE_JOINT);
}

function skinnedBoxForJoints(root: THREE.Object3D, pattern: RegExp): THREE.Box3 | null {
  const box = new THREE.Box3();
  root.traverse((o) => {
    const mesh = o as THREE.SkinnedMesh;
    if (!mesh.isSkinnedMesh) return;
    const faceJoints = new Set<number>();
    mesh.skeleton.bones.forEach((bone, i) => {
      if (pattern.test(bone.name)) faceJoints.add(i);
    });
    if (faceJoints.size === 0) return;
    const index = mesh.geometry.getAttribute('skinIndex');
    const weight = mesh.geometry.getAttribute('skinWeight');
    for (let v = 0; v < index.count; v++) {
      let w = 0;
      for (let c = 0; c < 4; c++) if (faceJoints.has(index.getComponent(v, c))) w += weight.getComponent(v, c);
      if (w > 0.5) box.expandByPoint(mesh.getVertexPosition(v, scratch).applyMatrix4(mesh.matrixWorld));
    }
  });
  return box.isEmpty() ? null : box;
}

/** World-space box around the rig's face. */
export function faceBounds(root: THREE.Object3D): THREE.Box3 {
  root.updateMatrixWorld(true);
  // A skinned body with blendshapes (Rocketbox's facial variant) is framed by its facial joints, not the whole body.
  const meshes = morphMeshes(root).filter((m) => !(m as THREE.SkinnedMesh).isSkinnedMesh);
  if (meshes.length > 0) {
    const box = new THREE.Box3();
    for (const mesh of meshes) box.expandByObject(mesh);
    return box;
  }
  return skinnedFaceBox(root) ?? new THREE.Box3().setFromObject(root);
}
