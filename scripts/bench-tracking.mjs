// `npm run bench:tracking`: the in-browser face tracker's figures on the real clips (../shared/data/video), printed
// as one JSON line per clip: frames, frames with a face (share), tracking frames/s on this machine's software WebGL,
// and the tracker's load time. It serves the built app (vite preview), drives Debian's Chromium with the test flags
// (playwright.config.ts) and reads the tracker's state from the app's test hook. A figure, not a test: nothing fails.
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { chromium } from '@playwright/test';
import { ROOT, log, runOrExit } from './lib.mjs';

const PORT = Number(process.env.GLISSOIR_BENCH_PORT ?? 4790);
const CLIPS = ['single_face.mp4', 'WolfgangLanger_Pexels.mp4', 'face_noface.mov'];
const VIDEO = join(ROOT, '..', 'shared', 'data', 'video');

runOrExit(process.execPath, [join(ROOT, 'scripts', 'build-web.mjs')]);
const server = spawn(process.execPath, [join(ROOT, 'node_modules', 'vite', 'bin', 'vite.js'), 'preview', '--port', String(PORT), '--strictPort', '--bypass-lock'], { cwd: ROOT, stdio: 'ignore' });
const base = `http://127.0.0.1:${PORT}/`;
for (let i = 0; ; i++) {
  try {
    if ((await fetch(base)).ok) break;
  } catch {
    if (i > 100) throw new Error(`vite preview did not answer on ${base}`);
  }
  await new Promise((resolve) => setTimeout(resolve, 200)); // polling the server's start: not a measured wait
}

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox', '--disable-background-networking'],
});
try {
  for (const clip of CLIPS) {
    const file = join(VIDEO, clip);
    if (!existsSync(file)) {
      log(`${clip}: not in ../shared/data/video, skipped`);
      continue;
    }
    const page = await browser.newPage({ serviceWorkers: 'block' });
    await page.goto(base);
    await page.getByTestId('bound-count').waitFor();
    await page.getByTestId('video-file-input').setInputFiles(file);
    const opened = await page.waitForFunction(() => {
      const text = document.querySelector('[data-testid="video-message"]')?.textContent ?? '';
      return /frames|fps|cannot|could not/.test(text) ? text : null;
    }, null, { timeout: 60_000 });
    const message = await opened.jsonValue();
    if (/cannot|could not/.test(message)) {
      process.stdout.write(`${JSON.stringify({ clip, tracked: false, message })}\n`);
      await page.close();
      continue;
    }
    const start = Date.now();
    await page.getByTestId('video-track').click();
    await page.waitForFunction(() => ['done', 'error', 'cancelled'].includes(window.__glissoir.tracking().phase), null, { timeout: 1_800_000, polling: 500 });
    const state = await page.evaluate(() => window.__glissoir.tracking());
    const frames = state.take?.frames ?? 0;
    const faces = frames - (state.take?.faceless.length ?? frames);
    process.stdout.write(`${JSON.stringify({
      clip,
      tracked: state.phase === 'done',
      frames,
      framesWithFace: faces,
      faceShare: frames ? Number((faces / frames).toFixed(4)) : 0,
      missingRanges: state.missing,
      trackingFramesPerSecond: Number((state.lastTakeFramesPerSecond ?? 0).toFixed(2)),
      wallSeconds: Number(((Date.now() - start) / 1000).toFixed(1)),
      message: state.message,
    })}\n`);
    await page.close();
  }
} finally {
  await browser.close();
  server.kill();
}
