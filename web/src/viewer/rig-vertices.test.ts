import { join } from 'node:path';
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { loadGltf } from '../rig/load-gltf';
import { faceBounds } from './framing';
import { RigVertices } from './rig-vertices';
import { readArrayBuffer } from '../node/read-array-buffer';

const RIGS = join(__dirname, '..', '..', '..', 'public', 'rigs');
async function load(file: string) {
  const { gltf } = await loadGltf(readArrayBuffer(join(RIGS, file)), file);
  gltf.scene.updateMatrixWorld(true);
  return gltf;
}

describe('rig vertices as the map addresses them', () => {
  it('facecap: the face skin is the head (eyes and teeth left out), and a click in front of the nose tip binds it', async () => {
    const gltf = await load('facecap.glb');
    const rig = new RigVertices(gltf);
    const skin = rig.faceSkin(faceBounds(gltf.scene));
    expect(skin.map((m) => rig.refFor(m, 0)!.mesh)).toEqual(['#2']);
    const tip = rig.worldPosition({ mesh: '#2', primitive: 0, vertex: 1331 })!;
    const raycaster = new THREE.Raycaster(new THREE.Vector3(tip.x, tip.y, 10), new THREE.Vector3(0, 0, -1));
    const hit = raycaster.intersectObjects(skin, false)[0];
    expect(rig.pickedVertex(hit)).toEqual({ mesh: '#2', primitive: 0, vertex: 1331 });
    expect(rig.candidates([{ mesh: '#2', primitive: 0 }]).refs).toHaveLength(2694);
    expect(rig.worldPosition({ mesh: '#2', primitive: 0, vertex: 2694 })).toBeNull();
    expect(rig.worldPosition({ mesh: 'head', primitive: 0, vertex: 0 })).toBeNull();
  });

  it('Rocketbox: the face skin is the head primitive of the skinned body, posed by its skeleton', async () => {
    const gltf = await load('rocketbox_Female_Adult_01.glb');
    const rig = new RigVertices(gltf);
    const skin = rig.faceSkin(faceBounds(gltf.scene));
    expect(skin.map((m) => rig.refFor(m, 0))).toEqual([{ mesh: 'f001_hipoly_81_bones_opacity', primitive: 1, vertex: 0 }]);
    // The nose tip after skinning: Y up, facing +Z, in metres (SOURCES.md: nose joint z = +0.068).
    const tip = rig.worldPosition({ mesh: 'f001_hipoly_81_bones_opacity', primitive: 1, vertex: 816 })!;
    expect(tip.y).toBeGreaterThan(1.5);
    expect(tip.z).toBeGreaterThan(0.068);
    expect(Math.abs(tip.x)).toBeLessThan(0.002);
  });
});
