// Bundles in the real app (docs/bundle.md): the project on screen, with its solve, a key and the reference video,
// saved as one .glissoir.zip and opened in a fresh browser (another context: no autosave, nothing shared) equal to
// the byte; a bad bundle refused naming the entry with the project on screen kept; and the partner round trip — the
// partner opens the studio's bundle, adds two keys and saves a bundle, the studio imports only its corrections,
// sees the two keys, and one undo takes them back; and a bundle made by the CLI opens in the app with its curves.
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { readFileSync, writeFileSync } from 'node:fs';
import type { Browser } from '@playwright/test';
import { unzipSync } from 'fflate';
import { callHook, expect, openFold, test, type Page } from './support';

const CLIP = '../shared/data/video/WolfgangLanger_Pexels.mp4';

interface Hook {
  project: { text(): Promise<{ name: string; text: string }>; ready(): Promise<void> };
  timeline: { keys(): number[]; blendPending(): boolean; seek(frame: number): void; curveValue(slider: string, frame: number): number | null };
  setSlider(name: string, value: number): boolean;
}
const hook = <T, A = undefined>(page: Page, fn: (g: Hook, arg: A) => T, arg?: A) => callHook(page, null, fn, arg);

async function openApp(page: Page): Promise<void> {
  page.on('pageerror', (e) => console.log('PAGEERROR', e.message));
  await page.goto('/');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready', { timeout: 30_000 });
  await expect(page.getByTestId('performance-status')).toContainText('openface-test.csv: 68 points, 100 frames');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await hook(page, (g) => g.project.ready());
  // The solve's settings are folded by default.
  await openFold(page, 'solve-settings');
}

async function solve(page: Page): Promise<void> {
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 120_000 });
}

/** Poses jawOpen at `frame` and keys it (K), as an artist does; resolves once the re-blend is on the timeline. */
async function key(page: Page, frame: number, jaw: number): Promise<void> {
  await hook(page, (g, f) => g.timeline.seek(f), frame);
  await hook(page, (g, v) => g.setSlider('jawOpen', v), jaw);
  await page.getByTestId('timeline-canvas').hover();
  await page.keyboard.press('k');
  await expect.poll(() => hook(page, (g) => g.timeline.keys())).toContain(frame);
  await expect.poll(() => hook(page, (g) => g.timeline.blendPending()), { timeout: 60_000 }).toBe(false);
}

async function saveBundle(page: Page, path: string): Promise<Buffer> {
  const download = page.waitForEvent('download');
  await page.getByTestId('bundle-save').click();
  const file = await download;
  expect(file.suggestedFilename()).toBe('openface-test.glissoir.zip');
  await file.saveAs(path);
  await expect(page.getByTestId('project-message')).toContainText('saved openface-test.glissoir.zip');
  return readFileSync(path);
}

/** The project as Save project writes it, without what may differ between two saves of the same project. */
async function projectOf(page: Page) {
  const doc = JSON.parse((await hook(page, (g) => g.project.text())).text);
  delete doc.savedAt;
  return doc;
}

async function freshPage(browser: Browser): Promise<Page> {
  const page = await (await browser.newContext()).newPage();
  await openApp(page);
  return page;
}

test('a bundle opens in a fresh browser equal to the project saved: curves, keys, settings, map, take, video and its sync', async ({ page, browser }, info) => {
  await openApp(page);
  await page.getByTestId('video-file-input').setInputFiles(CLIP);
  await expect(page.getByTestId('video-message')).toContainText('WolfgangLanger_Pexels.mp4: 640×360, 19.69 s', { timeout: 30_000 });
  await page.getByTestId('video-offset').fill('6');
  await page.getByTestId('solve-method').selectOption('fast');
  await solve(page);
  await key(page, 40, 0.7);
  const studio = await projectOf(page);
  expect(studio.video).toMatchObject({ name: 'WolfgangLanger_Pexels.mp4', offsetFrames: 6 });
  const path = info.outputPath('studio.glissoir.zip');
  const bytes = await saveBundle(page, path);
  // The video in the bundle the app wrote is the file, byte for byte.
  expect(Buffer.compare(Buffer.from(unzipSync(bytes)['video/WolfgangLanger_Pexels.mp4']), readFileSync(CLIP))).toBe(0);

  const other = await freshPage(browser);
  const started = Date.now();
  await other.getByTestId('bundle-file-input').setInputFiles(path);
  await expect(other.getByTestId('project-message')).toContainText('opened studio.glissoir.zip: rig facecap.glb, openface-test.csv (100 frames), 68 of 68 points bound, 1 correction key');
  await expect(other.getByTestId('video-message')).toContainText('WolfgangLanger_Pexels.mp4: 640×360', { timeout: 30_000 });
  // A figure, not an assertion (shared machines, software WebGL): from the file picked to the project and video on screen.
  console.log(`bundle of ${(bytes.length / 1e6).toFixed(2)} MB opened in the app in ${Date.now() - started} ms (read, checked, restored, video probed)`);
  const opened = await projectOf(other);
  // The same rig, by its bytes (the fresh app had the demo rig open already, with the same SHA-256: it stays).
  expect(opened.rig).toMatchObject({ name: 'facecap.glb', sha256: studio.rig.sha256 });
  // Everything else is the same to the byte (the curves, keys and samples are base64 doubles and floats: equal
  // text is equal values), and the video is the same file (its SHA-256) with the same rate and offset.
  for (const part of ['performance', 'map', 'solveSettings', 'corrections', 'results', 'video']) expect(opened[part], part).toEqual(studio[part]);
  expect(await hook(other, (g) => g.timeline.keys())).toEqual([40]);

  // A bad bundle changes nothing in the project open: refused, naming the entry.
  const cut = bytes.subarray(0, bytes.length - 4000);
  await other.getByTestId('bundle-file-input').setInputFiles({ name: 'cut.glissoir.zip', mimeType: 'application/zip', buffer: cut });
  await expect(other.getByTestId('project-message')).toHaveText(/^cut\.glissoir\.zip: video\/WolfgangLanger_Pexels\.mp4: not a complete zip archive .* — the current project is unchanged$/);
  expect(await projectOf(other)).toEqual(opened);

  // Dropped on the app, a bundle opens as a bundle (not as a rig or a take); with the video closed first, undo
  // closes the bundle's video again and redo brings it back (the project document names the video, it does not hold it).
  await other.getByTestId('video-close').click();
  await expect(other.getByTestId('reference-video')).toHaveCount(0);
  await other.evaluate(async (data) => {
    const dt = new DataTransfer();
    dt.items.add(new File([new Uint8Array(data)], 'dropped.glissoir.zip'));
    window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, Array.from(bytes));
  // Over solved curves and a key, it asks first.
  await expect(other.getByTestId('confirm-dialog')).toBeVisible();
  await other.getByTestId('confirm-yes').click();
  await expect(other.getByTestId('project-message')).toContainText('opened dropped.glissoir.zip');
  await expect(other.getByTestId('reference-video')).toHaveCount(1);
  await expect(other.getByTestId('history-undo')).toHaveText('undo: open project dropped.glissoir.zip');
  await other.getByTestId('history-undo').click();
  await expect(other.getByTestId('reference-video')).toHaveCount(0);
  expect(await projectOf(other)).toEqual({ ...opened, video: undefined }); // no video named: the one before the bundle
  await other.getByTestId('history-redo').click();
  await expect(other.getByTestId('reference-video')).toHaveCount(1);
  await expect.poll(async () => (await projectOf(other)).video).toEqual(opened.video);
});

test('partner round trip: the partner adds two keys to the studio bundle, the studio imports only the corrections, undo removes them', async ({ page, browser }, info) => {
  await openApp(page);
  await solve(page);
  // The studio's note to the partner travels in the bundle.
  await page.locator('.bundle-notes summary').click();
  await page.getByTestId('bundle-notes').fill('jaw too open around frame 30; check 70');
  const sent = info.outputPath('studio.glissoir.zip');
  await saveBundle(page, sent);

  const partner = await freshPage(browser);
  await partner.getByTestId('bundle-file-input').setInputFiles(sent);
  await expect(partner.getByTestId('project-message')).toContainText('opened studio.glissoir.zip');
  await expect(partner.getByTestId('project-message')).toContainText('note: “jaw too open around frame 30; check 70”');
  await expect(partner.getByTestId('bundle-notes')).toHaveValue('jaw too open around frame 30; check 70');
  await partner.getByTestId('bundle-notes').fill('jaw fixed at 30, 70 keyed');
  await solve(partner);
  await key(partner, 30, 0.8);
  await key(partner, 70, 0.1);
  const back = info.outputPath('partner.glissoir.zip');
  await saveBundle(partner, back);

  // The partner's answer is in the bundle that came back.
  const manifest = JSON.parse(Buffer.from(unzipSync(new Uint8Array(readFileSync(back)))['manifest.json']).toString('utf8')) as { notes?: string };
  expect(manifest.notes).toBe('jaw fixed at 30, 70 keyed');
  // Meanwhile the studio changed a setting: importing corrections takes only the keys.
  await page.getByTestId('solve-method').selectOption('reference');
  await page.getByTestId('corrections-import-input').setInputFiles(back);
  await expect(page.getByTestId('project-message')).toContainText('imported from partner.glissoir.zip: new keys at frames 30, 70');
  expect(await hook(page, (g) => g.timeline.keys())).toEqual([30, 70]);
  await expect(page.getByTestId('solve-method')).toHaveValue('reference');
  // Re-blended like keys set here: the shown curves take the partner's poses at the key frames.
  await expect.poll(() => hook(page, (g) => g.timeline.blendPending()), { timeout: 60_000 }).toBe(false);
  expect(await hook(page, (g) => g.timeline.curveValue('jawOpen', 30))).toBeCloseTo(0.8, 6);
  await expect(page.getByTestId('history-undo')).toHaveText('undo: import 2 keys from partner.glissoir.zip');
  await page.getByTestId('history-undo').click();
  await expect.poll(() => hook(page, (g) => g.timeline.keys())).toEqual([]);

  // Importing again over one key of our own at frame 30: the partner's key wins there, and that is said.
  await key(page, 30, 0.3);
  await page.getByTestId('corrections-import-input').setInputFiles(back);
  await expect(page.getByTestId('project-message')).toContainText("new keys at frames 70; the partner's key replaced ours at frames 30 (keyed on both sides)");
  expect(await hook(page, (g) => g.timeline.keys())).toEqual([30, 70]);

  // Corrections for another take (here the same points at another rate) are refused, nothing imported.
  const other = JSON.parse((await hook(partner, (g) => g.project.text())).text);
  other.performance.fps = 25;
  await page.getByTestId('corrections-import-input').setInputFiles({ name: 'other.glissoir.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(other)) });
  await expect(page.getByTestId('project-message')).toHaveText(
    /^other\.glissoir\.json: its take \(openface-test\.csv, 100 frames at 25 fps, content [0-9a-f]{8}…\) is not the take open here \(openface-test\.csv, 100 frames at 30 fps, content [0-9a-f]{8}…\): its keys would land on other frames — no keys were imported$/,
  );
  expect(await hook(page, (g) => g.timeline.keys())).toEqual([30, 70]);
});

test('CLI → bundle → app: a bundle made by glissoir bundle create opens with the CLI’s curves to 1e-9, its key and the video bytes', async ({ page }, info) => {
  const rigs = (name: string) => `public/rigs/${name}`;
  const files = ['--rig', rigs('facecap.glb'), '--performance', rigs('facecap-track-97.csv'), '--map', rigs('facecap97-facecap.map.json')];
  const keys = info.outputPath('keys.json');
  writeFileSync(keys, JSON.stringify({ corrections: [{ frame: 100, values: { jawOpen: 0.55 } }] }));
  const curvesPath = info.outputPath('cli.curves.json');
  const bundlePath = info.outputPath('cli.glissoir.zip');
  const cli = (args: string[]) => execFileSync(process.execPath, ['bin/glissoir.mjs', ...args], { encoding: 'utf8' });
  cli(['solve', ...files, '--corrections', keys, '--out', curvesPath]);
  cli(['bundle', 'create', ...files, '--curves', curvesPath, '--video', CLIP, '--video-fps', '25', '--video-offset', '-2', '--out', bundlePath]);

  await openApp(page);
  await page.getByTestId('bundle-file-input').setInputFiles(bundlePath);
  await expect(page.getByTestId('project-message')).toContainText('opened cli.glissoir.zip: rig facecap.glb, facecap-track-97.csv (335 frames), 97 of 97 points bound, 1 correction key, solved curves (52 sliders)');
  await expect(page.getByTestId('video-message')).toContainText('WolfgangLanger_Pexels.mp4: 640×360', { timeout: 30_000 });
  const doc = await projectOf(page);
  // The app's solved curves are the CLI's (frame-major doubles in the project, slider tracks in the curves file).
  const curves = JSON.parse(readFileSync(curvesPath, 'utf8')) as { sliders: { name: string; values: number[] }[] };
  const buf = Buffer.from(doc.results.solved.values, 'base64');
  const values = new Float64Array(buf.buffer, buf.byteOffset, buf.byteLength / 8);
  expect(doc.results.solved.sliderNames).toEqual(curves.sliders.map((c) => c.name));
  let worst = 0;
  curves.sliders.forEach((c, j) => c.values.forEach((v, t) => (worst = Math.max(worst, Math.abs(values[t * 52 + j] - v)))));
  expect(worst).toBeLessThanOrEqual(1e-9);
  expect(doc.corrections.keys.map((k: { frame: number }) => k.frame)).toEqual([100]);
  expect(doc.corrections.keys[0].values[doc.results.solved.sliderNames.indexOf('jawOpen')]).toBe(0.55);
  // The video the app opened is the file, byte for byte (its SHA-256), with the bundle's rate and offset.
  expect(doc.video).toMatchObject({ name: 'WolfgangLanger_Pexels.mp4', sha256: createHash('sha256').update(readFileSync(CLIP)).digest('hex'), fps: 25, offsetFrames: -2 });
});

// The take's own file is kept by the autosave like a user's rig: after a reload a bundle still holds it, byte for byte.
test('a take opened from a file is in a bundle saved after a reload, byte for byte', async ({ page }, info) => {
  await openApp(page);
  const takePath = '../shared/data/OpenFace_Test.csv';
  await page.getByTestId('performance-file-input').setInputFiles(takePath);
  await expect(page.getByTestId('performance-status')).toContainText('OpenFace_Test.csv: 68 points', { timeout: 30_000 });
  await callHook(page, 'project', (p: { flushAutosave(): Promise<void> }) => p.flushAutosave());
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 30_000 });
  await expect(page.getByTestId('performance-status')).toContainText('OpenFace_Test.csv');
  const download = page.waitForEvent('download');
  await page.getByTestId('bundle-save').click();
  const path = info.outputPath('after-reload.glissoir.zip');
  await (await download).saveAs(path);
  const entries = Object.entries(unzipSync(new Uint8Array(readFileSync(path))));
  const take = entries.find(([name]) => name.startsWith('take/'));
  expect(take?.[0]).toBe('take/OpenFace_Test.csv');
  expect(Buffer.from(take![1]).equals(readFileSync(takePath))).toBe(true);
});
