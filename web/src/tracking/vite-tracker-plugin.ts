// Vite plugin: serves and builds the tracker document beside the app (docs/tracking.md). It emits
//   tracker.html       the isolated page with its own CSP (tracker-page.ts),
//   tracker-frame.js   tracker-frame.ts bundled as a classic script (the sandboxed page has an opaque origin, so a
//                      module script would need CORS headers that a static host may not send),
//   mediapipe/*        the pinned @mediapipe/face_mesh files, copied from node_modules (never committed, never
//                      fetched from elsewhere).
// The dev server answers the same paths from memory.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { build, type Plugin } from 'vite';
import { FACE_MESH_FILES } from './tracker-protocol';
import { FACE_MESH_DIR, TRACKER_PAGE, TRACKER_SCRIPT, trackerPageHtml } from './tracker-page';

const here = dirname(fileURLToPath(import.meta.url));

function faceMeshDir(): string {
  const require = createRequire(import.meta.url);
  return dirname(require.resolve('@mediapipe/face_mesh/package.json'));
}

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
          return send(type, readFileSync(join(faceMeshDir(), name)));
        }
        next();
      });
    },
    async generateBundle() {
      this.emitFile({ type: 'asset', fileName: TRACKER_PAGE, source: trackerPageHtml() });
      this.emitFile({ type: 'asset', fileName: TRACKER_SCRIPT, source: await trackerScript() });
      for (const name of FACE_MESH_FILES) {
        this.emitFile({ type: 'asset', fileName: `${FACE_MESH_DIR}${name}`, source: readFileSync(join(faceMeshDir(), name)) });
      }
    },
  };
}
