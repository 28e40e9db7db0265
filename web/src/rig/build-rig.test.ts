// What buildRig refuses, with a message naming the file, and how VertexRef mesh keys are spelt.
import { describe, expect, it } from 'vitest';
import { writeGlb } from './glb-container';
import { loadRig } from './load-rig';
import { loadDemoRig } from './testing/shared-rigs';

/** A one-triangle GLB: the smallest real mesh, with neither morph targets nor a skin. */
export function triangleGlb(meshName?: string): ArrayBuffer {
  const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]);
  const json = {
    asset: { version: '2.0' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ ...(meshName ? { name: meshName } : {}), primitives: [{ attributes: { POSITION: 0 } }] }],
    accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: 36 }],
    buffers: [{ byteLength: 36 }],
  };
  return writeGlb({ json, bin: new Uint8Array(positions.buffer) });
}

describe('buildRig', () => {
  it('refuses a mesh with neither morph targets nor a skin', async () => {
    await expect(loadRig(triangleGlb('plate'), 'plate.glb')).rejects.toThrow('plate.glb: neither morph targets nor a skin: nothing to drive');
  });

  it('refuses a file without a mesh', async () => {
    const empty = new TextEncoder().encode('{"asset":{"version":"2.0"},"scenes":[{"nodes":[]}],"scene":0}').buffer as ArrayBuffer;
    await expect(loadRig(empty, 'empty.gltf')).rejects.toThrow('empty.gltf: the file holds no mesh');
  });

  it('keys meshes by glTF name, or "#index" when unnamed', async () => {
    const facecap = (await loadDemoRig('facecap')).rig;
    expect(facecap.meshes.map((m) => m.key)).toEqual(['#0', '#1', '#2', '#3']);
    expect(facecap.meshes[2].targetNames).toHaveLength(52);
    const rocketbox = (await loadDemoRig('rocketboxBones')).rig;
    expect(rocketbox.meshes.map((m) => m.key)).toEqual(['f001_hipoly_81_bones_opacity']);
    expect(rocketbox.primitives.map((p) => [p.primitive, p.vertexCount])).toEqual([
      [0, 2962],
      [1, 1921],
      [2, 555],
    ]);
    expect(rocketbox.jointNodes).toHaveLength(80);
  });
});
