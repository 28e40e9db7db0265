// A static file server for the e2e specs, written for them: the built dist/ served under a sub-path, as a plain
// static host would (no SPA fallback, no server code, nothing outside the sub-path), so a spec proves the site
// finds every file relative to its page. It records the requests it saw outside the sub-path.
import { createReadStream, existsSync, statSync } from 'node:fs';
import { createServer } from 'node:http';
import type { AddressInfo } from 'node:net';
import { extname, join, normalize, sep } from 'node:path';

const TYPES: Record<string, string> = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
  '.glb': 'model/gltf-binary',
  '.csv': 'text/csv; charset=utf-8',
  '.md': 'text/markdown; charset=utf-8',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
};

/** The dist folder the Playwright web server built (playwright.config.ts: GLISSOIR_DIST_DIR is relative to web/). */
export const DIST_DIR = join(process.cwd(), 'web', process.env.GLISSOIR_DIST_DIR ?? '../dist');

export interface StaticServer {
  /** The site's address, ending with the sub-path and its slash. */
  url: string;
  /** Requests for paths outside the sub-path (a file the site looked for at the host's root). */
  outside: string[];
  /** Stops serving and drops open connections: the network is gone for the page. */
  close(): Promise<void>;
}

/** `headers`: sent with every file besides the type (e.g. a Content-Security-Policy, which then reaches workers too). */
export async function serveStatic(root: string, prefix: string, headers: Record<string, string> = {}): Promise<StaticServer> {
  const outside: string[] = [];
  const server = createServer((request, response) => {
    const path = decodeURIComponent(new URL(request.url ?? '/', 'http://host').pathname);
    if (!path.startsWith(prefix)) {
      outside.push(path);
      response.writeHead(404).end();
      return;
    }
    let file = normalize(join(root, path.slice(prefix.length)));
    if (file !== root && !file.startsWith(root + sep)) {
      response.writeHead(403).end();
      return;
    }
    if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
    if (!existsSync(file) || !statSync(file).isFile()) {
      response.writeHead(404).end();
      return;
    }
    response.writeHead(200, { 'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream', 'Cache-Control': 'no-cache', ...headers });
    createReadStream(file).pipe(response);
  });
  await new Promise<void>((ready) => server.listen(0, '127.0.0.1', ready));
  const { port } = server.address() as AddressInfo;
  return {
    url: `http://127.0.0.1:${port}${prefix}`,
    outside,
    close: () =>
      new Promise<void>((closed) => {
        server.close(() => closed());
        server.closeAllConnections();
      }),
  };
}
