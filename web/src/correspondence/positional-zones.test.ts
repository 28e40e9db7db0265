// Zones and first anchors guessed from geometry for marker sets of no known layout, against real sets whose zones are
// known: OpenFace's 68 points (names stripped of their layout) and Facial-Sing.c3d's 38 markers (zoned by hand in
// public/rigs/facialsing38-facecap.map.json), plus facecap's 97-point take (its map's zones).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { OPENFACE_68, assignZones } from './layouts';
import { medianNeutral } from './neutral';
import { guessZonesFromPositions } from './positional-zones';
import { importPerformance } from '../performance/import-performance';
import { readShared } from '../performance/test-data';
import { PUBLIC_RIGS } from '../solver/facecap-ground-truth';

const agreement = (guess: string[], truth: string[]) => guess.filter((z, i) => z === truth[i]).length / truth.length;

describe('zones and anchors from positions, for an unknown layout', () => {
  it("OpenFace's 68 points, unnamed: the zones of the 68-point layout, and its seven anchors exactly", () => {
    const p = importPerformance(readFileSync(join(PUBLIC_RIGS, 'openface-test.csv'), 'utf8'), 'openface-test.csv');
    const guess = guessZonesFromPositions(medianNeutral(p), 68);
    // Inner and outer lips are one mouth by position: the inner lips count as the mouth.
    const truth = [...Array(68).keys()].map((i) => OPENFACE_68.zoneOf(i).replace('innerLips', 'outerLips'));
    const share = agreement(guess.zoneOfPoint, truth);
    console.log(`OpenFace 68: ${(share * 100).toFixed(0)}% of the points in their layout's zone`);
    expect(share).toBeGreaterThanOrEqual(0.9);
    expect(guess.anchors.map((a) => a.index)).toEqual(OPENFACE_68.anchors.map((a) => a.index));
  });

  it('Facial-Sing.c3d: the hand-made zones, and the brow ends, nose tip and mouth corners to bind first', () => {
    const p = importPerformance(readShared('mocap/Facial-Sing.c3d'), 'Facial-Sing.c3d', { up: '+z', forward: '-y' });
    const map = JSON.parse(readFileSync(join(PUBLIC_RIGS, 'facialsing38-facecap.map.json'), 'utf8')) as { points: { name: string; zone: string }[] };
    const guess = guessZonesFromPositions(medianNeutral(p), p.pointNames.length);
    const truth = p.pointNames.map((n) => map.points.find((q) => q.name === n)!.zone);
    const share = agreement(guess.zoneOfPoint, truth);
    console.log(`Facial-Sing: ${(share * 100).toFixed(0)}% of the markers in their hand-made zone`);
    expect(share).toBeGreaterThanOrEqual(0.75);
    const named = Object.fromEntries(guess.anchors.map((a) => [a.label, p.pointNames[a.index]]));
    expect(named).toMatchObject({ 'nose tip': 'section7-2', 'right mouth corner': 'section12-1', 'left mouth corner': 'section11-1', 'right brow, outer end': 'section2-2', 'left brow, outer end': 'section1-2' });
    // Seven zones in use, not one: the app no longer drops all 38 markers in one zone.
    expect(new Set(guess.zoneOfPoint).size).toBeGreaterThanOrEqual(6);
    // Through the editor's own path (no layout, a neutral), the same zones.
    expect(assignZones(p.pointNames, null, medianNeutral(p)).zoneOfPoint).toEqual(guess.zoneOfPoint);
  });

  it("facecap's 97 points: the zones its map gives", () => {
    const p = importPerformance(readFileSync(join(PUBLIC_RIGS, 'facecap-track-97.csv'), 'utf8'), 'facecap-track-97.csv');
    const map = JSON.parse(readFileSync(join(PUBLIC_RIGS, 'facecap97-facecap.map.json'), 'utf8')) as { points: { name: string; zone: string }[] };
    const guess = guessZonesFromPositions(medianNeutral(p), p.pointNames.length);
    const truth = p.pointNames.map((n) => map.points.find((q) => q.name === n)!.zone.replace('innerLips', 'outerLips'));
    const share = agreement(guess.zoneOfPoint, truth);
    console.log(`facecap 97: ${(share * 100).toFixed(0)}% of the points in their map's zone`);
    expect(share).toBeGreaterThanOrEqual(0.6);
  });

  it('gives nothing to guess from on too few or degenerate points', () => {
    expect(guessZonesFromPositions([0, 0, 0, Number.NaN, 1, 1], 2)).toEqual({ zoneOfPoint: ['cheeks', 'cheeks'], anchors: [] });
    expect(guessZonesFromPositions(new Float64Array(30), 10).anchors).toEqual([]);
  });
});
