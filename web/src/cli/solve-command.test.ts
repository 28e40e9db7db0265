// `glissoir solve` on facecap's own take: the curves file it writes comes back to the recorded weights.
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { parseCurves } from '../curves/curves-json';
import { PUBLIC_RIGS, readRecordedWeights, SHARED_DATA } from '../solver/facecap-ground-truth';
import { DEFAULT_CORRECTION_MODE } from '../solver/glissoir-api';
import { readLiveLinkCsv } from '../export/livelink-csv';
import { exportCommand } from './export-command';
import { solveCommand } from './solve-command';

async function run(args: string[]): Promise<{ code: number; out: string }> {
  let out = '';
  const spy = vi.spyOn(process.stdout, 'write').mockImplementation((chunk: string | Uint8Array) => {
    out += String(chunk);
    return true;
  });
  try {
    return { code: await solveCommand(args), out };
  } finally {
    spy.mockRestore();
  }
}

/** Weight MAE of a curves file against facecap's recorded weights. */
function maeAgainstRecorded(doc: ReturnType<typeof parseCurves>): number {
  const names = doc.sliders.map((s) => s.name);
  const recorded = readRecordedWeights(join(SHARED_DATA, 'facecap_weights.csv'), names);
  let sum = 0;
  doc.sliders.forEach((s, j) => s.values.forEach((v, t) => (sum += Math.abs(v - recorded[t * names.length + j]))));
  return sum / (names.length * doc.frameCount);
}

const base = ['--rig', join(PUBLIC_RIGS, 'facecap.glb'), '--performance', join(PUBLIC_RIGS, 'facecap-track-97.csv'), '--fps', '30', '--map', join(PUBLIC_RIGS, 'facecap97-facecap.map.json')];

describe('glissoir solve', () => {
  it('keys teach the solve (--teach points, the default, and reach): three keys with the recorded values bring the whole take closer', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-teach-'));
    const header = readFileSync(join(SHARED_DATA, 'facecap_weights.csv'), 'utf8').split(/\r?\n/)[0].split(',').slice(1);
    const recorded = readRecordedWeights(join(SHARED_DATA, 'facecap_weights.csv'), header);
    const keys = join(dir, 'k.json');
    const key = (t: number) => ({ frame: t, values: Object.fromEntries(header.map((name, j) => [name, recorded[t * header.length + j]])) });
    writeFileSync(keys, JSON.stringify({ corrections: [key(60), key(170), key(280)] }));
    const solveWith = async (teach: string) => {
      const out = join(dir, `${teach}.json`);
      const { code, out: line } = await run([...base, '--out', out, '--neutral', 'mean', '--corrections', keys, '--teach', teach]);
      expect(code).toBe(0);
      return { report: JSON.parse(line), mae: maeAgainstRecorded(parseCurves(readFileSync(out, 'utf8'), `${teach}.json`)) };
    };
    const off = await solveWith('off');
    const taught = await solveWith('points');
    const reach = await solveWith('reach');
    console.log(`glissoir solve --teach: weight MAE with three keys ${off.mae.toFixed(4)} (off) -> ${taught.mae.toFixed(4)} (points), ${reach.mae.toFixed(4)} (reach); taught ${JSON.stringify(taught.report.taught)}`);
    expect(reach.report).toMatchObject({ teach: 'reach', taught: { keys: 3 } });
    expect(reach.mae).toBeLessThan(off.mae);
    expect(off.report).toMatchObject({ teach: 'off' });
    expect(off.report.taught).toBeUndefined();
    expect(taught.report).toMatchObject({ teach: 'points', taught: { keys: 3 } });
    expect(taught.report.taught.offsetChange).toBeGreaterThan(0);
    expect(taught.mae).toBeLessThan(0.6 * off.mae);
  });

  it('solves facecap back to its recorded weights and writes a glissoir.curves file', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-solve-'));
    const out = join(dir, 'c.json');
    const keys = join(dir, 'k.json');
    writeFileSync(keys, JSON.stringify({ corrections: [{ frame: 120, values: { jawOpen: 0.9 } }] }));
    const { code, out: line } = await run([...base, '--out', out, '--neutral', 'mean', '--corrections', keys]);
    expect(code).toBe(0);
    const report = JSON.parse(line);
    expect(report).toMatchObject({ frames: 335, sliders: 52, points: 97, neutral: 'mean', method: 'fast', corrections: 1, correctionMode: DEFAULT_CORRECTION_MODE });
    expect(report.energy.fixed).toBeGreaterThan(report.energy.realigned);
    expect(report.seconds).toBeGreaterThan(0);
    const doc = parseCurves(readFileSync(out, 'utf8'), 'c.json');
    const mae = maeAgainstRecorded(doc);
    console.log(`glissoir solve facecap: weight MAE ${mae.toFixed(4)}`);
    expect(mae).toBeLessThan(0.12);
    expect(doc.sliders.find((s) => s.name === 'jawOpen')!.values[120]).toBeCloseTo(0.9, 5);
    expect(doc.corrections).toEqual([{ frame: 120, values: { jawOpen: 0.9 } }]);
    // The head motion the solve removed travels with the curves to a Live Link Face CSV (radians).
    expect(doc.head).toHaveLength(4 * doc.frameCount);
    const csv = join(dir, 'take.livelink.csv');
    expect(await exportCommand(['--rig', join(PUBLIC_RIGS, 'facecap.glb'), '--curves', out, '--format', 'livelink', '--out', csv])).toBe(0);
    const take = readLiveLinkCsv(readFileSync(csv, 'utf8'), 'take.livelink.csv');
    const turn = Math.max(...['HeadYaw', 'HeadPitch', 'HeadRoll'].flatMap((c) => Array.from(take.rotations[c], Math.abs)));
    console.log(`glissoir export livelink: largest head angle ${((turn * 180) / Math.PI).toFixed(1)}°`);
    expect(turn).toBeGreaterThan((3 * Math.PI) / 180);
    expect(turn).toBeLessThan((20 * Math.PI) / 180);
  });

  it("weighs the zones as the map says, the --zone-weight flags over it (single_face.mp4's take onto facecap)", async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-zones-'));
    const shipped = join(PUBLIC_RIGS, 'mediapipe468-facecap.map.json');
    // The shipped map without its zones' weights.
    const plain = join(dir, 'plain.map.json');
    const doc = JSON.parse(readFileSync(shipped, 'utf8')) as { zones: { weight?: number }[] };
    expect(doc.zones.some((z) => z.weight !== undefined)).toBe(true);
    doc.zones.forEach((z) => delete z.weight);
    writeFileSync(plain, JSON.stringify(doc));
    const take = ['--rig', join(PUBLIC_RIGS, 'facecap.glb'), '--performance', join(__dirname, '..', 'tracking', 'fixtures', 'single_face.mediapipe.json')];
    const solve = async (map: string, name: string, flags: string[] = []) => {
      const out = join(dir, `${name}.json`);
      expect((await run([...take, '--map', map, '--out', out, ...flags])).code).toBe(0);
      return parseCurves(readFileSync(out, 'utf8'), `${name}.json`).sliders.flatMap((s) => Array.from(s.values));
    };
    const byMap = await solve(shipped, 'map');
    const shippedWeights = (JSON.parse(readFileSync(shipped, 'utf8')) as { zones: { id: string; weight?: number }[] }).zones.filter((z) => z.weight !== undefined);
    const flags = (w?: number) => shippedWeights.flatMap((z) => ['--zone-weight', `${z.id}=${w ?? z.weight}`]);
    const byFlags = await solve(plain, 'flags', flags());
    const unweighted = await solve(plain, 'plain');
    const overridden = await solve(shipped, 'overridden', flags(1));
    const largest = (a: number[], b: number[]) => Math.max(...a.map((v, i) => Math.abs(v - b[i])));
    console.log(`zone weights: the map's against the flags ${largest(byMap, byFlags).toExponential(1)}, against none ${largest(byMap, unweighted).toFixed(3)}`);
    expect(largest(byMap, byFlags)).toBeLessThan(1e-9);
    expect(largest(overridden, unweighted)).toBeLessThan(1e-9);
    expect(largest(byMap, unweighted)).toBeGreaterThan(0.01);
  });

  it("records where each zone took its rest on a face video's take (single_face.mp4 onto facecap): a run of the take per map zone, and the frames marked neutral replace them", async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-rests-'));
    const map = join(PUBLIC_RIGS, 'mediapipe468-facecap.map.json');
    const take = ['--rig', join(PUBLIC_RIGS, 'facecap.glb'), '--map', map, '--performance', join(__dirname, '..', 'tracking', 'fixtures', 'single_face.mediapipe.json')];
    const out = join(dir, 'rest.json');
    const { code, out: printed } = await run([...take, '--out', out]);
    expect(code).toBe(0);
    const identity = (JSON.parse(readFileSync(out, 'utf8')) as { solve: { identity: { mode: string; restFrames?: { zone: string; first: number; last: number }[] } } }).solve.identity;
    const zones = (JSON.parse(readFileSync(map, 'utf8')) as { zones: { id: string }[] }).zones.map((z) => z.id);
    console.log(`single_face onto facecap, rest frames: ${identity.restFrames?.map((r) => `${r.zone} ${r.first}-${r.last}`).join(', ')}`);
    expect(identity.mode).toBe('rest');
    // Every zone of the map that holds points, in the map's order, each a run of at least kRestMinRunFrames (8) of the
    // take's 72 frames before his smile (30-71: clip-targets.ts), as the report printed says too.
    expect(identity.restFrames!.map((r) => r.zone)).toEqual(zones.filter((z) => identity.restFrames!.some((r) => r.zone === z)));
    expect(identity.restFrames!.length).toBeGreaterThanOrEqual(8);
    for (const r of identity.restFrames!) {
      expect(r.first).toBeGreaterThanOrEqual(0);
      expect(r.last - r.first).toBeGreaterThanOrEqual(7);
      expect(r.last).toBeLessThan(72);
    }
    expect(identity.restFrames!.filter((r) => r.zone.endsWith('Lips')).every((r) => r.last < 30)).toBe(true);
    expect(JSON.parse(printed).identity.restFrames).toEqual(identity.restFrames);
    // A marked neutral is the rest the user gave: no zone's rest is reported.
    const marked = join(dir, 'marked.json');
    expect((await run([...take, '--out', marked, '--neutral-frames', '0-10'])).code).toBe(0);
    expect((JSON.parse(readFileSync(marked, 'utf8')) as { solve: { identity: { restFrames?: unknown } } }).solve.identity.restFrames).toBeUndefined();
  });

  it('smooths both ways by default and records the sweeps in the report and the file', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-solve-'));
    const out = join(dir, 'c.json');
    const { code, out: line } = await run([...base, '--out', out, '--smooth', '0.5']);
    expect(code).toBe(0);
    expect(JSON.parse(line)).toMatchObject({ smooth: 0.5, smoothSweeps: 4 });
    expect(parseCurves(readFileSync(out, 'utf8'), 'c.json').solve).toMatchObject({ smooth: 0.5, smoothSweeps: 4 });
  });

  it('defaults to the actor neutral: facecap comes back exactly, the report names the identity and the unseen sliders', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-solve-'));
    const out = join(dir, 'c.json');
    const { code, out: line } = await run([...base, '--out', out]);
    expect(code).toBe(0);
    const report = JSON.parse(line);
    expect(report).toMatchObject({ neutral: 'actor', identity: { mode: 'none', asked: 'auto' }, minVisibility: 0.002 });
    expect(report.unseenSliders).toEqual(expect.arrayContaining(['eyeLookUp_L', 'eyeLookUp_R', 'tongueOut']));
    expect(report.unseenSliders).not.toContain('eyeBlink_L');
    const doc = parseCurves(readFileSync(out, 'utf8'), 'c.json');
    // What the model misses of this actor (nothing: the actor is the rig) and the threshold it leaves, in the report
    // and in the curves file's solve record alike.
    expect(report.identity.mismatch).toBeLessThan(1e-3);  // rig units: under 0.1% of facecap's face width
    expect(report.identity.minVisibility).toBe(0.002);
    expect(doc.solve).toMatchObject({ identity: { mismatch: report.identity.mismatch, minVisibility: 0.002 } });
    const mae = maeAgainstRecorded(doc);
    console.log(`glissoir solve facecap, default (actor): weight MAE ${mae.toFixed(4)}`);
    expect(mae).toBeLessThan(0.01);
    // A marked neutral range is taken as it is by default, refined by residual rounds when a mode is asked, and recorded.
    const exact = await run([...base, '--out', out, '--neutral-frames', '0-5']);
    expect(JSON.parse(exact.out).identity).toMatchObject({ mode: 'neutral-frames', asked: 'auto', neutralFrames: [0, 5] });
    const marked = await run([...base, '--out', out, '--neutral-frames', '0-5', '--identity', 'envelope']);
    expect(JSON.parse(marked.out).identity).toMatchObject({ mode: 'residual', asked: 'envelope', neutralFrames: [0, 5] });
  });

  it('smooths as much as the take is noisy: none on the clean take, some with 0.5 mm of noise, recorded as auto', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-solve-'));
    const out = join(dir, 'c.json');
    const clean = JSON.parse((await run([...base, '--out', out])).out);
    expect(clean).toMatchObject({ smooth: 0, smoothAuto: true });
    // The same take with 0.5 mm of Gaussian noise on every coordinate (the file is in metres), seeded.
    let seed = 12345;
    const uniform = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) + 0.5) / 2147483648;
    const gaussian = () => Math.sqrt(-2 * Math.log(uniform())) * Math.cos(2 * Math.PI * uniform());
    const lines = readFileSync(join(PUBLIC_RIGS, 'facecap-track-97.csv'), 'utf8').trim().split('\n');
    const noisy = [lines[0], ...lines.slice(1).map((l) => l.split(',').map((v, c) => (c < 2 ? v : (Number(v) + 0.0005 * gaussian()).toFixed(6))).join(','))];
    const noisyTake = join(dir, 'noisy.csv');
    writeFileSync(noisyTake, `${noisy.join('\n')}\n`);
    const args = ['--rig', join(PUBLIC_RIGS, 'facecap.glb'), '--performance', noisyTake, '--fps', '30', '--map', join(PUBLIC_RIGS, 'facecap97-facecap.map.json'), '--out', out];
    const report = JSON.parse((await run(args)).out);
    const smoothed = maeAgainstRecorded(parseCurves(readFileSync(out, 'utf8'), 'c.json'));
    expect(report).toMatchObject({ smoothAuto: true, smoothSweeps: 4 });
    expect(report.smooth).toBeGreaterThan(0.02);
    expect(parseCurves(readFileSync(out, 'utf8'), 'c.json').solve).toMatchObject({ smooth: report.smooth, smoothAuto: true });
    await run([...args, '--smooth', '0']);
    const plain = maeAgainstRecorded(parseCurves(readFileSync(out, 'utf8'), 'c.json'));
    console.log(`glissoir solve, facecap with 0.5 mm noise: smoothing auto ${report.smooth.toFixed(3)}, weight MAE ${smoothed.toFixed(4)} (without: ${plain.toFixed(4)})`);
    expect(smoothed).toBeLessThan(0.8 * plain);
    await expect(run([...args, '--smooth', 'lots'])).rejects.toThrow('--smooth "lots": expected auto or a number >= 0');
  });

  it('names a bad identity option', async () => {
    await expect(run([...base, '--out', '/tmp/x.json', '--neutral-frames', '12-3'])).rejects.toThrow('--neutral-frames "12-3": the last frame comes before the first');
    await expect(run([...base, '--out', '/tmp/x.json', '--neutral-frames', 'start'])).rejects.toThrow('--neutral-frames "start": expected FIRST-LAST or FRAME');
    await expect(run([...base, '--out', '/tmp/x.json', '--neutral-frames', '300-400'])).rejects.toThrow('--neutral-frames 300-400: facecap-track-97.csv has frames 0-334');
    await expect(run([...base, '--out', '/tmp/x.json', '--neutral', 'mean', '--identity', 'envelope'])).rejects.toThrow('--identity and --neutral-frames apply to --neutral actor (not "mean")');
    await expect(run([...base, '--out', '/tmp/x.json', '--identity', 'guess'])).rejects.toThrow('--identity "guess": expected none | residual | envelope | smooth | auto');
  });

  it('names a bad option and a bad correction key', async () => {
    await expect(run([...base, '--out', '/tmp/x.json', '--neutral', 'median'])).rejects.toThrow('--neutral "median": expected mean | mean-zones | rbf | rbf-zones');
    await expect(run([...base, '--out', '/tmp/x.json', '--smooth', '0.5', '--smooth-sweeps', 'many'])).rejects.toThrow('--smooth-sweeps "many": expected a number >= 0');
    await expect(run([...base, '--out', '/tmp/x.json', '--correction-mode', 'replace'])).rejects.toThrow('--correction-mode "replace": expected blend | offset');
    await expect(run([...base, '--out', '/tmp/x.json', '--teach', 'all'])).rejects.toThrow('--teach "all": expected off | points | sliders | reach');
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-solve-'));
    const keys = join(dir, 'k.json');
    writeFileSync(keys, JSON.stringify({ corrections: [{ frame: 12, values: { noSuchSlider: 1 } }] }));
    await expect(run([...base, '--out', join(dir, 'c.json'), '--corrections', keys])).rejects.toThrow('k.json: /corrections/0/values: the rig has no slider "noSuchSlider"');
  });
});
