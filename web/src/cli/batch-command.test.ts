// `glissoir batch` on real takes (../shared/data and public/rigs) plus a truncated one: the outputs are the files
// `glissoir solve` writes for the same takes, the broken take is the one error, the exit code says so, and a re-run
// solves only what changed. Two worker threads, short takes.
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, utimesSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { parseCurves } from '../curves/curves-json';
import { PUBLIC_RIGS, SHARED_DATA } from '../solver/facecap-ground-truth';
import { batchCommand, type TakeLine } from './batch-command';
import { solveCommand } from './solve-command';

async function capture(command: (args: string[]) => Promise<number>, args: string[]): Promise<{ code: number; lines: string[]; err: string }> {
  let out = '';
  let err = '';
  const spyOut = vi.spyOn(process.stdout, 'write').mockImplementation((chunk: string | Uint8Array) => ((out += String(chunk)), true));
  const spyErr = vi.spyOn(process.stderr, 'write').mockImplementation((chunk: string | Uint8Array) => ((err += String(chunk)), true));
  try {
    const code = await command(args);
    return { code, lines: out.trim().split('\n').filter(Boolean), err };
  } finally {
    spyOut.mockRestore();
    spyErr.mockRestore();
  }
}

async function batch(args: string[]) {
  const { code, lines, err } = await capture(batchCommand, args);
  const parsed = lines.map((l) => JSON.parse(l));
  return { code, takes: parsed.filter((l) => !l.summary) as TakeLine[], summary: parsed.find((l) => l.summary)?.summary, err };
}

/**
 * Both files' curves and head rotations agree to 1e-9 (the same solve path gives the same numbers); for the same
 * take file, the same options hash too (a batch re-run skips a take `glissoir solve` made).
 */
function expectSameCurves(batchFile: string, solveFile: string, sameTakeFile = true) {
  const a = parseCurves(readFileSync(batchFile, 'utf8'), batchFile);
  const b = parseCurves(readFileSync(solveFile, 'utf8'), solveFile);
  expect(a.frameCount).toBe(b.frameCount);
  expect(a.sliders.map((s) => s.name)).toEqual(b.sliders.map((s) => s.name));
  let worst = 0;
  a.sliders.forEach((s, j) => s.values.forEach((v, t) => (worst = Math.max(worst, Math.abs(v - b.sliders[j].values[t])))));
  (a.head ?? []).forEach((v, i) => (worst = Math.max(worst, Math.abs(v - b.head![i]))));
  expect(worst).toBeLessThanOrEqual(1e-9);
  if (sameTakeFile) expect(a.solve.optionsHash).toBe(b.solve.optionsHash);
  else expect(a.solve.optionsHash).not.toBe(b.solve.optionsHash);
}

const byStatus = (takes: TakeLine[], status: TakeLine['status']) => takes.filter((t) => t.status === status);

describe('glissoir batch', () => {
  it('solves a folder of real takes as solve does, reports the one broken take, exits 1, and skips what is up to date', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-batch-'));
    const takes = join(dir, 'takes');
    mkdirSync(takes);
    // The rig and map copied, so the test can touch them; the OpenFace take twice: as shipped and from ../shared/data.
    const rig = join(dir, 'facecap.glb');
    const map = join(dir, 'openface68-facecap.map.json');
    copyFileSync(join(PUBLIC_RIGS, 'facecap.glb'), rig);
    copyFileSync(join(PUBLIC_RIGS, 'openface68-facecap.map.json'), map);
    copyFileSync(join(PUBLIC_RIGS, 'openface-test.csv'), join(takes, 'openface-test.csv'));
    copyFileSync(join(SHARED_DATA, 'OpenFace_Test.csv'), join(takes, 'OpenFace_Test.csv'));
    const whole = readFileSync(join(SHARED_DATA, 'OpenFace_Test.csv'));
    writeFileSync(join(takes, 'truncated.csv'), whole.subarray(0, Math.floor(whole.length / 2)));
    const out = join(dir, 'out');
    const args = ['--rig', rig, '--map', map, '--performances', takes, '--out', out, '--jobs', '2', '--fps', '30'];

    const first = await batch(args);
    expect(first.code).toBe(1);
    expect(first.takes).toHaveLength(3);
    const errors = byStatus(first.takes, 'error');
    expect(errors).toHaveLength(1);
    expect(errors[0].take).toBe(join(takes, 'truncated.csv'));
    expect((errors[0] as { error: string }).error).toMatch(/^truncated\.csv: line \d+: expected 431 cells as in the header/);
    expect(first.summary).toMatchObject({ takes: 3, ok: 2, skipped: 0, failed: 1, jobs: 2 });
    for (const line of byStatus(first.takes, 'ok')) expect(line).toMatchObject({ frames: 100, out: expect.stringMatching(/\.curves\.json$/) });
    expect(existsSync(join(out, 'truncated.curves.json'))).toBe(false);
    expect(first.err).toContain('glissoir batch: 3/3 takes, 1 failed');

    // The same take through `glissoir solve`: the same file, to 1e-9.
    const solved = join(dir, 'solve.json');
    expect((await capture(solveCommand, ['--rig', rig, '--map', map, '--performance', join(takes, 'openface-test.csv'), '--fps', '30', '--out', solved])).code).toBe(0);
    expectSameCurves(join(out, 'openface-test.curves.json'), solved);
    expectSameCurves(join(out, 'OpenFace_Test.curves.json'), solved, false);

    // A re-run solves nothing new: the good takes are up to date, the broken one fails again.
    const again = await batch(args);
    expect(again.code).toBe(1);
    expect(again.summary).toMatchObject({ ok: 0, skipped: 2, failed: 1 });

    // A newer map makes every take stale; other options make them stale too (the hash in the file), --force always.
    // (Made by moving the outputs back in time, not the map forward: a map dated in the future would stay newer
    // than the outputs the next runs write, and whether they skip would depend on how fast they ran.)
    const ago = (seconds: number) => new Date(Date.now() - seconds * 1000);
    for (const name of ['openface-test.curves.json', 'OpenFace_Test.curves.json']) utimesSync(join(out, name), ago(120), ago(120));
    utimesSync(map, ago(60), ago(60));
    expect((await batch(args)).summary).toMatchObject({ ok: 2, skipped: 0, failed: 1 });
    expect((await batch([...args, '--smooth', '0.5'])).summary).toMatchObject({ ok: 2, skipped: 0, failed: 1 });
    expect((await batch([...args, '--smooth', '0.5'])).summary).toMatchObject({ ok: 0, skipped: 2, failed: 1 });
    const forced = await batch([...args, '--smooth', '0.5', '--force', '--performances', join(takes, 'open*.csv')]);
    expect(forced.code).toBe(0);
    expect(forced.summary).toMatchObject({ takes: 1, ok: 1, skipped: 0, failed: 0 });
  });

  it('runs a manifest whose takes have their own maps and options (the Facial-Sing C3D, facecap\'s take)', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-batch-'));
    const manifest = join(dir, 'takes.json');
    const sing = join(SHARED_DATA, 'mocap', 'Facial-Sing.c3d');
    writeFileSync(manifest, JSON.stringify({
      format: 'glissoir.batch',
      version: 1,
      rig: join(PUBLIC_RIGS, 'facecap.glb'),
      map: join(PUBLIC_RIGS, 'facecap97-facecap.map.json'),
      out: 'curves',
      options: { neutral: 'actor' },
      takes: [
        { performance: join(PUBLIC_RIGS, 'facecap-track-97.csv'), options: { fps: 30, trim: '0:59' } },
        { performance: sing, map: join(PUBLIC_RIGS, 'facialsing38-facecap.map.json'), options: { up: '+z', forward: '-y', trim: '1:120', 'zone-weight': ['jaw=2'] } },
      ],
    }));
    const run = await batch(['--manifest', manifest, '--jobs', '2']);
    expect(run.code).toBe(0);
    expect(run.summary).toMatchObject({ takes: 2, ok: 2, failed: 0, manifest });
    expect(Object.fromEntries(run.takes.map((t) => [t.take, t.status === 'ok' ? t.frames : t.status]))).toEqual({ [join(PUBLIC_RIGS, 'facecap-track-97.csv')]: 60, [sing]: 120 });
    const solved = join(dir, 'sing.json');
    const solveArgs = ['--rig', join(PUBLIC_RIGS, 'facecap.glb'), '--map', join(PUBLIC_RIGS, 'facialsing38-facecap.map.json'), '--performance', sing];
    expect((await capture(solveCommand, [...solveArgs, '--up', '+z', '--forward', '-y', '--trim', '1:120', '--zone-weight', 'jaw=2', '--neutral', 'actor', '--out', solved])).code).toBe(0);
    expectSameCurves(join(dir, 'curves', 'Facial-Sing.curves.json'), solved);
  });

  it('names the manifest field, the folder or the glob that is wrong, with exit code 2', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-batch-'));
    const manifest = join(dir, 'takes.json');
    const write = (doc: unknown) => writeFileSync(manifest, JSON.stringify(doc));
    const usage = async (args: string[]) => {
      const r = await batch(args);
      expect(r.code).toBe(2);
      expect(r.takes).toEqual([]);
      return r.err.split('\n')[0];
    };
    const files = { rig: 'r.glb', map: 'm.json', out: 'o' };
    write({ ...files, takes: [{ performance: 'a.csv' }, { performance: 'b.csv', options: { neutral: 'median' } }] });
    expect(await usage(['--manifest', manifest])).toBe('glissoir batch: takes.json: /takes/1/options/neutral: --neutral "median": expected mean | mean-zones | rbf | rbf-zones | actor');
    write({ ...files, options: { smooth: 'lots' }, takes: ['a.csv'] });
    expect(await usage(['--manifest', manifest])).toBe('glissoir batch: takes.json: /options/smooth: --smooth "lots": expected auto or a number >= 0');
    write({ ...files, takes: [{ performance: 'a.csv', options: { smoothness: 1 } }] });
    expect(await usage(['--manifest', manifest])).toBe('glissoir batch: takes.json: /takes/0/options: must NOT have additional properties "smoothness"');
    write({ out: 'o', map: 'm.json', takes: ['a.csv'] });
    expect(await usage(['--manifest', manifest])).toBe('glissoir batch: takes.json: /takes/0: no rig for this take (and none at /rig)');
    write({ ...files, takes: [] });
    expect(await usage(['--manifest', manifest])).toBe('glissoir batch: takes.json: /takes: must NOT have fewer than 1 items');
    writeFileSync(manifest, '{"takes": [');
    expect(await usage(['--manifest', manifest])).toMatch(/^glissoir batch: takes\.json: not valid JSON \(/);
    expect(await usage(['--manifest', manifest, '--neutral', 'mean'])).toBe('glissoir batch: --manifest: give --neutral in the manifest (its options apply to its takes)');
    const flags = ['--rig', 'r.glb', '--map', 'm.json', '--out', join(dir, 'o')];
    expect(await usage([...flags, '--performances', join(dir, 'nowhere')])).toBe(`glissoir batch: --performances ${join(dir, 'nowhere')}: no such folder or file (give a folder, a take or a glob such as "takes/*.c3d")`);
    expect(await usage([...flags, '--performances', join(dir, '*.c3d')])).toBe(`glissoir batch: --performances ${join(dir, '*.c3d')}: the glob matches no file`);
    expect(await usage([...flags, '--performances', dir, '--jobs', '0'])).toBe('glissoir batch: --jobs "0": expected a whole number >= 1');
    expect(await usage(['--performances', dir])).toBe('glissoir batch: --rig is required (or give --manifest)');
  });

  // A video among the takes (the shortest shared clip, 72 frames): tracked by the app's tracker in Chromium (as
  // glissoir track does), then solved like any take; a re-run keeps the tracked take and skips the solved one.
  it('tracks a video among the takes, then solves it; a re-run keeps both', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-batch-video-'));
    const takes = join(dir, 'takes');
    mkdirSync(takes);
    copyFileSync(join(SHARED_DATA, 'video', 'single_face.mp4'), join(takes, 'single_face.mp4'));
    const out = join(dir, 'curves');
    const args = ['--rig', join(PUBLIC_RIGS, 'facecap.glb'), '--map', join(PUBLIC_RIGS, 'mediapipe468-facecap.map.json'), '--performances', takes, '--out', out, '--jobs', '1'];
    const first = await batch(args);
    expect(first.code, first.err).toBe(0);
    expect(first.takes).toHaveLength(1);
    expect(first.takes[0]).toMatchObject({ take: join(out, 'single_face.mediapipe.json'), status: 'ok', frames: 72, out: join(out, 'single_face.curves.json') });
    expect((first.takes[0] as { tracking?: object }).tracking).toMatchObject({ video: join(takes, 'single_face.mp4'), status: 'tracked', frames: 72, faces: 72, noFace: [] });
    expect(parseCurves(readFileSync(join(out, 'single_face.curves.json'), 'utf8'), 'single_face.curves.json').frameCount).toBe(72);
    const again = await batch(args);
    expect(again.code).toBe(0);
    expect(again.takes[0]).toMatchObject({ status: 'skipped', tracking: { status: 'kept' } });
  });
});
