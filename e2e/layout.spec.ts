// Every step's primary action is on screen without scrolling, at 1280×800 and at 1920×1080: the workflow bar at the
// top of the side panel names the steps, marks what is done and holds the next step's action — bind, solve, set a
// key, export — and a step's name scrolls its panel into view. Screenshots of each step at both sizes.
import type { Locator } from '@playwright/test';
import { expect, test, type Page, callHook, openFold, seriousAxeViolations, watchConsole } from './support';

async function inView(page: Page, target: Locator): Promise<void> {
  await expect(target).toBeVisible();
  const box = (await target.boundingBox())!;
  const size = page.viewportSize()!;
  expect(box.x).toBeGreaterThanOrEqual(0);
  expect(box.y).toBeGreaterThanOrEqual(0);
  expect(box.x + box.width).toBeLessThanOrEqual(size.width);
  expect(box.y + box.height).toBeLessThanOrEqual(size.height);
}

/**
 * The top bar fits its width and the take's status line is whole (scrollWidth ≤ clientWidth): at 1280 px a long undo
 * label once squeezed it to "o…". Returns the figures for the log.
 */
async function topBarFits(page: Page, statusWhole = true): Promise<string> {
  const m = await page.evaluate(() => {
    const bar = document.querySelector('.top-bar') as HTMLElement;
    const status = document.querySelector('[data-testid="performance-status"]') as HTMLElement;
    const undo = document.querySelector('[data-testid="history-undo"]') as HTMLElement;
    const right = Math.max(...[...bar.querySelectorAll('*')].map((e) => e.getBoundingClientRect().right));
    // The controls left to right in DOM order, each at least 4 px clear of the one before (a squeezed picker's button
    // once ran out of its box, against the next label).
    const controls = [...bar.querySelectorAll('h1, label, button, [data-testid="performance-status"]')].map((e) => ({ name: e.textContent?.trim().slice(0, 24) ?? '', box: e.getBoundingClientRect() }));
    const overlaps = controls.slice(1).flatMap((c, i) => (c.box.left < controls[i].box.right + 4 ? [`${controls[i].name} | ${c.name}: ${(c.box.left - controls[i].box.right).toFixed(1)} px apart`] : []));
    return { text: status.textContent ?? '', scroll: status.scrollWidth, client: status.clientWidth, barScroll: bar.scrollWidth, barClient: bar.clientWidth, right, undo: [undo.scrollWidth, undo.clientWidth], overlaps };
  });
  expect(m.overlaps, 'top bar controls over one another').toEqual([]);
  expect(m.text.length).toBeGreaterThan(0);
  if (statusWhole) expect(m.scroll, `the status "${m.text}" is cut: ${m.scroll} px of text in ${m.client} px`).toBeLessThanOrEqual(m.client);
  // Cut or not, it keeps its 320 px (a longer one, the dropout figures of a C3D, is cut there: its title is whole).
  else expect(m.client).toBeGreaterThanOrEqual(Math.min(m.scroll, 320));
  expect(m.barScroll).toBeLessThanOrEqual(m.barClient);
  expect(m.right).toBeLessThanOrEqual(page.viewportSize()!.width);
  return `status "${m.text}" ${m.scroll} px in ${m.client} px; undo label ${m.undo[0]} px in ${m.undo[1]} px`;
}

/** The workflow bar's four steps on one row, each label whole (the fourth wrapped alone once a key was set). */
async function stepsOnOneRow(page: Page): Promise<void> {
  const steps = await page.evaluate(() =>
    ['bind', 'solve', 'correct', 'export'].map((s) => {
      const b = document.querySelector(`[data-testid="step-${s}"]`) as HTMLElement;
      return { text: b.textContent ?? '', top: Math.round(b.getBoundingClientRect().top), scroll: b.scrollWidth, client: b.clientWidth };
    }),
  );
  for (const step of steps) {
    expect(step.top, `"${step.text}" on the first step's row`).toBe(steps[0].top);
    expect(step.scroll, `"${step.text}" whole`).toBeLessThanOrEqual(step.client);
  }
}

/** A step's panel scrolled to by the workflow bar: its heading in view below the sticky bar, not under it. */
async function belowBar(page: Page, testId: string): Promise<void> {
  await expect(async () => {
    const [top, barBottom] = await page.evaluate((id) => {
      const heading = document.querySelector(`[data-testid="${id}"] h2`) as HTMLElement;
      return [heading.getBoundingClientRect().top, document.querySelector('[data-testid="workflow-bar"]')!.getBoundingClientRect().bottom];
    }, testId);
    expect(top, `${testId}'s heading below the workflow bar`).toBeGreaterThanOrEqual(barBottom - 1);
    expect(top).toBeLessThan(page.viewportSize()!.height);
  }).toPass({ timeout: 10_000 });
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
    console.log(`top bar at ${width}×${height}, opened: ${await topBarFits(page)}`);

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
    // The undo label is long now: it gives way (cut, whole in its tooltip), not the take's status line.
    await expect(page.getByTestId('history-undo')).toHaveText('undo: set key at frame 30');
    await expect(page.getByTestId('history-undo')).toHaveAttribute('title', 'Undo set key at frame 30 (Ctrl+Z)');
    console.log(`top bar at ${width}×${height}, keyed: ${await topBarFits(page)}`);
    await stepsOnOneRow(page);
    await shot('2-corrected');

    // Keyed: Export is here, and takes the user to the export panel.
    await inView(page, page.getByTestId('action-export'));
    await page.getByTestId('action-export').click();
    await expect(async () => inView(page, page.getByTestId('export-panel').getByRole('button').first())).toPass({ timeout: 10_000 });
    await belowBar(page, 'export-panel');
    await shot('3-export');

    // A take with no map: Bind is here, and turns bind mode on.
    await page.getByTestId('performance-file-input').setInputFiles('../shared/data/mocap/Facial-Sing.c3d');
    await page.getByTestId('import-open').click({ timeout: 30_000 });
    await page.getByTestId('confirm-yes').click({ timeout: 30_000 });
    await expect(page.getByTestId('step-bind')).toHaveText('bind 0/38', { timeout: 30_000 });
    // The longest status (the C3D's dropout) beside a long undo label: the bar still fits, nothing overlaps.
    console.log(`top bar at ${width}×${height}, C3D opened: ${await topBarFits(page, false)}`);
    await inView(page, page.getByTestId('action-bind'));
    await page.getByTestId('action-bind').click();
    await expect(page.getByTestId('bind-mode')).toHaveAttribute('aria-pressed', 'true');
    // The correspondence panel's heading and count show below the bar, and the Bind toggle with them.
    await belowBar(page, 'correspondence-panel');
    await inView(page, page.getByTestId('bound-count'));
    // The keys of the take replaced went with it, quietly: no error from their last sync (it read the gone
    // solve's session: "Cannot read properties of null (reading 'shape')").
    await expect(page.getByTestId('correction-panel').getByRole('alert')).toHaveCount(0);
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

// The side panel's length (issue 31 item 12: 2,818 px of content at 1280×800, 3,135 px on the solved demo before
// its settings were folded). 1,400 px is under three of the panel's own heights at that size (480 px visible between
// the top bar and the curve editor): with the defaults, an animator reaches the solve, the keys and the export
// within two scrolls, where before the solve's settings, 52 open sliders and the correspondence help stood between.
// Measured on the solved demo: 1,356 px (printed below), every fold open 2,888 px.
const SIDE_PANEL_LIMIT = 1400;

/** Each child of the side panel and its height, for the log. */
const panelParts = (page: Page) =>
  page.evaluate(() => {
    const side = document.querySelector('aside.side-panel') as HTMLElement;
    const parts = [...side.children].map((c) => `${c.getAttribute('aria-label') ?? c.getAttribute('data-testid') ?? c.className} ${Math.round(c.getBoundingClientRect().height)}`);
    return { scrollHeight: side.scrollHeight, clientHeight: side.clientHeight, parts };
  });

/** The demo (facecap, its OpenFace take, the map bound), solved with the defaults. */
async function solveDemo(page: Page): Promise<void> {
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await expect(page.getByTestId('action-solve')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('action-solve').click();
  await expect(page.getByTestId('step-solve')).toHaveText('✓ solve', { timeout: 60_000 });
  await expect(page.getByTestId('solve-summary')).toBeVisible();
}

test('at 1280×800 the side panel is short with the defaults: settings folded, each fold reached and opened by the keyboard, axe finds nothing serious', async ({ page }) => {
  const errors = watchConsole(page);
  await solveDemo(page);
  const solved = await panelParts(page);
  console.log(`side panel at 1280×800, the demo solved: ${solved.scrollHeight} px of content in ${solved.clientHeight} px (${solved.parts.join(', ')})`);
  expect(solved.scrollHeight).toBeLessThanOrEqual(SIDE_PANEL_LIMIT);
  // Folded by default, each fold saying whether its settings are the defaults.
  for (const id of ['solve-settings', 'correction-settings', 'export-fbx', 'correspondence-zones-bound']) {
    await expect(page.getByTestId(`disclosure-${id}`)).not.toHaveAttribute('open', '');
  }
  await expect(page.getByTestId('disclosure-solve-settings')).toContainText('solve settings · defaults');
  // The sliders' zones folded too.
  await expect(page.locator('[data-testid="slider-zone"][open]')).toHaveCount(0);

  // The keyboard reaches each fold's summary and Enter opens it: Tab from the solve panel's heading on.
  await page.getByTestId('solve-panel').locator('h2').click();
  const summary = page.getByTestId('disclosure-solve-settings').locator(':scope > summary');
  await expect(async () => {
    await page.keyboard.press('Tab');
    await expect(summary).toBeFocused({ timeout: 200 });
  }).toPass({ timeout: 10_000 });
  await page.keyboard.press('Enter');
  await expect(page.getByTestId('disclosure-solve-settings')).toHaveAttribute('open', '');
  // Its controls follow in the Tab order.
  await page.keyboard.press('Tab');
  await expect(page.getByTestId('solve-neutral')).toBeFocused();
  // A setting changed shows on the fold once closed.
  await page.getByTestId('solve-method').selectOption('reference');
  await summary.click();
  await expect(page.getByTestId('disclosure-solve-settings')).toContainText('solve settings · 1 changed');
  await openFold(page, 'solve-settings');
  await page.getByTestId('solve-method').selectOption('fast');

  // Every fold open, every slider zone open: all of it reachable, and axe finds nothing serious in it.
  for (const id of ['correction-settings', 'export-fbx', 'correspondence-zones-bound']) await openFold(page, id);
  for (const zone of await page.getByTestId('slider-zone').all()) await zone.locator(':scope > summary').click();
  await expect(page.locator('[data-testid="slider-zone"]:not([open])')).toHaveCount(0);
  const open = await panelParts(page);
  console.log(`side panel with every fold open: ${open.scrollHeight} px`);
  expect(await seriousAxeViolations(page, 'aside.side-panel')).toEqual([]);
  // The folds stay open over a reload (the user's choice).
  await page.reload();
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await expect(page.getByTestId('disclosure-solve-settings')).toHaveAttribute('open', '');
  await page.screenshot({ path: 'test-results/screenshots/layout-side-panel-open.png' });
  expect(errors).toEqual([]);
});

// The solver's words (issue 31 item 12): the side panel says what each setting does for the user; the technical
// name stays in a tooltip. Checked with every fold open and the demo solved, over the visible text (the selects'
// options included) and the titles.
test("the side panel speaks the user's words: no solver jargon in its visible text, each technical name in a tooltip", async ({ page }) => {
  const errors = watchConsole(page);
  await solveDemo(page);
  await expect(page.getByTestId('solve-identity')).toBeVisible();
  for (const id of ['solve-settings', 'correction-settings', 'export-fbx']) await openFold(page, id);
  const side = page.locator('aside.side-panel');
  const visible = await side.innerText();
  for (const jargon of ['bounded LSQ', 'LSQ', 'RBF', 'thesis:', 'envelope', '(residual)', 'realign every', 'refine neutral', 'rig units', 'RMS', 'keys teach the solve', 'mask width']) {
    expect(visible, `"${jargon}" in the side panel's visible text`).not.toContain(jargon);
  }
  // The transport row's point colours too.
  const transport = page.locator('.timeline-transport');
  await expect(transport).not.toContainText('residual');
  await expect(transport.locator('label', { hasText: 'colour by fit error' })).toHaveAttribute('title', /^Residual colours/);
  // The words shown, and the technical names in the tooltips.
  const titled = async (label: string, name: RegExp) => {
    const el = side.locator(`label:text-is("${label}")`);
    await expect(el).toBeVisible();
    await expect(el).toHaveAttribute('title', name);
  };
  await titled('solver', /bounded least squares per frame \(fast LSQ\)/);
  await titled('rest face', /per-zone RBF/);
  await titled('identity', /\(envelope\).*\n.*\(residual\)/s);
  await titled('follow the head every', /realignment every N iterations/);
  await titled('re-solve with a better rest face', /^Refine neutral/);
  await titled('how far a key spreads', /^RBF radius/);
  await titled('frames alike from', /^Threshold: the RBF activation/);
  await titled('fade over (frames)', /^Mask width/);
  await titled('keys also', /\(teach mode: points\)$/);
  await titled('a key', /\(correction mode: offset\)$/);
  await expect(page.getByTestId('solve-identity')).toHaveAttribute('title', /identity mode: (rest|envelope|residual|smooth|none)/);
  expect(errors).toEqual([]);
});
