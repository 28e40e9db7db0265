// Projects and reliability in the real app: autosave and restore on reload, save and open a .glissoir.json (a bad one
// refused with its field named, the current project intact), the app-wide undo/redo with its shortcuts and labels,
// a crashed solver worker restarted with the project intact, and point names with HTML shown as text only.
import { expect, openFold, test, type Page } from './support';

interface ProjectHook {
  text(): Promise<{ name: string; text: string }>;
  ready(): Promise<void>;
  flushAutosave(): Promise<void>;
  autosave(): { state: string };
  undoLabels(): string[];
  redoLabels(): string[];
  crashSolver(): void;
  supervisor(): { crashes: number; restarts: number; lastCrash: string | null };
}

const project = <T>(page: Page, fn: (p: ProjectHook) => T | Promise<T>) =>
  page.evaluate(async (source) => {
    const p = (window as unknown as { __glissoir: { project: ProjectHook } }).__glissoir.project;
    return (await new Function('p', `return (${source})(p)`)(p)) as T;
  }, fn.toString());

const timeline = <T>(page: Page, fn: (t: Record<string, (...a: never[]) => unknown>) => T) =>
  page.evaluate((source) => new Function('t', `return (${source})(t)`)((window as unknown as { __glissoir: { timeline: unknown } }).__glissoir.timeline) as T, fn.toString());

function watchErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('pageerror', (error) => errors.push(error.message));
  return errors;
}

async function openDemo(page: Page): Promise<void> {
  page.on('pageerror', (e) => console.log('PAGEERROR', e.message));
  page.on('console', (m) => m.type() === 'error' && console.log('CONSOLE', m.text()));
  await page.goto('/');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready', { timeout: 30_000 });
  await expect(page.getByTestId('rig-status')).toContainText('facecap.glb');
  await expect(page.getByTestId('performance-status')).toContainText('openface-test.csv: 68 points, 100 frames');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await project(page, (p) => p.ready());
  // The solve's settings are folded by default; open, they stay open over the reloads below.
  await openFold(page, 'solve-settings');
}

test('every edit is undoable with labels and shortcuts, autosaved, and restored after a reload', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page);
  const undo = page.getByTestId('history-undo');
  await expect(undo).toBeDisabled();

  // A map edit, then a setting: both enter the one history, with their names.
  await page.getByTestId('clear-map').click();
  await expect(page.getByTestId('bound-count')).toHaveText('0 / 68 bound');
  await page.getByTestId('solve-method').selectOption('reference');
  await expect(undo).toHaveText('undo: set method to reference');
  expect(await project(page, (p) => p.undoLabels())).toEqual(['clear map', 'set method to reference']);

  // Ctrl+Z twice goes back through both stores; Ctrl+Shift+Z and Ctrl+Y redo.
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('Control+z');
  await expect(page.getByTestId('solve-method')).toHaveValue('fast');
  await page.keyboard.press('Control+z');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.getByTestId('history-redo')).toHaveText('redo: clear map');
  await page.keyboard.press('Control+Shift+z');
  await expect(page.getByTestId('bound-count')).toHaveText('0 / 68 bound');
  await page.keyboard.press('Control+y');
  await expect(page.getByTestId('solve-method')).toHaveValue('reference');
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  // The one Undo, in the top bar, names what it undoes; the panels have none of their own.
  await page.getByTestId('clear-map').click();
  await expect(undo).toHaveText('undo: clear map');
  await undo.click();
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.getByTestId('history-redo')).toHaveText('redo: clear map');
  await expect(page.getByTestId('correspondence-panel').getByRole('button', { name: /undo/i })).toHaveCount(0);

  // Autosave after the change, then a reload brings the session back, and says so.
  await page.getByTestId('solve-method').selectOption('reference');
  await page.getByTestId('clear-map').click();
  await expect(page.getByTestId('autosave-status')).toContainText('autosaved');
  await project(page, (p) => p.flushAutosave());
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 30_000 });
  await expect(page.getByTestId('status-project')).toContainText('restored your last session');
  await expect(page.getByTestId('project-message')).toContainText('rig facecap.glb, openface-test.csv (100 frames), 0 of 68 points bound');
  await expect(page.getByTestId('bound-count')).toHaveText('0 / 68 bound');
  await expect(page.getByTestId('solve-method')).toHaveValue('reference');
  await page.screenshot({ path: 'test-results/project-restored.png' });

  // An edit followed at once by a reload (inside the autosave's debounce) is kept too: the page writes it as it goes.
  await page.getByTestId('solve-method').selectOption('fast');
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 30_000 });
  await expect(page.getByTestId('solve-method')).toHaveValue('fast');
  expect(errors).toEqual([]);
});

test("a user's own rig file comes back after a reload, from the bytes the autosave kept", async ({ page }) => {
  await openDemo(page);
  // The user opens a rig from disk: the bone rig with its sidecar (kind "file": the page cannot read it again).
  await page.getByTestId('rig-file-input').setInputFiles(['public/rigs/rocketbox_Female_Adult_01.glb', 'public/rigs/rocketbox_Female_Adult_01.rig.json']);
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01.glb: ');
  const sliders = await page.evaluate(() => (window as unknown as { __glissoir: { sliderNames(): string[] } }).__glissoir.sliderNames());
  expect(sliders.length).toBe(37);
  await expect(page.getByTestId('autosave-status')).toContainText('autosaved');
  await project(page, (p) => p.flushAutosave());
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 30_000 });
  await expect(page.getByTestId('project-message')).toContainText('rig rocketbox_Female_Adult_01.glb');
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01.glb: ');
  // The same 37 authored sliders: the sidecar came back with the bytes.
  expect(await page.evaluate(() => (window as unknown as { __glissoir: { sliderNames(): string[] } }).__glissoir.sliderNames())).toEqual(sliders);
  const saved = JSON.parse((await project(page, (p) => p.text())).text);
  expect(saved.rig).toMatchObject({ kind: 'file', name: 'rocketbox_Female_Adult_01.glb', sidecar: { name: 'rocketbox_Female_Adult_01.rig.json' } });
});

test('a project saves as one file, opens again, and a bad file is refused naming its field, changing nothing', async ({ page }) => {
  await openDemo(page);
  await page.getByTestId('solve-method').selectOption('reference');
  const download = page.waitForEvent('download');
  await page.getByTestId('project-save').click();
  const file = await download;
  expect(file.suggestedFilename()).toBe('openface-test.glissoir.json');
  const text = await (await file.createReadStream()).toArray().then((chunks) => Buffer.concat(chunks).toString('utf8'));
  const saved = JSON.parse(text);
  expect(saved.format).toBe('glissoir.project');
  expect(saved.version).toBe(1);
  expect(saved.rig).toMatchObject({ kind: 'demo', id: 'facecap', name: 'facecap.glb' });
  expect(saved.rig.sha256).toMatch(/^[0-9a-f]{64}$/);
  expect(saved.performance).toMatchObject({ demo: 'openface-test', source: 'openface-test.csv', frameCount: 100 });
  expect(saved.performance.pointNames).toHaveLength(68);
  expect(saved.map.points.filter((p: { mesh?: string }) => p.mesh)).toHaveLength(68);
  expect(saved.solveSettings.method).toBe('reference');
  await expect(page.getByTestId('project-message')).toContainText('saved openface-test.glissoir.json');

  // Change things, then open the saved file: everything comes back.
  await page.getByTestId('clear-map').click();
  await page.getByTestId('solve-method').selectOption('fast');
  const input = page.getByTestId('project-file-input');
  await input.setInputFiles({ name: 'openface-test.glissoir.json', mimeType: 'application/json', buffer: Buffer.from(text) });
  await expect(page.getByTestId('project-message')).toContainText('opened openface-test.glissoir.json: rig facecap.glb, openface-test.csv (100 frames), 68 of 68 points bound');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.getByTestId('solve-method')).toHaveValue('reference');

  // Hand-edited files: each refused with the JSON pointer, the project on screen untouched.
  await page.getByTestId('clear-map').click();
  const bad = (edit: (j: typeof saved) => void) => {
    const j = JSON.parse(text);
    edit(j);
    return Buffer.from(JSON.stringify(j));
  };
  const cases: [Buffer, RegExp][] = [
    [Buffer.from(text.slice(0, 200)), /broken\.glissoir\.json: not valid JSON \(line \d+, column \d+/],
    [bad((j) => (j.solveSettings.neutral = 'median')), /\/solveSettings\/neutral must be equal to one of the allowed values/],
    [bad((j) => (j.version = 7)), /\/version is 7: saved by a newer Glissoir/],
    [bad((j) => (j.map.points[3].zone = 'chin')), /\/map\/points\/3\/zone "chin" is not one of the map's zones/],
    [bad((j) => (j.rig = { kind: 'file', name: 'myhead.glb', sha256: 'a'.repeat(64) })), /broken\.glissoir\.json: the project uses the rig file myhead\.glb \(SHA-256 aaaaaaaaaaaa…\): open that rig first, then the project again/],
    [bad((j) => (j.performance.positions = j.performance.positions.slice(0, 100))), /\/performance\/positions holds 75 bytes, not a whole number of float32 values \(expected 20400\)/],
  ];
  for (const [buffer, message] of cases) {
    await input.setInputFiles({ name: 'broken.glissoir.json', mimeType: 'application/json', buffer });
    await expect(page.getByTestId('project-message')).toHaveText(message);
    await expect(page.getByTestId('project-message')).toContainText('the current project is unchanged');
    await expect(page.getByTestId('bound-count')).toHaveText('0 / 68 bound');
    await expect(page.getByTestId('solve-method')).toHaveValue('reference');
  }

  // Dropped on the page, a project file opens as a project (not as a performance or a rig).
  await page.evaluate(async (body) => {
    const dt = new DataTransfer();
    dt.items.add(new File([body], 'dropped.glissoir.json'));
    window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, text);
  await expect(page.getByTestId('project-message')).toContainText('opened dropped.glissoir.json');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.getByTestId('performance-status')).toContainText('openface-test.csv: 68 points, 100 frames');
  await page.getByTestId('clear-map').click();

  // A version-0 draft (the map a bare array of bindings) is migrated and opened.
  const draft = { version: 0, rig: saved.rig, performance: saved.performance, map: saved.map.points, solveSettings: { method: 'fast' }, keys: [] };
  await input.setInputFiles({ name: 'draft.glissoir.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(draft)) });
  await expect(page.getByTestId('project-message')).toContainText('opened draft.glissoir.json');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.getByTestId('solve-method')).toHaveValue('fast');
});

test('a crashed solver worker is reported, restarted, and the solve and the project are intact', async ({ page }) => {
  await openDemo(page);
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  const before = await timeline(page, (t) => ({ solve: t.solve(), value: t.curveValue('jawOpen' as never, 50 as never) }));
  expect((before.solve as { state: string }).state).toBe('done');

  await project(page, (p) => p.crashSolver());
  await expect.poll(() => project(page, (p) => p.supervisor().restarts), { timeout: 30_000 }).toBe(1);
  expect((await project(page, (p) => p.supervisor())).lastCrash).toMatch(/worker crash requested by the test hook/);
  await expect(page.getByTestId('solver-status')).toContainText('solver ready');
  await expect(page.getByTestId('project-message')).toContainText('the solver crashed');
  await expect(page.getByTestId('project-message')).toContainText('restarted; your project is intact');
  // The new worker got the session back (re-solved from the stores): same curves, and the map untouched.
  await expect.poll(() => timeline(page, (t) => (t.solve() as { state: string }).state), { timeout: 60_000 }).toBe('done');
  const after = await timeline(page, (t) => t.curveValue('jawOpen' as never, 50 as never));
  expect(after).toBeCloseTo(before.value as number, 9);
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
});

test('point names with HTML in a performance file are shown as text, never as markup', async ({ page }) => {
  await openDemo(page);
  const names = ['<img src=x onerror=window.__pwned=1>', '<b>bold</b>', 'ok&amp;', 'plain'];
  const header = ['frame', 'time', ...names.flatMap((n) => [`${n}_x`, `${n}_y`, `${n}_z`])].join(',');
  const rows = Array.from({ length: 30 }, (_, t) => [t + 1, (t / 30).toFixed(4), ...names.flatMap((_, i) => [0.01 * i, 0.02 * i + 0.001 * t, 0.1])].join(','));
  await page.getByTestId('performance-file-input').setInputFiles({ name: 'html-names.csv', mimeType: 'text/csv', buffer: Buffer.from(`${header}\n${rows.join('\n')}\n`) });
  await expect(page.getByTestId('performance-status')).toContainText('html-names.csv: 4 points, 30 frames');
  const panel = page.getByTestId('correspondence-panel');
  await expect(panel).toContainText('<b>bold</b>');
  await expect(panel).toContainText('ok&amp;');
  // Open every zone so every row is rendered, then look for markup that should not exist.
  for (const d of await panel.locator('details').all()) await d.evaluate((e) => ((e as HTMLDetailsElement).open = true));
  await expect(panel).toContainText('<img src=x onerror=window.__pwned=1>');
  expect(await page.locator('img[src="x"]').count()).toBe(0);
  expect(await page.locator('.app b').filter({ hasText: 'bold' }).count()).toBe(0);
  expect(await page.evaluate(() => (window as unknown as { __pwned?: number }).__pwned)).toBeUndefined();
  // Saved in the project and restored after a reload, still as text.
  await project(page, (p) => p.flushAutosave());
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 30_000 });
  await expect(page.getByTestId('performance-status')).toContainText('html-names.csv: 4 points, 30 frames');
  expect(await page.locator('img[src="x"]').count()).toBe(0);
  expect(await page.evaluate(() => (window as unknown as { __pwned?: number }).__pwned)).toBeUndefined();
});

test('a 100,000-frame take loads and solves without freezing the tab; memory is reported', async ({ page }) => {
  test.setTimeout(400_000);
  await openDemo(page);
  // Every main-thread task over 50 ms, from here on.
  await page.evaluate(() => {
    const w = window as unknown as { __longTasks: number[] };
    w.__longTasks = [];
    const marks = ((window as unknown as { __marks: string[] }).__marks = [] as string[]);
    new PerformanceObserver((list) => list.getEntries().forEach((e) => (w.__longTasks.push(e.duration), marks.push(`task ${e.startTime.toFixed(0)} +${e.duration.toFixed(0)}`)))).observe({ type: 'longtask', buffered: false });
    let last = '';
    setInterval(() => {
      const g = (window as unknown as { __glissoir: { timeline: { solve(): { state: string; phase?: string } }; project: { autosave(): { state: string } } } }).__glissoir;
      const now = `${g.timeline.solve().state}/${g.timeline.solve().phase ?? ''} autosave:${g.project.autosave().state}`;
      if (now !== last) marks.push(`${performance.now().toFixed(0)} ${now}`);
      last = now;
    }, 20);
  });
  const heapBefore = await page.evaluate(() => (window as unknown as { __glissoir: { project: { heapBytes(): number | null } } }).__glissoir.project.heapBytes());
  const { buildMs, loadMs } = await page.evaluate(() => (window as unknown as { __glissoir: { project: { loadStretchedTake(n: number): { buildMs: number; loadMs: number } } } }).__glissoir.project.loadStretchedTake(100_000));
  await expect(page.getByTestId('performance-status')).toContainText('openface-test-100000.csv: 68 points, 100000 frames');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  const loadTasks = await page.evaluate(() => (window as unknown as { __longTasks: number[] }).__longTasks.splice(0));

  // GLISSOIR_PROFILE=1: a CPU profile of the main thread over the solve, its heaviest functions printed.
  const cdp = process.env.GLISSOIR_PROFILE ? await page.context().newCDPSession(page) : null;
  if (cdp) {
    await cdp.send('Profiler.enable');
    await cdp.send('Profiler.setSamplingInterval', { interval: 1000 });
    await cdp.send('Profiler.start');
  }
  await page.getByTestId('solve-start').click();
  // While it solves, the page keeps answering: a timer scheduled every 100 ms never waits much longer.
  const lag = page.evaluate(
    () =>
      new Promise<number>((resolve) => {
        let worst = 0;
        let last = performance.now();
        const tick = setInterval(() => {
          const now = performance.now();
          worst = Math.max(worst, now - last - 100);
          last = now;
          const t = (window as unknown as { __glissoir: { timeline: { solve(): { state: string } } } }).__glissoir.timeline.solve();
          if (t.state !== 'running' && t.state !== 'idle') {
            clearInterval(tick);
            resolve(worst);
          }
        }, 100);
      }),
  );
  await expect(page.getByTestId('solve-progress')).toBeVisible({ timeout: 30_000 });
  await page.screenshot({ path: 'test-results/project-100k-solving.png' });
  await expect(page.getByTestId('solve-summary')).toContainText('100000 frames', { timeout: 360_000 });
  const worstLag = await lag;
  if (cdp) {
    const { profile } = (await cdp.send('Profiler.stop')) as { profile: { nodes: { id: number; callFrame: { functionName: string; url: string; lineNumber: number } }[]; samples: number[]; timeDeltas: number[] } };
    const self = new Map<number, number>();
    profile.samples.forEach((id, i) => self.set(id, (self.get(id) ?? 0) + (profile.timeDeltas[i] ?? 0)));
    const byName = new Map<string, number>();
    for (const n of profile.nodes) {
      const key = `${n.callFrame.functionName || '(anonymous)'} ${n.callFrame.url.split('/').pop()}:${n.callFrame.lineNumber}`;
      byName.set(key, (byName.get(key) ?? 0) + (self.get(n.id) ?? 0));
    }
    console.log([...byName].sort((a, b) => b[1] - a[1]).slice(0, 15).map(([k, us]) => `${(us / 1000).toFixed(0)} ms ${k}`).join('\n'));
  }
  const solveTasks = await page.evaluate(() => (window as unknown as { __longTasks: number[] }).__longTasks.splice(0));
  const heapAfter = await page.evaluate(() => (window as unknown as { __glissoir: { project: { heapBytes(): number | null } } }).__glissoir.project.heapBytes());
  const summary = await page.getByTestId('solve-summary').textContent();
  const longest = (xs: number[]) => (xs.length ? Math.max(...xs) : 0);
  console.log((await page.evaluate(() => (window as unknown as { __marks: string[] }).__marks)).join('\n'));
  console.log(
    `100k take: built in ${buildMs.toFixed(0)} ms (test code), taken in by the app in ${loadMs.toFixed(0)} ms, longest main-thread task while loading ${longest(loadTasks).toFixed(0)} ms; ` +
      `solve: ${summary?.replace(/\s+/g, ' ')}; longest main-thread task during the solve ${longest(solveTasks).toFixed(0)} ms ` +
      `(${solveTasks.length} over 50 ms), worst timer lag ${worstLag.toFixed(0)} ms; JS heap ${((heapBefore ?? 0) / 1e6).toFixed(0)} → ${((heapAfter ?? 0) / 1e6).toFixed(0)} MB`,
  );
  // The tab never hangs: the solve runs in the worker, and what the main thread does when the curves arrive
  // (slider-major → frame-major, the timeline store, the curve editor) stays under the 5 s a browser calls a hang.
  // Measured here: 1.1–3.4 s on the shared 2-core machine — a pause, not a freeze; moving that work off the main
  // thread is the next step (see the project report).
  expect(longest(solveTasks)).toBeLessThan(5000);
  expect(worstLag).toBeLessThan(5000);
  expect(heapAfter ?? 0).toBeLessThan(1.5e9);
  const value = await timeline(page, (t) => t.curveValue('jawOpen' as never, 99_999 as never));
  expect(Number.isFinite(value)).toBe(true);
});

test('cancel stops a 30,000-frame solve mid-way within seconds, without a crash', async ({ page }) => {
  await openDemo(page);
  await page.evaluate(() => (window as unknown as { __glissoir: { project: { loadStretchedTake(n: number): unknown } } }).__glissoir.project.loadStretchedTake(30_000));
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await page.getByTestId('solve-start').click();
  await expect.poll(() => timeline(page, (t) => (t.solve() as { done?: number; phase?: string }).done ?? 0), { timeout: 120_000 }).toBeGreaterThan(0);
  const clicked = Date.now();
  await page.getByTestId('solve-cancel').click();
  await expect.poll(() => timeline(page, (t) => (t.solve() as { state: string }).state), { timeout: 30_000 }).toBe('cancelled');
  const ms = Date.now() - clicked;
  console.log(`cancel: the 30,000-frame solve stopped ${ms} ms after the click`);
  expect(ms).toBeLessThan(5000);
  await expect(page.getByTestId('solve-panel')).toContainText('cancelled');
  const done = await timeline(page, (t) => t.solve());
  expect(done).toEqual({ state: 'cancelled' });
  expect(await project(page, (p) => p.supervisor().crashes)).toBe(0);
});

test('the reference solver on a 3,000-frame take says it solves every frame together, counting iterations', async ({ page }) => {
  await openDemo(page);
  await page.evaluate(() => (window as unknown as { __glissoir: { project: { loadStretchedTake(n: number): unknown } } }).__glissoir.project.loadStretchedTake(3000));
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await page.getByTestId('solve-method').selectOption('reference');
  await page.getByTestId('solve-start').click();
  // The first report after five iterations (the reference method's unit), not "10 / 2000 frames · 0 frames/s".
  const line = page.getByTestId('solve-progress-line');
  await expect(line).toContainText('iteration', { timeout: 120_000 });
  const text = (await line.textContent())!;
  console.log(`reference progress: ${text}`);
  expect(text).toMatch(/^reference solve, all 3,000 frames together: iteration \d+ \(at most \d+\) · [\d.]+ iterations\/s$/);
  expect(text).not.toMatch(/frames\/s/);
  await page.getByTestId('solve-cancel').click();
  await expect.poll(() => timeline(page, (t) => (t.solve() as { state: string }).state), { timeout: 60_000 }).toBe('cancelled');
});

test('a take too large for the solver memory is refused before it is sent; run out for real, the worker restarts and the session goes on', async ({ page }) => {
  test.setTimeout(600_000);
  const errors = watchErrors(page);
  await openDemo(page);
  // 1,000,000 frames of the demo's 68 points (816 MB of positions): about 5.7 GB of solver memory, the module has
  // 2 GB; sent anyway, the take's own copy into the heap and the session's track (3K doubles a frame) already pass it.
  const loading = Date.now();
  await page.evaluate(() => (window as unknown as { __glissoir: { project: { loadStretchedTake(n: number): unknown } } }).__glissoir.project.loadStretchedTake(1_000_000));
  await expect(page.getByTestId('performance-status')).toContainText('1000000 frames', { timeout: 300_000 });
  console.log(`the 1,000,000-frame take taken in by the app in ${((Date.now() - loading) / 1000).toFixed(1)} s`);
  const panel = page.getByTestId('solve-panel');
  await expect(panel).toContainText("this take is too large for the solver's memory: 1,000,000 frames × 68 points × 52 sliders need about 5.69 GB", { timeout: 60_000 });
  await expect(panel).toContainText('more than the 2.00 GB the solver (WebAssembly) can use');
  await expect(page.getByTestId('solve-start')).toBeDisabled();
  await page.screenshot({ path: 'test-results/screenshots/take-too-large.png' });
  expect(await project(page, (p) => p.supervisor().crashes)).toBe(0);

  // Sent anyway (the estimate bypassed once): the worker really runs out, the supervisor restarts it, the take and
  // the map stay, and the restarted worker's re-solve is refused by the estimate instead of crashing again.
  await page.evaluate(() => {
    const p = (window as unknown as { __glissoir: { project: { skipMemoryCheck(s: boolean): void; solveNow(): void } } }).__glissoir.project;
    p.skipMemoryCheck(true);
    p.solveNow();
  });
  await expect.poll(() => timeline(page, (t) => (t.solve() as { state: string }).state), { timeout: 30_000 }).toBe('running');
  await page.evaluate(() => (window as unknown as { __glissoir: { project: { skipMemoryCheck(s: boolean): void } } }).__glissoir.project.skipMemoryCheck(false));
  await expect.poll(() => project(page, (p) => p.supervisor().restarts), { timeout: 300_000 }).toBe(1);
  const crash = await project(page, (p) => (p as unknown as { supervisor(): { lastCrash: string | null } }).supervisor().lastCrash);
  console.log(`the worker ran out: ${crash}`);
  expect(crash).toMatch(/Aborted|memory|OOM|RuntimeError/i);
  await expect(page.getByTestId('project-message')).toContainText('the solver crashed');
  await expect(page.getByTestId('project-message')).toContainText('your project is intact');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready', { timeout: 60_000 });
  await expect(page.getByTestId('performance-status')).toContainText('1000000 frames');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(panel).toContainText("this take is too large for the solver's memory");
  expect(await project(page, (p) => p.supervisor().crashes)).toBe(1);
  // The restarted worker solves a take that fits.
  await page.evaluate(() => (window as unknown as { __glissoir: { project: { loadStretchedTake(n: number): unknown } } }).__glissoir.project.loadStretchedTake(300));
  await expect(page.getByTestId('performance-status')).toContainText('300 frames');
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toContainText('300 frames', { timeout: 120_000 });
  expect(errors).toEqual([]);
});

test('after a reload the fit error keeps its units and the curve editor its selection', async ({ page }) => {
  const errors = watchErrors(page);
  await openDemo(page);
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 120_000 });
  await expect(page.getByTestId('error-legend')).toContainText('fit error, % of the face width');
  // Two curves of the artist's choosing.
  await page.getByTestId('curve-sliders').getByRole('checkbox').first().waitFor();
  const chosen = ['jawOpen', 'mouthSmile_L'];
  const shown = await timeline(page, (t) => t.selected() as string[]);
  for (const name of [...shown.filter((n) => !chosen.includes(n)), ...chosen.filter((n) => !shown.includes(n))]) {
    await page.getByTestId('curve-sliders').getByText(name, { exact: true }).click();
  }
  await expect.poll(() => timeline(page, (t) => (t.selected() as string[]).slice().sort())).toEqual(chosen);
  const legend = (await page.getByTestId('error-legend').textContent())!;
  await project(page, (p) => p.flushAutosave());
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 60_000 });
  await expect(page.getByTestId('error-legend')).toHaveText(legend);
  expect((await timeline(page, (t) => t.selected() as string[])).slice().sort()).toEqual(chosen);
  expect(errors).toEqual([]);
});
