import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { importPerformance } from '../performance/import-performance';
import { assignZones, findLayout, MEDIAPIPE_478, OPENFACE_68 } from './layouts';
import { medianNeutral } from './neutral';
import { nextToBind, pickingOrder } from './ordering';

const openFace = () => importPerformance(readFileSync(join(__dirname, '..', '..', '..', '..', 'shared', 'data', 'OpenFace_Test.csv'), 'utf8'), 'OpenFace_Test.csv');

describe('zones of known layouts and the thesis picking order', () => {
  it('recognises the OpenFace 68 layout and puts the subject-left eye on +X', () => {
    const p = openFace();
    const layout = findLayout(p.pointNames, p.layout);
    expect(layout).toBe(OPENFACE_68);
    const neutral = medianNeutral(p);
    const { zoneOfPoint } = assignZones(p.pointNames, layout, neutral);
    expect(zoneOfPoint.filter((z) => z === 'jaw')).toHaveLength(17);
    expect(zoneOfPoint.filter((z) => z === 'innerLips')).toHaveLength(8);
    const meanX = (zone: string) => {
      const xs = zoneOfPoint.flatMap((z, i) => (z === zone ? [neutral[i * 3]] : []));
      return xs.reduce((a, b) => a + b, 0) / xs.length;
    };
    expect(meanX('eyeL')).toBeGreaterThan(meanX('eyeR'));
    expect(meanX('browL')).toBeGreaterThan(meanX('browR'));
  });

  it('orders a closed zone clockwise from its leftmost point, as seen from the front', () => {
    const p = openFace();
    const neutral = medianNeutral(p);
    // The subject's right eye, 36..41, runs outer corner, over the top, inner corner, back under: clockwise on screen.
    const eye = [36, 37, 38, 39, 40, 41].map((i) => ({ point: i, x: neutral[i * 3], y: neutral[i * 3 + 1] }));
    expect(pickingOrder([...eye].reverse(), true)).toEqual([36, 37, 38, 39, 40, 41]);
    // The outer lips 48..59 likewise.
    const lips = Array.from({ length: 12 }, (_, k) => 48 + k).map((i) => ({ point: i, x: neutral[i * 3], y: neutral[i * 3 + 1] }));
    expect(pickingOrder(lips.slice(5).concat(lips.slice(0, 5)), true)).toEqual(lips.map((l) => l.point));
  });

  it('orders an open zone top to bottom, then left to right within a row', () => {
    const order = pickingOrder(
      [
        { point: 0, x: 1, y: 0 },
        { point: 1, x: 0, y: 0.01 },
        { point: 2, x: 0.5, y: 1 },
        { point: 3, x: 0.5, y: -1 },
        { point: 4, x: NaN, y: NaN },
      ],
      false,
    );
    expect(order).toEqual([2, 1, 0, 3, 4]);
  });

  it('assigns MediaPipe 478 zones from its index groups, the rest by height', () => {
    const names = Array.from({ length: 478 }, (_, i) => `lm${i}`);
    const neutral = new Float64Array(478 * 3);
    neutral[10 * 3 + 1] = 5; // 10 is on the face oval, not decided by height
    neutral[151 * 3 + 1] = 5; // 151: mid-forehead, in no group: above the brows
    const { zoneOfPoint, zones } = assignZones(names, findLayout(names), neutral);
    expect(findLayout(names)).toBe(MEDIAPIPE_478);
    expect(zoneOfPoint[61]).toBe('outerLips');
    expect(zoneOfPoint[13]).toBe('innerLips');
    expect(zoneOfPoint[263]).toBe('eyeL');
    expect(zoneOfPoint[473]).toBe('irisL');
    expect(zoneOfPoint[10]).toBe('jaw');
    expect(zoneOfPoint[151]).toBe('forehead');
    expect(zoneOfPoint[50]).toBe('cheeks');
    expect(zones.map((z) => z.id)).toContain('irisR');
  });
});

describe('the point bind mode selects next', () => {
  const sequence = ['P17', 'P18', 'P36', 'P37', 'P39', 'P30', 'P31'];
  const anchors = ['P36', 'P39', 'P30'];
  it('goes from an anchor to the next unbound anchor, not to the next point of its zone', () => {
    const bound = new Set(['P36']);
    expect(nextToBind(sequence, anchors, (n) => bound.has(n), 'P36')).toBe('P39');
    bound.add('P39');
    expect(nextToBind(sequence, anchors, (n) => bound.has(n), 'P39')).toBe('P30');
    bound.add('P30');
    // Every anchor bound: the picking order again, from the point just bound.
    expect(nextToBind(sequence, anchors, (n) => bound.has(n), 'P30')).toBe('P31');
  });
  it('with nothing selected picks the first unbound anchor, then the first unbound point; null when all are bound', () => {
    expect(nextToBind(sequence, anchors, () => false, null)).toBe('P36');
    expect(nextToBind(sequence, anchors, (n) => anchors.includes(n), null)).toBe('P17');
    expect(nextToBind(sequence, anchors, () => true, null)).toBeNull();
  });
  it('after a point that is no anchor keeps the picking order', () => {
    expect(nextToBind(sequence, anchors, (n) => n === 'P17', 'P17')).toBe('P18');
  });
});
