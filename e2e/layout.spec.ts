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
    const errors = watchConsole(page);
    await page.setViewportSize({ width, height });
    await page.goto('/');
    await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
    const shot = (name: string) => page.screenshot({ path: `test-results/tutorial/layout-${width}x${height}-${name}.png` });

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

// The side panel and the curve editor are resizable: drag a handle (or focus it and press the arrows), the size is
// kept over a reload, a double-click puts the default back; the curve editor's canvas follows its box.
test('the side panel and the curve editor resize by their handles, and keep their sizes over a reload', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const side = page.locator('aside.side-panel');
  const canvas = page.getByTestId('timeline-canvas');
  const width = async () => (await side.boundingBox())!.width;
  const plot = async () => (await canvas.boundingBox())!.height;
  const [w0, h0] = [await width(), await plot()];
  expect(Math.round(w0)).toBe(320);

  // Drag the side panel's handle 200 px to the left: the panel is 200 px wider, the stage 200 px narrower.
  const handle = (await page.getByTestId('splitter-sideWidth').boundingBox())!;
  await page.mouse.move(handle.x + handle.width / 2, handle.y + handle.height / 2);
  await page.mouse.down();
  await page.mouse.move(handle.x + handle.width / 2 - 200, handle.y + handle.height / 2, { steps: 5 });
  await page.mouse.up();
  await expect.poll(width).toBeCloseTo(w0 + 200, 0);
  // Past its limit it stops (720 px), whatever the drag.
  await page.mouse.move(handle.x - 200 + 2, handle.y + 40);
  await page.mouse.down();
  await page.mouse.move(0, handle.y + 40, { steps: 5 });
  await page.mouse.up();
  await expect.poll(width).toBeCloseTo(720, 0);

  // The curve editor's handle, by keyboard: up makes the editor taller, 16 px a press, 64 with Shift.
  await page.getByTestId('splitter-plotHeight').focus();
  await page.keyboard.press('ArrowUp');
  await page.keyboard.press('Shift+ArrowUp');
  await expect.poll(plot).toBeCloseTo(h0 + 80, 0);
  // The arrows moved the handle, not the frame.
  expect(await callHook(page, 'timeline', (t: { frame(): number }) => t.frame())).toBe(0);
  await page.screenshot({ path: 'test-results/screenshots/layout-resized.png' });

  await page.reload();
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await expect.poll(width).toBeCloseTo(720, 0);
  await expect.poll(plot).toBeCloseTo(h0 + 80, 0);
  await page.getByTestId('splitter-sideWidth').dblclick();
  await page.getByTestId('splitter-plotHeight').dblclick();
  await expect.poll(width).toBeCloseTo(w0, 0);
  await expect.poll(plot).toBeCloseTo(h0, 0);
  expect(errors).toEqual([]);
});
