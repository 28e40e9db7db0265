// The zones' weights from the map to the solve (retargetPoints' zoneWeights, solveZoneWeights): the map's weight,
// 1 where it gives none, a merged zone's mean, and the solve settings' weights over all of them.
import { describe, expect, it } from 'vitest';
import type { CorrespondenceMap } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import { retargetPoints, solveZoneWeights } from './retarget-input';

const performance = {
  pointNames: ['a', 'b', 'c', 'd', 'e', 'f', 'g', 'h'],
  positions: new Float32Array(8 * 3 * 2).map((_, i) => i),
  frameCount: 2,
  fps: 30,
} as unknown as Performance;

function map(zoneOf: Record<string, string>, weights: Record<string, number | undefined>): CorrespondenceMap {
  return {
    zones: Object.entries(weights).map(([id, weight]) => ({ id, label: id, closed: false, ...(weight !== undefined ? { weight } : {}) })),
    points: Object.entries(zoneOf).map(([name, zone], i) => ({ name, zone, vertex: { mesh: 'head', primitive: 0, vertex: i } })),
  };
}

describe('zone weights', () => {
  it("takes each zone's weight from the map, 1 where it gives none", () => {
    const points = retargetPoints(performance, map({ a: 'eye', b: 'eye', c: 'eye', d: 'jaw', e: 'jaw', f: 'jaw' }, { eye: 3, jaw: undefined }), 'm.json');
    expect(points.zoneNames).toEqual(['eye', 'jaw']);
    expect([...points.zoneWeights]).toEqual([3, 1]);
  });

  it("gives a merged zone its zones' mean weight, and a zone folded into another that zone's", () => {
    const merged = retargetPoints(performance, map({ a: 'x', b: 'x', c: 'y', d: 'z', e: 'z', f: 'z' }, { x: 4, y: 2, z: 1 }), 'm.json');
    expect(merged.zoneNames).toEqual(['z', 'x+y']);
    expect([...merged.zoneWeights]).toEqual([1, 3]);
    const folded = retargetPoints(performance, map({ a: 'x', b: 'y', c: 'y', d: 'y' }, { x: 4, y: 2 }), 'm.json');
    expect(folded.zoneNames).toEqual(['y']);
    expect([...folded.zoneWeights]).toEqual([2]);
  });

  it("lets the solve settings' weights override the map's, zone by zone", () => {
    const points = retargetPoints(performance, map({ a: 'eye', b: 'eye', c: 'eye', d: 'jaw', e: 'jaw', f: 'jaw' }, { eye: 3, jaw: undefined }), 'm.json');
    expect([...solveZoneWeights(points)]).toEqual([3, 1]);
    expect([...solveZoneWeights(points, { jaw: 2 })]).toEqual([3, 2]);
    expect([...solveZoneWeights(points, { eye: 1, jaw: 0.5 })]).toEqual([1, 0.5]);
    expect([...solveZoneWeights({ zoneNames: ['eye'] })]).toEqual([1]);
  });
});
