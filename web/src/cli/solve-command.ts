// `glissoir solve --rig R.glb --performance P --map M.json --out C.json [...]` (or `--bundle B.glissoir.zip`): the
// whole retargeting pipeline under Node with the same WASM as the app (web/src/solver/solve-take.ts), writing a
// glissoir.curves file and printing one JSON line: frames, sliders, points, neutral, method, energies (fixed and
// realigned targets), seconds. The work itself is solve-job.ts, which `glissoir batch` runs for each of its takes.
import { createHash } from 'node:crypto';
import { existsSync, readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { parseArgs } from 'node:util';
import { PROJECT_ENTRY } from '../bundle/bundle-manifest';
import { readBundle } from '../bundle/bundle-read';
import { PERFORMANCE_FLAGS, joinAxisArguments } from '../performance/import-args';
import { loadRig, sidecarNameFor } from '../rig/load-rig';
import { loadGlissoirNode } from '../solver/wasm-node';
import { loadJobInputs, parseSolveFlags, solveInputs, solveJobHash, SOLVE_FLAGS, SOLVE_OPTIONS_USAGE, type SolveInputs, type SolveOptions } from './solve-job';

export { parseFrameRange, readCorrections } from './solve-job';

export const SOLVE_USAGE = `usage: glissoir solve --rig R.glb --performance P --map M.json --out C.json [options]
       glissoir solve --bundle B.glissoir.zip --out C.json [options]
  --bundle FILE          a bundle (docs/bundle.md): its rig, take, map, keys and solve options; the options below
                         given as well override the bundle's
  --rig FILE             the glTF/GLB rig
  --rig-def FILE         its sidecar NAME.rig.json (default: next to the rig if it exists)
  --map FILE             correspondence map (glissoir.map JSON)
  --out FILE             curves to write (glissoir.curves JSON)
  --performance FILE     .csv (generic or OpenFace 2.x), .trc, .c3d or MediaPipe .json
${SOLVE_OPTIONS_USAGE}`;

/** What `solve` and `bundle create` read the same way: the rig and its sidecar, the take, the map, the output. */
export const INPUT_FLAGS = {
  ...PERFORMANCE_FLAGS,
  rig: { type: 'string' },
  'rig-def': { type: 'string' },
  map: { type: 'string' },
  out: { type: 'string' },
} as const;

/** --rig-def, or the NAME.rig.json next to the rig when there is one. */
export function sidecarPathFor(rigPath: string, rigDef: string | undefined): string | undefined {
  return rigDef ?? (existsSync(sidecarNameFor(rigPath)) ? sidecarNameFor(rigPath) : undefined);
}

export async function solveCommand(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args: joinAxisArguments(args),
    options: {
      ...SOLVE_FLAGS,
      ...INPUT_FLAGS,
      bundle: { type: 'string' },
      help: { type: 'boolean' },
    },
    strict: true,
  });
  if (values.help) {
    process.stdout.write(`${SOLVE_USAGE}\n`);
    return 0;
  }
  if (values.bundle) {
    // One source for each input: the bundle's, or the files named.
    for (const flag of ['rig', 'rig-def', 'performance', 'map', 'corrections', ...Object.keys(PERFORMANCE_FLAGS)])
      if ((values as Record<string, unknown>)[flag] !== undefined) throw new Error(`--${flag} cannot be given with --bundle: the rig, take, map and keys come from the bundle`);
  } else {
    for (const flag of ['rig', 'performance', 'map'] as const) if (!values[flag]) throw new Error(`--${flag} is required (or --bundle)\n${SOLVE_USAGE}`);
  }
  if (!values.out) throw new Error(`--out is required\n${SOLVE_USAGE}`);
  const api = await loadGlissoirNode();
  if (values.bundle) {
    const { inputs, saved } = await readBundleForSolve(values.bundle);
    const options = parseSolveFlags(values, saved);
    // What decides the output: the bundle's bytes and the options (solve.optionsHash, as for files).
    const hash = createHash('sha256').update(readFileSync(values.bundle)).update(JSON.stringify(options)).digest('hex').slice(0, 16);
    process.stdout.write(`${JSON.stringify(solveInputs(api, inputs, options, values.out, hash))}\n`);
    return 0;
  }
  const options = parseSolveFlags(values);
  const job = { rig: values.rig!, rigDef: values['rig-def'] ?? null, map: values.map!, performance: values.performance!, out: values.out, options };
  process.stdout.write(`${JSON.stringify(solveInputs(api, await loadJobInputs(job), options, job.out, solveJobHash(job)))}\n`);
  return 0;
}

/** A bundle's rig (with its sidecar), decoded take, map and keys (by slider name), and its project's solve settings. */
async function readBundleForSolve(path: string): Promise<{ inputs: SolveInputs; saved: Partial<SolveOptions> }> {
  const name = basename(path);
  const { project, files } = await readBundle(new Uint8Array(readFileSync(path)), name);
  if (!files.rig || !project.rig) throw new Error(`${name}: the bundle holds no rig to solve`);
  if (!project.performance) throw new Error(`${name}: the bundle's project holds no take to solve`);
  if (!project.map) throw new Error(`${name}: the bundle's project holds no correspondence map`);
  const { rig, notes: rigNotes } = await loadRig(bufferOf(files.rig.bytes), files.rig.name, project.rig.sidecar);
  const sliders = project.results?.solved.sliderNames ?? [];
  const keys = project.corrections.keys.map((k) => ({ frame: k.frame, values: Object.fromEntries(sliders.map((n, j) => [n, k.values[j]])) }));
  const performance = project.performance.performance;
  const s = project.solveSettings;
  const k = project.corrections.settings;
  const saved: Partial<SolveOptions> = {
    neutral: s.neutral,
    identity: s.identity,
    neutralFrames: s.neutralFrames ?? null,
    method: s.method,
    realign: s.realignEvery,
    smooth: s.smoothness,
    temporal: s.temporal,
    refineNeutral: s.refineNeutral,
    zoneWeights: { ...s.zoneWeights },
    correctionMode: k.mode,
    teach: k.teach,
    correctionOptions: { threshold: k.threshold, widthFrames: k.widthFrames, radiusScale: k.radiusScale },
  };
  const inputs: SolveInputs = {
    rig, rigName: files.rig.name, rigNotes, map: project.map, mapName: `${name} (map)`, performance, perfName: performance.source,
    keys, keyFile: `${name} (${PROJECT_ENTRY})`, source: { bundle: name },
  };
  return { inputs, saved };
}

const bufferOf = (bytes: Uint8Array) => bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
