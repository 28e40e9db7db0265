/// <reference types="vitest/config" />
import { defineConfig, type Plugin } from 'vite';
import react from '@vitejs/plugin-react';
import { VitePWA } from 'vite-plugin-pwa';
import { CONTENT_SECURITY_POLICY } from './web/src/content-security-policy';
import { basisTranscoderPlugin } from './web/src/rig/vite-basis-plugin';
import { trackerPlugin } from './web/src/tracking/vite-tracker-plugin';

// The built app's Content-Security-Policy (web/src/content-security-policy.ts): no eval, no inline script. The dev
// server is left without it: its React refresh preamble is an inline script. The face tracker's document has the
// same policy (web/src/tracking/tracker-page.ts): its Face Mesh glue is rewritten without eval at build time.
export { CONTENT_SECURITY_POLICY };

function contentSecurityPolicy(): Plugin {
  return {
    name: 'glissoir-csp',
    apply: 'build',
    transformIndexHtml: () => [
      { tag: 'meta', attrs: { 'http-equiv': 'Content-Security-Policy', content: CONTENT_SECURITY_POLICY }, injectTo: 'head-prepend' },
    ],
  };
}

// The built site runs from any static host under any path, and offline once loaded: a Workbox service worker
// (vite-plugin-pwa) precaches every file of the build — the app, the solver's .wasm, the demo rigs of public/ and
// whatever else the build holds (other pages, model folders): the pattern is all of dist, not a list that goes
// stale. Its registration is an external script (registerSW.js, 'self' under the CSP: no inline script), with a
// relative scope, so the site works under a sub-path; worker-src 'self' covers the service worker. No web app
// manifest: the site is not offered for installation, it only keeps working without a network.
function offline() {
  return VitePWA({
    injectRegister: 'script-defer',
    registerType: 'autoUpdate',
    manifest: false,
    workbox: {
      globPatterns: ['**/*'],
      // The default (2 MiB) would silently leave big assets (a model's data file) out of the precache.
      maximumFileSizeToCacheInBytes: 64 * 2 ** 20,
      cleanupOutdatedCaches: true,
      // The page of the first visit is taken over as soon as the worker is active, so what it fetches later (another
      // demo rig, once the network is gone) comes from the precache too, without a reload first.
      clientsClaim: true,
      skipWaiting: true,
    },
  });
}

// The app lives in web/ (index.html, src/); static assets (demo rigs) in public/ at the root.
export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  plugins: [react(), contentSecurityPolicy(), trackerPlugin(), basisTranscoderPlugin(), offline()],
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
    // Hang guards, not speed limits (speed is measured by `npm run bench`): a test of the 5,220-frame or the
    // Rocketbox case takes 40-140 s when two suites share two cores, and a time limit must not fail it.
    testTimeout: 300_000,
    hookTimeout: 300_000,
  },
});
