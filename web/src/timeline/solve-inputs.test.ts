import { describe, expect, it } from 'vitest';
import { loadDemoTake } from './demo-take-fixture';
import { gatherSolveInputs } from './solve-inputs';

describe('solve inputs', () => {
  it('takes the demo track’s bound points, in map order, with their zones', async () => {
    const { performance, map, inputs } = await loadDemoTake();
    const bound = map.points.filter((p) => p.vertex);
    expect(inputs.pointNames).toEqual(bound.map((p) => p.name));
    expect(inputs.space.pointCount).toBe(bound.length);
    expect(inputs.positions.length).toBe(3 * bound.length * performance.frameCount);
    // Point i of frame 7 is the performance's column of that name.
    const i = 5;
    const c = performance.pointNames.indexOf(inputs.pointNames[i]);
    const k = performance.pointNames.length;
    expect(inputs.positions[(7 * bound.length + i) * 3 + 1]).toBe(performance.positions[(7 * k + c) * 3 + 1]);
    expect(inputs.zoneIds.length).toBeGreaterThan(3);
    expect(Math.max(...inputs.pointZone)).toBe(inputs.zoneIds.length - 1);
  });

  it('names map points the performance lacks', async () => {
    const { rig, performance, map: real } = await loadDemoTake();
    const map = { ...real, points: real.points.map((p, i) => (i === 3 ? { ...p, name: 'nosuch' } : p)) };
    expect(() => gatherSolveInputs(rig, performance, map, 'edited.map.json')).toThrow(/edited\.map\.json: 1 point\(s\) of the map are not in the performance facecap-track-97\.csv: "nosuch"/);
  });
});
