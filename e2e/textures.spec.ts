// Textured rigs in the app (issue 30 item 2): facecap's KTX2 texture transcoded by three's KTX2Loader with the Basis
// transcoder from our own origin (web/src/rig/ktx2-textures.ts) under the app's CSP, and PNG / JPEG textured rigs
// (facecap re-textured, web/src/rig/fixtures) opened by the user. The face on screen is textured: its pixels change
// when the texture is taken off (the base colour alone is white, lit), and vary more with it.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { DIST_DIR, serveStatic } from './static-server';
import { callHook, expect, readCanvasRegion, settle, test, watchConsole, type Page, type Rect } from './support';

interface Hook {
  faceRect(): Rect | null;
  rigTextures(): { mesh: string; slot: string; type: string; width: number; height: number }[];
  showRigTextures(on: boolean): void;
  timeRigLoad(file: string, textures: 'warm' | 'cold' | 'skipped'): Promise<{ milliseconds: number; notes: string[] }>;
  state(): { rig: { state: string; notes?: string[] } };
}

/** The middle of the face box on screen (brows to mouth, between the cheeks): mean RGB, the luminance's spread. */
async function facePixels(page: Page): Promise<{ mean: number[]; spread: number; pixels: number[] }> {
  const face = (await callHook(page, null, (g: Hook) => g.faceRect()))!;
  const rect = { x: face.x + face.width * 0.25, y: face.y + face.height * 0.25, width: face.width * 0.5, height: face.height * 0.5 };
  const pixels = await readCanvasRegion(page, rect);
  const n = pixels.length / 4;
  const mean = [0, 1, 2].map((c) => pixels.reduce((sum, v, i) => (i % 4 === c ? sum + v : sum), 0) / n);
  const luminance = Array.from({ length: n }, (_, i) => 0.299 * pixels[4 * i] + 0.587 * pixels[4 * i + 1] + 0.114 * pixels[4 * i + 2]);
  const average = luminance.reduce((a, b) => a + b, 0) / n;
  const spread = Math.sqrt(luminance.reduce((a, b) => a + (b - average) ** 2, 0) / n);
  return { mean, spread, pixels };
}

async function texturedAgainstPlain(page: Page, name: string, info: { outputPath(name: string): string }) {
  await settle(page);
  await page.getByTestId('viewer-canvas').screenshot({ path: info.outputPath(`${name}-textured.png`) });
  const textured = await facePixels(page);
  await callHook(page, null, (g: Hook) => g.showRigTextures(false));
  await settle(page);
  await page.getByTestId('viewer-canvas').screenshot({ path: info.outputPath(`${name}-untextured.png`) });
  const plain = await facePixels(page);
  await callHook(page, null, (g: Hook) => g.showRigTextures(true));
  await settle(page);
  let change = 0;
  for (let i = 0; i < textured.pixels.length; i++) if (i % 4 !== 3) change += Math.abs(textured.pixels[i] - plain.pixels[i]);
  change /= (textured.pixels.length / 4) * 3;
  console.log(`${name}: face mean RGB textured ${textured.mean.map(Math.round)} (luminance spread ${textured.spread.toFixed(1)}), untextured ${plain.mean.map(Math.round)} (spread ${plain.spread.toFixed(1)}); mean change per channel ${change.toFixed(1)}`);
  return { textured, plain, change };
}

test('facecap is textured: its KTX2 texture transcoded from our own origin, under the CSP, without eval', async ({ page, baseURL }, info) => {
  const errors = watchConsole(page);
  const violations: string[] = [];
  page.on('console', (msg) => /Content Security Policy|Refused to/i.test(msg.text()) && violations.push(msg.text()));
  const requested: string[] = [];
  page.on('request', (request) => requested.push(request.url()));
  await page.goto('/');
  await expect(page.getByTestId('rig-status')).toContainText('52 morph targets');
  await expect.poll(() => callHook(page, null, (g: Hook) => g.rigTextures().length)).toBeGreaterThan(0);
  const textures = await callHook(page, null, (g: Hook) => g.rigTextures());
  // One KTX2 image, one material shared by the head, the eyes and the teeth.
  expect(new Set(textures.map((t) => `${t.slot} ${t.type} ${t.width}×${t.height}`))).toEqual(new Set(['map compressed 1024×1024']));
  expect(textures.length).toBe(4);
  expect((await callHook(page, null, (g: Hook) => g.state())).rig.notes ?? []).not.toContainEqual(expect.stringMatching(/skipped/));
  const origin = new URL(baseURL!).origin;
  expect(requested).toContain(`${origin}/basis/basis_transcoder.wasm`);
  expect(requested).toContain(`${origin}/basis/ktx2-transcoder.js`);
  expect(requested.filter((u) => /basis_transcoder\.js/.test(u))).toEqual([]); // three's own glue, with its eval, is never fetched

  const { textured, plain, change } = await texturedAgainstPlain(page, 'facecap', info);
  // Untextured the face is the white base colour lit; the texture darkens it to its grey skin and draws the brows,
  // the lids and the nostrils (the screenshots beside the test's output).
  expect(change).toBeGreaterThan(20);
  expect(textured.mean[1]).toBeLessThan(plain.mean[1] - 20);

  // Load time of the same file: the texture transcoded by a new loader (its worker and transcoder started), by the
  // app's (already started), or skipped.
  const times = { cold: [] as number[], warm: [] as number[], skipped: [] as number[] };
  for (let i = 0; i < 3; i++) {
    for (const mode of ['cold', 'warm', 'skipped'] as const) {
      const load = await callHook(page, null, (g: Hook, m) => g.timeRigLoad('facecap.glb', m), mode);
      expect(load.notes.some((n) => /skipped/.test(n))).toBe(mode === 'skipped');
      times[mode].push(load.milliseconds);
    }
  }
  const list = (ms: number[]) => ms.map(Math.round).join(', ');
  console.log(`facecap.glb load, ms: texture transcoded, new loader ${list(times.cold)}; the app's loader ${list(times.warm)}; texture skipped ${list(times.skipped)}`);
  expect(violations).toEqual([]);
  expect(errors).toEqual([]);
});

test('a PNG- and a JPEG-textured rig opened by the user are textured', async ({ page }, info) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('rig-status')).toContainText('52 morph targets');
  for (const [file, format] of [['facecap-png.glb', 'png'], ['facecap-jpeg.glb', 'jpeg']]) {
    await page.getByTestId('rig-file-input').setInputFiles(`web/src/rig/fixtures/${file}`);
    await expect(page.getByTestId('rig-status')).toContainText(new RegExp(`^${file}: .*52 morph targets`));
    const textures = await callHook(page, null, (g: Hook) => g.rigTextures());
    expect(new Set(textures.map((t) => `${t.slot} ${t.type} ${t.width}×${t.height}`))).toEqual(new Set(['map image 512×512']));
    const { change } = await texturedAgainstPlain(page, format, info);
    expect(change).toBeGreaterThan(20);
  }
  expect(errors).toEqual([]);
});

// A host that sends the app's CSP as a header gives it to every file, the transcoder's worker included (a page's
// <meta> policy does not reach a worker loaded from a URL): the texture is still transcoded — the worker's glue
// needs no eval — and nothing is refused.
test('facecap is textured when the host sends the CSP as a header, which reaches the transcoder worker', async ({ page }) => {
  const csp = /http-equiv="Content-Security-Policy" content="([^"]+)"/.exec(readFileSync(join(DIST_DIR, 'index.html'), 'utf8'))![1].replace(/&#39;/g, "'");
  expect(csp).not.toContain("'unsafe-eval'");
  const server = await serveStatic(DIST_DIR, '/glissoir/', { 'Content-Security-Policy': csp });
  const errors = watchConsole(page);
  const violations: string[] = [];
  page.on('console', (msg) => /Content Security Policy|Refused to/i.test(msg.text()) && violations.push(msg.text()));
  try {
    await page.goto(server.url);
    await expect(page.getByTestId('rig-status')).toContainText('52 morph targets');
    await expect.poll(() => callHook(page, null, (g: Hook) => g.rigTextures().length)).toBe(4);
    expect((await callHook(page, null, (g: Hook) => g.rigTextures()))[0]).toMatchObject({ slot: 'map', type: 'compressed', width: 1024 });
    expect(violations).toEqual([]);
    expect(errors).toEqual([]);
  } finally {
    await server.close();
  }
});
