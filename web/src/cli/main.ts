// The headless CLI: the same domain code and WASM solver as the app, under Node. Each command prints one JSON
// object on stdout; errors go to stderr with a non-zero exit code.
import { loadGlissoirNode } from '../solver/wasm-node';
import { performanceCommand } from './performance-command';
import { exportCommand } from './export-command';
import { convertCommand } from './convert-command';
import { rigCommand } from './rig-command';
import { solveCommand } from './solve-command';
import { benchCommand } from './bench-command';
import { batchCommand } from './batch-command';
import { bundleCommand } from './bundle-command';
import { trackCommand } from './track-command';

type Command = (args: string[]) => Promise<number>;

const USAGE = `usage: glissoir <command> [options]
commands:
  version            print the solver's version and build as JSON
  performance        import a performance (--performance FILE) and print its frames, rate, units, dropout
  rig                load a rig (--rig FILE [--rig-def FILE.rig.json]) and print meshes, joints, sliders, linearisation error
  export             write curves as json|csv|glb|livelink (--rig R --curves C --format F [--reduce TOL] --out F),
                     or fbx onto the studio's FBX rig through Blender (--format fbx --rig RIG.fbx)
  convert            a rig from FBX, .blend or OBJ to GLB through Blender (--in RIG.fbx --out RIG.glb
                     [--textures embed|none]); pose takes become a proposed sidecar RIG.rig.json
  track              track a face video headless into a take (VIDEO --out TAKE.json [--max-frames N] [--fps F]):
                     the app's tracker in Debian's Chromium; prints frames, faces, the frames without a face, frames/s
  solve              solve slider curves (--rig R --performance P --map M | --bundle B, --out C.json [--neutral N] [--method fast|reference] ...)
  bundle             create a bundle (rig, take, map, curves, video: one .glissoir.zip) or print one's contents (create | info)
  batch              solve many takes on worker threads (--rig R --map M --performances DIR|GLOB --out DIR
                     [--jobs N] [--force] [solve options], or --manifest takes.json): a JSON line per take;
                     videos among the takes are tracked first (as glissoir track does)
  bench              benchmark reference vs fast, WASM vs native, on a 5,220-frame facecap case, and a 468-point
                     tracked take onto facecap and Rocketbox (JSON figures); --tracked: that take alone;
                     --take FILE: a tracked take of one's own (MediaPipe JSON) onto both rigs as well;
                     --live: that take streamed one frame at a time, as live mode solves it (ms a frame);
                     --batch: takes per hour with glissoir batch on the cores against one after another
  help               this text`;

const commands: Record<string, Command> = {
  performance: performanceCommand,
  export: exportCommand,
  convert: convertCommand,
  rig: rigCommand,
  solve: solveCommand,
  batch: batchCommand,
  track: trackCommand,
  bench: benchCommand,
  bundle: bundleCommand,
  async version() {
    const api = await loadGlissoirNode();
    process.stdout.write(`${JSON.stringify({ version: api.version(), build: api.buildInfo() })}\n`);
    return 0;
  },
  async help() {
    process.stdout.write(`${USAGE}\n`);
    return 0;
  },
};

export async function main(argv: string[]): Promise<number> {
  const [name = 'help', ...rest] = argv;
  const command = commands[name];
  if (!command) {
    process.stderr.write(`glissoir: unknown command "${name}"\n${USAGE}\n`);
    return 2;
  }
  try {
    return await command(rest);
  } catch (error) {
    process.stderr.write(`glissoir ${name}: ${error instanceof Error ? error.message : String(error)}\n`);
    return 1;
  }
}
