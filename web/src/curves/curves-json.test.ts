import { describe, expect, it } from 'vitest';
import { curvesFromSliderMajor } from './curves';
import { parseCurves, serializeCurves } from './curves-io';

const doc = curvesFromSliderMajor(['jawOpen', 'eyeBlink_L'], [[0, 1], [0, 1]], Float64Array.from([0, 0.5, 1, 0.25, 0.125, 0]), 3, 30, {
  corrections: [{ frame: 1, values: { jawOpen: 0.75 } }],
  solve: { neutral: 'rbf-zones', method: 'fast', energyFixed: 1.5 },
});

describe('glissoir.curves JSON', () => {
  it('round-trips values, corrections and the solve record', () => {
    const back = parseCurves(serializeCurves(doc), 'c.json');
    expect(back.frameCount).toBe(3);
    expect(Array.from(back.sliders[0].values)).toEqual([0, 0.5, 1]);
    expect(Array.from(back.sliders[1].values)).toEqual([0.25, 0.125, 0]);
    expect(back.corrections).toEqual([{ frame: 1, values: { jawOpen: 0.75 } }]);
    expect(back.solve.neutral).toBe('rbf-zones');
  });

  it('names the line and column of a syntax error', () => {
    expect(() => parseCurves('{"format": "glissoir.curves",\n  "fps": 30,,}', 'bad.json')).toThrow(/^bad\.json: not valid JSON \(line 2, column 13/);
  });

  it('names the field the schema refuses', () => {
    const text = serializeCurves(doc).replace('"fps":30', '"fps":-1');
    expect(() => parseCurves(text, 'c.json')).toThrow('c.json: /fps: must be > 0');
    const wrongFormat = serializeCurves(doc).replace('glissoir.curves', 'glissoir.map');
    expect(() => parseCurves(wrongFormat, 'c.json')).toThrow('c.json: /format: must be "glissoir.curves"');
  });

  it('names the slider whose value count disagrees with frameCount, and an unknown slider in a correction', () => {
    const short = serializeCurves(doc).replace('[0,0.5,1]', '[0,0.5]');
    expect(() => parseCurves(short, 'c.json')).toThrow('c.json: /sliders/0/values: 2 values for 3 frames (slider "jawOpen")');
    const unknown = serializeCurves(doc).replace('{"jawOpen":0.75}', '{"mouthX":0.75}');
    expect(() => parseCurves(unknown, 'c.json')).toThrow('c.json: /corrections/0/values: unknown slider "mouthX"');
  });
});
