// Vite plugin: serves and builds the tracker document beside the app (docs/tracking.md). It emits
//   tracker.html       the tracker's page, under the app's own policy (tracker-page.ts),
//   tracker-frame.js   tracker-frame.ts bundled as a classic script (an IIFE: Face Mesh's own scripts are classic
//                      and define globals),
//   mediapipe/*        the pinned @mediapipe/face_mesh files from node_modules, each checked against its SHA-256 and
//                      the glue rewritten without eval (face-mesh-glue.ts: another release fails the build, naming
//                      the file); never committed, never fetched from elsewhere.
// The dev server answers the same paths from memory; the CLI's `track` serves `trackerFiles()` (cli/track-command.ts).
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build, type Plugin } from 'vite';
import { faceMeshFile } from './face-mesh-glue';
import { FACE_MESH_FILES } from './tracker-protocol';
import { FACE_MESH_DIR, TRACKER_PAGE, TRACKER_SCRIPT, trackerPageHtml } from './tracker-page';

const here = dirname(fileURLToPath(import.meta.url));

async function bundleTrackerScript(): Promise<string> {
  const result = await build({
    configFile: false,
    logLevel: 'warn',
    publicDir: false,
    build: {
      write: false,
      target: 'es2022',
      minify: true,
      lib: { entry: join(here, 'tracker-frame.ts'), formats: ['iife'], name: 'GlissoirTrackerFrame', fileName: () => TRACKER_SCRIPT },
    },
  });
  const outputs = Array.isArray(result) ? result : [result];
  for (const output of outputs) {
    if (!('output' in output)) continue;
    const chunk = output.output.find((o) => o.type === 'chunk');
    if (chunk && chunk.type === 'chunk') return chunk.code;
  }
  throw new Error('the tracker script did not build');
}

/** Every file of the tracker by its path beside the app's page: the page, its script and the Face Mesh files. */
export async function trackerFiles(): Promise<Map<string, string | Buffer>> {
  const files = new Map<string, string | Buffer>([
    [TRACKER_PAGE, trackerPageHtml()],
    [TRACKER_SCRIPT, await bundleTrackerScript()],
  ]);
  for (const name of FACE_MESH_FILES) files.set(`${FACE_MESH_DIR}${name}`, faceMeshFile(name));
  return files;
}

export function trackerPlugin(): Plugin {
  let script: Promise<string> | null = null;
  const trackerScript = () => (script ??= bundleTrackerScript());
  return {
    name: 'glissoir-tracker',
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        const path = (req.url ?? '').split('?')[0];
        const send = (type: string, body: string | Buffer) => {
          res.setHeader('Content-Type', type);
          res.end(body);
        };
        if (path.endsWith(`/${TRACKER_PAGE}`)) return send('text/html', trackerPageHtml());
        if (path.endsWith(`/${TRACKER_SCRIPT}`)) {
          trackerScript().then((code) => send('text/javascript', code), next);
          return;
        }
        const name = path.split(`/${FACE_MESH_DIR}`)[1];
        if (name && (FACE_MESH_FILES as readonly string[]).includes(name)) {
          const type = name.endsWith('.wasm') ? 'application/wasm' : name.endsWith('.js') ? 'text/javascript' : 'application/octet-stream';
          return send(type, faceMeshFile(name as (typeof FACE_MESH_FILES)[number]));
        }
        next();
      });
    },
    async generateBundle() {
      this.emitFile({ type: 'asset', fileName: TRACKER_PAGE, source: trackerPageHtml() });
      this.emitFile({ type: 'asset', fileName: TRACKER_SCRIPT, source: await trackerScript() });
      for (const name of FACE_MESH_FILES) this.emitFile({ type: 'asset', fileName: `${FACE_MESH_DIR}${name}`, source: faceMeshFile(name) });
    },
  };
}
