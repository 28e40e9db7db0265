// `glissoir solve --rig R.glb --performance P --map M.json --out C.json [...]`: the whole retargeting pipeline under
// Node with the same WASM as the app (web/src/solver/solve-take.ts), writing a glissoir.curves file and printing
// one JSON line: frames, sliders, points, neutral, method, energies (fixed and realigned targets), seconds.
// The work itself is solveJob (solve-job.ts), which `glissoir batch` runs for each of its takes.
import { parseArgs } from 'node:util';
import { joinAxisArguments } from '../performance/import-args';
import { loadGlissoirNode } from '../solver/wasm-node';
import { parseSolveFlags, solveJob, SOLVE_FLAGS, SOLVE_OPTIONS_USAGE } from './solve-job';

export { parseFrameRange, readCorrections } from './solve-job';

export const SOLVE_USAGE = `usage: glissoir solve --rig R.glb --performance P --map M.json --out C.json [options]
  --rig FILE             the glTF/GLB rig
  --rig-def FILE         its sidecar NAME.rig.json (default: next to the rig if it exists)
  --map FILE             correspondence map (glissoir.map JSON)
  --out FILE             curves to write (glissoir.curves JSON)
  --performance FILE     .csv (generic or OpenFace 2.x), .trc, .c3d or MediaPipe .json
${SOLVE_OPTIONS_USAGE}`;

export async function solveCommand(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args: joinAxisArguments(args),
    options: {
      ...SOLVE_FLAGS,
      performance: { type: 'string' },
      rig: { type: 'string' },
      'rig-def': { type: 'string' },
      map: { type: 'string' },
      out: { type: 'string' },
      help: { type: 'boolean' },
    },
    strict: true,
  });
  if (values.help) {
    process.stdout.write(`${SOLVE_USAGE}\n`);
    return 0;
  }
  for (const flag of ['rig', 'performance', 'map', 'out'] as const)
    if (!values[flag]) throw new Error(`--${flag} is required\n${SOLVE_USAGE}`);
  const options = parseSolveFlags(values);
  const api = await loadGlissoirNode();
  const summary = await solveJob(api, { rig: values.rig!, rigDef: values['rig-def'] ?? null, map: values.map!, performance: values.performance!, out: values.out!, options });
  process.stdout.write(`${JSON.stringify(summary)}\n`);
  return 0;
}
