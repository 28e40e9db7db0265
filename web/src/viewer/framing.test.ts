// Face framing on real rigs (issue 30 item 6): a body with blendshapes (Rocketbox's facial variant, 1.74 m tall) is
// framed on what its morph targets move — also with its joints named otherwise, as another exporter may name them —
// a blendshape head (facecap) on its meshes as before, a bone rig on its facial joints.
import { describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { loadGltf } from '../rig/load-gltf';
import { readArrayBuffer } from '../node/read-array-buffer';
import { DEMO_RIGS } from '../rig/testing/shared-rigs';
import { faceBounds, skinBoxAtFace } from './framing';

async function scene(file: string): Promise<THREE.Object3D> {
  const { gltf } = await loadGltf(readArrayBuffer(file), file);
  gltf.scene.updateMatrixWorld(true);
  return gltf.scene;
}

const size = (box: THREE.Box3) => box.getSize(new THREE.Vector3());

describe('face framing', () => {
  it('frames a body with blendshapes on the face its morph targets move, whatever its joints are called', async () => {
    const root = await scene(DEMO_RIGS.rocketboxFacial.file);
    const body = new THREE.Box3().setFromObject(root, true);
    expect(size(body).y).toBeCloseTo(1.74, 2);
    const face = faceBounds(root);
    // Forehead to chin, ear to ear: the morphs' 17 cm (brows to chin) and a quarter more above for the forehead,
    // 12 cm wide, at the height of the eyes (LEye joint y = 1.612).
    console.log(`rocketbox facial: framed ${size(face).y.toFixed(3)} m high, ${face.min.y.toFixed(3)}-${face.max.y.toFixed(3)} m`);
    expect(size(face).y).toBeGreaterThan(0.15);
    expect(size(face).y).toBeLessThan(0.25);
    expect(size(face).x).toBeLessThan(0.15);
    expect(face.containsPoint(new THREE.Vector3(0.03, 1.612, 0.029))).toBe(true);
    // The same rig with neutral joint names (no "jaw", "eye", "head"...): the face still, not the 1.74 m character.
    root.traverse((o) => {
      if ((o as THREE.Bone).isBone) o.name = `joint_${o.id}`;
    });
    expect(faceBounds(root).equals(face)).toBe(true);
  });

  it('frames a blendshape head on its meshes, as before (facecap), and a bone rig on its facial joints', async () => {
    const facecap = await scene(DEMO_RIGS.facecap.file);
    const head = facecap.getObjectByName('mesh_2')!;
    expect(faceBounds(facecap).equals(new THREE.Box3().expandByObject(head))).toBe(true);
    const bones = faceBounds(await scene(DEMO_RIGS.rocketboxBones.file));
    // Chin to hairline: a face, not the head and neck.
    expect(size(bones).y).toBeGreaterThan(0.1);
    expect(size(bones).y).toBeLessThan(0.23);
    expect(bones.containsPoint(new THREE.Vector3(0.03, 1.612, 0.029))).toBe(true);
    // The forehead above the brows (1.628 m) and the chin's tip are framed too (issue 31 item 12: they were cut off).
    expect(bones.max.y).toBeGreaterThan(1.68);
    expect(bones.min.y).toBeLessThan(1.5);
  });

  it("measures the skin beside the face over the face's height only, not a body's arms", async () => {
    const root = await scene(DEMO_RIGS.rocketboxFacial.file);
    const face = faceBounds(root);
    const meshes: THREE.Mesh[] = [];
    root.traverse((o) => {
      if ((o as THREE.Mesh).isMesh) meshes.push(o as THREE.Mesh);
    });
    const whole = new THREE.Box3();
    for (const mesh of meshes) whole.union(new THREE.Box3().setFromObject(mesh, true));
    const band = skinBoxAtFace(meshes, face);
    console.log(`rocketbox facial: skin ${size(whole).x.toFixed(3)} m wide, ${size(band).x.toFixed(3)} m over the face's height (the face ${size(face).x.toFixed(3)} m)`);
    // The head with its ears and hair: wider than the face, far narrower than the body with its arms.
    expect(band.min.y).toBeGreaterThanOrEqual(face.min.y);
    expect(band.max.y).toBeLessThanOrEqual(face.max.y);
    expect(size(band).x).toBeGreaterThanOrEqual(size(face).x);
    expect(size(band).x).toBeLessThan(0.3);
    expect(size(whole).x).toBeGreaterThan(2 * size(band).x);
    expect(skinBoxAtFace(meshes, new THREE.Box3()).isEmpty()).toBe(true);
  });
});
