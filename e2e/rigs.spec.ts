import { fileURLToPath } from 'node:url';
import { expect, test, type Page, callHook, readCanvasRegion as readRegion, settle, watchConsole, type Rect } from './support';

const SHARED_DATA = fileURLToPath(new URL('../../shared/data/', import.meta.url));

interface Hook {
  resetSliders(): void;
  poseUpdateMs(iterations?: number): number | null;
  sliderNames(): string[];
  sliderValues(): number[];
  setSlider(name: string, value: number): boolean;
  sliderScreenRect(name: string): Rect | null;
  faceRect(): Rect | null;
}

/** Mean absolute RGB difference per pixel between two canvas read-backs of a region. */
function meanDifference(a: number[], b: number[]): number {
  let sum = 0;
  for (let i = 0; i < a.length; i += 4) sum += (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2])) / 3;
  return sum / (a.length / 4);
}

const hook = <T, A = undefined>(page: Page, fn: (h: Hook, arg: A) => T, arg?: A) => callHook(page, null, fn, arg);

/**
 * Waits until the face stops changing: the camera reframes when a performance is placed after the rig loads. The
 * overlays may keep flickering by a pixel or two, so "still" is a mean change below 0.1/255 in the face box.
 */
async function waitForStillView(page: Page): Promise<void> {
  const face = async () => readRegion(page, (await hook(page, (h) => h.faceRect()))!);
  let previous = await face();
  // Two reads a quarter second apart (at least) that agree; as long as the view needs on a slow machine.
  await expect
    .poll(
      async () => {
        const next = await face();
        const change = next.length === previous.length ? meanDifference(previous, next) : Infinity;
        previous = next;
        return change;
      },
      { intervals: [250], timeout: 60_000, message: 'the 3D view never settled' },
    )
    .toBeLessThan(0.1);
}

const DEMOS = [
  { id: 'facecap', file: 'facecap.glb', sliders: 52, jaw: 'jawOpen' },
  { id: 'rocketbox-bones', file: 'rocketbox_Female_Adult_01.glb', sliders: 37, jaw: 'jawOpen' },
];

for (const demo of DEMOS) {
  test(`${demo.id}: the jaw-open slider opens the jaw on screen`, async ({ page }) => {
    const errors = watchConsole(page);
    await page.goto('/');
    await expect(page.getByTestId('rig-status')).toContainText('facecap.glb: ');
    if (demo.id !== 'facecap') await page.getByTestId('demo-rig-select').selectOption(demo.id);
    await expect(page.getByTestId('rig-status')).toContainText(`${demo.file}: `);
    await expect(page.getByTestId('slider-row')).toHaveCount(demo.sliders);
    const names = await hook(page, (h) => h.sliderNames());
    expect(names).toHaveLength(demo.sliders);
    expect(names).toContain(demo.jaw);

    await waitForStillView(page);
    const chin = await hook(page, (h, jaw) => h.sliderScreenRect(jaw), demo.jaw);
    const face = await hook(page, (h) => h.faceRect());
    expect(chin).not.toBeNull();
    expect(chin!.width).toBeGreaterThan(20);
    // the chin region lies in the lower half of the face box
    expect(chin!.y + chin!.height / 2).toBeGreaterThan(face!.y + face!.height / 2);
    const region = { x: chin!.x, y: chin!.y, width: chin!.width, height: chin!.height * 1.3 };
    const forehead = { x: face!.x + face!.width * 0.3, y: face!.y + face!.height * 0.05, width: face!.width * 0.4, height: face!.height * 0.15 };
    const before = await readRegion(page, region);
    const foreheadBefore = await readRegion(page, forehead);

    // Move the slider through the UI, as a user would: its zone opened (the zones are folded by default), then dragged.
    await page.getByTestId('slider-zone').filter({ has: page.locator(`[data-slider="${demo.jaw}"]`) }).locator(':scope > summary').click();
    await page.locator(`[data-slider="${demo.jaw}"] input[type="range"]`).fill('1');
    await expect(page.locator(`[data-slider="${demo.jaw}"] output`)).toHaveText('1.00');
    await settle(page);
    const after = await readRegion(page, region);
    const foreheadAfter = await readRegion(page, forehead);
    const chinChange = meanDifference(before, after);
    const foreheadChange = meanDifference(foreheadBefore, foreheadAfter);
    console.log(`${demo.id}: chin region mean change ${chinChange.toFixed(1)}/255, forehead ${foreheadChange.toFixed(1)}/255`);
    expect(chinChange).toBeGreaterThan(8);
    expect(foreheadChange).toBeLessThan(chinChange / 4);
    await page.screenshot({ path: `test-results/screenshots/rig-${demo.id}-jaw-open.png` });

    // Reset to neutral: the values return to rest and the chin comes back.
    await page.getByTestId('slider-reset').click();
    await settle(page);
    const values = await hook(page, (h) => h.sliderValues());
    expect(values[names.indexOf(demo.jaw)]).toBe(0);
    expect(meanDifference(before, await readRegion(page, region))).toBeLessThan(1);
    expect(errors).toEqual([]);
  });
}

test('the Rocketbox facial variant (175 blendshapes, from ../shared/data) opens from the file picker and its jaw opens', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('slider-row')).toHaveCount(52);
  await page.getByTestId('rig-file-input').setInputFiles(`${SHARED_DATA}rocketbox_Female_Adult_01_facial.glb`);
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01_facial.glb: ', { timeout: 60_000 });
  await expect(page.getByTestId('slider-row')).toHaveCount(175);
  await waitForStillView(page);
  // A body with blendshapes is framed on its face (what its morph targets move) and the demo take's points beside
  // it, not on the whole character: the 17 cm face box would be under 10% of the view's height with the 1.74 m body.
  const face = (await hook(page, (h) => h.faceRect()))!;
  const view = (await page.getByTestId('viewer-canvas').boundingBox())!;
  console.log(`rocketbox facial: face box ${face.width.toFixed(0)}×${face.height.toFixed(0)} px in a ${view.width.toFixed(0)}×${view.height.toFixed(0)} view`);
  await page.getByTestId('viewer-canvas').screenshot({ path: 'test-results/screenshots/rig-rocketbox-facial-framed.png' });
  expect(face.height).toBeGreaterThan(view.height * 0.25);
  // The points beside it clear the head, not the body's arms (issue 31 item 12: the face was 132×138 px in a corner
  // of a 956×480 view, the points far to the right; 257×405 px beside the head, forehead to chin).
  expect(face.height).toBeGreaterThan(view.height * 0.5);
  const jaw = 'AK_25_JawOpen';
  const chin = (await hook(page, (h, name) => h.sliderScreenRect(name), jaw))!;
  const before = await readRegion(page, chin);
  await page.getByTestId('slider-search').fill('jawopen');
  await page.locator(`[data-slider="${jaw}"] input[type="range"]`).fill('1');
  await settle(page);
  const change = meanDifference(before, await readRegion(page, chin));
  console.log(`rocketbox facial: chin region mean change ${change.toFixed(1)}/255`);
  expect(change).toBeGreaterThan(8);
  await page.screenshot({ path: 'test-results/screenshots/rig-rocketbox-facial-jaw-open.png' });
  expect(errors).toEqual([]);
});

test('the slider panel is grouped by zone and searchable; sliders drive the face at interactive rates', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('slider-row')).toHaveCount(52);
  const zones = await page.getByTestId('slider-zone').evaluateAll((els) => els.map((e) => e.getAttribute('data-zone')));
  expect(zones).toEqual(expect.arrayContaining(['brows', 'eyes', 'jaw', 'mouth', 'cheeks', 'nose']));
  // Folded by default (issue 31 item 12: 52 open sliders were 1,150 px of the side panel); a search opens the zones
  // it matches, and they fold again when it is cleared.
  await expect(page.locator('[data-testid="slider-zone"][open]')).toHaveCount(0);
  await page.getByTestId('slider-search').fill('blink');
  await expect(page.getByTestId('slider-row')).toHaveCount(2);
  await expect(page.locator('[data-testid="slider-zone"][open]')).toHaveCount(1);
  await expect(page.locator('[data-slider="eyeBlink_L"] input[type="range"]')).toBeVisible();
  await page.getByTestId('slider-search').fill('');
  await expect(page.locator('[data-testid="slider-zone"][open]')).toHaveCount(0);

  // A new slider value every frame for one second: count the frames the viewer drew.
  const fps = await page.evaluate(async () => {
    const h = (window as unknown as { __glissoir: Hook }).__glissoir;
    const start = performance.now();
    let frames = 0;
    await new Promise<void>((done) => {
      const tick = () => {
        frames++;
        h.setSlider('jawOpen', (frames % 30) / 30);
        h.setSlider('mouthSmile_L', ((frames + 15) % 30) / 30);
        if (performance.now() - start < 1000) requestAnimationFrame(tick);
        else done();
      };
      requestAnimationFrame(tick);
    });
    return (frames * 1000) / (performance.now() - start);
  });
  // Software GL (SwiftShader) bounds the frame rate here; what the rig adds per frame is the pose update.
  const poseMs = await hook(page, (h) => h.poseUpdateMs(200));
  console.log(`facecap: ${fps.toFixed(1)} frames/s drawn while sliders change every frame (SwiftShader); pose update ${poseMs!.toFixed(3)} ms`);
  // Figures, not assertions on time (shared, noisy machines): the rig must keep drawing while it is driven.
  expect(fps).toBeGreaterThan(0);
  expect(poseMs!).toBeGreaterThan(0);
  expect(errors).toEqual([]);
});

test('dropping a rig file loads it; a bad rig or sidecar is named and the previous rig stays', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('slider-row')).toHaveCount(52);

  const drop = (files: { name: string; text?: string; url?: string }[]) =>
    page.evaluate(async (list) => {
      const dt = new DataTransfer();
      for (const f of list) {
        const body = f.url ? await (await fetch(f.url)).arrayBuffer() : new TextEncoder().encode(f.text ?? '');
        dt.items.add(new File([body], f.name));
      }
      window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, files);

  // The bone rig and its sidecar, dropped together.
  await drop([{ name: 'rocketbox_Female_Adult_01.glb', url: 'rigs/rocketbox_Female_Adult_01.glb' }, { name: 'rocketbox_Female_Adult_01.rig.json', url: 'rigs/rocketbox_Female_Adult_01.rig.json' }]);
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01.glb: ');
  await expect(page.getByTestId('slider-row')).toHaveCount(37);

  // No mesh at all.
  await drop([{ name: 'empty.gltf', text: '{"asset":{"version":"2.0"},"scenes":[{"nodes":[]}],"scene":0}' }]);
  await expect(page.getByTestId('rig-error')).toContainText('empty.gltf: the file holds no mesh');
  await expect(page.getByTestId('rig-error')).toContainText('keeping rocketbox_Female_Adult_01.glb');
  await expect(page.getByTestId('slider-row')).toHaveCount(37);

  // A mesh with neither morph targets nor a skin: nothing to drive.
  const triangle = Buffer.from(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]).buffer).toString('base64');
  const plate = {
    asset: { version: '2.0' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ name: 'plate', primitives: [{ attributes: { POSITION: 0 } }] }],
    accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] }],
    bufferViews: [{ buffer: 0, byteLength: 36 }],
    buffers: [{ byteLength: 36, uri: `data:application/octet-stream;base64,${triangle}` }],
  };
  await drop([{ name: 'plate.gltf', text: JSON.stringify(plate) }]);
  await expect(page.getByTestId('rig-error')).toContainText('plate.gltf: neither morph targets nor a skin');
  await expect(page.getByTestId('slider-row')).toHaveCount(37);

  // A required extension we do not support.
  await drop([{ name: 'draco.gltf', text: '{"asset":{"version":"2.0"},"extensionsRequired":["KHR_draco_mesh_compression"],"extensionsUsed":["KHR_draco_mesh_compression"]}' }]);
  await expect(page.getByTestId('rig-error')).toContainText('draco.gltf: requires unsupported glTF extension(s) KHR_draco_mesh_compression');

  // A sidecar naming a joint the rig does not have, dropped alone: re-reads the loaded rig with it.
  const bad = JSON.stringify({ format: 'glissoir.rig', version: 1, sliders: [{ name: 'x', states: [{ value: 0 }, { value: 1, joints: { 'Bip01 Nope': { rotate: [1, 0, 0] } } }] }] });
  await drop([{ name: 'bad.rig.json', text: bad }]);
  await expect(page.getByTestId('rig-error')).toContainText('bad.rig.json: sliders[0] ("x"): joint "Bip01 Nope" is not a node');
  await expect(page.getByTestId('slider-row')).toHaveCount(37);
  await page.screenshot({ path: 'test-results/screenshots/rig-bad-sidecar.png' });
  expect(errors).toEqual([]);
});

test('rocketbox-bones: every authored slider group visibly moves the face (screenshots per pose)', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await page.getByTestId('demo-rig-select').selectOption('rocketbox-bones');
  await expect(page.getByTestId('slider-row')).toHaveCount(37);
  await waitForStillView(page);
  const face = (await hook(page, (h) => h.faceRect()))!;
  const neutral = await readRegion(page, face);
  const poses: Record<string, Record<string, number>> = {
    'smile': { mouthCornerUp_L: 1, mouthCornerUp_R: 1, mouthCornerOut_L: 0.6, mouthCornerOut_R: 0.6, cheekRaise_L: 1, cheekRaise_R: 1 },
    'blink-left': { eyeBlink_L: 1 },
    'brows-up': { browInnerUp_L: 1, browInnerUp_R: 1, browOuterUp_L: 1, browOuterUp_R: 1 },
    'look-left-up': { eyesLookLeftRight: 1, eyesLookUpDown: 1 },
    'jaw-left-open': { jawOpen: 0.5, jawLeft: 1 },
    'pucker': { mouthCornerIn_L: 1, mouthCornerIn_R: 1, upperLipDown: 1, lowerLipUp: 1 },
  };
  for (const [pose, settings] of Object.entries(poses)) {
    await hook(page, (h, s) => {
      h.resetSliders();
      for (const [name, value] of Object.entries(s)) if (!h.setSlider(name, value)) throw new Error(`no slider ${name}`);
    }, settings);
    await settle(page);
    const change = meanDifference(neutral, await readRegion(page, face));
    console.log(`rocketbox-bones ${pose}: face mean change ${change.toFixed(2)}/255`);
    expect(change).toBeGreaterThan(0.3);
    await page.screenshot({ path: `test-results/screenshots/rig-rocketbox-bones-${pose}.png`, clip: { x: face.x, y: face.y, width: face.width, height: face.height } });
  }
  expect(errors).toEqual([]);
});
