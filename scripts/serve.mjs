// `npm start` after set-up: serves the app with Vite's dev server and prints the URL to open.
import { spawn } from 'node:child_process';
import { join } from 'node:path';
import { ROOT, log } from './lib.mjs';

const port = process.env.PORT ?? '5173';
const vite = spawn(process.execPath, [join(ROOT, 'node_modules', 'vite', 'bin', 'vite.js'), '--host', '127.0.0.1', '--port', port], {
  cwd: ROOT,
  stdio: ['inherit', 'pipe', 'inherit'],
});
vite.stdout.on('data', (chunk) => {
  const text = chunk.toString();
  process.stdout.write(text);
  const url = text.match(/http:\/\/127\.0\.0\.1:\d+\//);
  if (url) log(`Glissoir is running at ${url[0]} (demo rig: facecap) — Ctrl+C to stop`);
});
vite.on('exit', (code) => process.exit(code ?? 0));
for (const signal of ['SIGINT', 'SIGTERM']) process.on(signal, () => vite.kill(signal));
