import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { exportCommand } from '../cli/export-command';
import { readCurvesCsv, writeCurvesCsv } from './curves-csv';
import { exportCurves } from './export-curves';
import { writeCurvesJson } from '../curves/curves-json';
import { readCurvesFile } from './read-curves-file';
import { CURVES_SCHEMA } from '../curves/curves-schema';
import Ajv from 'ajv';
import { readLiveLinkCsv } from './livelink-csv';
import { facecapTakeCurves, SHARED_DATA } from './test-fixtures';

describe('exportCurves', () => {
  it('reports keys per frame and the largest error when reduced, and the rows hold the reduced curves', () => {
    const curves = facecapTakeCurves();
    const file = exportCurves('csv', { curves, reduceTolerance: 0.01, baseName: 'take' });
    expect(file.fileName).toBe('take.csv');
    const r = file.report.reduction!;
    expect(r.maxError).toBeLessThanOrEqual(0.01);
    expect(r.keysPerFrame).toBeGreaterThan(0);
    expect(r.keysPerFrame).toBeLessThan(0.3);
    const back = readCurvesCsv(new TextDecoder().decode(file.data), 'take.csv');
    let worst = 0;
    for (let i = 0; i < curves.values.length; i++) worst = Math.max(worst, Math.abs(back.values[i] - curves.values[i]));
    expect(worst).toBeLessThanOrEqual(0.01 + 1e-6);
    expect(worst).toBeGreaterThan(0.001); // it really is the reduced curve
  });

  it('round-trips the glissoir.curves JSON through the reader within 1e-6, keys and solve record included', () => {
    const curves = facecapTakeCurves();
    const keys = [{ frame: 120, values: { jawOpen: 0.8, eyeBlink_L: 0.25 } }];
    const solve = { neutral: 'rbf-zones', method: 'fast', energyFixed: 12.5 };
    const file = exportCurves('json', { curves, baseName: 'take', writeJson: (c, r) => writeCurvesJson(c, r, keys, solve) });
    expect(file.fileName).toBe('take.curves.json');
    const text = new TextDecoder().decode(file.data);
    const validate = new Ajv({ strict: false }).compile(CURVES_SCHEMA);
    expect(validate(JSON.parse(text))).toBe(true);
    const back = readCurvesFile('take.curves.json', text);
    expect(back.curves.sliderNames).toEqual(curves.sliderNames);
    expect(back.curves.fps).toBe(30);
    expect(back.curves.startTime).toBeCloseTo(0.0475, 12);
    expect(back.curves.ranges[24]).toEqual([0, 1]);
    let worst = 0;
    for (let i = 0; i < curves.values.length; i++) worst = Math.max(worst, Math.abs(back.curves.values[i] - curves.values[i]));
    expect(worst).toBeLessThan(1e-6);
    expect(back.corrections).toEqual(keys);
    expect(back.solve).toMatchObject(solve);
    // Reduced: the record says how, and the values are the reduced curves.
    const reduced = exportCurves('json', { curves, baseName: 'take', reduceTolerance: 0.02, writeJson: (c, r) => writeCurvesJson(c, r, [], {}) });
    const record = readCurvesFile('r.curves.json', new TextDecoder().decode(reduced.data)).solve.keyReduction as { maxError: number; keysPerFrame: number };
    expect(record.maxError).toBeLessThanOrEqual(0.02);
    expect(record.keysPerFrame).toBe(reduced.report.reduction!.keysPerFrame);
  });

  it('needs the rig for a GLB and a writer for JSON, and says so', () => {
    const curves = facecapTakeCurves();
    expect(() => exportCurves('glb', { curves, baseName: 'x' })).toThrow(/GLB export needs the rig/);
    expect(() => exportCurves('csv', { curves, baseName: 'x', reduceTolerance: -1 })).toThrow(/tolerance must be ≥ 0/);
  });
});

describe('glissoir export (CLI)', () => {
  it('writes a Live Link CSV and a baked GLB from a curves file, printing one JSON report', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-export-'));
    const curvesPath = join(dir, 'take.csv');
    writeFileSync(curvesPath, writeCurvesCsv(facecapTakeCurves()));
    const out: string[] = [];
    const spy = vi.spyOn(process.stdout, 'write').mockImplementation((chunk) => (out.push(String(chunk)), true));
    try {
      const rig = join(SHARED_DATA, 'facecap.glb');
      expect(await exportCommand(['--rig', rig, '--curves', curvesPath, '--format', 'livelink', '--out', join(dir, 'take.livelink.csv')])).toBe(0);
      expect(await exportCommand(['--rig', rig, '--curves', curvesPath, '--format', 'glb', '--reduce', '0.01', '--out', join(dir, 'take.glb')])).toBe(0);
    } finally {
      spy.mockRestore();
    }
    const reports = out.map((line) => JSON.parse(line));
    expect(reports[0].format).toBe('livelink');
    expect(reports[0].notes).toContain('rotation column(s) written as 0: HeadYaw, HeadPitch, HeadRoll, LeftEyeRoll, RightEyeRoll');
    expect(reports[1].reduction.maxError).toBeLessThanOrEqual(0.01);
    const take = readLiveLinkCsv(readFileSync(join(dir, 'take.livelink.csv'), 'utf8'), 'take.livelink.csv');
    expect(take.timecodes.length).toBe(335);
    expect(readFileSync(join(dir, 'take.glb')).readUInt32LE(0)).toBe(0x46546c67);
  });

  it('exports a glissoir.curves file again as reduced JSON, keeping its keys and solve record', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-export-'));
    const source = join(dir, 'take.curves.json');
    writeFileSync(source, writeCurvesJson(facecapTakeCurves(), null, [{ frame: 12, values: { jawOpen: 0.5 } }], { method: 'fast', energyFixed: 3 }));
    const out = join(dir, 'reduced.curves.json');
    const spy = vi.spyOn(process.stdout, 'write').mockImplementation(() => true);
    try {
      expect(await exportCommand(['--curves', source, '--format', 'json', '--reduce', '0.005', '--out', out])).toBe(0);
    } finally {
      spy.mockRestore();
    }
    const back = readCurvesFile('reduced.curves.json', readFileSync(out, 'utf8'));
    expect(back.corrections).toEqual([{ frame: 12, values: { jawOpen: 0.5 } }]);
    expect(back.solve.energyFixed).toBe(3);
    expect((back.solve.keyReduction as { maxError: number }).maxError).toBeLessThanOrEqual(0.005);
  });

  it('refuses a bad format or a rig that is not the curves’ rig', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-export-'));
    const curvesPath = join(dir, 'take.csv');
    writeFileSync(curvesPath, writeCurvesCsv(facecapTakeCurves()));
    const err = vi.spyOn(process.stderr, 'write').mockImplementation(() => true);
    try {
      expect(await exportCommand(['--curves', curvesPath, '--format', 'fbx', '--out', join(dir, 'x')])).toBe(2);
      await expect(
        exportCommand(['--rig', join(SHARED_DATA, 'rocketbox_Female_Adult_01.glb'), '--curves', curvesPath, '--format', 'csv', '--out', join(dir, 'x.csv')]),
      ).rejects.toThrow(/52 slider\(s\) not in rocketbox_Female_Adult_01\.glb: browInnerUp/);
    } finally {
      err.mockRestore();
    }
  });
});
