// `glissoir convert --in RIG.fbx|RIG.blend|RIG.obj --out RIG.glb [--textures embed|none] [--rig-def P]`: a studio's
// rig as a GLB through Blender (blender/convert.py, Blender 5.0.1 as a Python module): morph targets named as the
// shape keys, the bones and skin, the textures Blender found embedded. When the file carries named pose takes, a
// sidecar proposal NAME.rig.json beside the GLB: one bone slider per take (docs/rigs.md). Prints one JSON report.
import { existsSync, readFileSync } from 'node:fs';
import { basename, dirname, extname, join } from 'node:path';
import { parseArgs } from 'node:util';
import { readGlb } from '../rig/glb-container';
import { sidecarNameFor } from '../rig/load-rig';
import { runBlenderScript } from './blender-runner';

export const CONVERT_USAGE = `usage: glissoir convert --in RIG.fbx|RIG.blend|RIG.obj --out RIG.glb [options]
  --in FILE          the rig: FBX, a .blend, or OBJ (OBJ carries no shape keys)
  --out FILE.glb     the GLB to write
  --textures MODE    embed (default: the textures Blender finds, as PNG/JPEG in the GLB) | none
  --rig-def FILE     where to write the sidecar proposed from the file's pose takes (default: NAME.rig.json beside --out)`;

export const CONVERT_INPUTS = ['.fbx', '.blend', '.obj'];

interface BlenderConvertReport {
  in: string;
  out: string;
  meshes: number;
  shapeKeys: number;
  bones: number;
  missingImages: string[];
  takes: string[];
  sidecar: string | null;
  seconds: { open: number; write: number };
}

/** What the written GLB holds, read back from its JSON: what a user checks before opening it. */
function glbContents(path: string) {
  const bytes = readFileSync(path);
  const { json } = readGlb(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer, basename(path));
  const list = (key: string) => (json[key] as Record<string, unknown>[] | undefined) ?? [];
  return {
    bytes: bytes.byteLength,
    morphTargets: list('meshes').reduce((n, m) => n + (((m.extras as { targetNames?: string[] } | undefined)?.targetNames)?.length ?? 0), 0),
    joints: list('skins').reduce((n, s) => n + (s.joints as number[]).length, 0),
    images: list('images').map((i) => String(i.mimeType ?? 'uri')),
  };
}

export async function convertCommand(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args,
    options: { in: { type: 'string' }, out: { type: 'string' }, textures: { type: 'string' }, 'rig-def': { type: 'string' }, help: { type: 'boolean' } },
    strict: true,
  });
  if (values.help) {
    process.stdout.write(`${CONVERT_USAGE}\n`);
    return 0;
  }
  if (!values.in || !values.out) {
    process.stderr.write(`glissoir convert: missing ${[!values.in && '--in', !values.out && '--out'].filter(Boolean).join(', ')}\n${CONVERT_USAGE}\n`);
    return 2;
  }
  const textures = values.textures ?? 'embed';
  if (textures !== 'embed' && textures !== 'none') {
    process.stderr.write(`glissoir convert: --textures must be embed or none, got "${textures}"\n`);
    return 2;
  }
  if (!CONVERT_INPUTS.includes(extname(values.in).toLowerCase())) {
    process.stderr.write(`glissoir convert: ${basename(values.in)}: not an ${CONVERT_INPUTS.join(', ')} file\n`);
    return 2;
  }
  if (extname(values.out).toLowerCase() !== '.glb') {
    process.stderr.write(`glissoir convert: --out must be a .glb file, got "${values.out}"\n`);
    return 2;
  }
  const sidecar = values['rig-def'] ?? join(dirname(values.out), sidecarNameFor(basename(values.out)));
  // An authored sidecar is never overwritten by a proposal.
  const keep = existsSync(sidecar);
  const started = performance.now();
  const report = await runBlenderScript<BlenderConvertReport>('convert.py', [values.in, values.out, textures, keep ? '' : sidecar]);
  const { missingImages, ...rest } = report;
  const notes = missingImages.map((p) => `texture not found, not embedded: ${p}`);
  if (keep && report.takes.length) notes.push(`${sidecar} exists: the sliders proposed from the takes were not written (give --rig-def to write them elsewhere)`);
  if (extname(values.in).toLowerCase() === '.obj') notes.push('OBJ carries no shape keys: the GLB has no morph targets');
  const seconds = { ...report.seconds, total: (performance.now() - started) / 1000 };
  process.stdout.write(`${JSON.stringify({ ...rest, ...glbContents(values.out), seconds, notes })}\n`);
  return 0;
}
