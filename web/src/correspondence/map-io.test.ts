import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { boundCount } from './map-editor';
import { generateMapValidator, GENERATED_MAP_VALIDATOR } from './generate-map-validator';
import { MapFileError, parseMap, serializeMap } from './map-io';

const RIGS = join(__dirname, '..', '..', '..', 'public', 'rigs');

describe('correspondence map files', () => {
  it('reads the shipped OpenFace 68 -> facecap map with all 68 points bound, and writes it back byte for byte', () => {
    const text = readFileSync(join(RIGS, 'openface68-facecap.map.json'), 'utf8');
    const map = parseMap(text, 'openface68-facecap.map.json');
    expect(map.points).toHaveLength(68);
    expect(boundCount(map)).toBe(68);
    expect(map.rig).toBe('facecap.glb');
    expect(map.points.find((p) => p.name === 'P30')).toEqual({ name: 'P30', zone: 'nose', vertex: { mesh: '#2', primitive: 0, vertex: 1331 } });
    expect(serializeMap(map)).toBe(text);
  });

  it('names the line and column of a JSON syntax error', () => {
    expect(() => parseMap('{\n  "format": "glissoir.map",\n  oops\n}', 'broken.json')).toThrow(/broken\.json: not valid JSON \(line 3, column 3/);
  });

  it('names the field that breaks the schema', () => {
    const bad = { format: 'glissoir.map', version: 1, zones: [{ id: 'jaw', label: 'Jaw', closed: false }], points: [{ name: 'P0', zone: 'jaw', mesh: 'head', primitive: 0, vertex: -3 }] };
    expect(() => parseMap(JSON.stringify(bad), 'm.json')).toThrow(MapFileError);
    expect(() => parseMap(JSON.stringify(bad), 'm.json')).toThrow(/m\.json: .*\/points\/0\/vertex must be >= 0/);
    const half = { ...bad, points: [{ name: 'P0', zone: 'jaw', mesh: 'head' }] };
    expect(() => parseMap(JSON.stringify(half), 'm.json')).toThrow(/\/points\/0 must have properties primitive, vertex when property mesh is present$/);
    const wrongFormat = { ...bad, format: 'something.else' };
    expect(() => parseMap(JSON.stringify(wrongFormat), 'm.json')).toThrow(/\/format must be equal to constant/);
  });

  it("reads a zone's weight, writes it back, and names a negative one", () => {
    const text = readFileSync(join(RIGS, 'mediapipe468-facecap.map.json'), 'utf8');
    const map = parseMap(text, 'mediapipe468-facecap.map.json');
    expect(map.zones.filter((z) => z.weight !== undefined).map((z) => [z.id, z.weight])).toEqual([['eyeL', 3], ['eyeR', 3], ['innerLips', 3], ['outerLips', 3]]);
    expect(serializeMap(map)).toBe(text);
    const bad = { format: 'glissoir.map', version: 1, zones: [{ id: 'jaw', label: 'Jaw', closed: false, weight: -1 }], points: [] };
    expect(() => parseMap(JSON.stringify(bad), 'w.json')).toThrow(/w\.json: .*\/zones\/0\/weight must be >= 0/);
  });

  it('uses a generated validator that is current with the schema', () => {
    expect(readFileSync(GENERATED_MAP_VALIDATOR, 'utf8')).toBe(generateMapValidator());
  });

  it('rejects an empty name', () => {
    const base = { format: 'glissoir.map', version: 1, zones: [{ id: 'jaw', label: 'Jaw', closed: false }] };
    expect(() => parseMap(JSON.stringify({ ...base, points: [{ name: '', zone: 'jaw' }] }), 'm.json')).toThrow(/m\.json: \/points\/0\/name is empty/);
  });

  it('rejects a point in an unknown zone and a repeated name, naming them', () => {
    const base = { format: 'glissoir.map', version: 1, zones: [{ id: 'jaw', label: 'Jaw', closed: false }] };
    expect(() => parseMap(JSON.stringify({ ...base, points: [{ name: 'P0', zone: 'chin' }] }), 'm.json')).toThrow(/\/points\/0\/zone "chin" is not one of the map's zones/);
    expect(() => parseMap(JSON.stringify({ ...base, points: [{ name: 'P0', zone: 'jaw' }, { name: 'P0', zone: 'jaw' }] }), 'm.json')).toThrow(/\/points\/1\/name "P0" is listed twice/);
  });
});

// Found by the readers' fuzz test (testing/readers.fuzz.test.ts).
describe('fuzz findings: maps', () => {
  it('refuses a million entries that are not zones quickly, naming the first five (took 4 s: a million errors recorded and formatted)', () => {
    const text = readFileSync(join(RIGS, 'facecap97-facecap.map.json'), 'utf8').replace('"zones": [', `"zones": [${'0,'.repeat(1_000_000)}`);
    const start = performance.now();
    expect(() => parseMap(text, 'million.map.json')).toThrow(
      'million.map.json: not a glissoir.map version 1 map: /zones/0 must be object; /zones/1 must be object; /zones/2 must be object; /zones/3 must be object; /zones/4 must be object',
    );
    expect(performance.now() - start).toBeLessThan(1000);
  });
});
