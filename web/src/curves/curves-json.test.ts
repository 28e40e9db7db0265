import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { facecapRecordedHead, facecapTakeCurves } from '../export/test-fixtures';
import { curvesFromSliderMajor } from './curves';
import { parseCurves, serializeCurves, writeCurvesJson } from './curves-json';
import { GENERATED_CURVES_VALIDATOR, generateCurvesValidator } from './generate-curves-validator';

const doc = curvesFromSliderMajor(['jawOpen', 'eyeBlink_L'], [[0, 1], [0, 1]], Float64Array.from([0, 0.5, 1, 0.25, 0.125, 0]), 3, 30, {
  corrections: [{ frame: 1, values: { jawOpen: 0.75 } }],
  solve: { neutral: 'rbf-zones', method: 'fast', energyFixed: 1.5 },
});

describe('glissoir.curves JSON', () => {
  it('the committed validator is generated from the current schema', () => {
    expect(readFileSync(GENERATED_CURVES_VALIDATOR, 'utf8')).toBe(generateCurvesValidator());
  });

  it('round-trips values, corrections and the solve record', () => {
    const back = parseCurves(serializeCurves(doc), 'c.json');
    expect(back.frameCount).toBe(3);
    expect(Array.from(back.sliders[0].values)).toEqual([0, 0.5, 1]);
    expect(Array.from(back.sliders[1].values)).toEqual([0.25, 0.125, 0]);
    expect(back.corrections).toEqual([{ frame: 1, values: { jawOpen: 0.75 } }]);
    expect(back.solve.neutral).toBe('rbf-zones');
  });

  it('round-trips the exporters\' curves, bone-range values included, within 1e-6', () => {
    const curves = facecapTakeCurves();
    // A bone slider's range can pass 1: scale one curve to [-20, 20] degrees-like values.
    const n = curves.sliderNames.length;
    for (let t = 0; t < curves.frameCount; t++) curves.values[t * n + 3] = 40 * curves.values[t * n + 3] - 20 + 1e-4 * t;
    curves.ranges[3] = [-20, 20];
    const back = parseCurves(writeCurvesJson(curves, null, [], { method: 'fast' }), 'take.curves.json');
    expect(back.sliders.map((s) => s.name)).toEqual(curves.sliderNames);
    expect(back.sliders[3]).toMatchObject({ min: -20, max: 20 });
    let worst = 0;
    back.sliders.forEach((s, j) => {
      for (let t = 0; t < curves.frameCount; t++) worst = Math.max(worst, Math.abs(s.values[t] - curves.values[t * n + j]));
    });
    expect(worst).toBeLessThan(1e-6);
  });

  it('round-trips the head rotations within 1e-6, and names a head track that does not fit the take', () => {
    const curves = { ...facecapTakeCurves(), head: facecapRecordedHead() };
    const text = writeCurvesJson(curves, null, [], {});
    const back = parseCurves(text, 'take.curves.json');
    expect(back.head).toHaveLength(4 * curves.frameCount);
    expect(Math.max(...back.head!.map((v, i) => Math.abs(v - curves.head[i])))).toBeLessThan(1e-6);
    const json = JSON.parse(text) as { head: { rotation: number[][] } };
    json.head.rotation.pop();
    expect(() => parseCurves(JSON.stringify(json), 'short.curves.json')).toThrow(`short.curves.json: /head/rotation: ${curves.frameCount - 1} rotations for ${curves.frameCount} frames`);
    json.head.rotation.push([0, 0, 0, 2]);
    expect(() => parseCurves(JSON.stringify(json), 'bad.curves.json')).toThrow(`bad.curves.json: /head/rotation/${curves.frameCount - 1}: not a unit quaternion`);
    // Files without a head track read as before.
    expect(parseCurves(writeCurvesJson(facecapTakeCurves(), null, [], {}), 'plain.curves.json').head).toBeUndefined();
  });

  it('names the line and column of a syntax error', () => {
    expect(() => parseCurves('{"format": "glissoir.curves",\n  "fps": 30,,}', 'bad.json')).toThrow(/^bad\.json: not valid JSON \(line 2, column 13/);
    expect(() => parseCurves('{"format": "glissoir.curves"', 'a.json')).toThrow(/^a\.json: not valid JSON/);
  });

  it('names the field the schema refuses', () => {
    const text = serializeCurves(doc).replace('"fps":30', '"fps":-1');
    expect(() => parseCurves(text, 'c.json')).toThrow('c.json: /fps: must be > 0');
    const wrongFormat = serializeCurves(doc).replace('glissoir.curves', 'glissoir.map');
    expect(() => parseCurves(wrongFormat, 'c.json')).toThrow('c.json: /format: must be "glissoir.curves"');
    expect(() => parseCurves('{"format": "glissoir.map", "version": 1, "fps": 30, "frameCount": 1, "sliders": []}', 'b.json')).toThrow('b.json: /format: must be "glissoir.curves"');
  });

  it('names the slider whose value count disagrees with frameCount, and an unknown slider in a correction', () => {
    const short = serializeCurves(doc).replace('[0,0.5,1]', '[0,0.5]');
    expect(() => parseCurves(short, 'c.json')).toThrow('c.json: /sliders/0/values: 2 values for 3 frames (slider "jawOpen")');
    const bad = '{"format": "glissoir.curves", "version": 1, "fps": 30, "frameCount": 2, "sliders": [{"name": "jawOpen", "min": 0, "max": 1, "values": [0]}]}';
    expect(() => parseCurves(bad, 'c.json')).toThrow('c.json: /sliders/0/values: 1 values for 2 frames (slider "jawOpen")');
    const unknown = serializeCurves(doc).replace('{"jawOpen":0.75}', '{"mouthX":0.75}');
    expect(() => parseCurves(unknown, 'c.json')).toThrow('c.json: /corrections/0/values: unknown slider "mouthX"');
  });
});

// Found by the readers' fuzz test (testing/readers.fuzz.test.ts).
describe('fuzz findings: curves files', () => {
  it('refuses a number that overflows to Infinity (JSON Schema\'s "number" lets it through), naming its pointer', () => {
    const text = serializeCurves(doc).replace('"startTime":0', '"startTime":1e999');
    expect(() => parseCurves(text, 'inf.json')).toThrow('inf.json: /startTime: not a finite number');
    const value = serializeCurves(doc).replace('[0,0.5,1]', '[0,1e999,1]');
    expect(() => parseCurves(value, 'inf.json')).toThrow('inf.json: /sliders/0/values/1: not a finite number');
  });

  it('refuses a million bad values quickly (the validator used to record a million errors, 2 s)', () => {
    const text = serializeCurves(doc).replace('[0,0.5,1]', `[${'"x",'.repeat(1_000_000)}0]`);
    const start = performance.now();
    expect(() => parseCurves(text, 'million.json')).toThrow('million.json: /sliders/0/values/0: must be number');
    expect(performance.now() - start).toBeLessThan(1000);
  });
});
