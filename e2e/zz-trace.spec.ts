import { expect, test } from '@playwright/test';
import { callHook } from './support';
test('profile edits', async ({ page }) => {
  test.setTimeout(240_000);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await callHook(page, 'project', (p: any) => p.loadStretchedTake(5220));
  await expect(page.getByTestId('performance-status')).toContainText('5220 frames');
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 180_000 });
  await page.waitForTimeout(2000);
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
  const byName = new Map<string, number>();
  for (const [frame, v] of [[1000, 0.9], [2600, 0.5], [1000, 0.4], [4100, 0.7], [2600, 0.2]]) {
    await callHook(page, 'timeline', (t: any, f: number) => t.clearRedrawMs() ?? t.seek(f), frame);
    await callHook(page, null, (g: any, x: number) => g.setSlider('jawOpen', x), v);
    await page.waitForTimeout(700);
    await page.getByTestId('timeline-canvas').hover();
    await cdp.send('Profiler.start');
    await page.keyboard.press('k');
    await expect.poll(() => callHook(page, 'timeline', (t: any) => t.lastRedrawMs())).not.toBeNull();
    const { profile } = (await cdp.send('Profiler.stop')) as any;
    const self = new Map<number, number>();
    profile.samples.forEach((id: number, i: number) => self.set(id, (self.get(id) ?? 0) + (profile.timeDeltas[i] ?? 0)));
    for (const n of profile.nodes) {
      const key = `${n.callFrame.functionName || '(anonymous)'} ${n.callFrame.url.split('/').pop()}:${n.callFrame.lineNumber}`;
      byName.set(key, (byName.get(key) ?? 0) + (self.get(n.id) ?? 0));
    }
    console.log('redraw', await callHook(page, 'timeline', (t: any) => t.lastRedrawMs()));
    await page.waitForTimeout(700);
  }
  console.log([...byName].filter(([k]) => !k.startsWith('(idle)') && !k.startsWith('(program)')).sort((a, b) => b[1] - a[1]).slice(0, 30).map(([k, us]) => `${(us / 1000 / 5).toFixed(1)} ms/edit ${k}`).join('\n'));
});
