// The built site as a static host serves it: dist/ under the sub-path /tools/glissoir/ (e2e/static-server.ts, no
// server code, nothing at the host's root), the workflow's core path there — the demo rig and take, solve, export —
// then the network cut (the server stopped and the browser offline) and the page reloaded: the service worker's
// precache serves the whole app, the solver's WASM and the demo content, and the same path works again; a partner's
// path, offline: the studio's bundle (saved from the site before) opened, a frame keyed, a bundle saved; and a face
// video tracked offline (the tracker's page and Face Mesh's files come from the precache too).
import { readFileSync } from 'node:fs';
import { unzipSync } from 'fflate';
import { callHook, downloadCsvExport, expect, test, watchConsole, type Page } from './support';
import { DIST_DIR, serveStatic } from './static-server';

// The other specs block service workers (playwright.config.ts); this one is about it.
test.use({ serviceWorkers: 'allow' });

async function loadSolveExport(page: Page): Promise<void> {
  await expect(page.getByTestId('solver-status')).toContainText('solver ready', { timeout: 30_000 });
  await expect(page.getByTestId('rig-status')).toContainText('52 morph targets');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  const { fileName, lines: csv } = await downloadCsvExport(page);
  expect(fileName).toMatch(/^openface-test.*\.csv$/);
  expect(csv).toHaveLength(101);
  expect(csv[0].split(',')).toHaveLength(2 + 52);
  await expect(page.getByTestId('export-report')).toContainText('100 frames × 52 sliders');
}

async function saveBundle(page: Page, path: string): Promise<Buffer> {
  const download = page.waitForEvent('download');
  await page.getByTestId('bundle-save').click();
  await (await download).saveAs(path);
  return readFileSync(path);
}

/** The keys a bundle's project holds, by frame. */
function bundleKeys(bundle: Buffer): number[] {
  const entries = unzipSync(new Uint8Array(bundle));
  const name = 'project.glissoir.json';
  const project = JSON.parse(Buffer.from(entries[name]).toString('utf8')) as { corrections: { keys: { frame: number }[] } };
  return project.corrections.keys.map((k) => k.frame);
}

test('the built site runs under a sub-path, and offline once loaded', async ({ page, context }, info) => {
  const server = await serveStatic(DIST_DIR, '/tools/glissoir/');
  const errors = watchConsole(page);
  const foreign: string[] = [];
  page.on('request', (request) => {
    const url = request.url();
    if (!url.startsWith(server.url) && !/^(data|blob):/.test(url)) foreign.push(url);
  });
  try {
    await page.goto(server.url);
    await loadSolveExport(page);
    // The service worker is active (its install precached every file) and controls the page.
    expect(await page.evaluate(async () => (await navigator.serviceWorker.ready).active?.scriptURL)).toBe(`${server.url}sw.js`);
    await expect.poll(() => page.evaluate(() => navigator.serviceWorker.controller?.scriptURL ?? null)).toBe(`${server.url}sw.js`);
    expect(server.outside).toEqual([]);
    expect(foreign).toEqual([]);
    const csp = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
    expect(csp).toContain("worker-src 'self'");
    expect(await page.locator('script:not([src])').count()).toBe(0);
    // The studio's bundle, saved from the site, for the partner below.
    await saveBundle(page, info.outputPath('studio.glissoir.zip'));
  } finally {
    await server.close();
  }
  await context.setOffline(true);
  await page.reload();
  await loadSolveExport(page);
  // A partner with only this browser, offline: opens the studio's bundle, keys a frame, saves a bundle to send back.
  await page.getByTestId('bundle-file-input').setInputFiles(info.outputPath('studio.glissoir.zip'));
  // The solve on screen would be replaced: the app asks first.
  await page.getByTestId('confirm-yes').click();
  await expect(page.getByTestId('project-message')).toContainText('opened studio.glissoir.zip', { timeout: 30_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  await callHook(page, 'timeline', (t: { seek(frame: number): void }) => t.seek(30));
  await callHook(page, null, (g: { setSlider(name: string, value: number): boolean }) => g.setSlider('jawOpen', 0.8));
  await page.getByTestId('timeline-canvas').hover();
  await page.keyboard.press('k');
  await expect.poll(() => callHook(page, 'timeline', (t: { keys(): number[] }) => t.keys())).toEqual([30]);
  await expect.poll(() => callHook(page, 'timeline', (t: { blendPending(): boolean }) => t.blendPending()), { timeout: 60_000 }).toBe(false);
  expect(bundleKeys(await saveBundle(page, info.outputPath('partner.glissoir.zip')))).toEqual([30]);
  // Tracking offline: the tracker's page and the Face Mesh files are the app's own (same origin, the app's policy),
  // so the service worker serves them from its precache like the rest (docs/tracking.md).
  await page.getByTestId('video-file-input').setInputFiles('../shared/data/video/single_face.mp4');
  await expect(page.getByTestId('video-message')).toContainText('72 frames', { timeout: 30_000 });
  await page.getByTestId('video-track').click();
  // The tracked take would replace the keyed solve on screen: the app asks first.
  await page.getByTestId('confirm-yes').click({ timeout: 180_000 });
  await expect(page.getByTestId('video-track-message')).toContainText('tracked 72 frames of single_face.mp4', { timeout: 180_000 });
  await expect(page.getByTestId('video-track-message')).toContainText('a face in 72 (100.0%)');
  expect(errors).toEqual([]);
});
