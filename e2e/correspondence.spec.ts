import { readFileSync } from 'node:fs';
import { expect, test, type Page, callHook, settle, watchConsole } from './support';

interface Ref {
  mesh: string;
  primitive: number;
  vertex: number;
}
interface CorrespondenceHook {
  performance(): { source: string; points: number; frames: number; layout: string | null } | null;
  boundCount(): number;
  pointCount(): number;
  selected(): string | null;
  binding(name: string): Ref | null;
  suggestionCount(): number;
  clickPointFor(ref: Ref): { x: number; y: number } | null;
  pointCanvasPosition(name: string): { x: number; y: number } | null;
  setFrame(frame: number): void;
  clickToFullMs(): number | null;
  distanceToVertex(name: string, ref: Ref): number | null;
}

const hook = <T>(page: Page, fn: (c: CorrespondenceHook, arg: unknown) => T, arg?: unknown) => callHook(page, 'correspondence', fn, arg);

const shippedMap = JSON.parse(readFileSync('public/rigs/openface68-facecap.map.json', 'utf8')) as { points: (Ref & { name: string })[] };
const shippedRef = (name: string): Ref => {
  const p = shippedMap.points.find((q) => q.name === name)!;
  return { mesh: p.mesh, primitive: p.primitive, vertex: p.vertex };
};

async function openDemo(page: Page): Promise<void> {
  await page.goto('/');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready', { timeout: 30_000 });
  await expect(page.getByTestId('rig-status')).toContainText('facecap.glb');
  await expect(page.getByTestId('performance-status')).toContainText('openface-test.csv: 68 points, 100 frames');
}

test('bind 5 anchors by clicking the rig, accept auto-suggest, save, reload, load: all 68 bound', async ({ page }) => {
  const errors = watchConsole(page);
  await openDemo(page);
  // npm start shows the shipped map at once.
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await settle(page);
  await page.screenshot({ path: 'test-results/screenshots/correspondence-shipped.png' });

  await page.getByTestId('clear-map').click();
  await expect(page.getByTestId('bound-count')).toHaveText('0 / 68 bound');
  await settle(page);

  // Hovering a tracked point names it.
  const p30 = await hook(page, (c) => c.pointCanvasPosition('P30'));
  const canvas = (await page.getByTestId('viewer-canvas').boundingBox())!;
  await page.mouse.move(canvas.x + p30!.x, canvas.y + p30!.y);
  await expect(page.getByTestId('point-label')).toContainText('P30 · Nose');
  // With the points hidden (P) nothing is under the pointer: no label (issue 31 item 12).
  await page.keyboard.press('p');
  await page.mouse.move(canvas.x + p30!.x + 1, canvas.y + p30!.y);
  await expect(page.getByTestId('point-label')).toBeHidden();
  await page.keyboard.press('p');
  await page.mouse.move(canvas.x + p30!.x, canvas.y + p30!.y);
  await expect(page.getByTestId('point-label')).toContainText('P30 · Nose');

  // "Bind points (B)" with nothing selected selects the first anchor, so the first click binds (issue 31 item 9).
  expect(await hook(page, (c) => c.selected())).toBeNull();
  await page.getByTestId('action-bind').click();
  await expect(page.getByTestId('bind-mode')).toHaveAttribute('aria-pressed', 'true');
  expect(await hook(page, (c) => c.selected())).toBe('P36');

  // Five anchors: outer eye corners, nose tip, mouth corners — select each, click the canvas on its vertex.
  const anchors = ['P36', 'P45', 'P30', 'P48', 'P54'];
  for (const name of anchors) {
    if (name !== 'P36') await page.getByTestId(`anchor-${name}`).click();
    expect(await hook(page, (c) => c.selected())).toBe(name);
    // Panels above may reflow after an edit (longer labels) and resize the canvas: let the viewer settle first.
    await settle(page);
    const box = (await page.getByTestId('viewer-canvas').boundingBox())!;
    const target = shippedRef(name);
    const at = await hook(page, (c, ref) => c.clickPointFor(ref as Ref), target);
    expect(at, `a clickable spot on vertex ${target.vertex} for ${name}`).not.toBeNull();
    await page.mouse.click(box.x + at!.x, box.y + at!.y);
    expect(await hook(page, (c, n) => c.binding(n as string), name)).toEqual(target);
    // After an anchor, the next anchor to bind (P39, the right eye's inner corner), not the next point of the eye.
    if (name === 'P36') expect(await hook(page, (c) => c.selected())).toBe('P39');
  }
  await expect(page.getByTestId('bound-count')).toHaveText('5 / 68 bound');
  await page.screenshot({ path: 'test-results/screenshots/correspondence-5-anchors.png' });

  // Five points solve, but see too little of the rig: the solve says so, not a fit figure (issue 31 item 2).
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-coverage')).toContainText('too few points bound for this rig: 5 of 68 bound, which see only', { timeout: 60_000 });
  await expect(page.getByTestId('solve-summary')).not.toContainText('points land within');
  await expect(page.getByTestId('workflow-coverage')).toContainText('too few points bound for this rig');
  await expect(page.getByTestId('step-solve')).toHaveText('solve ⚠');
  console.log(`correspondence: 5 anchors bound: ${await page.getByTestId('solve-coverage').textContent()}`);
  await page.screenshot({ path: 'test-results/screenshots/correspondence-5-anchors-solved.png' });

  await page.getByTestId('auto-suggest').click();
  await expect(page.getByTestId('accept-suggestions')).toHaveText('Accept 63');
  // The anchors' fit in the user's words, the engineer's figure in the tooltip (issue 31 item 12).
  await expect(page.getByTestId('correspondence-message')).toContainText(/anchors, which land on their vertices to within [\d.]+% of the face width/);
  await expect(page.getByTestId('correspondence-message')).not.toContainText(/RMS|rig units/);
  await expect(page.getByTestId('correspondence-message')).toHaveAttribute('title', /^anchor fit RMS [\d.e-]+ rig units/);
  // Bind mode is still on from the anchors, with the next point of the picking order selected.
  await expect(page.getByTestId('bind-mode')).toHaveAttribute('aria-pressed', 'true');
  const pending = (await hook(page, (c) => c.selected()))!;
  expect(pending).not.toBeNull();
  await page.getByTestId('accept-suggestions').click();
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  // Accepting ends the binding pass: bind mode off, nothing selected, said in the panel; a click on the face is an
  // orbit again and rebinds nothing.
  await expect(page.getByTestId('bind-mode')).toHaveAttribute('aria-pressed', 'false');
  await expect(page.getByTestId('bind-mode')).toHaveText('Bind (B)');
  expect(await hook(page, (c) => c.selected())).toBeNull();
  await expect(page.getByTestId('correspondence-message')).toHaveText('63 suggested points bound; bind mode is off (B turns it back on)');
  {
    await settle(page);
    const box = (await page.getByTestId('viewer-canvas').boundingBox())!;
    const before = await hook(page, (c, n) => c.binding(n as string), pending);
    const at = await hook(page, (c, ref) => c.clickPointFor(ref as Ref), shippedRef('P30'));
    await page.mouse.click(box.x + at!.x, box.y + at!.y);
    await settle(page);
    expect(await hook(page, (c, n) => c.binding(n as string), pending)).toEqual(before);
    await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  }
  // The map changed: the curves are out of date until solved again.
  await expect(page.getByTestId('step-solve')).toHaveText('solve (out of date)');
  await expect(page.getByTestId('solve-stale')).toHaveText('out of date: the map changed since this solve; solve again');
  await expect(page.getByTestId('action-solve')).toHaveText('Solve again');
  await page.screenshot({ path: 'test-results/screenshots/correspondence-out-of-date.png' });
  await page.getByTestId('action-solve').click();
  await expect(page.getByTestId('step-solve')).toHaveText('✓ solve', { timeout: 60_000 });
  await expect(page.getByTestId('solve-coverage')).toHaveCount(0);
  await expect(page.getByTestId('solve-summary')).toContainText('points land within');
  console.log(`correspondence: 68 points bound: ${await page.getByTestId('solve-unseen').getAttribute('data-count')} of 52 sliders unseen`);
  const ms = await hook(page, (c) => c.clickToFullMs());
  expect(ms).not.toBeNull();
  console.log(`correspondence: first click to a full 68-point map in ${(ms! / 1000).toFixed(1)} s (test-driven clicks)`);

  // Select a point by clicking it in the cloud, unbind it with the keyboard, then rebind it by clicking the rig.
  {
    const box = (await page.getByTestId('viewer-canvas').boundingBox())!;
    const p = await hook(page, (c) => c.pointCanvasPosition('P30'));
    await page.mouse.click(box.x + p!.x, box.y + p!.y);
  }
  expect(await hook(page, (c) => c.selected())).toBe('P30');
  await page.keyboard.press('Delete');
  await expect(page.getByTestId('bound-count')).toHaveText('67 / 68 bound');
  await expect(page.getByTestId('step-solve')).toHaveText('solve (out of date)');
  {
    // Out of bind mode (it ended with the accept) a click on the face is the start of an orbit: it never binds, even
    // with a point selected.
    await expect(page.getByTestId('bind-mode')).toHaveAttribute('aria-pressed', 'false');
    expect(await hook(page, (c) => c.selected())).toBe('P30');
    await settle(page);
    const box = (await page.getByTestId('viewer-canvas').boundingBox())!;
    const at = await hook(page, (c, ref) => c.clickPointFor(ref as Ref), shippedRef('P30'));
    await page.mouse.click(box.x + at!.x, box.y + at!.y);
    await settle(page);
    await expect(page.getByTestId('bound-count')).toHaveText('67 / 68 bound');
    expect(await hook(page, (c) => c.binding('P30'))).toBeNull();
    // B enters bind mode: the same click binds.
    await page.keyboard.press('b');
    await expect(page.getByTestId('bind-mode')).toHaveAttribute('aria-pressed', 'true');
    await page.mouse.click(box.x + at!.x, box.y + at!.y);
    await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
    expect(await hook(page, (c) => c.binding('P30'))).toEqual(shippedRef('P30'));
    // Bound again where it was: the map is the one solved, the curves current again.
    await expect(page.getByTestId('step-solve')).toHaveText('✓ solve');
  }

  // Auto-suggest from 5 anchors against the shipped map (made from 7 anchors): how many points land on the same
  // vertex, and how far the others are (facecap's face is about 1.9 units wide).
  const distances = await hook(page, (c, shipped) => (shipped as ({ name: string } & Ref)[]).map((p) => c.distanceToVertex(p.name, { mesh: p.mesh, primitive: p.primitive, vertex: p.vertex }) ?? Infinity), shippedMap.points);
  const same = distances.filter((d) => d === 0).length;
  const sorted = [...distances].sort((a, b) => a - b);
  console.log(`correspondence: 5-anchor map vs the shipped 7-anchor map: ${same} of 68 on the same vertex, median distance ${sorted[34].toFixed(3)}, max ${sorted[67].toFixed(3)} (face ≈ 1.9 wide)`);
  expect(sorted[34]).toBeLessThan(0.05);
  expect(sorted[67]).toBeLessThan(0.25);

  await page.getByTestId('placement-over').check();
  await settle(page);
  await page.screenshot({ path: 'test-results/screenshots/correspondence-over.png' });

  const downloadPromise = page.waitForEvent('download');
  await page.getByTestId('save-map').click();
  const download = await downloadPromise;
  const saved = 'test-results/correspondence-saved.map.json';
  await download.saveAs(saved);
  const savedJson = JSON.parse(readFileSync(saved, 'utf8')) as { format: string; rig: string; points: { vertex?: number }[] };
  expect(savedJson.format).toBe('glissoir.map');
  expect(savedJson.rig).toBe('facecap.glb');
  expect(savedJson.points.filter((p) => p.vertex !== undefined)).toHaveLength(68);

  // The reload must find the session as it is on screen: the last edits' autosave written first (on a loaded machine
  // the reload came while it was still being written, and the session came back with the 5-anchor map).
  await callHook(page, 'project', (p: { flushAutosave(): Promise<void> }) => p.flushAutosave());
  await page.reload();
  await openDemo(page);
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  // The project's autosave brings the last session back shortly after a reload: let it land before clearing.
  await callHook(page, 'project', (p: { ready(): Promise<void> }) => p.ready());
  await expect(page.getByTestId('autosave-status')).not.toContainText('restoring');
  await page.getByTestId('clear-map').click();
  await expect(page.getByTestId('bound-count')).toHaveText('0 / 68 bound');
  await page.getByTestId('map-file-input').setInputFiles(saved);
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.getByTestId('correspondence-message')).toContainText('68 of 68 points bound');
  for (const name of anchors) expect(await hook(page, (c, n) => c.binding(n as string), name)).toEqual(shippedRef(name));

  // The cloud moves with the timeline's frame.
  const before = await hook(page, (c) => c.pointCanvasPosition('P8'));
  await hook(page, (c) => c.setFrame(99));
  // The cloud is moved in the render loop, which software WebGL runs slowly here: wait for it, do not guess a delay.
  await expect
    .poll(async () => {
      const after = await hook(page, (c) => c.pointCanvasPosition('P8'));
      return Math.hypot(after!.x - before!.x, after!.y - before!.y);
    })
    .toBeGreaterThan(0.2);
  expect(errors).toEqual([]);
});

test('a broken map file gets a message naming the file and field, and the map stays', async ({ page }) => {
  const errors = watchConsole(page);
  await openDemo(page);
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await page.getByTestId('map-file-input').setInputFiles({
    name: 'broken.map.json',
    mimeType: 'application/json',
    buffer: Buffer.from(JSON.stringify({ format: 'glissoir.map', version: 1, zones: [], points: [{ name: 'P0', zone: 'jaw', mesh: '#2' }] })),
  });
  await expect(page.getByTestId('correspondence-message')).toContainText('broken.map.json');
  await expect(page.getByTestId('correspondence-message')).toContainText('/points/0');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  expect(errors).toEqual([]);
});

test('a tracking file dropped on the page loads as the performance, not as a rig', async ({ page }) => {
  const errors = watchConsole(page);
  await openDemo(page);
  const csv = readFileSync('public/rigs/facecap-track-97.csv', 'utf8');
  const dataTransfer = await page.evaluateHandle((text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'dropped-track.csv', { type: 'text/csv' }));
    return dt;
  }, csv);
  await page.getByTestId('viewer').dispatchEvent('dragenter', { dataTransfer });
  await page.getByTestId('viewer').dispatchEvent('drop', { dataTransfer });
  await expect(page.getByTestId('performance-status')).toContainText('dropped-track.csv: 97 points, 335 frames');
  await expect(page.getByTestId('rig-status')).toContainText('facecap.glb');
  await expect(page.getByTestId('rig-drop-zone')).toHaveCount(0);
  await expect(page.getByTestId('bound-count')).toHaveText('0 / 97 bound');
  expect(errors).toEqual([]);
});

test('the 97-point facecap track comes bound to Rocketbox', async ({ page }) => {
  const errors = watchConsole(page);
  await openDemo(page);
  await page.getByTestId('demo-rig-select').selectOption('rocketbox-bones');
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01.glb');
  await page.getByTestId('demo-performance-select').selectOption('facecap-track-97');
  await expect(page.getByTestId('performance-status')).toContainText('facecap-track-97.csv: 97 points, 335 frames');
  await expect(page.getByTestId('bound-count')).toHaveText('97 / 97 bound');
  await settle(page);
  await page.screenshot({ path: 'test-results/screenshots/correspondence-rocketbox-97.png' });

  // Every shipped map, drawn over its rig with all links, for checking by eye.
  await page.getByTestId('placement-over').check();
  await page.getByTestId('all-links').check();
  for (const [rig, rigFile, performance, file, points] of [
    ['rocketbox-bones', 'rocketbox_Female_Adult_01.glb', 'facecap-track-97', 'facecap-track-97.csv', 97],
    ['rocketbox-bones', 'rocketbox_Female_Adult_01.glb', 'openface-test', 'openface-test.csv', 68],
    ['facecap', 'facecap.glb', 'openface-test', 'openface-test.csv', 68],
    ['facecap', 'facecap.glb', 'facecap-track-97', 'facecap-track-97.csv', 97],
  ] as const) {
    await page.getByTestId('demo-rig-select').selectOption(rig);
    await expect(page.getByTestId('rig-status')).toContainText(rigFile);
    await page.getByTestId('demo-performance-select').selectOption(performance);
    await expect(page.getByTestId('performance-status')).toContainText(file);
    await expect(page.getByTestId('bound-count')).toHaveText(`${points} / ${points} bound`);
    await settle(page);
    await page.screenshot({ path: `test-results/screenshots/map-${performance}-on-${rig}.png` });
  }
  expect(errors).toEqual([]);
});
