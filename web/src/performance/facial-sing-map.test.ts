import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { parseMap } from '../correspondence/map-io';
import { loadGltf } from '../rig/load-gltf';
import { RigVertices } from '../viewer/rig-vertices';
import { importPerformance } from './import-performance';
import { readShared } from './test-data';
import { readArrayBuffer } from '../node/read-array-buffer';

const ROOT = join(__dirname, '..', '..', '..');
const MAP = 'facialsing38-facecap.map.json';

let facecap: GLTF;
beforeAll(async () => {
  facecap = (await loadGltf(readArrayBuffer(join(ROOT, 'public', 'rigs', 'facecap.glb')), 'facecap.glb')).gltf;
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

describe('Facial-Sing.c3d retargeted onto facecap through that map', () => {
  it('solves the whole take (3000 frames, 30 s), and jawOpen follows the singer opening the mouth', async () => {
    const { loadRig } = await import('../rig/load-rig');
    const { buildRigSpace } = await import('../rig/rig-space-builder');
    const { retargetPoints } = await import('../solver/retarget-input');
    const { solveTake } = await import('../solver/solve-take');
    const { loadGlissoirNode } = await import('../solver/wasm-node');
    const { rig } = await loadRig(readArrayBuffer(join(ROOT, 'public', 'rigs', 'facecap.glb')), 'facecap.glb');
    const map = parseMap(readFileSync(join(ROOT, 'public', 'rigs', MAP), 'utf8'), MAP);
    const p = importPerformance(readShared('mocap/Facial-Sing.c3d'), 'Facial-Sing.c3d', { up: '+z', forward: '-y'});
    const points = retargetPoints(p, map, MAP);
    expect(points.names).toHaveLength(33);
    const space = buildRigSpace(rig, points.vertices);
    const result = solveTake(await loadGlissoirNode(), space, points, {
      neutral: 'mean',
      settings: { method: 'fast', realign: 1, realignMode: 'global', smooth: 0, sparsity: 0 }, // the CLI's defaults
    });
    expect(result.frameCount).toBe(3000);
    const P = result.frameCount;
    const jaw = result.curves.subarray(space.sliderNames.indexOf('jawOpen') * P, (space.sliderNames.indexOf('jawOpen') + 1) * P);
    // The actor's mouth opening: upper lip middle to chin middle (39–97 mm over the take).
    const K = p.pointNames.length;
    const [lip, chin] = [p.pointNames.indexOf('section10-2'), p.pointNames.indexOf('section14-2')];
    const gap: number[] = [];
    const open: number[] = [];
    for (let t = 0; t < P; t++) {
      const d = Math.hypot(...[0, 1, 2].map((a) => p.positions[(t * K + lip) * 3 + a] - p.positions[(t * K + chin) * 3 + a]));
      if (Number.isNaN(d)) continue;
      gap.push(d);
      open.push(jaw[t]);
    }
    expect(Math.max(...open)).toBeGreaterThan(0.3);
    expect(correlation(gap, open)).toBeGreaterThan(0.85);
  });
});

function correlation(x: number[], y: number[]): number {
  const mean = (v: number[]) => v.reduce((s, a) => s + a, 0) / v.length;
  const [mx, my] = [mean(x), mean(y)];
  let sxy = 0;
  let sxx = 0;
  let syy = 0;
  for (let i = 0; i < x.length; i++) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) ** 2;
    syy += (y[i] - my) ** 2;
  }
  return sxy / Math.sqrt(sxx * syy);
}
