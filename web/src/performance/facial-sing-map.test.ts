import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { parseMap } from '../correspondence/map-io';
import { loadGltf } from '../rig/load-gltf';
import { RigVertices } from '../viewer/rig-vertices';
import { importPerformance } from './import-performance';
import { readShared } from './test-data';

const ROOT = join(__dirname, '..', '..', '..');
const MAP = 'facialsing38-facecap.map.json';

let facecap: GLTF;
beforeAll(async () => {
  const b = readFileSync(join(ROOT, 'public', 'rigs', 'facecap.glb'));
  facecap = (await loadGltf(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer, 'facecap.glb')).gltf;
  facecap.scene.updateMatrixWorld(true);
});

describe('the Facial-Sing.c3d → facecap map', () => {
  it('binds the 33 face and forehead markers to facecap head vertices on the same side and in the same vertical order', () => {
    const map = parseMap(readFileSync(join(ROOT, 'public', 'rigs', MAP), 'utf8'), MAP);
    const p = importPerformance(readShared('mocap/Facial-Sing.c3d'), 'Facial-Sing.c3d', { up: '+z', forward: '-y', trim: { last: 1 } });
    expect(map.points.map((q) => q.name).sort()).toEqual([...p.pointNames].sort());
    const bound = map.points.filter((q) => q.vertex);
    expect(bound).toHaveLength(33);
    expect(map.points.filter((q) => !q.vertex).map((q) => q.name)).toEqual(['root-1', 'root-2', 'root-5', 'root-6', 'Unlabeled1']);
    const rig = new RigVertices(facecap);
    const marker = (name: string) => {
      const k = p.pointNames.indexOf(name);
      return [0, 1, 2].map((a) => p.positions[k * 3 + a]);
    };
    const vertex = (name: string) => rig.worldPosition(map.points.find((q) => q.name === name)!.vertex!)!;
    // Subject's left on +X for both (facecap: eyeBlink_L moves +X vertices; the performance after conversion).
    const mid = marker('section7-2')[0];
    for (const q of bound) {
      const dx = marker(q.name)[0] - mid;
      if (Math.abs(dx) > 0.01) expect(Math.sign(vertex(q.name).x)).toBe(Math.sign(dx));
    }
    // Brow above nose tip above upper lip above lower lip above chin, on the rig as on the actor.
    const column = ['section1-1', 'section7-2', 'section10-2', 'section13-2', 'section14-2'];
    for (let i = 1; i < column.length; i++) {
      expect(marker(column[i])[1]).toBeLessThan(marker(column[i - 1])[1]);
      expect(vertex(column[i]).y).toBeLessThan(vertex(column[i - 1]).y);
    }
    expect(map.points.find((q) => q.name === 'section11-1')!.zone).toBe('outerLips');
    expect(map.points.find((q) => q.name === 'section2-2')!.zone).toBe('browR');
  });
});
