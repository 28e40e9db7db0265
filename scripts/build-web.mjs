// Builds the app into dist/ unless the sources are unchanged since the last build (content stamp), so that a
// second `npm test` with nothing changed rebuilds nothing.
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, contentHash, log, readStamp, runOrExit, writeStamp } from './lib.mjs';

const distDir = process.env.GLISSOIR_DIST_DIR ? join(ROOT, 'web', process.env.GLISSOIR_DIST_DIR) : join(ROOT, 'dist');
const stampFile = join(distDir, '.glissoir-web.sha256');
const hash = contentHash(['web', 'public', 'vite.config.ts', 'package-lock.json', 'web/src/wasm-build']);
if (readStamp(stampFile) === hash && existsSync(join(distDir, 'index.html'))) {
  log('web build is up to date');
} else {
  log('building the web app (vite build)');
  runOrExit(process.execPath, [join(ROOT, 'node_modules', 'vite', 'bin', 'vite.js'), 'build', '--logLevel', 'warn']);
  writeStamp(stampFile, hash);
}
