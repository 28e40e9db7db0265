import { readdirSync, readFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { CONTENT_SECURITY_POLICY } from '../web/src/content-security-policy';
import { DYNAMIC_CODE } from '../web/src/tracking/face-mesh-glue';
import { DIST_DIR } from './static-server';
import { expect, test, watchConsole, type Page } from './support';

test('the app requests nothing beyond its own origin and runs under a strict CSP', async ({ page, baseURL }) => {
  const errors = watchConsole(page);
  const origin = new URL(baseURL!).origin;
  const foreign: string[] = [];
  const violations: string[] = [];
  page.on('request', (request) => {
    const url = new URL(request.url());
    if (url.protocol === 'data:' || url.protocol === 'blob:') return;
    if (url.origin !== origin) foreign.push(request.url());
  });
  page.on('console', (msg) => {
    if (/Content Security Policy|Refused to/i.test(msg.text())) violations.push(msg.text());
  });
  await page.goto('/');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready');
  await expect(page.getByTestId('rig-status')).toContainText('52 morph targets');
  const csp = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
  expect(csp).toContain("script-src 'self' 'wasm-unsafe-eval'");
  expect(csp).not.toContain('unsafe-inline');
  expect(csp).not.toMatch(/'unsafe-eval'/);
  const inlineScripts = await page.locator('script:not([src])').count();
  expect(inlineScripts).toBe(0);
  expect(foreign).toEqual([]);
  expect(violations).toEqual([]);
  expect(errors).toEqual([]);
});

// The face tracker runs under the app's own policy (docs/tracking.md): Face Mesh's glue is rewritten at build time
// without eval, so its document is a page of the app's origin with the app's CSP; eval is refused there as on the
// app's page, tracking raises no CSP violation, and nothing is fetched from another origin.
test('the face tracker runs under the app policy: same origin, no eval, no violation while it tracks', async ({ page, baseURL }) => {
  const origin = new URL(baseURL!).origin;
  const foreign: string[] = [];
  const refused: string[] = [];
  page.on('request', (request) => {
    const url = new URL(request.url());
    if (url.protocol !== 'data:' && url.protocol !== 'blob:' && url.origin !== origin) foreign.push(request.url());
  });
  page.on('console', (msg) => {
    if (/Content Security Policy|Refused to/i.test(msg.text())) refused.push(msg.text());
  });
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const appPolicy = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
  await page.getByTestId('video-file-input').setInputFiles('../shared/data/video/single_face.mp4');
  await expect(page.getByTestId('video-message')).toContainText('72 frames', { timeout: 30_000 });
  await page.getByTestId('video-track').click();
  const frameElement = page.locator('iframe.tracker-frame');
  await expect(frameElement).toHaveCount(1);
  expect(await frameElement.getAttribute('sandbox')).toBeNull();
  // While the tracker works (Face Mesh loaded, its bindings made, frames coming back), look inside it.
  await expect(page.getByTestId('video-track-progress')).toContainText('frames/s', { timeout: 60_000 });
  expect(refused).toEqual([]);
  const tracker = page.frames().find((f) => f.url().endsWith('/tracker.html'))!;
  expect(tracker).toBeTruthy();
  const inside = await tracker.evaluate(() => ({
    origin: self.origin,
    csp: document.querySelector('meta[http-equiv="Content-Security-Policy"]')?.getAttribute('content') ?? '',
  }));
  expect(inside.origin).toBe(origin);
  expect(inside.csp).toBe(appPolicy);
  expect(inside.csp).not.toContain("'unsafe-eval'");
  // Both documents refuse a string evaluated as code. (DevTools' own evaluation is exempt from the CSP, so the
  // string runs from a timer, as page code would: the browser blocks it and reports the violation.)
  const tryEval = async (target: { evaluate: Page['evaluate'] }) => {
    await target.evaluate(() => {
      const w = window as unknown as { __violations: string[]; __evalRan?: boolean };
      w.__violations = [];
      document.addEventListener('securitypolicyviolation', (e) => w.__violations.push(`${e.effectiveDirective} ${e.blockedURI}`));
      (setTimeout as unknown as (code: string, ms: number) => void)('window.__evalRan = true', 0);
    });
    await expect.poll(() => target.evaluate(() => (window as unknown as { __violations: string[] }).__violations)).toEqual(['script-src eval']);
    expect(await target.evaluate(() => (window as unknown as { __evalRan?: boolean }).__evalRan)).toBeUndefined();
  };
  await tryEval(page);
  await tryEval(tracker);
  await expect.poll(async () => page.locator('iframe.tracker-frame').count(), { timeout: 120_000 }).toBe(0);
  await expect(page.getByTestId('video-track-message')).toContainText('tracked 72 frames');
  await expect(page.getByTestId('video-track-message')).toContainText('a face in 72 (100.0%)');
  // The two refusals above, and nothing else.
  expect(refused).toHaveLength(2);
  for (const message of refused) expect(message).toMatch(/^Evaluating a string as JavaScript violates/);
  expect(foreign).toEqual([]);
});

// No 'unsafe-eval' anywhere in what ships: every HTML page's policy is the app's, no served header relaxes it, and no
// script of the build (the app's, the workers', the tracker's, Face Mesh's rewritten glue) builds code from a string.
test("the build has no 'unsafe-eval' and no eval: its pages, its headers, its scripts", async ({ request }) => {
  const files = readdirSync(DIST_DIR, { recursive: true, withFileTypes: true }).filter((f) => f.isFile()).map((f) => relative(DIST_DIR, join(f.parentPath, f.name)));
  const pages = files.filter((f) => f.endsWith('.html'));
  expect(pages.sort()).toEqual(['index.html', 'tracker.html']);
  // Vite writes attribute values with entities (&#39; for a quote): read the text as the browser would.
  const decoded = (text: string) => text.replace(/&#39;|&#x27;|&quot;|&amp;/g, (e) => ({ '&#39;': "'", '&#x27;': "'", '&quot;': '"', '&amp;': '&' })[e]!);
  for (const name of pages) {
    const html = decoded(readFileSync(join(DIST_DIR, name), 'utf8'));
    const policies = [...html.matchAll(/http-equiv="Content-Security-Policy" content="([^"]*)"/g)].map((m) => m[1]);
    expect(policies, name).toEqual([CONTENT_SECURITY_POLICY]);
    expect(html, name).not.toMatch(/<script(?![^>]*\bsrc=)[^>]*>/);
    const response = await request.get(`/${name}`);
    expect(response.ok(), name).toBe(true);
    expect(response.headers()['content-security-policy'] ?? '', name).not.toContain("'unsafe-eval'");
  }
  const scripts = files.filter((f) => /\.(m?js)$/.test(f));
  expect(scripts).toEqual(expect.arrayContaining(['tracker-frame.js', 'sw.js', 'mediapipe/face_mesh.js', 'mediapipe/face_mesh_solution_simd_wasm_bin.js', 'mediapipe/face_mesh_solution_wasm_bin.js']));
  for (const name of files.filter((f) => /\.(m?js|html|json|webmanifest|txt|md)$/.test(f))) {
    const text = decoded(readFileSync(join(DIST_DIR, name), 'utf8'));
    expect(text.includes("'unsafe-eval'"), name).toBe(false);
    if (scripts.includes(name)) expect(DYNAMIC_CODE.exec(text)?.[0] ?? null, name).toBeNull();
  }
});
