// `glissoir export --rig R.glb --curves C.json --format json|csv|glb|livelink|fbx [--reduce TOL] --out F`: writes
// the curves in a format an engine or DCC reads, and prints one JSON report (frames, sliders, bytes, keys per frame
// and largest error when reduced, notes). fbx goes through Blender onto the studio's FBX rig (fbx-export.ts).
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import { parseArgs } from 'node:util';
import { EXPORT_FORMATS, exportCurves, isExportFormat } from '../export/export-curves';
import { readCurvesFile } from '../export/read-curves-file';
import { loadRig, sidecarNameFor } from '../rig/load-rig';
import { writeCurvesJson } from '../curves/curves-json';
import { exportFbx } from './fbx-export';

export const EXPORT_USAGE = `usage: glissoir export --rig R.glb --curves C.json --format ${EXPORT_FORMATS.join('|')}|fbx [--reduce TOL] --out F
  --rig FILE       the rig the curves drive (needed by glb; its NAME.rig.json sidecar is read when present);
                   for fbx the studio's own RIG.fbx (or .blend), its sidecar RIG.rig.json
  --rig-def FILE   a sidecar to use instead of NAME.rig.json
  --curves FILE    glissoir.curves JSON (or a curves CSV)
  --format F       json | csv | glb | livelink | fbx (through Blender: every frame keyed on the rig's shape keys,
                   bone sliders as bone keys through the sidecar's states, the head rotation on the head bone)
  --reduce TOL     keep the fewest linear keys per slider within TOL (slider units); reports keys per frame
  --out FILE       where to write`;

const toArrayBuffer = (b: Buffer) => b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;

export async function exportCommand(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args,
    options: {
      rig: { type: 'string' },
      'rig-def': { type: 'string' },
      curves: { type: 'string' },
      format: { type: 'string' },
      reduce: { type: 'string' },
      out: { type: 'string' },
      help: { type: 'boolean' },
    },
    strict: true,
  });
  if (values.help) {
    process.stdout.write(`${EXPORT_USAGE}\n`);
    return 0;
  }
  const missing = (['curves', 'format', 'out'] as const).filter((k) => !values[k]);
  if (missing.length) {
    process.stderr.write(`glissoir export: missing ${missing.map((m) => `--${m}`).join(', ')}\n${EXPORT_USAGE}\n`);
    return 2;
  }
  const format = values.format!;
  if (format === 'fbx') return exportFbxCommand(values);
  if (!isExportFormat(format)) {
    process.stderr.write(`glissoir export: --format must be one of ${EXPORT_FORMATS.join(', ')}, fbx, got "${format}"\n`);
    return 2;
  }
  let reduceTolerance: number | null = null;
  if (values.reduce !== undefined) {
    reduceTolerance = Number(values.reduce);
    if (!(reduceTolerance >= 0)) {
      process.stderr.write(`glissoir export: --reduce must be a number ≥ 0, got "${values.reduce}"\n`);
      return 2;
    }
  }
  if (format === 'glb' && !values.rig) {
    process.stderr.write('glissoir export: --format glb needs --rig\n');
    return 2;
  }

  const curvesPath = values.curves!;
  const { curves, corrections, solve } = readCurvesFile(basename(curvesPath), readFileSync(curvesPath, 'utf8'));
  let rig = null;
  const notes: string[] = [];
  if (values.rig) {
    const rigPath = values.rig;
    const sidecarPath = values['rig-def'] ?? join(dirname(rigPath), sidecarNameFor(basename(rigPath)));
    const sidecar = existsSync(sidecarPath) ? { name: basename(sidecarPath), text: readFileSync(sidecarPath, 'utf8') } : undefined;
    if (values['rig-def'] && !sidecar) throw new Error(`${values['rig-def']}: no such file`);
    const data = toArrayBuffer(readFileSync(rigPath));
    const loaded = await loadRig(data, basename(rigPath), sidecar);
    rig = { data, fileName: basename(rigPath), model: loaded.rig };
    if (sidecar) notes.push(`sidecar ${sidecar.name}`);
    // Every curve slider must be a slider of the rig, whatever the format: a mismatch means the wrong rig.
    const known = new Set(loaded.rig.sliders.map((s) => s.name));
    const unknown = curves.sliderNames.filter((n) => !known.has(n));
    if (unknown.length) throw new Error(`${basename(curvesPath)}: ${unknown.length} slider(s) not in ${basename(rigPath)}: ${unknown.slice(0, 5).join(', ')}`);
  }
  const file = exportCurves(format, {
    curves,
    rig,
    reduceTolerance,
    writeJson: (c, reduction) => writeCurvesJson(c, reduction, corrections, solve),
    baseName: basename(values.out!).replace(/\..*$/, ''),
  });
  writeFileSync(values.out!, file.data);
  process.stdout.write(`${JSON.stringify({ out: values.out, ...file.report, notes: [...notes, ...file.report.notes] })}\n`);
  return 0;
}

async function exportFbxCommand(values: { rig?: string; 'rig-def'?: string; curves?: string; reduce?: string; out?: string }): Promise<number> {
  if (!values.rig) {
    process.stderr.write('glissoir export: --format fbx needs --rig RIG.fbx (the rig the animation is written onto)\n');
    return 2;
  }
  if (values.reduce !== undefined) {
    process.stderr.write('glissoir export: --reduce is not applied to fbx: every frame is keyed\n');
    return 2;
  }
  const curvesPath = values.curves!;
  const curves = readCurvesFile(basename(curvesPath), readFileSync(curvesPath, 'utf8'));
  const report = await exportFbx({ rigPath: values.rig, rigDefPath: values['rig-def'], curves, out: values.out! });
  const { curves: c } = curves;
  process.stdout.write(`${JSON.stringify({ format: 'fbx', frames: c.frameCount, sliders: c.sliderNames.length, ...report })}\n`);
  return 0;
}
