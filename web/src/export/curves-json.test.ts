import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseCurves } from '../curves/curves-io';
import { parseCurvesJson, writeCurvesJson } from './curves-json';
import { GENERATED_CURVES_VALIDATOR, generateCurvesValidator } from './generate-curves-validator';
import { facecapTakeCurves } from './test-fixtures';

describe('glissoir.curves JSON (CSP-safe)', () => {
  it('the committed validator is generated from the current schema', () => {
    expect(readFileSync(GENERATED_CURVES_VALIDATOR, 'utf8')).toBe(generateCurvesValidator());
  });

  it('is read the same by the curves module reader, and round-trips bone-range values within 1e-6', () => {
    const curves = facecapTakeCurves();
    // A bone slider's range can pass 1: scale one curve to [-20, 20] degrees-like values.
    const n = curves.sliderNames.length;
    for (let t = 0; t < curves.frameCount; t++) curves.values[t * n + 3] = 40 * curves.values[t * n + 3] - 20 + 1e-4 * t;
    curves.ranges[3] = [-20, 20];
    const text = writeCurvesJson(curves, null, [], { method: 'fast' });
    const ours = parseCurvesJson(text, 'take.curves.json');
    const theirs = parseCurves(text, 'take.curves.json');
    expect(ours.sliders.map((s) => s.name)).toEqual(theirs.sliders.map((s) => s.name));
    let worst = 0;
    ours.sliders.forEach((s, j) => {
      for (let t = 0; t < curves.frameCount; t++) worst = Math.max(worst, Math.abs(s.values[t] - curves.values[t * n + j]));
    });
    expect(worst).toBeLessThan(1e-6);
  });

  it('names the file and the field of a bad document', () => {
    expect(() => parseCurvesJson('{"format": "glissoir.curves"', 'a.json')).toThrow(/a\.json: not valid JSON/);
    expect(() => parseCurvesJson('{"format": "glissoir.map", "version": 1, "fps": 30, "frameCount": 1, "sliders": []}', 'b.json')).toThrow(/b\.json: \/format: must be "glissoir.curves"/);
    const bad = '{"format": "glissoir.curves", "version": 1, "fps": 30, "frameCount": 2, "sliders": [{"name": "jawOpen", "min": 0, "max": 1, "values": [0]}]}';
    expect(() => parseCurvesJson(bad, 'c.json')).toThrow('c.json: /sliders/0/values: 1 values for 2 frames (slider "jawOpen")');
  });
});
