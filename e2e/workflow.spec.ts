// The whole workflow as a new user, from the start page: load a rig, load a performance, correspond (five clicked
// anchors + auto-suggest), solve, review, correct two frames, export — with numbers asserted at each step and a
// screenshot of each under test-results/tutorial/ (copied to docs/tutorial/, used by docs/tutorial.md, by
// `npm run tutorial-screenshots`; a test run never rewrites committed files).
import { readFileSync } from 'node:fs';
import { downloadCsvExport, expect, test, type Page } from './support';

interface Ref {
  mesh: string;
  primitive: number;
  vertex: number;
}

type Hook = {
  correspondence: { selected(): string | null; clickPointFor(ref: Ref): { x: number; y: number } | null; binding(name: string): Ref | null };
  timeline: {
    seek(frame: number): void;
    frame(): number;
    solve(): { state: string; summary?: { energyFixed: number; energyRealigned: number; frames: number } };
    curveValue(slider: string, frame: number): number | null;
    solvedValue(slider: string, frame: number): number | null;
    correctionDelta(): number[] | null;
    keys(): number[];
    blendPending(): boolean;
  };
  sliderNames(): string[];
  sliderValues(): number[];
  setSlider(name: string, value: number): boolean;
};

const hook = <T>(page: Page, fn: (h: Hook, arg: unknown) => T, arg?: unknown) =>
  page.evaluate(([source, a]) => new Function('h', 'arg', `return (${source})(h, arg)`)((window as unknown as { __glissoir: Hook }).__glissoir, a) as T, [fn.toString(), arg] as const);

const shot = (page: Page, name: string) => page.screenshot({ path: `test-results/tutorial/${name}.png` });
const settle = (page: Page) => page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));

// The anchors a user clicks: outer eye corners, nose tip, mouth corners, on the vertices of the shipped facecap map.
const shippedMap = JSON.parse(readFileSync('public/rigs/openface68-facecap.map.json', 'utf8')) as { points: (Ref & { name: string })[] };
const anchorRef = (name: string): Ref => {
  const p = shippedMap.points.find((q) => q.name === name)!;
  return { mesh: p.mesh, primitive: p.primitive, vertex: p.vertex };
};

test('a new user goes from the start page to an exported, corrected take', async ({ page }) => {
  const pageErrors: string[] = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));

  // 1. The start page: the solver starts, the demo rig shows.
  await page.goto('/');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready', { timeout: 30_000 });
  await expect(page.getByTestId('rig-status')).toContainText('52 morph targets');
  await settle(page);
  await shot(page, '01-start');

  // 2. Load a rig from a file (the user's own rig; here facecap.glb from disk).
  await page.getByTestId('rig-file-input').setInputFiles('public/rigs/facecap.glb');
  await expect(page.getByTestId('rig-status')).toHaveText('facecap.glb: 4368 vertices, 52 morph targets, 0 joints');
  expect(await hook(page, (h) => h.sliderNames().length)).toBe(52);
  await shot(page, '02-rig');

  // 3. Load a performance from a file: an OpenFace 2.x CSV, 68 landmarks, 100 frames; nothing is bound yet.
  await page.getByTestId('performance-file-input').setInputFiles('public/rigs/openface-test.csv');
  await expect(page.getByTestId('performance-status')).toContainText('openface-test.csv: 68 points, 100 frames');
  await expect(page.getByTestId('bound-count')).toHaveText('0 / 68 bound');
  await settle(page);
  await shot(page, '03-performance');

  // 4. Correspond: five anchors clicked on the face, then auto-suggest proposes the other 63.
  for (const name of ['P36', 'P45', 'P30', 'P48', 'P54']) {
    await page.getByTestId(`anchor-${name}`).click();
    expect(await hook(page, (h) => h.correspondence.selected())).toBe(name);
    await settle(page);
    const box = (await page.getByTestId('viewer-canvas').boundingBox())!;
    const at = await hook(page, (h, ref) => h.correspondence.clickPointFor(ref as Ref), anchorRef(name));
    expect(at, `a clickable spot for ${name}`).not.toBeNull();
    await page.mouse.click(box.x + at!.x, box.y + at!.y);
    expect(await hook(page, (h, n) => h.correspondence.binding(n as string), name)).toEqual(anchorRef(name));
  }
  await expect(page.getByTestId('bound-count')).toHaveText('5 / 68 bound');
  await shot(page, '04-anchors');
  await page.getByTestId('auto-suggest').click();
  await expect(page.getByTestId('accept-suggestions')).toHaveText('Accept 63');
  await page.getByTestId('accept-suggestions').click();
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await settle(page);
  await shot(page, '05-corresponded');

  // 5. Solve: every frame, and the energy falls when the target is realigned to the rig.
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toContainText('100 frames', { timeout: 120_000 });
  const solve = await hook(page, (h) => h.timeline.solve());
  expect(solve.state).toBe('done');
  const { energyFixed, energyRealigned } = solve.summary!;
  console.log(`workflow: solve energy ${energyFixed.toPrecision(4)} (fixed target) → ${energyRealigned.toPrecision(4)} (realigned)`);
  expect(Number.isFinite(energyFixed) && Number.isFinite(energyRealigned)).toBe(true);
  expect(energyRealigned).toBeLessThan(energyFixed);
  await settle(page);
  await shot(page, '06-solved');

  // 6. Review: at frame 50 the rig shows the curves' values, and the take's jaw moves over the take.
  await hook(page, (h) => h.timeline.seek(50));
  await expect.poll(() => hook(page, (h) => h.timeline.frame())).toBe(50);
  const names = await hook(page, (h) => h.sliderNames());
  const jaw = names.indexOf('jawOpen');
  expect(jaw).toBeGreaterThanOrEqual(0);
  await expect.poll(async () => Math.abs((await hook(page, (h) => h.sliderValues()))[jaw] - (await hook(page, (h) => h.timeline.curveValue('jawOpen', 50)))!)).toBeLessThan(1e-6);
  const jawCurve = await hook(page, (h) => Array.from({ length: 100 }, (_, t) => h.timeline.curveValue('jawOpen', t)!));
  const spread = Math.max(...jawCurve) - Math.min(...jawCurve);
  console.log(`workflow: jawOpen over the take ${Math.min(...jawCurve).toFixed(3)} … ${Math.max(...jawCurve).toFixed(3)}`);
  expect(spread).toBeGreaterThan(0.01);
  await settle(page);
  await shot(page, '07-review');

  // 7. Correct two frames: pose the rig (a slider) at the frame and set a key; the corrected curve goes through it.
  const corrections: { frame: number; slider: string; value: number }[] = [];
  for (const [frame, slider] of [
    [30, 'jawOpen'],
    [75, 'mouthSmile_L'],
  ] as const) {
    await hook(page, (h, f) => h.timeline.seek(f as number), frame);
    await expect.poll(() => hook(page, (h) => h.timeline.frame())).toBe(frame);
    // The previous key's re-blend first: when it lands, the playhead puts the new curves on the rig, over a pose.
    await expect.poll(() => hook(page, (h) => h.timeline.blendPending())).toBe(false);
    const j = names.indexOf(slider);
    // The curves shown (with what the previous key taught the solve, and its blend) are what the artist poses from.
    const shown = (await hook(page, (h, a) => h.timeline.curveValue((a as string[])[0], Number((a as string[])[1])), [slider, String(frame)]))!;
    // The playhead puts the curves on the rig first; pose it after that.
    await expect.poll(async () => Math.abs((await hook(page, (h) => h.sliderValues()))[j] - shown)).toBeLessThan(1e-9);
    await settle(page);
    const value = shown > 0.5 ? shown - 0.3 : shown + 0.3;
    expect(await hook(page, (h, a) => h.setSlider((a as [string, number])[0], (a as [string, number])[1]), [slider, value])).toBe(true);
    expect((await hook(page, (h) => h.sliderValues()))[j]).toBeCloseTo(value, 9);
    await page.getByTestId('correction-set-key').click();
    corrections.push({ frame, slider, value });
  }
  await expect.poll(() => hook(page, (h) => h.timeline.keys())).toEqual([30, 75]);
  for (const c of corrections) {
    await expect.poll(() => hook(page, (h, a) => h.timeline.curveValue((a as string[])[0], Number((a as string[])[1])), [c.slider, String(c.frame)]), { timeout: 20_000 }).toBeCloseTo(c.value, 6);
  }
  // Once the re-solve with what the keys taught is on the timeline too.
  await expect.poll(() => hook(page, (h) => h.timeline.blendPending()), { timeout: 60_000 }).toBe(false);
  const delta = (await hook(page, (h) => h.timeline.correctionDelta()))!;
  console.log(`workflow: correction changes frame 30 by ${delta[30].toFixed(3)}, frame 75 by ${delta[75].toFixed(3)}, frame 0 by ${delta[0].toExponential(1)}`);
  // Each key moved its frame by 0.3 (asserted above); the keys taught the solve, which was re-solved and moved part of
  // the way itself, so what is left for the correction over the new solve is less, but not nothing.
  expect(delta[30]).toBeGreaterThan(0.05);
  expect(delta[75]).toBeGreaterThan(0.05);
  await settle(page);
  await shot(page, '08-corrected');

  // 8. Export the corrected curves as CSV: one row per frame, a column per slider, the keyed values in it.
  const { fileName, lines: csv } = await downloadCsvExport(page);
  expect(fileName).toMatch(/^openface-test.*\.csv$/);
  expect(csv).toHaveLength(101);
  const header = csv[0].split(',');
  expect(header.slice(0, 2)).toEqual(['frame', 'time_s']);
  expect(header).toHaveLength(2 + 52);
  for (const c of corrections) {
    const cell = Number(csv[1 + c.frame].split(',')[header.indexOf(c.slider)]);
    expect(cell).toBeCloseTo(c.value, 6);
  }
  const jawAt50 = Number(csv[51].split(',')[header.indexOf('jawOpen')]);
  expect(jawAt50).toBeCloseTo((await hook(page, (h) => h.timeline.curveValue('jawOpen', 50)))!, 6);
  await expect(page.getByTestId('export-report')).toContainText('100 frames × 52 sliders');
  await shot(page, '09-exported');

  // And the afternoon's work is one project file.
  const projectDownload = page.waitForEvent('download');
  await page.getByTestId('project-save').click();
  const saved = JSON.parse(Buffer.concat(await (await (await projectDownload).createReadStream()).toArray()).toString('utf8'));
  expect(saved.rig).toMatchObject({ kind: 'file', name: 'facecap.glb' });
  expect(saved.corrections.keys.map((k: { frame: number }) => k.frame)).toEqual([30, 75]);
  expect(saved.results.solved.frameCount).toBe(100);
  expect(typeof saved.results.corrected).toBe('string');
  await expect(page.getByTestId('project-message')).toContainText('saved openface-test.glissoir.json');
  await page.getByTestId('project-panel').scrollIntoViewIfNeeded();
  await shot(page, '10-project');
  expect(pageErrors).toEqual([]);
});
