import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { importPerformance } from '../performance/import-performance';
import { loadGltf } from '../rig/load-gltf';
import type { GlissoirApi } from '../solver/glissoir-api';
import { loadGlissoirNode } from '../solver/wasm-node';
import { RigVertices } from '../viewer/rig-vertices';
import { AutoSuggestError, suggestBindings, type FitSimilarity } from './auto-suggest';
import { applyLoadedMap, bindMany, bindPoint, boundCount, createMap, unbindPoint } from './map-editor';
import { parseMap } from './map-io';
import { medianNeutral } from './neutral';
import { readArrayBuffer } from '../node/read-array-buffer';

const ROOT = join(__dirname, '..', '..', '..');
const read = readArrayBuffer;

let api: GlissoirApi;
let facecap: GLTF;
let fit: FitSimilarity;
beforeAll(async () => {
  api = await loadGlissoirNode();
  fit = async (src, dst) => api.fitSimilarity(src, dst, true);
  facecap = (await loadGltf(read(join(ROOT, 'public', 'rigs', 'facecap.glb')), 'facecap.glb')).gltf;
  facecap.scene.updateMatrixWorld(true);
});

describe('auto-suggest on the real OpenFace take and the facecap rig', () => {
  it('refuses with fewer than five anchors, and proposes the other 61 points once seven are bound', async () => {
    const performance = importPerformance(readFileSync(join(ROOT, 'public', 'rigs', 'openface-test.csv'), 'utf8'), 'openface-test.csv');
    const shipped = parseMap(readFileSync(join(ROOT, 'public', 'rigs', 'openface68-facecap.map.json'), 'utf8'), 'map');
    const rig = new RigVertices(facecap);
    const neutral = medianNeutral(performance);
    const head = { mesh: '#2', primitive: 0 };
    const positionOf = (ref: Parameters<typeof rig.worldPosition>[0]) => rig.worldPosition(ref)?.toArray() ?? null;
    let map = createMap(performance, 'facecap.glb', neutral);
    const anchors = ['P36', 'P39', 'P42', 'P45', 'P30', 'P48', 'P54'];
    for (const name of anchors.slice(0, 4)) map = bindPoint(map, name, shipped.points.find((p) => p.name === name)!.vertex!);
    await expect(suggestBindings(map, neutral, rig.candidates([head]), positionOf, fit)).rejects.toThrow(AutoSuggestError);
    for (const name of anchors.slice(4)) map = bindPoint(map, name, shipped.points.find((p) => p.name === name)!.vertex!);

    const suggestion = await suggestBindings(map, neutral, rig.candidates([head]), positionOf, fit);
    expect(suggestion.bindings).toHaveLength(61);
    // An actor's face is not the rig's: the anchors fit to within a few percent of the face width (~1.9 units).
    expect(suggestion.anchorRms).toBeLessThan(0.08);
    expect(suggestion.fit.scale).toBeGreaterThan(5); // metres to facecap's decimetres, and a smaller face
    const full = bindMany(map, suggestion.bindings);
    expect(boundCount(full)).toBe(68);
    // The shipped map was made exactly this way (scripts/make-demo-content.ts).
    expect(full.points).toEqual(shipped.points);
    // Each suggested vertex lies on the right side of the face: subject-left points on +X.
    const chinX = rig.worldPosition(full.points[8].vertex!)!.x;
    expect(Math.abs(chinX)).toBeLessThan(0.15);
    expect(rig.worldPosition(full.points[16].vertex!)!.x).toBeGreaterThan(0.5);
    expect(rig.worldPosition(full.points[0].vertex!)!.x).toBeLessThan(-0.5);
  });

  it('applies a saved map to another performance of the same layout by point name', () => {
    const performance = importPerformance(readFileSync(join(ROOT, 'public', 'rigs', 'openface-test.csv'), 'utf8'), 'openface-test.csv');
    const shipped = parseMap(readFileSync(join(ROOT, 'public', 'rigs', 'openface68-facecap.map.json'), 'utf8'), 'map');
    const partial = unbindPoint(shipped, 'P3');
    const applied = applyLoadedMap(createMap(performance, 'facecap.glb', null), { ...partial, points: [...partial.points, { name: 'EXTRA', zone: 'jaw', vertex: null }] });
    expect(boundCount(applied.map)).toBe(67);
    expect(applied.unbound).toEqual(['P3']);
    expect(applied.unknown).toEqual(['EXTRA']);
  });
});
