import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import type * as THREE from 'three';
import { loadGltf } from './load-gltf';
import { RigFileError } from './gltf-prepare';
import { summarizeRig } from './rig-summary';
import { readArrayBuffer } from '../node/read-array-buffer';

const SHARED = join(__dirname, '..', '..', '..', '..', 'shared', 'data');
const read = (name: string) => readArrayBuffer(join(SHARED, name));

describe('loading glTF rigs in Node', () => {
  it('loads facecap (meshopt, quantised, its KTX2 texture skipped under Node) with its 52 morph targets', async () => {
    const { gltf, notes } = await loadGltf(read('facecap.glb'), 'facecap.glb');
    const summary = summarizeRig('facecap.glb', gltf.scene);
    expect(summary.meshes).toBe(4);
    expect(summary.vertices).toBe(4368);
    expect(summary.morphTargets).toBe(52);
    expect(notes.join(' ')).toMatch(/KTX2/);
    let head: THREE.Mesh | undefined;
    gltf.scene.traverse((o) => {
      if ((o as THREE.Mesh).morphTargetInfluences?.length) head = o as THREE.Mesh;
    });
    expect(head!.morphTargetDictionary!.jawOpen).toBe(24);
  });

  it('loads the Rocketbox skinned rig with its skeleton', async () => {
    const { gltf } = await loadGltf(read('rocketbox_Female_Adult_01.glb'), 'rocketbox_Female_Adult_01.glb');
    const summary = summarizeRig('rocketbox', gltf.scene);
    expect(summary.joints).toBe(80);
    expect(summary.morphTargets).toBe(0);
  });

  it('names the file when it is not glTF', async () => {
    const junk = new TextEncoder().encode('hello, not a rig').buffer as ArrayBuffer;
    await expect(loadGltf(junk, 'notes.txt')).rejects.toThrow(RigFileError);
    await expect(loadGltf(junk, 'notes.txt')).rejects.toThrow(/notes\.txt: neither a GLB/);
  });

  it('names a truncated GLB', async () => {
    const full = read('facecap.glb');
    await expect(loadGltf(full.slice(0, 5000), 'cut.glb')).rejects.toThrow(/cut\.glb: truncated GLB/);
  });
});

describe('rig summary', () => {
  it('counts the 175 shared targets of the facial variant once, not once per primitive', async () => {
    const { gltf } = await loadGltf(read('rocketbox_Female_Adult_01_facial.glb'), 'facial.glb');
    const summary = summarizeRig('facial.glb', gltf.scene);
    expect(summary.meshes).toBe(3);
    expect(summary.vertices).toBe(5673);
    expect(summary.morphTargets).toBe(175);
    expect(summary.joints).toBe(80);
  });
});
