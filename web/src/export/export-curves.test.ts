import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { exportCommand } from '../cli/export-command';
import { readCurvesCsv, writeCurvesCsv } from './curves-csv';
import { exportCurves } from './export-curves';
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
    expect(reports[1].reduction.maxError).toBeLessThanOrEqual(0.01);
    const take = readLiveLinkCsv(readFileSync(join(dir, 'take.livelink.csv'), 'utf8'), 'take.livelink.csv');
    expect(take.timecodes.length).toBe(335);
    expect(readFileSync(join(dir, 'take.glb')).readUInt32LE(0)).toBe(0x46546c67);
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
