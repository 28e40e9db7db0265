import type { FileChooser } from '@playwright/test';
import { expect, test, callHook, readCanvasRegion, seriousAxeViolations, settle, watchConsole, type Page, type Rect } from './support';

test('the app shell shows the lit demo face with a ready solver', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready', { timeout: 30_000 });
  // The build is in the tooltip (for bug reports), not in the artist's way.
  await expect(page.getByTestId('solver-status')).toHaveAttribute('title', /glissoir \d+\.\d+\.\d+ \(wasm32-emscripten/);
  await expect(page.getByTestId('rig-status')).toContainText('facecap.glb: 4368 vertices, 52 morph targets');

  // Until the face is framed and drawn (the viewer draws on demand, once the rig is placed), read the canvas back.
  await expect(async () => {
    const face = await callHook(page, null, (h: { faceRect(): Rect | null }) => h.faceRect());
    expect(face).not.toBeNull();
    expect(face!.width).toBeGreaterThan(100);

    // The central half of the face box: it must be lit face, not background (0x20242b).
    const { x, y, width, height } = face!;
    const data = await readCanvasRegion(page, { x: x + width / 4, y: y + height / 4, width: width / 2, height: height / 2 });
    let faceSamples = 0;
    let sum = 0;
    for (let i = 0; i < data.length; i += 4) {
      const isBackground = Math.abs(data[i] - 0x20) + Math.abs(data[i + 1] - 0x24) + Math.abs(data[i + 2] - 0x2b) < 12;
      if (!isBackground) faceSamples++;
      sum += (data[i] + data[i + 1] + data[i + 2]) / 3;
    }
    expect(faceSamples / (data.length / 4)).toBeGreaterThan(0.8);
    expect(sum / (data.length / 4)).toBeGreaterThan(60); // lit, not a black silhouette
  }).toPass({ timeout: 30_000 });

  await page.screenshot({ path: 'test-results/screenshots/app-shell.png' });
  expect(errors).toEqual([]);
});

/** Presses Tab until the control with this test id has the focus (at most `limit` presses); fails otherwise. */
async function tabTo(page: Page, testId: string, limit = 120): Promise<void> {
  for (let i = 0; i < limit; i++) {
    if ((await page.evaluate(() => document.activeElement?.getAttribute('data-testid'))) === testId) return;
    await page.keyboard.press('Tab');
  }
  throw new Error(`Tab never reached ${testId} in ${limit} presses`);
}

test('every file-open control is reached by Tab and opens its picker with Enter; axe finds nothing serious', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await expect(page.getByTestId('solver-status')).toContainText('solver ready', { timeout: 30_000 });
  // Rig, performance, project, bundle (issue 31 item 7): each a button in the Tab order, Enter opens the picker.
  // (Space stays the timeline's play/pause whatever button has the focus: timeline.spec.ts, "transport keys".)
  // The pickers are caught from before the first press: Playwright intercepts them only once it listens.
  const pickers: FileChooser[] = [];
  page.on('filechooser', (picker) => pickers.push(picker));
  await page.evaluate(() => 0);
  for (const control of ['rig-file-input', 'performance-file-input', 'project-file-input', 'bundle-file-input']) {
    await page.locator('body').click({ position: { x: 5, y: 5 } });
    await tabTo(page, `${control}-button`);
    const opened = pickers.length;
    await page.keyboard.press('Enter');
    await expect.poll(() => pickers.length).toBe(opened + 1);
    const picker = pickers[opened];
    expect(await picker.element().getAttribute('data-testid')).toBe(control);
    if (control === 'performance-file-input') {
      // And the file picked opens.
      await picker.setFiles('../shared/data/OpenFace_Test.csv');
      await expect(page.getByTestId('performance-status')).toContainText('OpenFace_Test.csv: 68 points');
    }
  }
  // No serious or critical accessibility violation on the first screen.
  expect(await seriousAxeViolations(page)).toEqual([]);
  expect(errors).toEqual([]);
});

test('the viewer turns the head by the solved head rotation at each frame; the toggle keeps it still', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  // No curves, no head rotation to show: no toggle.
  await expect(page.getByTestId('viewer-head')).toHaveCount(0);
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('step-solve')).toHaveText('✓ solve', { timeout: 60_000 });
  type Turn = { node: string; turn: number; expected: number | null } | null;
  const headTurn = () => callHook(page, null, (g: { headTurn(): Turn }) => g.headTurn());
  // On by default once the curves carry the head's rotation (issue 31 item 4): the frame the take turns most.
  await expect(page.getByTestId('viewer-head')).toHaveAttribute('aria-pressed', 'true');
  let frame = 0;
  let most = 0;
  for (let f = 0; f < 100; f += 3) {
    await callHook(page, 'timeline', (t: { seek(f: number): void }, at: number) => t.seek(at), f);
    const e = (await headTurn())!.expected ?? 0;
    if (e > most) [frame, most] = [f, e];
  }
  await callHook(page, 'timeline', (t: { seek(f: number): void }, at: number) => t.seek(at), frame);
  await expect.poll(async () => Math.abs((await headTurn())!.turn - most)).toBeLessThan(1e-4);
  console.log(`head motion: facecap's ${(await headTurn())!.node} turned ${((most * 180) / Math.PI).toFixed(2)}° at frame ${frame}, the most of the take's sampled frames`);
  expect(most).toBeGreaterThan(0.005);
  await settle(page);
  await page.screenshot({ path: 'test-results/screenshots/head-motion-on.png' });
  await page.getByTestId('viewer-head').click();
  await expect(page.getByTestId('viewer-head')).toHaveText('head motion: off');
  // (At rest to float precision: the rest rotation is stored in 32 bits.)
  await expect.poll(async () => (await headTurn())!.turn).toBeLessThan(1e-3);
  await settle(page);
  await page.screenshot({ path: 'test-results/screenshots/head-motion-off.png' });
  expect(errors).toEqual([]);
});

test('a file that is not a rig gets a message naming it, and the demo rig stays loaded', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('rig-status')).toContainText('52 morph targets');
  await page.getByTestId('rig-file-input').setInputFiles({ name: 'broken.glb', mimeType: 'model/gltf-binary', buffer: Buffer.from('glTF\x02\x00\x00\x00garbage') });
  await expect(page.getByTestId('rig-error')).toContainText('broken.glb');
  await expect(page.getByTestId('rig-error')).toContainText('keeping facecap.glb');
  await expect(page.getByTestId('rig-facts')).toContainText('4368');
  // The newest problem, in full, over the stage; it goes once a rig loads again.
  await expect(page.getByTestId('notice-rig')).toContainText('broken.glb');
  await expect(page.getByTestId('notice-rig')).toContainText('kept facecap.glb');
  // The header names the rig still on screen, not "no rig" (issue 31 item 3).
  await expect(page.getByTestId('workflow-bar')).toContainText('facecap.glb · openface-test.csv');

  // A take declined over solved curves is "not opened"; opened the next time, that line and the rig's refusal go.
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('step-solve')).toHaveText('✓ solve', { timeout: 60_000 });
  const take = '../shared/data/OpenFace_Test.csv';
  await page.getByTestId('performance-file-input').setInputFiles(take);
  await page.getByTestId('confirm-no').click();
  await expect(page.getByTestId('status-project')).toContainText('OpenFace_Test.csv was not opened');
  await page.getByTestId('performance-file-input').setInputFiles(take);
  await page.getByTestId('confirm-yes').click();
  await expect(page.getByTestId('performance-status')).toContainText('OpenFace_Test.csv: 68 points');
  await expect(page.getByTestId('status-project')).toHaveCount(0);
  await expect(page.getByTestId('rig-error')).toHaveCount(0);
  await expect(page.getByTestId('notice-rig')).toHaveCount(0);
  await expect(page.getByTestId('rig-status')).toContainText('facecap.glb: 4368 vertices, 52 morph targets');
  await expect(page.getByTestId('rig-status')).not.toHaveClass(/status-error/);
  expect(errors).toEqual([]);
});

test('without WebGL the viewer says so instead of showing a blank page', async ({ page }) => {
  await page.addInitScript(() => {
    const original = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (this: HTMLCanvasElement, type: string, ...rest: unknown[]) {
      if (type.startsWith('webgl')) return null;
      return (original as (...a: unknown[]) => unknown).call(this, type, ...rest);
    } as typeof HTMLCanvasElement.prototype.getContext;
  });
  await page.goto('/');
  await expect(page.getByTestId('viewer-error')).toContainText('WebGL is not available');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready');
});

test('the viewer draws on demand: nothing while idle, a frame when a slider or the camera moves', async ({ page }) => {
  const errors = watchConsole(page);
  type Hook = { viewerFrames(): number | null; setSlider(name: string, value: number): boolean };
  const frames = () => callHook(page, null, (h: Hook) => h.viewerFrames()!);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  // Idle: once loading and framing are over, a whole second passes without a frame drawn. The orbit's damping ends
  // after a number of frames, not of seconds: on a slow page (few frames a second) that takes longer, hence the
  // generous waits below.
  const framesInASecond = async () => {
    const before = await frames();
    await page.waitForTimeout(1000);
    return (await frames()) - before;
  };
  await expect.poll(framesInASecond, { timeout: 90_000 }).toBe(0);
  const idle = await frames();

  await callHook(page, null, (h: Hook) => h.setSlider('jawOpen', 0.8));
  await expect.poll(frames).toBeGreaterThan(idle);
  const afterSlider = await frames();

  // Orbiting draws while the camera moves (damping included), then stops again.
  const canvas = page.getByTestId('viewer-canvas');
  const box = (await canvas.boundingBox())!;
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 80, box.y + box.height / 2, { steps: 5 });
  await page.mouse.up();
  await expect.poll(frames).toBeGreaterThan(afterSlider);
  await expect.poll(framesInASecond, { timeout: 90_000 }).toBe(0);
  expect(errors).toEqual([]);
});

test('a refused performance file changes nothing: the solved take stays loaded, bound, keyed and solvable', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await expect(page.getByTestId('solve-start')).toBeEnabled({ timeout: 60_000 });
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  const timeline = <T>(fn: (t: { curveValue(s: string, f: number): number | null; keys(): number[]; blendPending(): boolean }) => T) => callHook(page, 'timeline', fn);
  await callHook(page, 'timeline', (t: { seek(f: number): void }) => t.seek(40));
  await page.keyboard.press('k');
  await expect.poll(() => timeline((t) => t.keys())).toEqual([40]);
  await expect.poll(() => timeline((t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
  const jaw = await timeline((t) => t.curveValue('jawOpen', 55));

  for (const bad of [
    { name: 'truncated.csv', mimeType: 'text/csv', buffer: Buffer.from('frame,time,a_x,a_y\n0,0,1') },
    { name: 'photo.csv', mimeType: 'text/csv', buffer: Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13]) },
  ]) {
    await page.getByTestId('performance-file-input').setInputFiles(bad);
    await expect(page.getByTestId('performance-status')).toContainText(bad.name);
    // In full where the user looks, not only in the cut-off status beside the picker.
    await expect(page.getByTestId('notice-performance')).toContainText(`${bad.name}`);
    await expect(page.getByTestId('notice-performance')).toContainText('kept openface-test.csv');
    await expect(page.getByTestId('performance-status')).toContainText('kept openface-test.csv');
    // The picker names the take still there, the map is still bound, the curves and the key are still on the timeline.
    await expect(page.getByTestId('demo-performance-select')).toHaveValue('openface-test');
    await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
    expect(await timeline((t) => t.keys())).toEqual([40]);
    expect(await timeline((t) => t.curveValue('jawOpen', 55))).toBe(jaw);
    await expect(page.getByTestId('solve-start')).toBeEnabled();
  }
  // And the kept take solves again.
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 60_000 });
  await expect.poll(() => timeline((t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
  expect(await timeline((t) => t.keys())).toEqual([40]);
  expect(errors).toEqual([]);
});

test('the face and its tracked points fill the view; F (or the button) frames them again after a zoom', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const faceRect = () => callHook(page, null, (h: { faceRect(): Rect | null }) => h.faceRect());
  const viewer = (await page.getByTestId('viewer').boundingBox())!;
  // The framing settles once the points are placed beside the face.
  let framed: Rect | null = null;
  await expect(async () => {
    const a = await faceRect();
    await page.waitForFunction(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true)))));
    const b = await faceRect();
    expect(a && b && Math.abs(a.width - b.width) < 0.5).toBe(true);
    framed = b;
  }).toPass({ timeout: 30_000 });
  // At 1280x800 the head is a good part of the view, not a thumbnail (it was 140 px wide).
  expect(framed!.height).toBeGreaterThan(viewer.height * 0.6);
  await page.mouse.move(viewer.x + viewer.width / 2, viewer.y + viewer.height / 2);
  await page.mouse.wheel(0, 600);
  await expect.poll(async () => (await faceRect())!.width).toBeLessThan(framed!.width * 0.9);
  await page.keyboard.press('f');
  await expect.poll(async () => Math.abs((await faceRect())!.width - framed!.width)).toBeLessThan(1);
  await page.mouse.wheel(0, -600);
  await expect.poll(async () => (await faceRect())!.width).toBeGreaterThan(framed!.width * 1.1);
  await page.getByTestId('viewer-frame').click();
  await expect.poll(async () => Math.abs((await faceRect())!.width - framed!.width)).toBeLessThan(1);
  await page.screenshot({ path: 'test-results/screenshots/framed.png' });
  // P hides the points and bindings over the rig (the face alone), and shows them again; the view draws each change.
  const overlay = () => callHook(page, null, (h: { viewerOverlayVisible(): boolean | null }) => h.viewerOverlayVisible());
  const frames = () => callHook(page, null, (h: { viewerFrames(): number | null }) => h.viewerFrames());
  expect(await overlay()).toBe(true);
  const before = (await frames())!;
  await page.keyboard.press('p');
  await expect.poll(overlay).toBe(false);
  await expect.poll(async () => (await frames())!).toBeGreaterThan(before);
  await expect(page.getByTestId('viewer-points')).toHaveText('show points (P)');
  await page.screenshot({ path: 'test-results/screenshots/points-hidden.png' });
  await page.getByTestId('viewer-points').click();
  await expect.poll(overlay).toBe(true);
  expect(errors).toEqual([]);
});

test('F frames the face from the angle orbited to; Home over the view resets it to the front, Home elsewhere goes to the first frame', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const direction = async () => (await callHook(page, null, (h: { viewDirection(): number[] | null }) => h.viewDirection()))!;
  const faceRect = async () => (await callHook(page, null, (h: { faceRect(): Rect | null }) => h.faceRect()))!;
  const frame = () => callHook(page, 'timeline', (t: { frame(): number }) => t.frame());
  const viewer = (await page.getByTestId('viewer').boundingBox())!;
  await expect.poll(async () => (await direction())[2]).toBeGreaterThan(0.999);
  // The framing settles once the points are placed beside the face.
  let settled: Rect | null = null;
  await expect(async () => {
    const a = await faceRect();
    await page.waitForFunction(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true)))));
    const b = await faceRect();
    expect(Math.abs(a.width - b.width)).toBeLessThan(0.5);
    settled = b;
  }).toPass({ timeout: 30_000 });
  // An orbit (a drag over the view, not in bind mode: about 37 degrees to the side), then a wheel zooms out.
  const cx = viewer.x + viewer.width / 2;
  const cy = viewer.y + viewer.height / 2;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx + 50, cy + 20, { steps: 8 });
  await page.mouse.up();
  await page.mouse.wheel(0, 1200);
  await expect.poll(async () => (await faceRect()).height).toBeLessThan(settled!.height * 0.8);
  const zoomedOut = await faceRect();
  // F at once, the orbit perhaps still gliding: the glide ends where it was heading and the view stays as framed.
  await page.keyboard.press('f');
  await expect.poll(async () => (await faceRect()).height).toBeGreaterThan(zoomedOut.height * 1.2);
  const framed = await direction();
  await page.waitForFunction(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true)))));
  const later = await direction();
  expect(Math.hypot(later[0] - framed[0], later[1] - framed[1], later[2] - framed[2])).toBeLessThan(1e-9);
  // The angle orbited to is kept (not the front view), and the face is inside the view.
  expect(framed[2]).toBeLessThan(0.97);
  await page.screenshot({ path: 'test-results/screenshots/framed-orbited.png' });
  const rect = await faceRect();
  expect(rect.x).toBeGreaterThanOrEqual(-1);
  expect(rect.x + rect.width).toBeLessThanOrEqual(viewer.width + 1);
  // End goes to the last frame; Home with the pointer over the view resets the view and keeps the frame.
  await page.keyboard.press('End');
  const last = await frame();
  expect(last).toBeGreaterThan(0);
  await page.keyboard.press('Home');
  await expect.poll(async () => (await direction())[2]).toBeGreaterThan(0.999);
  expect(await frame()).toBe(last);
  // Home with the pointer over the timeline goes to the first frame and leaves the view.
  const timelineBox = (await page.getByTestId('timeline').boundingBox())!;
  await page.mouse.move(timelineBox.x + timelineBox.width / 2, timelineBox.y + timelineBox.height / 2);
  await page.keyboard.press('Home');
  await expect.poll(frame).toBe(0);
  expect((await direction())[2]).toBeGreaterThan(0.999);
  expect(errors).toEqual([]);
});

test('the wheel zooms toward the point under the pointer; F with the points hidden frames the face alone', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const faceRect = async () => (await callHook(page, null, (h: { faceRect(): Rect | null }) => h.faceRect()))!;
  const canvas = (await page.getByTestId('viewer-canvas').boundingBox())!;
  await expect(async () => {
    const a = await faceRect();
    await page.waitForFunction(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true)))));
    expect(Math.abs(a.width - (await faceRect()).width)).toBeLessThan(0.5);
  }).toPass({ timeout: 30_000 });
  // A point a quarter of the face's width in from its left side and a third down, off the view's centre, at the
  // orbit centre's depth.
  const face = await faceRect();
  const pointer = { x: canvas.x + face.x + face.width * 0.25, y: canvas.y + face.y + face.height * 0.35 };
  const picked = await callHook(page, null, (h: { viewerPointAt(x: number, y: number): number[] | null }, p: { x: number; y: number }) => h.viewerPointAt(p.x, p.y), pointer);
  expect(picked).not.toBeNull();
  const onPage = () => callHook(page, null, (h: { viewerProject(p: number[]): { x: number; y: number } | null }, p: number[]) => h.viewerProject(p), picked!);
  const before = (await onPage())!;
  expect(Math.hypot(before.x - pointer.x, before.y - pointer.y)).toBeLessThan(2);
  await page.mouse.move(pointer.x, pointer.y);
  await page.mouse.wheel(0, -400);
  await expect.poll(async () => (await faceRect()).width).toBeGreaterThan(face.width * 1.15);
  // Zoomed in, the point stays under the pointer (toward the view's centre it would have slid ~100 px away).
  const after = (await onPage())!;
  console.log(`wheel zoom: face ${face.width.toFixed(0)} -> ${(await faceRect()).width.toFixed(0)} px wide, the point under the pointer moved ${Math.hypot(after.x - pointer.x, after.y - pointer.y).toFixed(1)} px`);
  expect(Math.hypot(after.x - pointer.x, after.y - pointer.y)).toBeLessThan(6);

  // F frames the face and the points beside it: the face's centre is off the view's centre.
  const centreOffset = async () => {
    const r = await faceRect();
    return Math.abs(r.x + r.width / 2 - canvas.width / 2);
  };
  await page.keyboard.press('f');
  await expect.poll(async () => Math.abs((await faceRect()).width - face.width)).toBeLessThan(1);
  const beside = await centreOffset();
  expect(beside).toBeGreaterThan(20);
  // With the points hidden, F frames what is shown: the face alone, in the middle of the view.
  await page.keyboard.press('p');
  await page.keyboard.press('f');
  await expect.poll(centreOffset).toBeLessThan(3);
  await page.screenshot({ path: 'test-results/screenshots/framed-points-hidden.png' });
  // Shown again, F frames them with the face.
  await page.keyboard.press('p');
  await page.keyboard.press('f');
  await expect.poll(centreOffset).toBeGreaterThan(beside - 2);
  expect(errors).toEqual([]);
});
