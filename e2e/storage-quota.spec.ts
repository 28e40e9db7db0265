// The browser's storage full (issue 31 item 14), in Chromium itself: DevTools' Storage.overrideQuotaForOrigin gives
// the app's origin a 4 MB quota, a 20,000-frame take (16 MB of positions) cannot be autosaved, and the app says so:
// which part was not saved, its size, the quota, what would and would not come back after a reload. Nothing on
// screen is lost, and what fits (the rig, the map, a solve setting changed after) is autosaved and restored.
import { expect, test, callHook, openFold } from './support';

test('storage full: the user is told the take was not autosaved; the rest is kept and restored, nothing on screen lost', async ({ page, context }) => {
  test.setTimeout(180_000);
  // The quota is set before the app opens its database (IndexedDB reads it when the origin's storage opens).
  const cdp = await context.newCDPSession(page);
  const origin = new URL(test.info().project.use.baseURL!).origin;
  await cdp.send('Storage.overrideQuotaForOrigin', { origin, quotaSize: 4_000_000 });
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await callHook(page, 'project', (p: { ready(): Promise<void> }) => p.ready());
  // (The override refuses writes past it, while navigator.storage.estimate() still reports the disk's quota: the
  // message leaves such figures out.)

  await callHook(page, 'project', (p: { loadStretchedTake(n: number): unknown }) => p.loadStretchedTake(20_000));
  await expect(page.getByTestId('performance-status')).toContainText('openface-test-20000.csv: 68 points, 20000 frames');
  const status = page.getByTestId('autosave-status');
  await expect(status).toContainText('not autosaved: the take openface-test-20000.csv (16.', { timeout: 30_000 });
  const text = (await status.textContent())!;
  console.log(`autosave: ${text}`);
  expect(text).toContain("the browser's storage for this site is full");
  expect(text).toContain('Nothing on screen is lost');
  // Said where the user looks, not only in the project panel's status line.
  await expect(page.getByTestId('notice-autosave')).toContainText('not autosaved: the take openface-test-20000.csv');
  // The notice leaves the viewer's tools clear (issue 31 item 12: it covered "hide points").
  const notice = (await page.getByTestId('notices').boundingBox())!;
  for (const tool of ['viewer-points', 'viewer-frame']) {
    const box = (await page.getByTestId(tool).boundingBox())!;
    const overlap = box.x < notice.x + notice.width && notice.x < box.x + box.width && box.y < notice.y + notice.height && notice.y < box.y + box.height;
    expect(overlap, `the notice covers ${tool}`).toBe(false);
  }
  await page.getByTestId('viewer-points').click();
  await expect(page.getByTestId('viewer-points')).toHaveText('show points (P)');
  await page.getByTestId('viewer-points').click();
  // Nothing on screen lost: the take is the one shown, and a setting changed now is autosaved (the message stays:
  // the take is still not in the database).
  await openFold(page, 'solve-settings');
  await page.getByTestId('solve-refine-neutral').fill('2');
  await callHook(page, 'project', (p: { flushAutosave(): Promise<void> }) => p.flushAutosave());
  await expect(status).toContainText('not autosaved: the take openface-test-20000.csv');
  await expect(page.getByTestId('performance-status')).toContainText('20000 frames');
  await page.screenshot({ path: 'test-results/screenshots/storage-full.png' });

  // After a reload: what fit comes back (the setting, the map), not the take (no stale take pairs with it either).
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 60_000 });
  await expect(page.getByTestId('solve-refine-neutral')).toHaveValue('2');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.getByTestId('performance-status')).not.toContainText('20000 frames');
});
