// `glissoir bundle create | info` and `glissoir solve --bundle`: a bundle made from the CLI holds what the files
// hold (the app reads the same project, to 1e-9; the video bytes identical), info prints its entries, and solving the
// bundle is solving the files.
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { readBundle } from '../bundle/bundle-read';
import { writeBundle } from '../bundle/bundle-write';
import { VIDEO_PATH } from '../bundle/bundle-fixtures';
import { parseCurves } from '../curves/curves-json';
import { importPerformance } from '../performance/import-performance';
import { sha256Hex } from '../project/content-hash';
import { PUBLIC_RIGS } from '../rig/testing/shared-rigs';
import { runCli as cli } from './testing/run-cli';

const rigs = (name: string) => join(PUBLIC_RIGS, name);
const files = ['--rig', rigs('facecap.glb'), '--performance', rigs('facecap-track-97.csv'), '--map', rigs('facecap97-facecap.map.json')];

describe('glissoir bundle', () => {
  it('create → info → solve --bundle: the bundle holds the files, and solving it is solving them (keys included)', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-bundle-'));
    const keys = join(dir, 'keys.json');
    writeFileSync(keys, JSON.stringify({ corrections: [{ frame: 120, values: { jawOpen: 0.6, mouthClose: 0.05 } }] }));
    const direct = join(dir, 'direct.curves.json');
    expect((await cli(['solve', ...files, '--corrections', keys, '--out', direct])).code).toBe(0);

    const bundle = join(dir, 'take.glissoir.zip');
    const created = await cli(['bundle', 'create', ...files, '--curves', direct, '--video', VIDEO_PATH, '--video-fps', '25', '--video-offset', '-4', '--notes', 'fix frame 120', '--out', bundle]);
    expect(created.err).toBe('');
    expect(created.code).toBe(0);
    const info = await cli(['bundle', 'info', bundle]);
    expect(info.code).toBe(0);
    const report = JSON.parse(info.out);
    expect(JSON.parse(created.out)).toMatchObject({ ...report, unbound: 0 });
    expect(report).toMatchObject({ file: 'take.glissoir.zip', format: 'glissoir.bundle', version: 1, projectVersion: 1, notes: 'fix frame 120' });
    expect(report.bytes).toBe(readFileSync(bundle).length);
    const video = readFileSync(VIDEO_PATH);
    expect(report.entries).toEqual([
      { path: 'project.glissoir.json', role: 'project', bytes: expect.any(Number), sha256: expect.stringMatching(/^[0-9a-f]{64}$/) },
      { path: 'rig/facecap.glb', role: 'rig', bytes: readFileSync(rigs('facecap.glb')).length, sha256: await sha256Hex(readFileSync(rigs('facecap.glb'))) },
      { path: 'take/facecap-track-97.csv', role: 'take', bytes: readFileSync(rigs('facecap-track-97.csv')).length, sha256: await sha256Hex(readFileSync(rigs('facecap-track-97.csv'))) },
      { path: 'map/facecap97-facecap.map.json', role: 'map', bytes: expect.any(Number), sha256: expect.any(String) },
      { path: 'curves/direct.curves.json', role: 'curves', bytes: readFileSync(direct).length, sha256: await sha256Hex(readFileSync(direct)) },
      { path: 'video/WolfgangLanger_Pexels.mp4', role: 'video', bytes: video.length, sha256: await sha256Hex(video) },
    ]);
    expect(report.project).toMatchObject({ rig: 'facecap.glb', take: { source: 'facecap-track-97.csv', frames: 335, points: 97, fps: 30 }, map: { points: 97, bound: 97 }, sliders: 52, keys: [120] });
    expect(report.project.video).toMatchObject({ name: 'WolfgangLanger_Pexels.mp4', fps: 25, offsetFrames: -4 });

    // CLI → bundle → app: the reader the app uses sees the take as imported from the file, the curves as solved.
    const opened = await readBundle(new Uint8Array(readFileSync(bundle)), 'take.glissoir.zip');
    const take = importPerformance(readFileSync(rigs('facecap-track-97.csv'), 'utf8'), 'facecap-track-97.csv');
    const p = opened.project.performance!.performance;
    expect(p.frameCount).toBe(take.frameCount);
    let worst = 0;
    for (let i = 0; i < take.positions.length; i++) worst = Math.max(worst, Number.isNaN(take.positions[i]) ? (Number.isNaN(p.positions[i]) ? 0 : Infinity) : Math.abs(p.positions[i] - take.positions[i]));
    expect(worst).toBeLessThanOrEqual(1e-9);
    const curves = parseCurves(readFileSync(direct, 'utf8'), 'direct.curves.json');
    const solved = opened.project.results!.solved;
    worst = 0;
    curves.sliders.forEach((s, j) => s.values.forEach((v, t) => (worst = Math.max(worst, Math.abs(solved.values[t * 52 + j] - v)))));
    expect(worst).toBeLessThanOrEqual(1e-9);
    const jaw = solved.sliderNames.indexOf('jawOpen');
    expect(opened.project.corrections.keys.map((k) => [k.frame, k.values[jaw]])).toEqual([[120, 0.6]]);
    expect(Buffer.compare(opened.files.video!.bytes, video)).toBe(0);

    // solve --bundle: the bundle's rig, take, map, settings and key, through the same solve.
    const fromBundle = join(dir, 'bundle.curves.json');
    const solvedBundle = await cli(['solve', '--bundle', bundle, '--out', fromBundle]);
    expect(solvedBundle.err).toBe('');
    expect(JSON.parse(solvedBundle.out)).toMatchObject({ frames: 335, sliders: 52, points: 97, corrections: 1 });
    const a = parseCurves(readFileSync(direct, 'utf8'), 'a');
    const b = parseCurves(readFileSync(fromBundle, 'utf8'), 'b');
    worst = 0;
    a.sliders.forEach((s, j) => s.values.forEach((v, t) => (worst = Math.max(worst, Math.abs(v - b.sliders[j].values[t])))));
    expect(worst).toBeLessThanOrEqual(1e-6);
    expect(b.solve).toMatchObject({ bundle: 'take.glissoir.zip', rig: 'facecap.glb', performance: 'facecap-track-97.csv' });

    // The bundle's correction reach is the app's setting, and solve --bundle honours it as the app does.
    const f = opened.files;
    const wider = join(dir, 'wider.glissoir.zip');
    const project = { ...opened.project, corrections: { ...opened.project.corrections, settings: { ...opened.project.corrections.settings, radiusScale: 2, threshold: 0.2 } } };
    writeFileSync(wider, await writeBundle({ project, rig: f.rig, take: f.take, map: f.map, curves: f.curves, video: f.video, createdBy: 'test' }));
    const widerCurves = join(dir, 'wider.curves.json');
    expect((await cli(['solve', '--bundle', wider, '--out', widerCurves])).code).toBe(0);
    const c = parseCurves(readFileSync(widerCurves, 'utf8'), 'c');
    let moved = 0;
    c.sliders.forEach((s, j) => s.values.forEach((v, t) => (moved = Math.max(moved, Math.abs(v - b.sliders[j].values[t])))));
    expect(moved).toBeGreaterThan(1e-3); // a wider reach moves other frames (0.09 here)

    // The files and the bundle are one source or the other, never both.
    const both = await cli(['solve', '--bundle', bundle, '--map', rigs('facecap97-facecap.map.json'), '--out', fromBundle]);
    expect(both.code).toBe(1);
    expect(both.err).toContain('--map cannot be given with --bundle');
  });

  it('info refuses a truncated bundle with the entry named, exit code 1', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-bundle-'));
    const bundle = join(dir, 'b.glissoir.zip');
    expect((await cli(['bundle', 'create', ...files, '--video', VIDEO_PATH, '--out', bundle])).code).toBe(0);
    const cut = join(dir, 'cut.glissoir.zip');
    const bytes = readFileSync(bundle);
    writeFileSync(cut, bytes.subarray(0, bytes.length - 5000));
    const { code, err } = await cli(['bundle', 'info', cut]);
    expect(code).toBe(1);
    expect(err).toMatch(/^glissoir bundle: cut\.glissoir\.zip: video\/WolfgangLanger_Pexels\.mp4: not a complete zip archive/);
  });
});
