// Every step's primary action is on screen without scrolling, at 1280×800 and at 1920×1080: the workflow bar at the
// top of the side panel names the steps, marks what is done and holds the next step's action — bind, solve, set a
// key, export — and a step's name scrolls its panel into view. Screenshots of each step at both sizes.
import type { Locator } from '@playwright/test';
import { expect, test, type Page, callHook, watchConsole } from './support';

async function inView(page: Page, target: Locator): Promise<void> {
  await expect(target).toBeVisible();
  const box = (await target.boundingBox())!;
  const size = page.viewportSize()!;
  expect(box.x).toBeGreaterThanOrEqual(0);
  expect(box.y).toBeGreaterThanOrEqual(0);
  expect(box.x + box.width).toBeLessThanOrEqual(size.width);
  expect(box.y + box.height).toBeLessThanOrEqual(size.height);
}

for (const [width, height] of [
  [1280, 800],
  [1920, 1080],
] as const) {
  test(`at ${width}×${height} each step's primary action is in view without scrolling`, async ({ page }) => {
    test.setTimeout(180_000);
    const errors = watchConsole(page);
    await page.setViewportSize({ width, height });
    await page.goto('/');
    await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
    const shot = (name: string) => page.screenshot({ path: `test-results/screenshots/layout-${width}x${height}-${name}.png` });

    // Bound already (the demo's map): the next step is Solve, here.
    await expect(page.getByTestId('step-bind')).toHaveText('✓ bind 68/68');
    await expect(page.getByTestId('action-solve')).toBeEnabled({ timeout: 60_000 });
    await inView(page, page.getByTestId('action-solve'));
    await shot('1-solve');
    await page.getByTestId('action-solve').click();
    await expect(page.getByTestId('step-solve')).toHaveText('✓ solve', { timeout: 60_000 });

    // Solved: Set key is here.
    await inView(page, page.getByTestId('action-key'));
    await callHook(page, 'timeline', (t: { seek(f: number): void }) => t.seek(30));
    await callHook(page, null, (g: { setSlider(n: string, v: number): boolean }) => g.setSlider('jawOpen', 0.7));
    await page.getByTestId('action-key').click();
    await expect(page.getByTestId('step-correct')).toHaveText('✓ correct (1 key)');
    await shot('2-corrected');

    // Keyed: Export is here, and takes the user to the export panel.
    await inView(page, page.getByTestId('action-export'));
    await page.getByTestId('action-export').click();
    await expect(async () => inView(page, page.getByTestId('export-panel').getByRole('button').first())).toPass({ timeout: 10_000 });
    await shot('3-export');

    // A take with no map: Bind is here, and turns bind mode on.
    await page.getByTestId('performance-file-input').setInputFiles('../shared/data/mocap/Facial-Sing.c3d');
    await page.getByTestId('import-open').click({ timeout: 30_000 });
    await page.getByTestId('confirm-yes').click({ timeout: 30_000 });
    await expect(page.getByTestId('step-bind')).toHaveText('bind 0/38', { timeout: 30_000 });
    await inView(page, page.getByTestId('action-bind'));
    await page.getByTestId('action-bind').click();
    await expect(page.getByTestId('bind-mode')).toHaveAttribute('aria-pressed', 'true');
    await shot('4-bind');
    expect(errors).toEqual([]);
  });
}
