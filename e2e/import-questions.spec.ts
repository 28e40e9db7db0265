// A file that does not say what the take needs asks before it lands: the Facial-Sing C3D states no up axis, so the
// import dialog asks up and forward, filled with the guess read off the face (up +z, forward -y); Esc (or Cancel)
// changes nothing, Open brings the take in upright. A generic CSV without a time column asks its frame rate.
import { expect, test, callHook, watchConsole } from './support';

const SHARED = '../shared/data/';

test('a C3D without axes asks up and forward with a guess; cancel keeps the take, open brings it in upright', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const input = page.getByTestId('performance-file-input');
  const dialog = page.getByTestId('import-dialog');

  await input.setInputFiles(`${SHARED}mocap/Facial-Sing.c3d`);
  await expect(dialog).toBeVisible({ timeout: 30_000 });
  await expect(dialog).toContainText('Opening Facial-Sing.c3d');
  await expect(dialog).toContainText('does not say which axis is up');
  await expect(page.getByTestId('import-up')).toHaveValue('+z');
  await expect(page.getByTestId('import-forward')).toHaveValue('-y');
  // The live preview: with the guess a crown marker is on top and the nose tip in front; upside down, the chin.
  const preview = page.getByTestId('import-preview');
  await expect(preview).toHaveAttribute('data-top', /^root-/);
  await expect(preview).toHaveAttribute('data-front', 'section7-2');
  await page.screenshot({ path: 'test-results/screenshots/import-question.png' });
  await page.getByTestId('import-up').selectOption('-z');
  await page.getByTestId('import-forward').selectOption('+y');
  await expect(preview).toHaveAttribute('data-top', /^section14-/);
  await page.getByTestId('import-up').selectOption('+z');
  await page.getByTestId('import-forward').selectOption('-y');
  await expect(preview).toHaveAttribute('data-top', /^root-/);
  await page.keyboard.press('Escape');
  await expect(dialog).toBeHidden();
  await expect(page.getByTestId('performance-status')).toContainText('openface-test.csv');
  await expect(page.getByTestId('demo-performance-select')).toHaveValue('openface-test');

  // The same axis twice cannot be chosen.
  await input.setInputFiles(`${SHARED}mocap/Facial-Sing.c3d`);
  await page.getByTestId('import-forward').selectOption('-z');
  await expect(dialog).toContainText('must be different axes');
  await expect(page.getByTestId('import-open')).toBeDisabled();
  await page.getByTestId('import-forward').selectOption('-y');
  await page.getByTestId('import-open').click();
  await expect(page.getByTestId('performance-status')).toContainText('Facial-Sing.c3d: 38 points, 3000 frames', { timeout: 30_000 });
  // What the tracking lost, said on import.
  await expect(page.getByTestId('performance-status')).toContainText('3.3% of samples missing (most: Unlabeled1, 99%)');
  // Upright: the head markers (root-*, on the crown) are above the mouth's (section*, the face), Y up.
  const heights = await callHook(page, null, (g: { performancePointHeights?(): Record<string, number> }) => g.performancePointHeights?.() ?? null);
  expect(heights).not.toBeNull();
  const mean = (prefix: string) => {
    const v = Object.entries(heights!).filter(([n]) => n.startsWith(prefix)).map(([, y]) => y);
    return v.reduce((a, b) => a + b, 0) / v.length;
  };
  console.log(`Facial-Sing.c3d opened with up +z, forward -y: root markers at ${mean('root').toFixed(3)} m, section markers at ${mean('section').toFixed(3)} m`);
  expect(mean('root')).toBeGreaterThan(mean('section'));
  // No known layout: the zones come from where the markers are (brows, nose, mouth, jaw, cheeks, forehead), not all
  // in one, and the points to bind first are suggested by name (the brow ends, the nose tip, the mouth corners).
  for (const [zone, count] of [['browL', 4], ['browR', 4], ['nose', 5], ['outerLips', 8], ['jaw', 4]] as const) {
    await expect(page.getByTestId(`zone-${zone}`)).toContainText(`0/${count}`);
  }
  await expect(page.getByTestId('correspondence-panel')).toContainText('Bind first (suggested from where the points are)');
  await expect(page.getByTestId('anchor-section7-2')).toHaveText('section7-2 (nose tip),');
  await expect(page.getByTestId('anchor-section12-1')).toContainText('right mouth corner');
  await page.getByTestId('anchor-section7-2').click();
  await expect(page.getByTestId('bind-mode')).toHaveAttribute('aria-pressed', 'true');
  await page.screenshot({ path: 'test-results/screenshots/import-c3d-upright.png' });
  expect(errors).toEqual([]);
});

test('a generic CSV without a time column asks its frame rate, and the take lands at that rate', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const names = ['a', 'b', 'c', 'd'];
  const header = ['frame', ...names.flatMap((n) => [`${n}_x`, `${n}_y`, `${n}_z`])].join(',');
  const rows = Array.from({ length: 50 }, (_, t) => [t, 0, 0, 0, 0.14, 0, 0, 0, 0.2, 0, 0.07, 0.1, 0.03 + 0.001 * t].join(','));
  await page.getByTestId('performance-file-input').setInputFiles({ name: 'no-time.csv', mimeType: 'text/csv', buffer: Buffer.from(`${header}\n${rows.join('\n')}\n`) });
  await expect(page.getByTestId('import-dialog')).toContainText('no time column');
  await page.getByTestId('import-fps').fill('60');
  await page.getByTestId('import-open').click();
  await expect(page.getByTestId('performance-status')).toContainText('no-time.csv: 4 points, 50 frames');
  expect(await callHook(page, 'timeline', (t: { take(): { fps: number } | null }) => t.take()?.fps)).toBe(60);
  expect(errors).toEqual([]);
});
