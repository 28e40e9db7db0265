import { describe, expect, it } from 'vitest';
import type { CorrespondenceMap } from '../domain/correspondence';
import { SOLVE_DEFAULTS } from '../store/timeline-store';
import { solvedFor, staleReason } from './solve-freshness';

const rig = {};
const take = {};
const map: CorrespondenceMap = {
  zones: [{ id: 'nose', label: 'Nose', closed: false }],
  points: [
    { name: 'P30', zone: 'nose', vertex: { mesh: 'head', primitive: 0, vertex: 12 } },
    { name: 'P31', zone: 'nose', vertex: null },
  ],
};

describe('curves out of date', () => {
  const solved = solvedFor(rig, take, map, SOLVE_DEFAULTS);
  it('are current while nothing the solve read changed, whatever the objects', () => {
    expect(staleReason(solved, solvedFor(rig, take, structuredClone(map), { ...SOLVE_DEFAULTS }))).toBeNull();
    // Zone weights in another order are the same settings.
    const a = solvedFor(rig, take, map, { ...SOLVE_DEFAULTS, zoneWeights: { nose: 2, jaw: 1 } });
    expect(staleReason(a, solvedFor(rig, take, map, { ...SOLVE_DEFAULTS, zoneWeights: { jaw: 1, nose: 2 } }))).toBeNull();
    expect(staleReason(null, solvedFor({}, {}, null, SOLVE_DEFAULTS))).toBeNull();
  });
  it('name what changed: a binding, a setting, the take, the rig', () => {
    const rebound = { ...map, points: [map.points[0], { ...map.points[1], vertex: { mesh: 'head', primitive: 0, vertex: 3 } }] };
    expect(staleReason(solved, solvedFor(rig, take, rebound, SOLVE_DEFAULTS))).toBe('the map changed since this solve');
    const rezoned = { ...map, points: [{ ...map.points[0], zone: 'jaw' }, map.points[1]] };
    expect(staleReason(solved, solvedFor(rig, take, rezoned, SOLVE_DEFAULTS))).toBe('the map changed since this solve');
    // A zone's weight in the map is read by the solve (solveZoneWeights); its default 1 written out is the same map.
    const reweighed = { ...map, zones: [{ ...map.zones[0], weight: 3 }] };
    expect(staleReason(solved, solvedFor(rig, take, reweighed, SOLVE_DEFAULTS))).toBe('the map changed since this solve');
    expect(staleReason(solved, solvedFor(rig, take, { ...map, zones: [{ ...map.zones[0], weight: 1 }] }, SOLVE_DEFAULTS))).toBeNull();
    expect(staleReason(solved, solvedFor(rig, take, map, { ...SOLVE_DEFAULTS, realignEvery: 2 }))).toBe('the solve settings changed since this solve');
    expect(staleReason(solved, solvedFor(rig, {}, rebound, { ...SOLVE_DEFAULTS, zoneWeights: { nose: 2 } }))).toBe('the take, the map and the solve settings changed since this solve');
    expect(staleReason(solved, solvedFor({}, take, map, SOLVE_DEFAULTS))).toBe('the rig changed since this solve');
  });
});
