// Nothing lost on a click: opening another take over solved curves and correction keys asks first; "keep" changes
// nothing; "open" replaces the take and Ctrl+Z brings the old one back — take, map, keys and curves, bit for bit —
// and Ctrl+Shift+Z the new one. The same for another rig. One undo for the whole app, in the top bar.
import { expect, test, type Page, callHook, watchConsole } from './support';

interface TimelineHook {
  seek(frame: number): void;
  take(): { frameCount: number; source: string } | null;
  keys(): number[];
  blendPending(): boolean;
  curvesSnapshot(): number[];
  keyAt(frame: number, slider: string, value: number): void;
  frame(): number;
  curveValue(slider: string, frame: number): number | null;
}

interface AppHook {
  sliderValues(): number[];
  sliderInfo(): { name: string; rest: number }[];
}
const app = <T>(page: Page, fn: (g: AppHook) => T) => callHook(page, null, fn);

const timeline = <T, A = undefined>(page: Page, fn: (t: TimelineHook, arg: A) => T, arg?: A) => callHook(page, 'timeline', fn, arg);
const settled = (page: Page) => expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);

async function solveDemoWithAKey(page: Page, frame: number): Promise<number[]> {
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  await timeline(page, (t, f) => t.seek(f), frame);
  await page.keyboard.press('k');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([frame]);
  await settled(page);
  return timeline(page, (t) => t.curvesSnapshot());
}

test('opening another take over curves and keys asks first; keep changes nothing; open is undone and redone exactly', async ({ page }) => {
  const errors = watchConsole(page);
  const curves = await solveDemoWithAKey(page, 40);
  const dialog = page.getByTestId('confirm-dialog');

  // Keep what is open: the question names what would go; nothing changes, the picker shows the take still there.
  await page.getByTestId('demo-performance-select').selectOption('facecap-track-97');
  await expect(dialog).toBeVisible();
  await expect(dialog).toContainText('facecap-track-97.csv');
  await expect(dialog).toContainText('its solved curves and 1 correction key');
  await expect(page.getByTestId('confirm-no')).toBeFocused();
  await page.screenshot({ path: 'test-results/screenshots/replace-take-question.png' });
  await page.getByTestId('confirm-no').click();
  await expect(dialog).toBeHidden();
  await expect(page.getByTestId('demo-performance-select')).toHaveValue('openface-test');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  expect(await timeline(page, (t) => t.take()?.frameCount)).toBe(100);
  expect(await timeline(page, (t) => t.keys())).toEqual([40]);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual(curves);

  // Esc keeps too.
  await page.getByTestId('demo-performance-select').selectOption('facecap-track-97');
  await expect(dialog).toBeVisible();
  await page.keyboard.press('Escape');
  await expect(dialog).toBeHidden();
  expect(await timeline(page, (t) => t.take()?.frameCount)).toBe(100);

  // Open: the new take, its map, no keys, no curves.
  await page.getByTestId('demo-performance-select').selectOption('facecap-track-97');
  await page.getByTestId('confirm-yes').click();
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(335);
  await expect(page.getByTestId('bound-count')).toHaveText('97 / 97 bound');
  expect(await timeline(page, (t) => t.keys())).toEqual([]);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual([]);
  await expect(page.getByTestId('history-undo')).toHaveText('undo: open take facecap-track-97.csv');

  // Undo brings all of it back, exactly; redo the new take again.
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('Control+z');
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(100);
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([40]);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual(curves);
  await expect(page.getByTestId('demo-performance-select')).toHaveValue('openface-test');
  await expect(page.getByTestId('history-redo')).toHaveText('redo: open take facecap-track-97.csv');
  await page.keyboard.press('Control+Shift+z');
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(335);
  await expect(page.getByTestId('bound-count')).toHaveText('97 / 97 bound');
  expect(await timeline(page, (t) => t.keys())).toEqual([]);

  // And back once more: the restored take solves again, the key still there.
  await page.keyboard.press('Control+z');
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(100);
  await expect(page.getByTestId('solve-start')).toBeEnabled();
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  await settled(page);
  expect(await timeline(page, (t) => t.keys())).toEqual([40]);
  await page.screenshot({ path: 'test-results/screenshots/replace-take.png' });
  expect(errors).toEqual([]);
});

test('another take over a keyed solve puts the rig back to rest, then shows the new take\'s solve', async ({ page }) => {
  const errors = watchConsole(page);
  await solveDemoWithAKey(page, 40);
  // The key opens the mouth at frame 40, and the rig shows it.
  await timeline(page, (t) => t.keyAt(40, 'jawOpen', 0.8));
  await settled(page);
  const jaw = (await app(page, (g) => g.sliderInfo())).findIndex((s) => s.name === 'jawOpen');
  const rest = (await app(page, (g) => g.sliderInfo())).map((s) => s.rest);
  await expect.poll(async () => (await app(page, (g) => g.sliderValues()))[jaw]).toBeCloseTo(0.8, 6);

  await page.getByTestId('demo-performance-select').selectOption('facecap-track-97');
  await page.getByTestId('confirm-yes').click();
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(335);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual([]);
  // No curves: the rig at rest, not in the old take's keyed pose.
  await expect.poll(() => app(page, (g) => g.sliderValues())).toEqual(rest);

  // Solved: the new take's curves at the frame drive it.
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  const frame = await timeline(page, (t) => t.frame());
  const shown = await timeline(page, (t, f) => t.curveValue('jawOpen', f), frame);
  await expect.poll(async () => (await app(page, (g) => g.sliderValues()))[jaw]).toBeCloseTo(shown!, 6);
  expect(errors).toEqual([]);
});

test('opening another rig over curves and keys asks first, and undo brings the rig, its map and the keys back', async ({ page }) => {
  const errors = watchConsole(page);
  const curves = await solveDemoWithAKey(page, 30);
  await page.getByTestId('demo-rig-select').selectOption('rocketbox-bones');
  await expect(page.getByTestId('confirm-dialog')).toContainText('Open the rig rocketbox_Female_Adult_01.glb?');
  await page.getByTestId('confirm-yes').click();
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01.glb', { timeout: 30_000 });
  await expect(page.getByTestId('history-undo')).toHaveText('undo: open rig rocketbox_Female_Adult_01.glb');
  await page.getByTestId('history-undo').click();
  await expect(page.getByTestId('rig-status')).toContainText('facecap.glb', { timeout: 30_000 });
  await expect(page.getByTestId('demo-rig-select')).toHaveValue('facecap');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([30]);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual(curves);
  // The panels have no undo of their own: one undo, in the top bar.
  await expect(page.getByRole('button', { name: /^undo/i })).toHaveCount(1);
  expect(errors).toEqual([]);
});
