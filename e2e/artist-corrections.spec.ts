// An artist's correction session where the truth is known: facecap's recorded take posed on the rig as another
// actor (a smooth identity field on the face, web/src/solver/actor-cases.ts), written as the generic wide CSV the
// demo track uses and opened in the app with the demo map. Solve; then at three frames the error strip shows among
// the worst, pose the rig with the slider panel's own sliders (each the solve got visibly wrong, set to what the
// actor did, as an artist matching the reference would) and press K. After each key the instant blend shows, then
// the take re-solved with what the keys taught the solve (core/teach.h). The error strip (each frame's fit residual,
// of the curves shown) drops where the keys reach, and so does the error against the recorded weights; the key
// track's bars say how much each frame moved; undo and redo give back the curves exactly, bit for bit.
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { makeActorCase } from '../web/src/solver/actor-cases';
import { loadFacecapCase } from '../web/src/solver/facecap-ground-truth';
import { loadGlissoirNode } from '../web/src/solver/wasm-node';
import { expect, test, type Page, callHook, settle, watchConsole } from './support';

interface TimelineHook {
  frame(): number;
  seek(frame: number): void;
  curveValue(slider: string, frame: number): number | null;
  curvesSnapshot(): number[];
  residuals(): number[];
  keys(): number[];
  blendPending(): boolean;
  lastTeach(): { keys: number; solverMs: number; ms: number; offsetChange: number } | null;
  influence(): { frame: number; runs: [number, number][] }[];
  moved(): number[];
  sliderNames(): string[];
}

const timeline = <T, A = undefined>(page: Page, fn: (t: TimelineHook, arg: A) => T, arg?: A) => callHook(page, 'timeline', fn, arg);
const sliderValues = (page: Page) => callHook(page, null, (g: { sliderValues(): number[] }) => g.sliderValues());
const settled = (page: Page) => expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
const mean = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / Math.max(1, xs.length);

/** The other actor's take as a wide CSV (frame, time, then x, y, z per point, metres), and its recorded weights. */
async function otherActorTake(): Promise<{ path: string; weights: Float64Array; sliders: string[]; frames: number }> {
  const api = await loadGlissoirNode();
  const facecap = await loadFacecapCase();
  const actor = makeActorCase(api, facecap, { identitySeed: 1 });
  const { names, frameCount, positions } = actor.points;
  const header = ['frame', 'time', ...names.flatMap((n) => [`${n}_x`, `${n}_y`, `${n}_z`])].join(',');
  const rows = Array.from({ length: frameCount }, (_, t) =>
    [String(t), (t / 30).toFixed(6), ...Array.from(positions.subarray(3 * names.length * t, 3 * names.length * (t + 1)), (v) => v.toPrecision(9))].join(','),
  );
  const dir = join('test-results', 'timeline');
  mkdirSync(dir, { recursive: true });
  const path = join(dir, 'other-actor-97.csv');
  writeFileSync(path, `${header}\n${rows.join('\n')}\n`);
  return { path, weights: actor.weights, sliders: facecap.space.sliderNames, frames: frameCount };
}

test("an artist's session: pose and key three frames, the error drops where the keys reach, undo and redo are exact", async ({ page }) => {
  const errors = watchConsole(page);
  const take = await otherActorTake();
  const n = take.sliders.length;
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await page.getByTestId('performance-file-input').setInputFiles(take.path);
  await expect(page.getByTestId('performance-status')).toContainText('other-actor-97.csv: 97 points, 335 frames');
  await page.getByTestId('map-file-input').setInputFiles('public/rigs/facecap97-facecap.map.json');
  await expect(page.getByTestId('bound-count')).toHaveText('97 / 97 bound');
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 120_000 });
  const before = await timeline(page, (t) => t.residuals());
  expect(before).toHaveLength(take.frames);
  const curveOrder = await timeline(page, (t) => t.sliderNames());
  expect(curveOrder).toEqual(take.sliders);
  // Per frame, the mean |shown - recorded| over the sliders.
  const weightError = (curves: number[]) =>
    Array.from({ length: take.frames }, (_, t) => mean(Array.from({ length: n }, (_, j) => Math.abs(curves[t * n + j] - take.weights[t * n + j]))));
  const errorBefore = weightError(await timeline(page, (t) => t.curvesSnapshot()));

  // Three times: the frame that looks worst against the reference now (the largest error against what the actor did,
  // at least 15 frames from a key), as an artist reviewing the take picks it.
  const frames: number[] = [];
  const names = await callHook(page, null, (g: { sliderNames(): string[] }) => g.sliderNames());
  const snapshots: { curves: number[]; residuals: number[] }[] = [];
  for (let count = 0; count < 3; count++) {
    const now = weightError(await timeline(page, (t) => t.curvesSnapshot()));
    const frame = now.map((e, t) => [e, t]).filter(([, t]) => frames.every((f) => Math.abs(f - t) >= 15)).sort((x, y) => y[0] - x[0])[0][1];
    frames.push(frame);
    await timeline(page, (t, f) => t.seek(f), frame);
    await expect.poll(() => timeline(page, (t) => t.frame())).toBe(frame);
    await settled(page);
    // The playhead puts the curves shown on the rig; the artist poses from there every slider visibly wrong (off by
    // more than 0.01), matching the actor's face.
    const shown = await timeline(page, (t) => t.curvesSnapshot());
    const jaw = names.indexOf('jawOpen');
    await expect.poll(async () => Math.abs((await sliderValues(page))[jaw] - shown[frame * n + take.sliders.indexOf('jawOpen')])).toBeLessThan(1e-9);
    const wrong = take.sliders
      .map((name, j) => ({ name, value: take.weights[frame * n + j], off: Math.abs(shown[frame * n + j] - take.weights[frame * n + j]) }))
      .filter((s) => s.off > 0.01)
      .sort((a, b) => b.off - a.off);
    expect(wrong.length).toBeGreaterThan(0);
    // The slider panel's zones are folded by default: the artist opens them.
    for (const zone of await page.getByTestId('slider-zone').all()) {
      if (!(await zone.evaluate((d) => (d as HTMLDetailsElement).open))) await zone.locator(':scope > summary').click();
    }
    for (const s of wrong) {
      await page.locator(`[data-testid="slider-row"][data-slider="${s.name}"] input[type="range"]`).fill(String(s.value));
      await expect.poll(async () => Math.abs((await sliderValues(page))[names.indexOf(s.name)] - s.value)).toBeLessThan(2e-3);
    }
    await page.keyboard.press('k'); // the slider keeps the focus: K still keys
    await settled(page);
    const taught = (await timeline(page, (t) => t.lastTeach()))!;
    expect(taught.keys).toBe(snapshots.length + 1);
    const s0 = wrong[0];
    expect(await timeline(page, (t, a) => t.curveValue(a[0], a[1]), [s0.name, frame] as [string, number])).toBeCloseTo((await sliderValues(page))[names.indexOf(s0.name)], 9);
    // The key track's bars: the key frame moved by the pose.
    expect((await timeline(page, (t) => t.moved()))[frame]).toBeGreaterThan(0.05);
    snapshots.push({ curves: await timeline(page, (t) => t.curvesSnapshot()), residuals: await timeline(page, (t) => t.residuals()) });
  }
  const keyedInOrder = [...frames];
  frames.sort((x, y) => x - y);
  expect(await timeline(page, (t) => t.keys())).toEqual(frames);

  // Where the keys reach, the fit error the strip shows is lower than before the keys, and so is the error against
  // what the actor did.
  const after = snapshots[2].residuals;
  const errorAfter = weightError(snapshots[2].curves);
  const reached = new Set<number>();
  for (const key of await timeline(page, (t) => t.influence())) for (const [a, b] of key.runs) for (let t = a; t <= b; t++) reached.add(t);
  const inReach = [...reached];
  const teach = (await timeline(page, (t) => t.lastTeach()))!;
  console.log(
    `artist session: keys at ${frames.join(', ')}; ${inReach.length} frames reached; mean fit residual there ${mean(inReach.map((t) => before[t])).toFixed(4)} → ` +
      `${mean(inReach.map((t) => after[t])).toFixed(4)}, over the take ${mean(before).toFixed(4)} → ${mean(after).toFixed(4)}; at the keys ` +
      `${frames.map((f) => `${before[f].toFixed(4)} → ${after[f].toFixed(4)}`).join(', ')}; weight MAE there ${mean(inReach.map((t) => errorBefore[t])).toFixed(4)} → ` +
      `${mean(inReach.map((t) => errorAfter[t])).toFixed(4)}, over the take ${mean(errorBefore).toFixed(4)} → ${mean(errorAfter).toFixed(4)}; ` +
      `last teach and re-solve ${teach.solverMs.toFixed(0)} ms in the worker`,
  );
  expect(inReach.length).toBeGreaterThanOrEqual(3);
  // The fit residual is what the strip can show without the truth; the solve already fitted the points (it read the
  // actor's face as expression), so it drops less than the error against the actor does.
  expect(mean(inReach.map((t) => after[t]))).toBeLessThan(mean(inReach.map((t) => before[t])));
  expect(mean(after)).toBeLessThan(mean(before));
  expect(mean(inReach.map((t) => errorAfter[t]))).toBeLessThan(0.5 * mean(inReach.map((t) => errorBefore[t])));
  expect(mean(errorAfter)).toBeLessThan(mean(errorBefore));
  await settle(page);
  await page.screenshot({ path: 'test-results/timeline/artist-session-3-keys.png' });

  // Undo the third key, then redo it: the curves and the strip are exactly those of before and after it.
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('Control+z');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual(keyedInOrder.slice(0, 2).sort((x, y) => x - y));
  await settled(page);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual(snapshots[1].curves);
  expect(await timeline(page, (t) => t.residuals())).toEqual(snapshots[1].residuals);
  await page.keyboard.press('Control+Shift+z');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual(frames);
  await settled(page);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual(snapshots[2].curves);
  expect(await timeline(page, (t) => t.residuals())).toEqual(snapshots[2].residuals);
  expect(errors).toEqual([]);
});
