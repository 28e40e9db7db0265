// Another rig replaces the solved curves and the correction keys, as the question says (issue 31 item 1): after
// "Open rocketbox…", no curves (facecap's slider names must not drive Rocketbox's sliders of the same names), no
// keys, the solve not done (the workflow bar offers Solve), export disabled until solved and then not refused for
// foreign sliders; Ctrl+Z brings facecap back with its curves and its 2 keys exactly.
import { expect, test, type Page, callHook, watchConsole } from './support';

interface TimelineHook {
  seek(frame: number): void;
  keys(): number[];
  blendPending(): boolean;
  curvesSnapshot(): number[];
  sliderNames(): string[];
  solve(): { state: string };
  plotDrawn(): { curves: number; solved: number; keys: number; reach: number; mask: number; moved: number };
  plotLayerPixels(): { solved: number; edit: number };
}

const NOTHING_DRAWN = { curves: 0, solved: 0, keys: 0, reach: 0, mask: 0, moved: 0 };

const timeline = <T, A = undefined>(page: Page, fn: (t: TimelineHook, arg: A) => T, arg?: A) => callHook(page, 'timeline', fn, arg);
const settled = (page: Page) => expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);

async function addKey(page: Page, frame: number): Promise<void> {
  await timeline(page, (t, f) => t.seek(f), frame);
  await page.keyboard.press('k');
  await expect.poll(() => timeline(page, (t) => t.keys())).toContain(frame);
  await settled(page);
}

test('switching the rig clears the solved curves and the keys, offers Solve, and undo brings them back exactly', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  await addKey(page, 30);
  await addKey(page, 60);
  expect(await timeline(page, (t) => t.keys())).toEqual([30, 60]);
  const curves = await timeline(page, (t) => t.curvesSnapshot());
  const facecapSliders = await timeline(page, (t) => t.sliderNames());
  expect(curves.length).toBeGreaterThan(0);
  await expect(page.getByTestId('step-solve')).toHaveText('✓ solve');
  // The curve editor draws them: the curves, the automatic ones dashed under them, both keys and their reach.
  const drawn = await timeline(page, (t) => t.plotDrawn());
  expect(drawn.curves).toBeGreaterThan(0);
  expect(drawn.keys).toBe(2);
  expect(drawn.reach).toBeGreaterThan(0);
  const pixels = await timeline(page, (t) => t.plotLayerPixels());
  expect(pixels.solved).toBeGreaterThan(0);
  expect(pixels.edit).toBeGreaterThan(0);

  await page.getByTestId('demo-rig-select').selectOption('rocketbox-bones');
  await expect(page.getByTestId('confirm-dialog')).toContainText('its solved curves and 2 correction keys');
  await page.getByTestId('confirm-yes').click();
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01.glb', { timeout: 30_000 });
  await expect(page.getByTestId('history-undo')).toHaveText('undo: open rig rocketbox_Female_Adult_01.glb');

  // Gone: curves, keys, the solve; Solve is the next step; nothing to export yet.
  await expect.poll(() => timeline(page, (t) => t.curvesSnapshot().length)).toBe(0);
  expect(await timeline(page, (t) => t.keys())).toEqual([]);
  expect(await timeline(page, (t) => t.sliderNames())).toEqual([]);
  expect(await timeline(page, (t) => t.solve().state)).toBe('idle');
  // And the curve editor draws nothing of them: no curve, no dashed automatic curve, no key, no reach, no mask.
  await expect(page.getByTestId('timeline').getByText('no curves yet')).toBeVisible();
  await expect.poll(() => timeline(page, (t) => t.plotDrawn())).toEqual(NOTHING_DRAWN);
  // Its cached layers hold nothing either (a cleared layer once kept the old curves' pixels).
  await expect.poll(() => timeline(page, (t) => t.plotLayerPixels())).toEqual({ solved: 0, edit: 0 });
  await page.screenshot({ path: 'test-results/screenshots/replace-rig-cleared.png' });
  await expect(page.getByTestId('step-solve')).toHaveText('solve');
  await expect(page.getByTestId('step-solve')).toHaveClass(/\bnext\b/);
  await expect(page.getByTestId('export-run')).toBeDisabled();
  await expect(page.getByTestId('solve-start')).toBeEnabled();

  // Solved on Rocketbox, its own sliders; the GLB export takes them.
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('step-solve')).toHaveText('✓ solve', { timeout: 60_000 });
  const rocketboxSliders = await timeline(page, (t) => t.sliderNames());
  expect(rocketboxSliders.length).toBeGreaterThan(0);
  expect(rocketboxSliders).not.toEqual(facecapSliders);
  await page.getByTestId('export-format').selectOption('glb');
  const download = page.waitForEvent('download');
  await page.getByTestId('export-run').click();
  expect((await download).suggestedFilename()).toMatch(/\.glb$/);
  await expect(page.getByTestId('export-report')).not.toContainText('not sliders of');

  // A solve is no edit: one Ctrl+Z undoes the rig switch, bringing facecap back with its curves and its keys.
  await expect(page.getByTestId('history-undo')).toHaveText('undo: open rig rocketbox_Female_Adult_01.glb');
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('Control+z');
  await expect(page.getByTestId('rig-status')).toContainText('facecap.glb', { timeout: 30_000 });
  await expect(page.getByTestId('demo-rig-select')).toHaveValue('facecap');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([30, 60]);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual(curves);
  expect(await timeline(page, (t) => t.sliderNames())).toEqual(facecapSliders);
  await expect(page.getByTestId('step-solve')).toHaveText('✓ solve');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.getByTestId('history-redo')).toHaveText('redo: open rig rocketbox_Female_Adult_01.glb');
  expect(errors).toEqual([]);
});
