import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { applyLoadedMap, createMap } from '../correspondence/map-editor';
import { parseMap } from '../correspondence/map-io';
import { medianNeutral } from '../correspondence/neutral';
import { DEFAULT_ZONES } from '../domain/correspondence';
import { facecapRecordedHead, facecapTakeCurves } from '../export/test-fixtures';
import { importPerformance } from '../performance/import-performance';
import { CORRECTION_DEFAULTS } from '../store/corrections-store';
import { SOLVE_DEFAULTS } from '../store/timeline-store';
import { sha256Hex } from './content-hash';
import { generateProjectValidator, GENERATED_VALIDATOR } from './generate-project-validator';
import type { ProjectDocument } from './project-document';
import { parseProject, ProjectFileError, serializeProject } from './project-io';

const RIGS = join(__dirname, '..', '..', '..', 'public', 'rigs');
const rigText = (name: string) => readFileSync(join(RIGS, name), 'utf8');

/** The demo take sampled from facecap at 97 points, its shipped map, facecap's own 335-frame curves, two keys. */
async function realProject(): Promise<ProjectDocument> {
  const performance = importPerformance(rigText('facecap-track-97.csv'), 'facecap-track-97.csv');
  const fresh = createMap(performance, 'facecap.glb', medianNeutral(performance));
  const map = applyLoadedMap(fresh, parseMap(rigText('facecap97-facecap.map.json'), 'facecap97-facecap.map.json')).map;
  const solved = { ...facecapTakeCurves(), head: facecapRecordedHead() };
  const residuals = Float32Array.from({ length: solved.frameCount }, (_, t) => 0.001 + t * 1e-6);
  const key = (frame: number) => ({ frame, values: solved.values.slice(frame * 52, frame * 52 + 52).map((v) => Math.min(1, v + 0.25)) });
  const glb = readFileSync(join(RIGS, 'facecap.glb'));
  const corrected = Float64Array.from(solved.values, (v, i) => (Math.floor(i / 52) >= 35 && Math.floor(i / 52) <= 45 ? Math.min(1, v + 0.1) : v));
  const mask = Float32Array.from({ length: solved.frameCount }, (_, t) => (t >= 35 && t <= 45 ? 1 : 0));
  return {
    rig: { kind: 'demo', id: 'facecap', name: 'facecap.glb', sha256: await sha256Hex(glb) },
    performance: { demo: 'facecap-track-97', performance },
    map,
    solveSettings: { ...SOLVE_DEFAULTS, neutral: 'mean-zones', zoneWeights: { jaw: 2 } },
    corrections: { settings: { ...CORRECTION_DEFAULTS, widthFrames: 14 }, keys: [key(40), key(200)] },
    results: { solved, residuals, rejected: Int32Array.from({ length: solved.frameCount }, (_, t) => (t % 17 === 3 ? 2 : 0)), corrected: { values: corrected, mask } },
  };
}

function errorOf(text: string): ProjectFileError {
  try {
    parseProject(text, 'take.glissoir.json');
  } catch (error) {
    expect(error).toBeInstanceOf(ProjectFileError);
    return error as ProjectFileError;
  }
  throw new Error('the project was accepted');
}

/** A saved real project, edited by hand: `edit` changes the parsed JSON. */
async function edited(edit: (json: Record<string, any>) => void): Promise<string> {
  const json = JSON.parse(serializeProject(await realProject()));
  edit(json);
  return JSON.stringify(json, null, 1);
}

describe('project file', () => {
  it('round-trips every part of a real project exactly (NaN samples, keys, settings, curves, residuals, rejected points)', async () => {
    const doc = await realProject();
    const text = serializeProject(doc, '2026-12-12T12:00:00.000Z');
    const back = parseProject(text, 'take.glissoir.json');
    const p = doc.performance!.performance;
    const q = back.performance!.performance;
    expect(q.pointNames).toEqual(p.pointNames);
    expect(q.frameCount).toBe(335);
    expect(Buffer.from(q.positions.buffer).equals(Buffer.from(p.positions.buffer))).toBe(true);
    expect(Array.from(q.times)).toEqual(Array.from(p.times));
    expect(Array.from(q.frameNumbers)).toEqual(Array.from(p.frameNumbers));
    expect(q.conversion).toEqual(p.conversion);
    expect(back.performance!.demo).toBe('facecap-track-97');
    expect(back.rig).toEqual(doc.rig);
    expect(back.rig!.sha256).toMatch(/^[0-9a-f]{64}$/);
    expect(back.map).toEqual(doc.map);
    expect(back.map!.points.filter((b) => b.vertex).length).toBe(97);
    expect(back.solveSettings).toEqual(doc.solveSettings);
    expect(back.corrections.settings.widthFrames).toBe(14);
    expect(back.corrections.keys.map((k) => k.frame)).toEqual([40, 200]);
    expect(Array.from(back.corrections.keys[1].values)).toEqual(Array.from(doc.corrections.keys[1].values));
    expect(Array.from(back.results!.solved.values)).toEqual(Array.from(doc.results!.solved.values));
    expect(back.results!.solved.sliderNames).toEqual(doc.results!.solved.sliderNames);
    expect(Array.from(back.results!.solved.head!)).toEqual(Array.from(doc.results!.solved.head!));
    expect(Array.from(back.results!.residuals!)).toEqual(Array.from(doc.results!.residuals!));
    // The frames whose points the robust weights rejected: the error strip marks them again after a reload.
    expect(Array.from(back.results!.rejected!)).toEqual(Array.from(doc.results!.rejected!));
    expect(Array.from(back.results!.corrected!.values)).toEqual(Array.from(doc.results!.corrected!.values));
    expect(Array.from(back.results!.corrected!.mask!)).toEqual(Array.from(doc.results!.corrected!.mask!));
    // Saving what was read gives the same file: nothing is lost or reordered on the way.
    expect(serializeProject(back, '2026-12-12T12:00:00.000Z')).toBe(text);
  });

  it("round-trips the 'actor' neutral's settings: identity mode and marked neutral frames", async () => {
    const doc = await realProject();
    doc.solveSettings = { ...doc.solveSettings, neutral: 'actor', identity: 'envelope', neutralFrames: [3, 9] };
    const text = serializeProject(doc, '2026-12-12T12:00:00.000Z');
    expect(JSON.parse(text).solveSettings).toMatchObject({ neutral: 'actor', identity: 'envelope', neutralFrames: [3, 9] });
    const back = parseProject(text, 'take.glissoir.json');
    expect(back.solveSettings).toEqual(doc.solveSettings);
    expect(back.solveSettings.neutralFrames).toEqual([3, 9]);
    expect(back.solveSettings.identity).toBe('envelope');
    expect(serializeProject(back, '2026-12-12T12:00:00.000Z')).toBe(text);
  });

  it("round-trips the smoothing model; a file saved before it smooths with the default", async () => {
    const doc = await realProject();
    doc.solveSettings = { ...doc.solveSettings, temporal: 'global' };
    const text = serializeProject(doc, '2026-12-12T12:00:00.000Z');
    expect(JSON.parse(text).solveSettings.temporal).toBe('global');
    expect(parseProject(text, 'take.glissoir.json').solveSettings.temporal).toBe('global');
    const before = JSON.parse(text);
    delete before.solveSettings.temporal;
    expect(parseProject(JSON.stringify(before), 'old.glissoir.json').solveSettings.temporal).toBe(SOLVE_DEFAULTS.temporal);
    const bad = JSON.parse(text);
    bad.solveSettings.temporal = 'kalman';
    expect(() => parseProject(JSON.stringify(bad), 'take.glissoir.json')).toThrow(/\/solveSettings\/temporal/);
  });

  it('names the reference video by content and sync (not its bytes); a file without one has none; a bad hash is refused', async () => {
    const doc = await realProject();
    const video = { name: 'WolfgangLanger_Pexels.mp4', sha256: await sha256Hex(new Uint8Array([1, 2, 3]).buffer), fps: 23.976, offsetFrames: -12, layout: 'overlay' as const, opacity: 0.6 };
    const text = serializeProject({ ...doc, video }, '2026-12-12T12:00:00.000Z');
    expect(JSON.parse(text).video).toEqual(video);
    expect(parseProject(text, 'take.glissoir.json').video).toEqual(video);
    expect(parseProject(serializeProject(doc), 'take.glissoir.json').video).toBeNull();
    const bad = JSON.parse(text);
    bad.video.sha256 = 'nope';
    expect(() => parseProject(JSON.stringify(bad), 'take.glissoir.json')).toThrow(/\/video\/sha256/);
  });

  it('opens a version-1 file saved before the identity settings: they take their defaults, the neutral is kept', async () => {
    const text = await edited((j) => {
      j.solveSettings = { neutral: 'rbf-zones', method: 'fast', realignEvery: 1, smoothness: 0, zoneWeights: {} };
    });
    const back = parseProject(text, 'old.glissoir.json');
    expect(back.solveSettings).toEqual({ ...SOLVE_DEFAULTS, neutral: 'rbf-zones', realignEvery: 1, smoothness: 0, zoneWeights: {} });
    expect(back.solveSettings.identity).toBe(SOLVE_DEFAULTS.identity);
    expect(back.solveSettings.neutralFrames).toBeNull();
    expect(back.solveSettings.refineNeutral).toBe(0);
  });

  it('migrates a version-0 draft (the map a bare array of bindings, keys at the top level) to version 1', async () => {
    const v1 = JSON.parse(serializeProject(await realProject()));
    const v0 = {
      version: 0,
      rig: v1.rig,
      performance: v1.performance,
      map: v1.map.points,
      solveSettings: { method: 'reference' },
      keys: v1.corrections.keys,
      results: v1.results,
    };
    const doc = parseProject(JSON.stringify(v0), 'draft.glissoir.json');
    expect(doc.map!.zones.map((z) => z.id)).toEqual(DEFAULT_ZONES.map((z) => z.id).concat(v1.map.zones.map((z: { id: string }) => z.id).filter((id: string) => !DEFAULT_ZONES.some((z) => z.id === id))));
    expect(doc.map!.rig).toBe('facecap.glb');
    expect(doc.map!.points.filter((b) => b.vertex).length).toBe(97);
    expect(doc.map!.points[5]).toEqual({ name: v1.map.points[5].name, zone: v1.map.points[5].zone, vertex: { mesh: v1.map.points[5].mesh, primitive: v1.map.points[5].primitive, vertex: v1.map.points[5].vertex } });
    expect(doc.solveSettings).toEqual({ ...SOLVE_DEFAULTS, method: 'reference' });
    // A draft's keys were made with the thesis' blend, the only mode then.
    expect(doc.corrections.settings).toEqual({ ...CORRECTION_DEFAULTS, mode: 'blend' });
    expect(doc.corrections.keys.map((k) => k.frame)).toEqual([40, 200]);
  });

  it("records the correction mode; a version-1 file saved before the modes blends its keys the thesis' way", async () => {
    expect(parseProject(await edited((j) => (j.corrections.settings.mode = 'offset')), 'new.glissoir.json').corrections.settings.mode).toBe('offset');
    expect(parseProject(await edited((j) => (j.corrections.settings.mode = 'blend')), 'new.glissoir.json').corrections.settings.mode).toBe('blend');
    const old = parseProject(await edited((j) => delete j.corrections.settings.mode), 'old.glissoir.json');
    expect(old.corrections.settings).toEqual({ ...CORRECTION_DEFAULTS, widthFrames: 14, mode: 'blend' });
    const e = errorOf(await edited((j) => (j.corrections.settings.mode = 'replace')));
    expect(e.message).toMatch(/\/corrections\/settings\/mode must be equal to one of the allowed values \("blend", "offset"\)/);
  });

  it('names the field of a bad version-0 draft in the draft itself', async () => {
    const v1 = JSON.parse(serializeProject(await realProject()));
    const v0 = { version: 0, rig: v1.rig, performance: v1.performance, map: [{ name: 'P1', zone: 'jaw', mesh: 'head' }] };
    const error = errorOf(JSON.stringify(v0));
    expect(error.pointer).toBe('/map/0');
    expect(error.message).toMatch(/take\.glissoir\.json: \/map\/0 must have properties primitive, vertex when property mesh is present \(project version 0\)/);
  });

  it('the generated validator is current with the schemas', () => {
    expect(readFileSync(GENERATED_VALIDATOR, 'utf8')).toBe(generateProjectValidator());
  });
});

describe('bad project files name the file and the field', () => {
  it('JSON syntax: line and column', () => {
    const error = errorOf('{\n "format": "glissoir.project",\n "version": 1,,\n}');
    expect(error.message).toMatch(/take\.glissoir\.json: not valid JSON \(line 3, column 15/);
  });

  it('another kind of file, a newer version, a version that is not a number', () => {
    expect(errorOf('{"format": "glissoir.map", "version": 1}').message).toMatch(/\/format is "glissoir.map", not "glissoir.project"/);
    expect(errorOf('{"format": "glissoir.project", "version": 2}').message).toMatch(/\/version is 2: saved by a newer Glissoir; this one reads project versions 0 … 1/);
    expect(errorOf('{"format": "glissoir.project", "version": "1"}').message).toMatch(/\/version must be a whole number/);
    expect(errorOf('[1, 2]').message).toMatch(/must be a JSON object/);
  });

  it('schema: a missing field, an unknown field, a value out of range, a bad enum', async () => {
    let e = errorOf(await edited((j) => delete j.solveSettings));
    expect(e.message).toMatch(/\/ must have required property 'solveSettings' \(project version 1\)/);
    e = errorOf(await edited((j) => (j.corrections.colour = 'red')));
    expect(e.pointer).toBe('/corrections');
    expect(e.message).toMatch(/must NOT have additional properties \("colour"\)/);
    e = errorOf(await edited((j) => (j.map.points[12].vertex = -3)));
    expect(e.pointer).toBe('/map/points/12/vertex');
    expect(e.message).toMatch(/\/map\/points\/12\/vertex must be >= 0/);
    e = errorOf(await edited((j) => (j.solveSettings.neutral = 'median')));
    expect(e.message).toMatch(/\/solveSettings\/neutral must be equal to one of the allowed values \("mean", "mean-zones", "rbf", "rbf-zones", "actor"\)/);
    e = errorOf(await edited((j) => (j.solveSettings.identity = 'median')));
    expect(e.message).toMatch(/\/solveSettings\/identity must be equal to one of the allowed values \("none", "residual", "envelope", "smooth", "auto", "rest"\)/);
    e = errorOf(await edited((j) => (j.solveSettings.neutralFrames = [3])));
    expect(e.pointer).toBe('/solveSettings/neutralFrames');
    expect(e.message).toMatch(/must NOT have fewer than 2 items/);
    e = errorOf(await edited((j) => (j.solveSettings.neutralFrames = [-1, 4])));
    expect(e.pointer).toBe('/solveSettings/neutralFrames/0');
    e = errorOf(await edited((j) => (j.corrections.settings.threshold = 1.5)));
    expect(e.pointer).toBe('/corrections/settings/threshold');
  });

  it('payloads: truncated positions, non-base64 curves, a non-finite curve value', async () => {
    let e = errorOf(await edited((j) => (j.performance.positions = j.performance.positions.slice(0, 400))));
    expect(e.message).toMatch(/\/performance\/positions holds 75 float32 values, expected 97485/);
    e = errorOf(await edited((j) => (j.performance.times = j.performance.times.slice(0, 402))));
    expect(e.message).toMatch(/\/performance\/times holds 301 bytes, not a whole number of float64 values \(expected 335\)/);
    e = errorOf(await edited((j) => (j.results.solved.values = 'not base64!')));
    expect(e.message).toMatch(/\/results\/solved\/values is not base64/);
    const nan = Buffer.from(new Float64Array(335 * 52).fill(0.5).map((v, i) => (i === 52 * 7 + 3 ? NaN : v)).buffer).toString('base64');
    e = errorOf(await edited((j) => (j.results.solved.values = nan)));
    expect(e.message).toMatch(/\/results\/solved\/values frame 7, slider "\w+": value is not a finite number/);
  });

  it('consistency: duplicate points, a map of another take, keys outside the take or of the wrong size', async () => {
    let e = errorOf(await edited((j) => (j.performance.pointNames[3] = j.performance.pointNames[2])));
    expect(e.message).toMatch(/\/performance\/pointNames\/3 point "\w+" appears twice/);
    e = errorOf(await edited((j) => (j.map.points[4].name = 'X_99')));
    expect(e.message).toMatch(/\/map\/points\/4\/name is "X_99", but point 4 of the performance is/);
    e = errorOf(await edited((j) => (j.map.points[4].zone = 'chin')));
    expect(e.message).toMatch(/\/map\/points\/4\/zone "chin" is not one of the map's zones/);
    e = errorOf(await edited((j) => (j.corrections.keys[1].frame = 335)));
    expect(e.message).toMatch(/\/corrections\/keys\/1\/frame 335 is past the take's last frame \(334\)/);
    e = errorOf(await edited((j) => j.corrections.keys[0].values.pop()));
    expect(e.message).toMatch(/\/corrections\/keys\/0\/values has 51 values, the curves have 52 sliders/);
    e = errorOf(await edited((j) => (j.results.solved.frameCount = 300)));
    expect(e.message).toMatch(/\/results\/solved\/frameCount is 300, but the performance has 335 frames/);
    e = errorOf(await edited((j) => (j.solveSettings.neutralFrames = [9, 3])));
    expect(e.pointer).toBe('/solveSettings/neutralFrames');
    expect(e.message).toMatch(/\[9, 3\] is not a range: the first frame is after the last/);
    e = errorOf(await edited((j) => (j.solveSettings.neutralFrames = [300, 335])));
    expect(e.message).toMatch(/\/solveSettings\/neutralFrames\/1 335 is past the take's last frame \(334\)/);
    e = errorOf(await edited((j) => (j.rig.sha256 = 'abc')));
    expect(e.message).toMatch(/\/rig\/sha256 must be 64 lower-case hex digits/);
  });
});
