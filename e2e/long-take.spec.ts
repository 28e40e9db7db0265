// A long take from a file: the import runs in a Web Worker (performance/import.worker.ts), so the page keeps
// answering while a 20,000-frame, 68-point CSV (about 40 MB of text) parses. Figures are printed, not asserted on
// time: the machines are shared and noisy.
import { expect, test, watchConsole } from './support';

function longCsv(frames: number, points: number): Buffer {
  const header = ['frame', 'time', ...Array.from({ length: points }, (_, i) => [`p${i}_x`, `p${i}_y`, `p${i}_z`]).flat()].join(',');
  const rows: string[] = [header];
  for (let t = 0; t < frames; t++) {
    const cells: string[] = [String(t), (t / 60).toFixed(6)];
    for (let i = 0; i < points; i++) {
      const a = (i / points) * 2 * Math.PI;
      cells.push((0.07 * Math.cos(a)).toFixed(6), (0.09 * Math.sin(a) + 0.002 * Math.sin(t / 7)).toFixed(6), (0.01 * Math.cos(3 * a)).toFixed(6));
    }
    rows.push(cells.join(','));
  }
  return Buffer.from(rows.join('\n'));
}

test('a 20,000-frame CSV imports off the main thread; the page keeps answering', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready');
  await expect(page.getByTestId('performance-status')).toContainText('frames');
  const file = longCsv(20_000, 68);
  await page.evaluate(() => {
    const w = window as unknown as { __longTasks: [number, number][]; __ticks: number; __ticksWhileLoading: number };
    w.__longTasks = [];
    w.__ticks = 0;
    w.__ticksWhileLoading = 0;
    new PerformanceObserver((list) => list.getEntries().forEach((e) => w.__longTasks.push([e.startTime, e.duration]))).observe({ type: 'longtask', buffered: false });
    setInterval(() => {
      w.__ticks++;
      if (document.querySelector('[data-testid="performance-status"]')?.textContent === 'loading long-take.csv…') w.__ticksWhileLoading++;
    }, 20);
  });
  const started = Date.now();
  await page.getByTestId('performance-file-input').setInputFiles({ name: 'long-take.csv', mimeType: 'text/csv', buffer: file });
  // Tasks before this moment are Playwright handing the 40 MB file to the page, not the app.
  const handedOver = await page.evaluate(() => performance.now());
  // While the parse runs (seconds long for 40 MB), the page's timers keep running and the page says it is loading:
  // with the import on the main thread the timer could only tick before the parse and after it. The page itself
  // counts the ticks that saw 'loading…' (no fixed wait here: a slow or fast machine changes the count, not the
  // outcome).
  await expect(page.getByTestId('performance-status')).toHaveText('long-take.csv: 68 points, 20000 frames', { timeout: 120_000 });
  const ticksWhileLoading = await page.evaluate(() => (window as unknown as { __ticksWhileLoading: number }).__ticksWhileLoading);
  const seconds = (Date.now() - started) / 1000;
  const { longest, ticks, tasks } = await page.evaluate((from) => {
    const w = window as unknown as { __longTasks: [number, number][]; __ticks: number };
    const after = w.__longTasks.filter(([start]) => start >= from - 1).map(([, d]) => d);
    return { longest: Math.max(0, ...after), ticks: w.__ticks, tasks: w.__longTasks.map(([s, d]) => `${(s - from).toFixed(0)}:${d.toFixed(0)}`).join(' ') };
  }, handedOver);
  console.log(`long tasks (start relative to hand-over : ms): ${tasks}`);
  console.log(`long take: ${(file.length / 1e6).toFixed(1)} MB CSV imported in ${seconds.toFixed(1)} s; longest main-thread task ${longest.toFixed(0)} ms; ${ticks} timer ticks ran meanwhile`);
  // The page's timers kept running while the worker parsed: at least 10 ticks of 20 ms with 'loading…' shown.
  console.log(`long take: ${ticksWhileLoading} timer ticks saw 'loading…'`);
  expect(ticks).toBeGreaterThan(0);
  expect(ticksWhileLoading).toBeGreaterThan(10);
  expect(errors).toEqual([]);
});
