// What the e2e specs share: the `test` they run under (with the opt-in CPU throttle), the console-error watcher, the
// test-hook accessor (window.__glissoir, installed by web/src/testing/test-hook.ts) and canvas read-backs.
import AxeBuilder from '@axe-core/playwright';
import { expect as check, test as base, type CDPSession, type JSHandle, type Page } from '@playwright/test';

export { expect, type Page } from '@playwright/test';

/**
 * GLISSOIR_E2E_CPU_THROTTLE=4 runs every spec with the page's main thread slowed down 4× (CDP
 * Emulation.setCPUThrottlingRate; the solver worker keeps its speed): worker replies then land in other places
 * between the page's steps, which is how the suite is checked for assertions that depend on timing. Off when unset.
 */
export const CPU_THROTTLE = Number(process.env.GLISSOIR_E2E_CPU_THROTTLE ?? 1);

/** Slows the page's main thread `rate` times (1: full speed). The session stays open for the page's life. */
export async function throttleCpu(page: Page, rate: number): Promise<CDPSession> {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setCPUThrottlingRate', { rate });
  return cdp;
}

export const test = base.extend<{ cpuThrottle: number }>({
  cpuThrottle: [
    async ({ page }, use) => {
      if (CPU_THROTTLE > 1) await throttleCpu(page, CPU_THROTTLE);
      await use(CPU_THROTTLE);
    },
    { auto: true },
  ],
});

/** Collects console errors and page errors; a spec ends with `expect(errors).toEqual([])`. */
export function watchConsole(page: Page): string[] {
  const errors: string[] = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') errors.push(msg.text());
  });
  page.on('pageerror', (error) => {
    console.log('PAGEERROR', error.message);
    errors.push(error.message);
  });
  return errors;
}

/**
 * Runs `fn` in the page on the test hook (`part` null) or one of its parts (`__glissoir.timeline`, …). `fn` is
 * serialised, so it sees only its arguments: pass what it needs as `arg`.
 */
export async function callHook<H, T, A = undefined>(page: Page, part: string | null, fn: (hook: H, arg: A) => T, arg?: A): Promise<Awaited<T>> {
  const handle = (await page.evaluateHandle((p) => {
    const root = (window as unknown as { __glissoir: Record<string, unknown> }).__glissoir;
    return p ? root[p] : root;
  }, part)) as JSHandle<H>;
  try {
    return (await handle.evaluate(fn as never, arg as never)) as Awaited<T>;
  } finally {
    await handle.dispose();
  }
}

/** Two animation frames: the render loop has applied what changed and drawn. */
export async function settle(page: Page): Promise<void> {
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(() => done(null)))));
}

export interface Rect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** The viewer canvas's RGBA pixels in a region (CSS pixels), read back through a 2D copy. */
export async function readCanvasRegion(page: Page, rect: Rect): Promise<number[]> {
  return page.evaluate((r) => {
    const canvas = document.querySelector('[data-testid="viewer-canvas"]') as HTMLCanvasElement;
    const copy = document.createElement('canvas');
    copy.width = canvas.clientWidth;
    copy.height = canvas.clientHeight;
    const ctx = copy.getContext('2d')!;
    ctx.drawImage(canvas, 0, 0, copy.width, copy.height);
    const x = Math.max(0, Math.floor(r.x));
    const y = Math.max(0, Math.floor(r.y));
    const data = ctx.getImageData(x, y, Math.max(1, Math.ceil(r.width)), Math.max(1, Math.ceil(r.height))).data;
    return Array.from(data);
  }, rect);
}

/** Exports the curves as CSV from the export panel and reads the download: its suggested name and its lines. */
export async function downloadCsvExport(page: Page): Promise<{ fileName: string; lines: string[] }> {
  await page.getByTestId('export-format').selectOption('csv');
  const download = page.waitForEvent('download');
  await page.getByTestId('export-run').click();
  const file = await download;
  const text = Buffer.concat(await (await file.createReadStream()).toArray()).toString('utf8');
  return { fileName: file.suggestedFilename(), lines: text.trim().split('\n') };
}

/**
 * Opens a fold of the side panel (web/src/ui/Disclosure.tsx: a step's rarely needed settings, closed by default) by
 * its summary, as a user would, unless it is open already; the user's choice is kept over a reload.
 */
export async function openFold(page: Page, id: string): Promise<void> {
  const fold = page.getByTestId(`disclosure-${id}`);
  if (!(await fold.evaluate((d) => (d as HTMLDetailsElement).open))) await fold.locator(':scope > summary').click();
  await check(fold).toHaveAttribute('open', '');
}

/**
 * axe-core's serious and critical violations on the page (or inside `include`), each as "rule: help — first nodes";
 * every violation's rule and impact printed.
 */
export async function seriousAxeViolations(page: Page, include?: string): Promise<string[]> {
  const builder = new AxeBuilder({ page });
  const result = await (include ? builder.include(include) : builder).analyze();
  const bad = result.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
  console.log(`axe: ${result.violations.length} violation rule(s), ${bad.length} serious or critical${result.violations.length ? `: ${result.violations.map((v) => `${v.id} (${v.impact}, ${v.nodes.length})`).join(', ')}` : ''}`);
  return bad.map((v) => `${v.id}: ${v.help} — ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join('; ')}`);
}
