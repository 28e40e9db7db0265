// A correction key on the thesis' 87 s take at 60 fps (5,220 frames): each edit re-blends the whole take in the
// worker and redraws the curves. The time from the edit to the curve editor's draw is printed, not asserted (the
// machines are shared and noisy). playwright.config.ts runs this spec twice: in stock headless Chromium, where after
// a key press Chromium holds every other task (the worker's reply too) until the frame showing the key press is
// presented, slow here because the page is composited by SwiftShader in software; and with that deferral off
// ("reblend-latency-no-input-deferral"), which leaves the app's own path: worker, main thread, draw.
import { expect, test, type Page, callHook, settle, watchConsole } from './support';
import { MainThreadTrace } from './main-thread-trace';

// GLISSOIR_TRACE_KEYS=1: each key press traced (Chromium's tracing), the main thread's tasks until the redraw printed.
const TRACE_KEYS = process.env.GLISSOIR_TRACE_KEYS === '1';

interface TimelineHook {
  seek(frame: number): void;
  take(): { frameCount: number } | null;
  curveValue(slider: string, frame: number): number | null;
  correctionDelta(): number[] | null;
  keys(): number[];
  lastSolverBlendMs(): number | null;
  lastBlendMs(): number | null;
  lastApplyMs(): number | null;
  lastBlendPath(): { toWorkerMs: number; backMs: number } | null;
  lastRedrawMs(): number | null;
  clearRedrawMs(): void;
  blendPending(): boolean;
  lastTeach(): { keys: number; solverMs: number; ms: number; helperUsed?: boolean; phases?: { teachMs: number; resolveMs: number; blendMs: number; residualsMs: number } } | null;
}

const timeline = <T, A = undefined>(page: Page, fn: (t: TimelineHook, arg: A) => T, arg?: A) => callHook(page, 'timeline', fn, arg);

test('a 5,220-frame take: every key edit re-blends the whole take and redraws it (figures printed)', async ({ page }) => {
  // Six re-solves of the take (about 1 s each unloaded, 10-15 s on the two cores at load 20-30): ten minutes, so a
  // loaded run prints its figures rather than being cut off.
  test.setTimeout(600_000);
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  // The thesis' 87 s take at 60 fps, from the demo take played back and forth (the same points, so the same map).
  await callHook(page, 'project', (p: { loadStretchedTake(n: number): unknown }) => p.loadStretchedTake(5220));
  await expect(page.getByTestId('performance-status')).toContainText('5220 frames');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 180_000 });
  expect(await timeline(page, (t) => t.take()?.frameCount)).toBe(5220);
  // The worker's helper (resolve-helper.ts; it would start at the first key) is started now and has done its copy of
  // the solve: from now on each key's re-solve is shared with it (the same curves either way: resolve-parts.test.ts).
  type HelperStatus = { helper: boolean; enabled: boolean; behind: boolean };
  const helper = (enabled?: boolean) =>
    callHook(page, 'project', (p: { solverHelper(enabled?: boolean): Promise<HelperStatus> | null }, e: boolean | undefined) => p.solverHelper(e), enabled);
  await expect.poll(() => helper(true), { timeout: 180_000 }).toEqual({ helper: true, enabled: true, behind: false });
  // The solve's own blend (no key yet) is no edit: the panel says nothing of frames moved ("moved 0 frames" before).
  await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
  await expect(page.getByTestId('correction-moved')).toHaveCount(0);

  // Key, re-key and key again as an artist would: each edit is timed from its sending to the curve editor's draw.
  const edits = [
    { frame: 1000, jaw: 0.9 },
    { frame: 1000, jaw: 0.6 },
    { frame: 2600, jaw: 0.8 },
    { frame: 4100, jaw: 0.7 },
    { frame: 2600, jaw: 0.3 },
    { frame: 4100, jaw: 0.5 },
  ];
  // Every other edit re-solves without the helper, so both are timed in the same run, under the same load.
  const figures: { redraw: number; solver: number; reply: number; apply: number; draw: number; toWorker: number; back: number; longTasks: string; teach: number; taught: number; resolve: number; helper: boolean }[] = [];
  for (const [index, edit] of edits.entries()) {
    const withHelper = index % 2 === 0;
    await helper(withHelper);
    // The previous edit's second state (the take re-solved with what the keys taught) first.
    await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
    await timeline(page, (t) => t.clearRedrawMs());
    await timeline(page, (t, frame) => t.seek(frame), edit.frame);
    await callHook(page, null, (g: { setSlider(n: string, v: number): boolean }, v: number) => g.setSlider('jawOpen', v), edit.jaw);
    await page.getByTestId('timeline-canvas').hover();
    // The artist sees the posed face, then keys it: the viewer draws the pose (two animation frames) and a human's
    // reaction time passes, so the key's figure does not carry the slider's own frame still being drawn in software.
    await settle(page);
    await page.waitForTimeout(250);
    // The pose is on the rig as K is pressed (a reply landing meanwhile keeps it: playback-driver.ts).
    expect((await callHook(page, null, (g: { sliderValues(): number[]; sliderNames(): string[] }) => g.sliderValues()[g.sliderNames().indexOf('jawOpen')]))).toBeCloseTo(edit.jaw, 2);
    // The main thread's long tasks (over 50 ms) from the key press on: what holds the worker's reply back.
    await page.evaluate(() => {
      const w = window as unknown as { __longTasks: { start: number; ms: number }[]; __longTaskObserver?: PerformanceObserver; __keyAt: number };
      w.__longTaskObserver?.disconnect();
      w.__longTasks = [];
      w.__keyAt = performance.now();
      w.__longTaskObserver = new PerformanceObserver((list) => list.getEntries().forEach((e) => w.__longTasks.push({ start: e.startTime - w.__keyAt, ms: e.duration })));
      w.__longTaskObserver.observe({ type: 'longtask' });
    });
    const trace = TRACE_KEYS ? await MainThreadTrace.start(page) : null;
    await page.keyboard.press('k');
    await expect.poll(() => timeline(page, (t) => t.lastRedrawMs())).not.toBeNull();
    if (trace) console.log(`[${test.info().project.name}] key ${index + 1}: the main thread's tasks from the keydown (redraw at ${(await timeline(page, (t) => t.lastRedrawMs()))!.toFixed(0)} ms)\n${await trace.stop(200)}`);
    // Then the keys teach the solve and the worker re-solves the take: wait for that second state before reading.
    await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
    const teach = (await timeline(page, (t) => t.lastTeach()))!;
    expect(teach.helperUsed).toBe(withHelper);
    const jawAtKey = await timeline(page, (t, frame) => t.curveValue('jawOpen', frame), edit.frame);
    expect(jawAtKey).toBeCloseTo(edit.jaw, 6); // the key's own frame takes the key's values
    // Where the time went: the reply handled (the worker's blend, the message, the main thread's queue), the blend put
    // on the timeline, then the wait for the curve editor's draw.
    const blend = (await timeline(page, (t) => t.lastBlendMs()))!;
    const apply = (await timeline(page, (t) => t.lastApplyMs()))!;
    const redraw = (await timeline(page, (t) => t.lastRedrawMs()))!;
    const path = (await timeline(page, (t) => t.lastBlendPath()))!;
    const longTasks = await page.evaluate(() =>
      (window as unknown as { __longTasks: { start: number; ms: number }[] }).__longTasks.filter((l) => l.start > -50 && l.start < 500).map((l) => `${l.ms.toFixed(0)} ms at +${l.start.toFixed(0)}`).join(', '),
    );
    figures.push({ redraw, solver: (await timeline(page, (t) => t.lastSolverBlendMs()))!, reply: blend - apply, apply, draw: redraw - blend, toWorker: path.toWorkerMs, back: path.backMs, longTasks, teach: teach.solverMs, taught: teach.ms, resolve: teach.phases?.resolveMs ?? NaN, helper: withHelper });
    if (teach.phases) console.log(`teach phases (ms): offset ${teach.phases.teachMs.toFixed(0)}, re-solve ${teach.phases.resolveMs.toFixed(0)} (${teach.helperUsed ? 'half of it on the helper worker' : 'all in the worker'}), corrected curves ${teach.phases.blendMs.toFixed(0)}, residual strip ${teach.phases.residualsMs.toFixed(0)}`);
  }
  expect(await timeline(page, (t) => t.keys())).toEqual([1000, 2600, 4100]);
  const delta = (await timeline(page, (t) => t.correctionDelta()))!;
  expect(delta).toHaveLength(5220);
  // The take replays its 100 frames every 198: a frame 198 after a key shows the same face, far from the key in
  // time, and takes the correction too (thesis 3.4: corrections spread to similar frames, not to neighbours only).
  expect(delta[4100 + 198]).toBeGreaterThan(0.01);
  const untouched = delta.filter((d) => d < 1e-9).length;
  const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
  const shared = figures.filter((f) => f.helper), alone = figures.filter((f) => !f.helper);
  console.log(
    `[${test.info().project.name}] 5,220 frames, ${edits.length} key edits: re-blended and redrawn in ${figures.map((f) => f.redraw.toFixed(0)).join(', ')} ms ` +
      `(median ${median(figures.map((f) => f.redraw)).toFixed(0)} ms); solver ${figures.map((f) => f.solver.toFixed(1)).join(', ')} ms; ` +
      `${untouched} frames untouched; keys teach and the take is re-solved in the worker with its helper in ${shared.map((f) => f.teach.toFixed(0)).join(', ')} ms ` +
      `(median ${median(shared.map((f) => f.teach)).toFixed(0)} ms, the re-solve ${median(shared.map((f) => f.resolve)).toFixed(0)} ms), alone in ` +
      `${alone.map((f) => f.teach.toFixed(0)).join(', ')} ms (median ${median(alone.map((f) => f.teach)).toFixed(0)} ms, the re-solve ${median(alone.map((f) => f.resolve)).toFixed(0)} ms): ` +
      `${(median(alone.map((f) => f.teach)) / median(shared.map((f) => f.teach))).toFixed(2)}x; on the timeline ${figures.map((f) => f.taught.toFixed(0)).join(', ')} ms after the key`,
  );
  console.log(
    `[${test.info().project.name}] where the redraw's time went (medians, ms): the reply handled ${median(figures.map((f) => f.reply)).toFixed(1)} ` +
      `(of it the way to the worker ${median(figures.map((f) => f.toWorker)).toFixed(1)}, the worker's blend ${median(figures.map((f) => f.solver)).toFixed(1)}, the way back ${median(figures.map((f) => f.back)).toFixed(1)}), put on the timeline ${median(figures.map((f) => f.apply)).toFixed(1)}, then to the draw ${median(figures.map((f) => f.draw)).toFixed(1)}`,
  );
  console.log(`[${test.info().project.name}] the main thread's long tasks from each key press: ${figures.map((f) => `[${f.longTasks}]`).join(' ')}`);
  for (const f of figures) expect(f.solver).toBeGreaterThan(0);
  await page.screenshot({ path: `test-results/timeline/timeline-5220-keys-${test.info().project.name}.png` });
  expect(errors).toEqual([]);
});
