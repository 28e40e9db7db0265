import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { CPU_THROTTLE, expect, test, throttleCpu, type Page, callHook, openFold, watchConsole } from './support';

const HERE = dirname(fileURLToPath(import.meta.url));

interface TimelineHook {
  frame(): number;
  playing(): boolean;
  seek(frame: number): void;
  take(): { frameCount: number; fps: number; source: string } | null;
  solve(): { state: string; [key: string]: unknown };
  sliderNames(): string[];
  curveValue(slider: string, frame: number): number | null;
  solvedValue(slider: string, frame: number): number | null;
  correctionDelta(): number[] | null;
  keys(): number[];
  lastBlendMs(): number | null;
  lastSolverBlendMs(): number | null;
  lastApplyMs(): number | null;
  blendError(): string | null;
  blendPending(): boolean;
  watchCurve(slider: string, frame: number): void;
  watchedValues(): number[];
  fitOverlay(): { frame: number; residuals: number[] | null };
  view(): { frameStart: number; frameEnd: number; valueMin: number; valueMax: number } | null;
}

const timeline = <T>(page: Page, fn: (t: TimelineHook) => T) => callHook(page, 'timeline', fn);

/** facecap's recorded take (shared data) as our curves CSV: real weights to review on the timeline. */
function facecapTakeCsv(): string {
  const lines = readFileSync(join(HERE, '..', '..', 'shared', 'data', 'facecap_weights.csv'), 'utf8').trim().split(/\r?\n/);
  const names = lines[0].split(',').slice(1);
  const rows = lines.slice(1).map((line, t) => {
    const [time, ...values] = line.split(',');
    return [String(t), time, ...values].join(',');
  });
  const dir = join(HERE, '..', 'test-results', 'timeline');
  mkdirSync(dir, { recursive: true });
  const path = join(dir, 'facecap-take.csv');
  writeFileSync(path, `${['frame', 'time_s', ...names].join(',')}\n${rows.join('\n')}\n`);
  return path;
}

test('timeline: curves on the canvas, play with space, step with arrows, timecode at the take rate', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('timeline-frame')).toBeVisible();
  await page.getByTestId('demo-performance-select').selectOption('facecap-track-97');
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(335);

  await page.getByTestId('curves-open').setInputFiles(facecapTakeCsv());
  await expect(page.getByTestId('export-report')).toContainText('335 frames × 52 sliders');
  await expect.poll(() => timeline(page, (t) => t.sliderNames().length)).toBe(52);

  // Arrows step, Space plays and pauses.
  await page.getByTestId('timeline-canvas').click({ position: { x: 200, y: 60 } });
  const clicked = await timeline(page, (t) => t.frame());
  expect(clicked).toBeGreaterThan(0);
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(clicked + 2);
  await page.keyboard.press('Shift+ArrowLeft');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(clicked - 8);
  await page.keyboard.press(' ');
  await expect.poll(() => timeline(page, (t) => t.playing())).toBe(true);
  await expect.poll(() => timeline(page, (t) => t.frame())).toBeGreaterThan(clicked - 8); // it plays
  await page.keyboard.press(' ');
  await expect.poll(() => timeline(page, (t) => t.playing())).toBe(false);
  const paused = await timeline(page, (t) => t.frame());
  expect(paused).toBeGreaterThan(clicked - 8);

  await timeline(page, (t) => t.seek(60));
  await expect(page.getByTestId('timeline-timecode')).toHaveText(/^00:00:0[12]:\d\d$/);
  // The rig follows the playhead: the slider store holds the curves' values at the frame.
  const jaw = await timeline(page, (t) => t.curveValue('jawOpen', 60));
  await expect
    .poll(() => callHook(page, null, (g: { sliderNames(): string[]; sliderValues(): number[] }) => g.sliderValues()[g.sliderNames().indexOf('jawOpen')]))
    .toBeCloseTo(jaw!, 6);
  await page.screenshot({ path: 'test-results/timeline/timeline-curves.png' });
  expect(errors).toEqual([]);
});

/** The app on facecap's 97-point demo take, ready to solve (the demo map binds the points; the solve waits for it). */
async function openFacecapTake(page: Page): Promise<void> {
  await page.goto('/');
  await page.getByTestId('demo-performance-select').selectOption('facecap-track-97');
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(335);
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
}

/**
 * Opens a curves file on the timeline and waits until the app has settled on it: the report names the file's keys
 * and no re-blend is pending. Meanwhile the shown jawOpen at frame 120 is recorded (watchCurve), so that the caller
 * can check every state the timeline went through. Opening a file used to clear the keys and then set the file's
 * again, and the solver's re-blend of the empty set showed the curves without the key between two worker replies:
 * a read there saw jawOpen 0.084 off (the flake of issue 12).
 */
async function reopenCurves(page: Page, path: string, keys: number): Promise<void> {
  await timeline(page, (t) => t.watchCurve('jawOpen', 120));
  await page.getByTestId('curves-open').setInputFiles(path);
  await expect(page.getByTestId('export-report')).toContainText(new RegExp(`sliders at [\\d.]+ fps, ${keys} correction key`));
  await expect.poll(() => timeline(page, (t) => t.blendPending())).toBe(false);
}

test('solve the demo, set a correction key, neighbours change, export JSON valid against the schema', async ({ page }) => {
  const errors = watchConsole(page);
  await openFacecapTake(page);
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 120_000 });
  const solve = await timeline(page, (t) => t.solve());
  expect(solve.state).toBe('done');
  expect(await timeline(page, (t) => t.sliderNames().length)).toBe(52);
  await expect(page.getByTestId('error-legend')).toContainText('fit error, % of the face width');

  // Tracked and fitted points together, the tracked ones coloured by their residual.
  await timeline(page, (t) => t.seek(200));
  await page.getByTestId('timeline-show-points').check();
  await expect.poll(() => timeline(page, (t) => t.fitOverlay().frame)).toBe(200);
  const fit = await timeline(page, (t) => t.fitOverlay().residuals!);
  expect(fit.length).toBeGreaterThan(50);
  const sorted = fit.filter(Number.isFinite).sort((a, b) => a - b);
  console.log(`frame 200: ${sorted.length} points, residual median ${sorted[sorted.length >> 1].toFixed(4)}, max ${sorted[sorted.length - 1].toFixed(4)} (rig units; the head is about 1.9 wide)`);
  expect(sorted[sorted.length >> 1]).toBeLessThan(0.1);
  await page.screenshot({ path: 'test-results/timeline/timeline-fit-points.png' });
  await page.getByTestId('timeline-show-points').uncheck();

  // A pose not keyed is kept over frame steps with its "unkeyed" cue, until keyed or discarded (issue 31 item 5).
  const sliderValue = (name: string) => callHook(page, null, (g: { sliderNames(): string[]; sliderValues(): number[] }, n: string) => g.sliderValues()[g.sliderNames().indexOf(n)], name);
  await timeline(page, (t) => t.seek(100));
  const jaw = [(await timeline(page, (t) => t.curveValue('jawOpen', 100)))!, (await timeline(page, (t) => t.curveValue('jawOpen', 101)))!];
  const unkeyedJaw = jaw[0] > 0.5 ? jaw[0] - 0.3 : jaw[0] + 0.3;
  await callHook(page, null, (g: { setSlider(n: string, v: number): boolean }, v: number) => g.setSlider('jawOpen', v), unkeyedJaw);
  await expect(page.getByTestId('unkeyed-pose')).toContainText('unkeyed: jawOpen');
  await expect(page.locator('[data-testid="slider-row"][data-slider="jawOpen"]')).toHaveAttribute('data-unkeyed', 'true');
  await page.getByTestId('timeline-canvas').hover();
  await page.keyboard.press('ArrowRight');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(101);
  expect(await sliderValue('jawOpen')).toBeCloseTo(unkeyedJaw, 9);
  await expect(page.getByTestId('unkeyed-pose')).toHaveAttribute('data-count', '1');
  await page.screenshot({ path: 'test-results/timeline/timeline-unkeyed.png' });
  await page.getByTestId('unkeyed-discard').click();
  await expect(page.getByTestId('unkeyed-pose')).toHaveCount(0);
  expect(await sliderValue('jawOpen')).toBeCloseTo(jaw[1], 9);

  // Pose the rig at frame 120 with the slider panel's values and key it (K): jaw wider open than the solve.
  const keyFrame = 120;
  await timeline(page, (t) => t.seek(120));
  const solvedJaw = (await timeline(page, (t) => t.curveValue('jawOpen', 120)))!;
  const neighbours = [(await timeline(page, (t) => t.curveValue('jawOpen', 119)))!, (await timeline(page, (t) => t.curveValue('jawOpen', 121)))!];
  const posed = Math.min(1, solvedJaw + 0.35);
  await callHook(page, null, (g: { setSlider(n: string, v: number): boolean }, v: number) => g.setSlider('jawOpen', v), posed);
  await page.getByTestId('timeline-canvas').hover();
  await page.keyboard.press('k');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([keyFrame]);
  await expect(page.getByTestId('unkeyed-pose')).toHaveCount(0);
  // The instant blend, then the take re-solved with what the key taught: read once both are on the timeline.
  await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
  expect(await timeline(page, (t) => t.curveValue('jawOpen', 120))).toBeCloseTo(posed, 6);
  expect(Math.abs((await timeline(page, (t) => t.curveValue('jawOpen', 119)))! - neighbours[0])).toBeGreaterThan(0.01); // neighbouring frames change
  expect(Math.abs((await timeline(page, (t) => t.curveValue('jawOpen', 121)))! - neighbours[1])).toBeGreaterThan(0.01);
  const delta = (await timeline(page, (t) => t.correctionDelta()))!;
  expect(delta.filter((d) => d < 1e-9).length).toBeGreaterThan(100); // frames the key does not reach keep the solve
  // How long the re-blend took is a figure printed here (and in `npm run bench`), not an assertion: the machines are
  // shared and noisy, and the round trip waits for a main thread that renders WebGL in software (SwiftShader).
  const blend = await timeline(page, (t) => ({ total: t.lastBlendMs()!, solver: t.lastSolverBlendMs()!, apply: t.lastApplyMs()! }));
  console.log(`re-blend after the key: solver ${blend.solver.toFixed(1)} ms, apply ${blend.apply.toFixed(1)} ms, round trip ${blend.total.toFixed(1)} ms`);
  expect(blend.solver).toBeGreaterThan(0);
  await page.screenshot({ path: 'test-results/timeline/timeline-corrected.png' });
  await page.getByTestId('solve-panel').screenshot({ path: 'test-results/timeline/solve-panel.png' });
  await page.getByTestId('correction-panel').screenshot({ path: 'test-results/timeline/correction-panel.png' });

  // Undo removes the key and its effect; redo puts it back.
  await page.keyboard.press('Control+z');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([]);
  await expect.poll(() => timeline(page, (t) => Math.max(...(t.correctionDelta() ?? [1])))).toBeLessThan(1e-9);
  await page.keyboard.press('Control+Shift+z');
  await expect.poll(() => timeline(page, (t) => t.keys())).toEqual([keyFrame]);

  // Export the JSON, read the downloaded file and validate it against the schema.
  await page.getByTestId('export-format').selectOption('json');
  const download = page.waitForEvent('download');
  await page.getByTestId('export-run').click();
  const file = await download;
  const text = readFileSync((await file.path())!, 'utf8');
  const { CURVES_SCHEMA } = await import('../web/src/curves/curves-schema');
  const Ajv = (await import('ajv')).default;
  const validate = new Ajv({ strict: false, allErrors: true }).compile(CURVES_SCHEMA);
  const json = JSON.parse(text);
  expect(validate(json), JSON.stringify(validate.errors)).toBe(true);
  expect(json.frameCount).toBe(335);
  expect(json.sliders.length).toBe(52);
  expect(json.corrections.map((c: { frame: number }) => c.frame)).toEqual([keyFrame]);
  const jawTrack = json.sliders.find((s: { name: string }) => s.name === 'jawOpen');
  expect(jawTrack.values[keyFrame]).toBeCloseTo(posed, 5);
  expect(json.solve.energyRealigned).toBeGreaterThan(0);
  expect(json.head.rotation).toHaveLength(335); // the head motion the realignment removed, per frame

  // FBX is made by the CLI through Blender: the panel names the command.
  await expect(page.getByTestId('export-fbx-hint')).toContainText('npx glissoir export --format fbx --rig RIG.fbx');

  // Live Link Face CSV and the baked GLB download too.
  const exportAs = async (format: string) => {
    await page.getByTestId('export-format').selectOption(format);
    const pending = page.waitForEvent('download');
    await page.getByTestId('export-run').click();
    return readFileSync((await (await pending).path())!);
  };
  const liveLink = (await exportAs('livelink')).toString('utf8').split('\n');
  expect(liveLink[0].split(',').slice(0, 3)).toEqual(['Timecode', 'BlendShapeCount', 'EyeBlinkLeft']);
  expect(liveLink.filter((l) => l.length > 0).length).toBe(336);
  // HeadYaw/HeadPitch/HeadRoll carry the solve's head rotation (facecap's take turns its head by up to ~11°).
  const headColumn = liveLink[0].split(',').indexOf('HeadYaw');
  const headAngles = liveLink.slice(1).filter((l) => l.length > 0).flatMap((l) => l.split(',').slice(headColumn, headColumn + 3).map(Number));
  expect(Math.max(...headAngles.map(Math.abs))).toBeGreaterThan(0.03);
  const glb = await exportAs('glb');
  expect(glb.readUInt32LE(0)).toBe(0x46546c67); // 'glTF'
  const gltf = JSON.parse(glb.subarray(20, 20 + glb.readUInt32LE(12)).toString('utf8'));
  expect(gltf.animations[0].name).toBe('glissoir');
  expect(gltf.animations[0].channels.map((c: { target: { path: string } }) => c.target.path)).toContain('weights');
  await page.getByTestId('export-format').selectOption('json');

  // The downloaded JSON opens back onto the timeline with the same values (round trip through the app), and shows
  // them from the start: never the curves without its key in between (reopenCurves says why).
  const before = await timeline(page, (t) => [t.curveValue('jawOpen', 120), t.curveValue('mouthSmile_L', 200), t.curveValue('eyeBlink_R', 30)]);
  await reopenCurves(page, (await file.path())!, 1);
  const after = await timeline(page, (t) => [t.curveValue('jawOpen', 120), t.curveValue('mouthSmile_L', 200), t.curveValue('eyeBlink_R', 30)]);
  after.forEach((v, i) => expect(Math.abs(v! - before[i]!)).toBeLessThan(1e-6));
  const seen = await timeline(page, (t) => t.watchedValues());
  expect(seen.every((v) => Math.abs(v - before[0]!) < 1e-6), `jawOpen at 120 while reopening: ${seen}`).toBe(true);
  // The file's curves are not the solver session's: its keys wait for the next solve, and the panel says so.
  expect(await timeline(page, (t) => t.blendError())).toContain('solve the take');

  // A thesis-reference solve shows its progress and can be cancelled mid-solve; the curves on the timeline stay.
  await openFold(page, 'solve-settings');
  await page.getByTestId('solve-method').selectOption('reference');
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-progress')).toBeVisible();
  // It counts iterations over the whole take (issue 31 item 10), not frames.
  await expect(page.getByTestId('solve-progress')).toContainText('iterations/s');
  await expect.poll(() => timeline(page, (t) => { const s = t.solve(); return s.state === 'running' && String(s.phase).startsWith('reference solve, all') && (s.done as number) > 0; })).toBe(true);
  await page.getByTestId('solve-cancel').click();
  await expect.poll(() => timeline(page, (t) => t.solve().state), { timeout: 60_000 }).toBe('cancelled');
  expect(await timeline(page, (t) => t.curveValue('jawOpen', 120))).toBeCloseTo(after[0]!, 9);
  // Cancel pressed right after Solve stops it too, whichever step it lands in (before the solve request is sent, the
  // controller stops; after, the worker does). This spec cannot force the earlier window; it is what flaked here.
  await page.getByTestId('solve-start').click();
  await page.getByTestId('solve-cancel').click();
  await expect.poll(() => timeline(page, (t) => t.solve().state), { timeout: 60_000 }).toBe('cancelled');
  expect(await timeline(page, (t) => t.curveValue('jawOpen', 120))).toBeCloseTo(after[0]!, 9);
  expect(errors).toEqual([]);
});

test('export at once after K and reopen at once, the main thread 4× slower: the file and the timeline hold the key throughout', async ({ page }) => {
  const errors = watchConsole(page);
  // Worker replies then land later relative to the page's own steps, as on a loaded machine (whatever
  // GLISSOIR_E2E_CPU_THROTTLE says: this case is about that).
  await throttleCpu(page, Math.max(4, CPU_THROTTLE));
  await openFacecapTake(page);
  await page.getByTestId('solve-start').click();
  await expect.poll(() => timeline(page, (t) => t.solve().state), { timeout: 180_000 }).toBe('done');
  await timeline(page, (t) => t.seek(120));
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(120);
  const solvedJaw = (await timeline(page, (t) => t.curveValue('jawOpen', 120)))!;
  const before121 = (await timeline(page, (t) => t.curveValue('jawOpen', 121)))!;
  const posed = Math.min(1, solvedJaw + 0.35);
  await callHook(page, null, (g: { setSlider(n: string, v: number): boolean }, v: number) => g.setSlider('jawOpen', v), posed);
  await page.getByTestId('timeline-canvas').hover();
  // K, then Export without waiting for anything: the export waits for the key's re-blend itself.
  await page.keyboard.press('k');
  const download = page.waitForEvent('download');
  await page.getByTestId('export-run').click();
  const path = (await (await download).path())!;
  const json = JSON.parse(readFileSync(path, 'utf8'));
  expect(json.corrections.map((c: { frame: number }) => c.frame)).toEqual([120]);
  const jaw: number[] = json.sliders.find((s: { name: string }) => s.name === 'jawOpen').values;
  expect(jaw[120]).toBeCloseTo(posed, 5);
  // The key reached its neighbour too (the blend, and the re-solve with what it taught), not only its own frame.
  expect(Math.abs(jaw[121] - before121)).toBeGreaterThan(0.01);
  // The file is what the timeline shows, every frame.
  await expect.poll(() => timeline(page, (t) => t.blendPending())).toBe(false);
  const shown = await timeline(page, (t) => Array.from({ length: 335 }, (_, f) => t.curveValue('jawOpen', f)!));
  expect(Math.max(...shown.map((v, f) => Math.abs(v - jaw[f])))).toBeLessThan(1e-6);
  // Reopened at once: the timeline shows the file's values from the first state to the last.
  await reopenCurves(page, path, 1);
  const seen = await timeline(page, (t) => t.watchedValues());
  expect(seen.every((v) => Math.abs(v - jaw[120]) < 1e-6), `jawOpen at 120 while reopening: ${seen}`).toBe(true);
  expect(await timeline(page, (t) => t.keys())).toEqual([120]);
  expect(errors).toEqual([]);
});

test('the actor neutral: the default solve names the actor\'s face and the unseen sliders; "Neutral here" marks a range the solve uses', async ({ page }) => {
  const errors = watchConsole(page);
  await openFacecapTake(page);
  await expect(page.getByTestId('solve-neutral')).toHaveValue('actor');
  await expect(page.getByTestId('solve-identity-mode')).toHaveValue('auto');
  // "Neutral here" is among the solve's settings, folded by default.
  await openFold(page, 'solve-settings');
  await page.getByTestId('solve-start').click();
  await expect.poll(() => timeline(page, (t) => t.solve().state), { timeout: 120_000 }).toBe('done');
  // facecap's own take: auto keeps the rig's own face, and the fit is exact.
  await expect(page.getByTestId('solve-identity')).toHaveAttribute('data-mode', 'none');
  const summary = (await timeline(page, (t) => t.solve().summary)) as {
    energyRealigned: number;
    unseenSliders: string[];
    identity: { mode: string; mismatch: number; minVisibility: number };
  };
  expect(summary.energyRealigned).toBeLessThan(1e-3);
  // What the model misses of this actor (nothing: the actor is the rig) and the threshold it leaves, as the CLI's
  // report gives them (web/src/cli/solve-command.test.ts).
  expect(summary.identity).toMatchObject({ mode: 'none', minVisibility: 0.002 });
  expect(summary.identity.mismatch).toBeLessThan(1e-3);
  expect(summary.unseenSliders).toEqual(expect.arrayContaining(['eyeLookUp_L', 'tongueOut']));
  await expect(page.getByTestId('solve-unseen')).toHaveAttribute('data-count', String(summary.unseenSliders.length));
  // The slider panel tags the same sliders, and only those.
  await expect(page.getByTestId('slider-unseen')).toHaveCount(summary.unseenSliders.length);
  // Neutral here at frame 30, then at 36: the range between, kept by the solve (its shape taken as it is).
  await timeline(page, (t) => t.seek(30));
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(30);
  await page.getByTestId('solve-neutral-here').click();
  await timeline(page, (t) => t.seek(36));
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(36);
  await page.getByTestId('solve-neutral-here').click();
  await expect(page.getByTestId('solve-neutral-frames')).toHaveAttribute('data-first', '30');
  await expect(page.getByTestId('solve-neutral-frames')).toHaveAttribute('data-last', '36');
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-identity')).toHaveAttribute('data-mode', 'neutral-frames', { timeout: 120_000 });
  await expect.poll(() => timeline(page, (t) => t.solve().state)).toBe('done');
  await page.getByTestId('solve-neutral-clear').click();
  await expect(page.getByTestId('solve-neutral-frames')).toHaveCount(0);
  expect(errors).toEqual([]);
});

test('the solve panel refines the neutral and smooths both ways: lower energy, then smoother curves', async ({ page }) => {
  const errors = watchConsole(page);
  await openFacecapTake(page);
  // Refinement and smoothing matter with a thesis neutral: the default 'actor' solves facecap's own take exactly
  // (energy ~0, the recorded curves' own roughness), leaving nothing for either to improve.
  await openFold(page, 'solve-settings');
  await page.getByTestId('solve-neutral').selectOption('rbf-zones');
  const solve = async () => {
    await page.getByTestId('solve-start').click();
    await expect.poll(() => timeline(page, (t) => t.solve().state), { timeout: 120_000 }).toBe('done');
    const summary = (await timeline(page, (t) => t.solve().summary)) as { energyRealigned: number };
    // Roughness of jawOpen: the mean absolute second difference over the take.
    const jaw = await timeline(page, (t) => Array.from({ length: 335 }, (_, f) => t.curveValue('jawOpen', f) ?? 0));
    const roughness = jaw.slice(2).reduce((sum, v, i) => sum + Math.abs(v - 2 * jaw[i + 1] + jaw[i]), 0) / (jaw.length - 2);
    return { energy: summary.energyRealigned, roughness };
  };
  const plain = await solve();
  await expect(page.getByTestId('step-solve')).toHaveText('✓ solve');
  await page.getByTestId('solve-refine-neutral').fill('2');
  // A setting changed: the curves are out of date until solved again (issue 31 item 2).
  await expect(page.getByTestId('step-solve')).toHaveText('solve (out of date)');
  await expect(page.getByTestId('solve-stale')).toHaveText('out of date: the solve settings changed since this solve; solve again');
  await expect(page.getByTestId('solve-start')).toHaveText('Solve again');
  const refined = await solve();
  await expect(page.getByTestId('step-solve')).toHaveText('✓ solve');
  // Smoothing is automatic by default (none on this clean take): a weight of one's own, unticking auto.
  await page.getByTestId('solve-smoothing-auto').uncheck();
  await page.locator('#solve-smoothing').fill('0.5');
  const smoothed = await solve();
  console.log(
    `solve panel, facecap take: realigned energy ${plain.energy.toFixed(3)} → ${refined.energy.toFixed(3)} with the neutral refined twice; ` +
      `jawOpen roughness ${refined.roughness.toFixed(4)} → ${smoothed.roughness.toFixed(4)} smoothed (0.5, both ways)`,
  );
  expect(refined.energy).toBeLessThan(plain.energy);
  expect(smoothed.roughness).toBeLessThan(refined.roughness);
  expect(errors).toEqual([]);
});

test('curve editor: the wheel zooms time about the pointer, Shift+wheel zooms value, right-drag pans', async ({ page }) => {
  await page.goto('/');
  // The start-up take first: a choice made while it still loads is overwritten by it.
  await expect(page.getByTestId('performance-status')).toContainText('openface-test.csv');
  await page.getByTestId('demo-performance-select').selectOption('facecap-track-97');
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(335);
  await page.getByTestId('curves-open').setInputFiles(facecapTakeCsv());
  await expect.poll(() => timeline(page, (t) => t.sliderNames().length)).toBe(52);
  const canvas = page.getByTestId('timeline-canvas');
  const box = (await canvas.boundingBox())!;
  const view = () => timeline(page, (t) => t.view());
  const full = (await view())!;
  await page.mouse.move(box.x + box.width / 2, box.y + 60);
  await page.mouse.wheel(0, -600);
  await expect.poll(async () => (await view())!.frameEnd - (await view())!.frameStart).toBeLessThan((full.frameEnd - full.frameStart) / 1.5);
  const zoomed = (await view())!;
  // The frame under the pointer stays under it.
  const mid = (v: typeof zoomed, x: number) => v.frameStart + (x / box.width) * (v.frameEnd - v.frameStart);
  expect(Math.abs(mid(zoomed, box.width / 2) - mid(full, box.width / 2))).toBeLessThan(1);
  await page.keyboard.down('Shift');
  await page.mouse.wheel(0, -400);
  await page.keyboard.up('Shift');
  await expect.poll(async () => (await view())!.valueMax - (await view())!.valueMin).toBeLessThan(full.valueMax - full.valueMin);
  await page.mouse.down({ button: 'right' });
  await page.mouse.move(box.x + box.width / 2 - 200, box.y + 60, { steps: 4 });
  await page.mouse.up({ button: 'right' });
  await expect.poll(async () => (await view())!.frameStart).toBeGreaterThan(zoomed.frameStart);
  await page.screenshot({ path: 'test-results/timeline/timeline-zoomed.png' });
});

test('transport keys drive the timeline whatever control has the focus, except a text field', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await expect.poll(() => timeline(page, (t) => t.take()?.frameCount)).toBe(100);
  await timeline(page, (t) => t.seek(10));
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(10);
  // The slider's zone and the keys' settings are folded by default: opened as a user would.
  await page.locator('[data-testid="slider-zone"][data-zone="jaw"] > summary').click();
  await openFold(page, 'correction-settings');
  const jaw = page.locator('[data-testid="slider-row"][data-slider="jawOpen"] input[type="range"]');
  await expect(jaw).toBeVisible();
  const jawValue = () => jaw.evaluate((e) => (e as HTMLInputElement).value);
  const before = await jawValue();

  // A slider the artist just touched: the arrows step the frame, not the slider.
  await jaw.focus();
  await page.keyboard.press('ArrowRight');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(11);
  await page.keyboard.press('Shift+ArrowLeft');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(1);
  expect(await jawValue()).toBe(before);
  // A select: the arrows step, space plays and pauses, and the select keeps its choice.
  const select = page.getByTestId('correction-teach');
  const choice = await select.inputValue();
  await select.focus();
  await page.keyboard.press('ArrowRight');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(2);
  await page.keyboard.press(' ');
  await expect.poll(() => timeline(page, (t) => t.playing())).toBe(true);
  await page.keyboard.press(' ');
  await expect.poll(() => timeline(page, (t) => t.playing())).toBe(false);
  expect(await select.inputValue()).toBe(choice);
  // Typing in a text field keeps its keys.
  const frame = await timeline(page, (t) => t.frame());
  await page.getByTestId('slider-search').focus();
  await page.keyboard.type('jaw');
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press(' ');
  expect(await timeline(page, (t) => t.frame())).toBe(frame);
  expect(await timeline(page, (t) => t.playing())).toBe(false);
  await expect(page.getByTestId('slider-search')).toHaveValue('ja w');
  expect(errors).toEqual([]);
});

test('a frame number typed in the transport row goes there; Escape and nonsense leave the frame; the rate is written short', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const field = page.getByTestId('frame-field');
  await expect(field).toHaveValue('0');
  await field.fill('42');
  await field.press('Enter');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(42);
  await expect(field).toHaveValue('42');
  // Past the end: the last frame. Not a number, or Escape: the frame stays.
  await field.fill('5000');
  await field.press('Enter');
  await expect.poll(() => timeline(page, (t) => t.frame())).toBe(99);
  await field.fill('abc');
  await field.press('Enter');
  await expect(field).toHaveValue('99');
  await field.fill('12');
  await field.press('Escape');
  await expect(field).toHaveValue('99');
  expect(await timeline(page, (t) => t.frame())).toBe(99);
  // The arrows step the frame again once the field is left, and the field follows.
  await page.keyboard.press('ArrowLeft');
  await expect(field).toHaveValue('98');
  await expect(page.getByTestId('timeline-frame')).toHaveAttribute('data-frame', '98');
  await page.screenshot({ path: 'test-results/screenshots/frame-field.png' });
  expect(errors).toEqual([]);
});
