// Where the face is in a loaded rig, so the camera can frame it. A blendshape rig: the region its morph targets move
// when the meshes that carry them are a body (or a bust) around it — whatever the skin, the joints' names or the
// exporter (issue 30 item 6: a GLB from Blender framed the whole character) — else, a head, the meshes themselves.
// A bone rig: the vertices weighted to its facial joints, else to its head joints. Else the whole scene.
import * as THREE from 'three';

/** A vertex is in the morphs' region when some target moves it by at least this share of the rig's largest move. */
const MOVED_SHARE = 0.01;
/** The morphs' region is a face on a body when it is less than this share of the morphed meshes' height. */
const BODY_SHARE = 0.5;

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

/** Each vertex's largest move over the mesh's position targets (glTF's are relative: three's morphTargetsRelative). */
function largestMoves(mesh: THREE.Mesh): Float32Array {
  const base = mesh.geometry.getAttribute('position');
  const moves = new Float32Array(base.count);
  const relative = mesh.geometry.morphTargetsRelative;
  for (const target of mesh.geometry.morphAttributes.position ?? []) {
    for (let v = 0; v < base.count; v++) {
      const dx = target.getX(v) - (relative ? 0 : base.getX(v));
      const dy = target.getY(v) - (relative ? 0 : base.getY(v));
      const dz = target.getZ(v) - (relative ? 0 : base.getZ(v));
      moves[v] = Math.max(moves[v], Math.hypot(dx, dy, dz));
    }
  }
  return moves;
}

/**
 * World boxes, at the pose on the scene (skinned where skinned), of the vertices the morph targets move and of the
 * morphed meshes' vertices. (A mesh's geometry box is no use here: three's holds every target's reach.)
 */
export function morphRegion(meshes: THREE.Mesh[]): { moved: THREE.Box3; meshes: THREE.Box3 } {
  const moves = meshes.map(largestMoves);
  const largest = moves.reduce((m, list) => list.reduce((a, b) => Math.max(a, b), m), 0);
  const moved = new THREE.Box3();
  const all = new THREE.Box3();
  meshes.forEach((mesh, i) => {
    moves[i].forEach((move, v) => {
      const p = mesh.getVertexPosition(v, scratch).applyMatrix4(mesh.matrixWorld);
      all.expandByPoint(p);
      if (largest > 0 && move >= MOVED_SHARE * largest) moved.expandByPoint(p);
    });
  });
  return { moved, meshes: all };
}

function skinnedFaceBox(root: THREE.Object3D): THREE.Box3 | null {
  const facial = skinnedBoxForJoints(root, FACIAL_JOINT);
  if (!facial) return skinnedBoxForJoints(root, FACE_JOINT);
  // The facial joints weight the brows to the jaw: the forehead above them and the chin's tip under them are the
  // head joint's (issue 31 item 12: Rocketbox's framing cut both off). Measured on Rocketbox: the facial box spans
  // 1.507-1.647 m, the brows at 1.628, the hairline about 5 cm above: 35% of its height up, 10% down, kept
  // inside the head's own box.
  const height = facial.max.y - facial.min.y;
  const framed = facial.clone();
  framed.max.y += 0.35 * height;
  framed.min.y -= 0.1 * height;
  const head = skinnedBoxForJoints(root, FACE_JOINT);
  if (head) {
    framed.max.y = Math.min(framed.max.y, Math.max(facial.max.y, head.max.y));
    framed.min.y = Math.max(framed.min.y, Math.min(facial.min.y, head.min.y));
  }
  return framed;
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
  const morphed = morphMeshes(root);
  if (morphed.length > 0) {
    const region = morphRegion(morphed);
    const height = (box: THREE.Box3) => box.max.y - box.min.y;
    if (!region.moved.isEmpty() && height(region.moved) < BODY_SHARE * height(region.meshes)) {
      // The morphs move the brows and down to the chin: the forehead above them is framed too (issue 31 item 12:
      // on Rocketbox's facial variant the view cut it off at the hairline), a quarter of the region's height.
      const framed = region.moved.clone();
      framed.max.y += 0.25 * height(region.moved);
      return framed;
    }
    // A head (facecap): its meshes, as their geometry boxes hold them.
    const heads = morphed.filter((m) => !(m as THREE.SkinnedMesh).isSkinnedMesh);
    if (heads.length > 0) {
      const box = new THREE.Box3();
      for (const mesh of heads) box.expandByObject(mesh);
      return box;
    }
  }
  return skinnedFaceBox(root) ?? new THREE.Box3().setFromObject(root);
}

/**
 * The posed skin's box over the face's height only: what the points placed beside the face must clear (the cheeks,
 * the ears, the hair), not a body's shoulders and arms (issue 31 item 12: on Rocketbox's facial variant, one mesh from
 * head to hands, the whole mesh's box set the points far to the right and the framing left the face small in a
 * corner). Skinning and morphs applied (Mesh.getVertexPosition). Empty when no vertex lies in the band.
 */
export function skinBoxAtFace(meshes: THREE.Mesh[], face: THREE.Box3): THREE.Box3 {
  const box = new THREE.Box3();
  if (face.isEmpty()) return box;
  for (const mesh of meshes) {
    const count = mesh.geometry.getAttribute('position').count;
    for (let v = 0; v < count; v++) {
      const p = mesh.getVertexPosition(v, scratch).applyMatrix4(mesh.matrixWorld);
      if (p.y >= face.min.y && p.y <= face.max.y) box.expandByPoint(p);
    }
  }
  return box;
}
