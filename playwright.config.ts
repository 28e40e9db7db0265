import { defineConfig } from '@playwright/test';
import { CHROMIUM_ARGS, CHROMIUM_PATH } from './web/src/node/chromium';
import { LIVE_CAMERA_FILE } from './e2e/live-camera-file';

// Debian's Chromium, never a downloaded browser; WebGL through SwiftShader (web/src/node/chromium.ts).
// GLISSOIR_E2E_PORT / GLISSOIR_DIST_DIR let several checkouts' runs coexist on one machine.
const PORT = Number(process.env.GLISSOIR_E2E_PORT ?? 4173);
export default defineConfig({
  testDir: 'e2e',
  testMatch: '**/*.spec.ts',
  outputDir: 'test-results/playwright',
  workers: 1,
  // A test's time limit only catches a hang: every step waits on a state. Five minutes, so that a two-page test
  // on a loaded two-core machine is never cut off (the bundle round trip took 84-96 s beside another run); the
  // two longest specs (100,000 frames, tracking a 472-frame clip) set their own.
  timeout: 300_000,
  expect: { timeout: 30_000 },
  reporter: [['list']],
  use: {
    baseURL: `http://127.0.0.1:${PORT}`,
    viewport: { width: 1280, height: 800 },
    launchOptions: { executablePath: CHROMIUM_PATH, args: CHROMIUM_ARGS },
    // The built site's service worker (vite.config.ts) would precache the whole build in every spec's fresh
    // context and take over its requests mid-test; only e2e/static-site.spec.ts, which is about it, allows it.
    serviceWorkers: 'block',
  },
  projects: [
    // live.spec.ts needs its fake camera: its own project below.
    { name: 'chromium', testIgnore: ['live.spec.ts', '*.setup.ts'] },
    // Live mode for real (issue 29): Chromium's fake camera plays a .y4m made from a shared clip by ffmpeg in the
    // set-up project; the spec grants or refuses the camera per context.
    { name: 'live-camera-setup', testMatch: 'live-camera.setup.ts' },
    {
      name: 'live-camera',
      testMatch: 'live.spec.ts',
      dependencies: ['live-camera-setup'],
      use: { launchOptions: { executablePath: CHROMIUM_PATH, args: [...CHROMIUM_ARGS, '--use-fake-device-for-media-stream', `--use-file-for-fake-video-capture=${LIVE_CAMERA_FILE}`] } },
    },
    // The re-blend latency once more without Chromium's deferral of tasks after input (e2e/reblend-latency.spec.ts
    // says why): the two figures side by side in one run.
    {
      name: 'reblend-latency-no-input-deferral',
      testMatch: 'reblend-latency.spec.ts',
      use: { launchOptions: { executablePath: CHROMIUM_PATH, args: [...CHROMIUM_ARGS, '--disable-features=DeferRendererTasksAfterInput'] } },
    },
  ],
  webServer: {
    command: `node scripts/build-web.mjs && node node_modules/vite/bin/vite.js preview --port ${PORT} --strictPort --bypass-lock --outDir ${process.env.GLISSOIR_DIST_DIR ?? '../dist'}`,
    url: `http://127.0.0.1:${PORT}`,
    reuseExistingServer: false,
    timeout: 120_000,
  },
});
