// The curve editor as an animator reads it: each slider keeps its colour whatever else is shown; the curve under the
// pointer is named and drawn bold; a double-click (or S) shows one curve alone and brings the others back; a key's
// diamond drags to another frame (one undoable edit); "keyed" shows the sliders the keys change; the rows under
// the curves have a legend; ? lists every key.
import { expect, test, type Page, callHook, watchConsole } from './support';

interface TimelineHook {
  seek(frame: number): void;
  keys(): number[];
  blendPending(): boolean;
  selected(): string[];
  canvasPoint(slider: string | null, frame: number): { x: number; y: number } | null;
}
const timeline = <T, A = undefined>(page: Page, fn: (t: TimelineHook, arg: A) => T, arg?: A) => callHook(page, 'timeline', fn, arg);

test('stable colours, a named curve under the pointer, solo, keys dragged in time, a legend and the help overlay', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  const shown = await timeline(page, (t) => t.selected());
  expect(shown.length).toBeGreaterThan(1);

  // A slider's swatch keeps its colour when another curve is added.
  const swatch = (name: string) => page.getByTestId('curve-sliders').locator('.slider-row', { hasText: name }).locator('.swatch');
  const colour = await swatch(shown[0]).evaluate((e) => getComputedStyle(e).backgroundColor);
  await page.getByTestId('curve-sliders').locator('.slider-row', { hasText: 'jawOpen' }).locator('input[type=checkbox]').check();
  expect(await swatch(shown[0]).evaluate((e) => getComputedStyle(e).backgroundColor)).toBe(colour);
  expect(await swatch('jawOpen').evaluate((e) => getComputedStyle(e).backgroundColor)).not.toBe(colour);

  // Hover on a curve: its name and value.
  const p = (await timeline(page, (t, s) => t.canvasPoint(s, 50), 'jawOpen'))!;
  await page.mouse.move(p.x, p.y);
  await expect(page.getByTestId('curve-hover')).toContainText(/jawOpen \d\.\d{3} · frame 50/);

  // Double-click shows it alone; again brings the others back; S does the same.
  await page.mouse.dblclick(p.x, p.y);
  await expect.poll(() => timeline(page, (t) => t.selected())).toEqual(['jawOpen']);
  const q = (await timeline(page, (t, s) => t.canvasPoint(s, 50), 'jawOpen'))!;
  await page.mouse.dblclick(q.x, q.y);
  await expect.poll(() => timeline(page, (t) => t.selected())).toEqual([...shown, 'jawOpen']);
  await page.getByTestId(`solo-${shown[0]}`).click();
  await expect.poll(() => timeline(page, (t) => t.selected())).toEqual([shown[0]]);
  await page.getByTestId(`solo-${shown[0]}`).click();
  await expect.poll(() => timeline(page, (t) => t.selected())).toEqual([...shown, 'jawOpen']);

  // A key, dragged from frame 40 to 60: one edit, undone by Ctrl+Z.
  await timeline(page, (t) => t.seek(40));
  await callHook(page, null, (g: { setSlider(n: string, v: number): boolean }) => g.setSlider('jawOpen', 0.9));
  await page.keyboard.press('k');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([40]);
  await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
  // "keyed" shows the sliders the keys change: here the jaw alone.
  await page.getByTestId('show-keyed').click();
  await expect.poll(() => timeline(page, (t) => t.selected())).toEqual(['jawOpen']);
  await expect(page.getByTestId('track-legend')).toContainText('frames it reaches');
  const from = (await timeline(page, (t) => t.canvasPoint(null, 40)))!;
  const to = (await timeline(page, (t) => t.canvasPoint(null, 60)))!;
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move((from.x + to.x) / 2, from.y, { steps: 3 });
  await page.mouse.move(to.x, to.y, { steps: 3 });
  await expect(page.getByTestId('key-drag')).toHaveText('move key 40 → 60');
  await page.mouse.up();
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([60]);
  await expect(page.getByTestId('history-undo')).toHaveText('undo: move key from frame 40 to 60');
  await page.keyboard.press('Control+z');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([40]);

  // A key at frame 90 of 100 is in view at 1280 px: nothing over the curve editor covers the key row (issue 31 item 8).
  await timeline(page, (t) => t.seek(90));
  await page.keyboard.press('k');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([40, 90]);
  await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
  const key90 = (await timeline(page, (t) => t.canvasPoint(null, 90)))!;
  const covering = await page.evaluate(({ x, y }) => {
    const wrap = document.querySelector('[data-testid="timeline-canvas"]')!.parentElement!;
    return [...wrap.children]
      .filter((e) => e.tagName !== 'CANVAS')
      .filter((e) => {
        const r = e.getBoundingClientRect();
        return x >= r.left - 6 && x <= r.right + 6 && y >= r.top - 7 && y <= r.bottom + 7;
      })
      .map((e) => e.textContent);
  }, key90);
  expect(covering).toEqual([]);
  await expect(page.getByTestId('track-legend')).toBeVisible();
  // The legend beside the transport gives way by whole parts at 1280 px: none of its words is cut.
  const legend = await page.getByTestId('track-legend').evaluate((e) => ({ text: (e as HTMLElement).innerText, scroll: e.scrollWidth, client: e.clientWidth }));
  expect(legend.text).toContain('frames it reaches');
  expect(legend.scroll).toBeLessThanOrEqual(legend.client);
  await page.screenshot({ path: 'test-results/screenshots/curve-editor.png' });

  // ? lists the keys; Esc closes it.
  await page.keyboard.press('?');
  await expect(page.getByTestId('shortcuts-help')).toContainText('drag a key');
  await page.screenshot({ path: 'test-results/screenshots/shortcuts-help.png' });
  await page.keyboard.press('Escape');
  await expect(page.getByTestId('shortcuts-help')).toBeHidden();
  expect(errors).toEqual([]);
});
