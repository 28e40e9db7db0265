import { expect, test, watchConsole } from './support';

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

// The face tracker needs 'unsafe-eval' (MediaPipe's emscripten glue): it runs in its own document, sandboxed with
// scripts only, so it has an opaque origin — no access to the app's storage or DOM — and its own CSP; the app's
// page keeps refusing eval while it runs, and nothing is fetched from another origin (docs/tracking.md).
test('the face tracker runs isolated: sandboxed, opaque origin, its own CSP; the app page still refuses eval', async ({ page, baseURL }) => {
  const origin = new URL(baseURL!).origin;
  const foreign: string[] = [];
  page.on('request', (request) => {
    const url = new URL(request.url());
    if (url.protocol !== 'data:' && url.protocol !== 'blob:' && url.origin !== origin) foreign.push(request.url());
  });
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await page.getByTestId('video-file-input').setInputFiles('../shared/data/video/single_face.mp4');
  await expect(page.getByTestId('video-message')).toContainText('72 frames', { timeout: 30_000 });
  await page.getByTestId('video-track').click();
  const frameElement = page.locator('iframe.tracker-frame');
  await expect(frameElement).toHaveCount(1);
  expect(await frameElement.getAttribute('sandbox')).toBe('allow-scripts');
  // While the tracker works (frames coming back), look inside it.
  await expect(page.getByTestId('video-track-progress')).toContainText('frames/s', { timeout: 60_000 });
  const tracker = page.frames().find((f) => f.url().endsWith('/tracker.html'))!;
  expect(tracker).toBeTruthy();
  const inside = await tracker.evaluate(() => {
    const attempt = (f: () => unknown) => {
      try {
        f();
        return 'allowed';
      } catch (e) {
        return (e as Error).name;
      }
    };
    return {
      origin: self.origin,
      csp: document.querySelector('meta[http-equiv="Content-Security-Policy"]')?.getAttribute('content') ?? '',
      storage: attempt(() => window.localStorage.length),
      indexedDB: attempt(() => indexedDB.open('glissoir')),
      parentDocument: attempt(() => window.parent.document.title),
    };
  });
  expect(inside.origin).toBe('null');
  expect(inside.csp).toContain("'unsafe-eval'");
  expect(inside.csp).toContain("default-src 'none'");
  expect(inside.storage).toBe('SecurityError');
  expect(inside.indexedDB).toBe('SecurityError');
  expect(inside.parentDocument).toBe('SecurityError');
  // The app's own page refuses eval, as before. (DevTools' own evaluation is exempt from the CSP, so the string runs
  // from a timer, as page code would: the browser blocks it and reports the violation.)
  await page.evaluate(() => {
    const w = window as unknown as { __violations: string[]; __evalRan?: boolean };
    w.__violations = [];
    document.addEventListener('securitypolicyviolation', (e) => w.__violations.push(`${e.effectiveDirective} ${e.blockedURI}`));
    (setTimeout as unknown as (code: string, ms: number) => void)('window.__evalRan = true', 0);
  });
  await expect.poll(() => page.evaluate(() => (window as unknown as { __violations: string[] }).__violations)).toEqual(['script-src eval']);
  expect(await page.evaluate(() => (window as unknown as { __evalRan?: boolean }).__evalRan)).toBeUndefined();
  await expect.poll(async () => page.locator('iframe.tracker-frame').count(), { timeout: 120_000 }).toBe(0);
  await expect(page.getByTestId('video-track-message')).toContainText('tracked 72 frames');
  expect(foreign).toEqual([]);
});
