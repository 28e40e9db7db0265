// `glissoir export --format fbx --rig RIG.fbx --curves C --out OUT.fbx`: the solved animation written onto the
// studio's own FBX rig (or .blend) through Blender (blender/export_fbx.py with the glissoir_curves add-on): every
// frame keyed, shape-key weights by slider name, bone sliders as bone keys through the sidecar's states
// (RIG.rig.json beside the rig, or --rig-def), the head rotation on the head bone. The app cannot run Blender; its
// export panel names this command.
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, dirname, extname, join } from 'node:path';
import type { CurvesFile } from '../export/read-curves-file';
import { writeCurvesJson } from '../curves/curves-json';
import { runBlenderScript } from './blender-runner';

export const FBX_RIGS = ['.fbx', '.blend'];

interface BlenderExportReport {
  out: string;
  keys: number;
  notes: string[];
  seconds: { openAndKey: number; write: number };
}

/** RIG.fbx → RIG.rig.json, the name `glissoir convert` gives the sidecar of RIG.glb. */
export function fbxSidecarFor(rigPath: string): string {
  return join(dirname(rigPath), `${basename(rigPath, extname(rigPath))}.rig.json`);
}

export async function exportFbx(options: { rigPath: string; rigDefPath?: string; curves: CurvesFile; out: string }) {
  const { rigPath, curves, out } = options;
  if (!FBX_RIGS.includes(extname(rigPath).toLowerCase())) {
    throw new Error(`--format fbx writes onto the studio's own rig: --rig must be an ${FBX_RIGS.join(' or ')} file, got ${basename(rigPath)}`);
  }
  const rigDef = options.rigDefPath ?? fbxSidecarFor(rigPath);
  if (options.rigDefPath && !existsSync(rigDef)) throw new Error(`${rigDef}: no such file`);
  const dir = mkdtempSync(join(tmpdir(), 'glissoir-fbx-'));
  try {
    // The add-on reads glissoir.curves JSON: a curves CSV is passed on in that form.
    const curvesJson = join(dir, 'curves.json');
    writeFileSync(curvesJson, writeCurvesJson(curves.curves, null, curves.corrections, curves.solve));
    const args = [rigPath, curvesJson, out, ...(existsSync(rigDef) ? [rigDef] : [])];
    const report = await runBlenderScript<BlenderExportReport>('export_fbx.py', args);
    return { ...report, sidecar: existsSync(rigDef) ? basename(rigDef) : null };
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
