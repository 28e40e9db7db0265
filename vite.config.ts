/// <reference types="vitest/config" />
import { defineConfig, type Plugin } from 'vite';
import react from '@vitejs/plugin-react';
import { trackerPlugin } from './web/src/tracking/vite-tracker-plugin';

// The built app's Content-Security-Policy: nothing beyond its own origin, no eval and no inline script.
// 'wasm-unsafe-eval' only allows compiling WebAssembly (the solver, the meshopt decoder); blob: is where GLTFLoader
// puts embedded images, and media-src blob: is the reference video the user opens (its bytes, never a remote URL).
// The dev server is left without it: its React refresh preamble is an inline script. The face tracker, which needs
// 'unsafe-eval', runs in its own sandboxed document with its own policy (web/src/tracking/tracker-page.ts).
export const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self'",
  "style-src 'self'",
  "img-src 'self' data: blob:",
  "connect-src 'self' data: blob:",
  "media-src 'self' blob:",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
].join('; ');

function contentSecurityPolicy(): Plugin {
  return {
    name: 'glissoir-csp',
    apply: 'build',
    transformIndexHtml: () => [
      { tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CONTENT_SECURITY_POLICY }, injectTo: 'head-prepend' },
    ],
  };
}

// The app lives in web/ (index.html, src/); static assets (demo rigs) in public/ at the root.
export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  plugins: [react(), contentSecurityPolicy(), trackerPlugin()],
  build: {
    outDir: process.env.GLISSOIR_DIST_DIR ?? '../dist',
    emptyOutDir: true,
    target: 'es2022',
  },
  worker: { format: 'es' },
  server: { host: '127.0.0.1', port: 5173, strictPort: false },
  preview: { host: '127.0.0.1', port: 4173, strictPort: true },
  test: {
    root: '.',
    include: ['web/src/**/*.test.ts'],
    environment: 'node',
    testTimeout: 60_000,
  },
});
