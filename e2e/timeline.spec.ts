import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect, test, type Page } from '@playwright/test';

const HERE = dirname(fileURLToPath(import.meta.url));

interface TimelineHook {
  frame(): number;
  playing(): boolean;
  seek(frame: number): void;
  take(): { frameCount: number; fps: number; source: string } | null;
  solve(): { state: string; [key: string]: unknown };
  sliderNames(): string[];
  curveValue(slider: string, frame: number): number | null;
  solvedValue(slider: string, frame: number): number | null;
  correctionDelta(): number[] | null;
  keys(): number[];
  lastBlendMs(): number | null;
  blendError(): string | null;
}

const timeline = <T>(page: Page, fn: (t: TimelineHook) => T) =>
  page.evaluate((source) => {
    const t = (window as unknown as { __glissoir: { timeline: TimelineHook } }).__glissoir.timeline;
    return new Function('t', `return (${source})(t)`)(t);
  }, fn.toString()) as Promise<Awaited<T>>;

function watchConsole(page: Page): string[] {
  const errors: string[] = [];
  page.on('console', (msg) => msg.type() === 'error' && errors.push(msg.text()));
  page.on('pageerror', (error) => errors.push(error.message));
  return errors;
}

/** facecap's recorded take (shared data) as our curves CSV: real weights to review on the timeline. */
function facecapTakeCsv(): string {
  const lines = readFileSync(join(HERE, '..', '..', 'shared', 'data', 'facecap_weights.csv'), 'utf8').trim().split(/\r?\n/);
  const names = lines[0].split(',').slice(1);
  const rows = lines.slice(1).map((line, t) => {
    const [time, ...values] = line.split(',');
    return [String(t), time, ...values].join(',');
  });
  const dir = join(HERE, '..', 'test-results', 'timeline');
  mkdirSync(dir, { recursive: true });
  const path = join(dir, 'facecap-take.csv');
  writeFileSync(path, `${['frame', 'time_s', ...names].join(',')}\n${rows.join('\n')}\n`);
  return path;
}

test('timeline: curves on the canvas, play with space, step with arrows, timecode at the take rate', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('timeline-frame')).toBeVisible();
  await page.getByTestId('demo-performance-select').selectOption('facecap-track-97');
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(335);

  await page.getByTestId('curves-open').setInputFiles(facecapTakeCsv());
  await expect(page.getByTestId('export-report')).toContainText('335 frames × 52 sliders');
  await expect.poll(() => timeline(page, (t) => t.sliderNames().length)).toBe(52);

  // Arrows step, Space plays and pauses.
  await page.getByTestId('timeline-canvas').click({ position: { x: 200, y: 60 } });
  const clicked = await timeline(page, (t) => t.frame());
  expect(clicked).toBeGreaterThan(0);
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(clicked + 2);
  await page.keyboard.press('Shift+ArrowLeft');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(clicked - 8);
  await page.keyboard.press(' ');
  await expect.poll(() => timeline(page, (t) => t.playing())).toBe(true);
  await page.waitForTimeout(500);
  await page.keyboard.press(' ');
  await expect.poll(() => timeline(page, (t) => t.playing())).toBe(false);
  expect(await timeline(page, (t) => t.frame())).toBeGreaterThan(clicked - 8);

  await timeline(page, (t) => t.seek(60));
  await expect(page.getByTestId('timeline-timecode')).toHaveText(/^00:00:0[12]:\d\d$/);
  // The rig follows the playhead: the slider store holds the curves' values at the frame.
  const jaw = await timeline(page, (t) => t.curveValue('jawOpen', 60));
  await expect
    .poll(() => page.evaluate(() => {
      const g = (window as unknown as { __glissoir: { sliderNames(): string[]; sliderValues(): number[] } }).__glissoir;
      return g.sliderValues()[g.sliderNames().indexOf('jawOpen')];
    }))
    .toBeCloseTo(jaw!, 6);
  await page.screenshot({ path: 'test-results/timeline/timeline-curves.png' });
  expect(errors).toEqual([]);
});
