// A face video tracked in the browser into a take (issue 15): MediaPipe Face Mesh in the tracker document (no eval),
// every frame of the video once (the file's sample tables), 468 metric points per frame, frames without a face
// missing and reported, the take opened in sync with the video, bound by the shipped map and solved.
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { expect, test, type Page, callHook, openFold, watchConsole } from './support';
import { trackVideoFile } from '../web/src/cli/track-video';
import { describeTargets, meanOver, pexelsTargets, singleFaceTargets, type TargetRig } from '../web/src/tracking/clip-targets';

const VIDEO = '../shared/data/video';

type TakeLandmarks = { frames: { faceLandmarks: unknown[] }[] };

interface Tracking {
  phase: string;
  frames: number;
  total: number;
  framesPerSecond: number;
  message: string | null;
  missing: [number, number][] | null;
  take: { source: string; frames: number; points: number; fps: number; layout: string | null; faceless: number[]; camera: object | null } | null;
}
const tracking = (page: Page) => callHook(page, null, (g: { tracking(): Tracking }) => g.tracking());

/** Opens a clip as the reference video (unless `open` is false: the caller did) and tracks it; returns the tracker's state once the take landed. */
async function trackClip(page: Page, clip: string, frames: number, from: 'demo' | 'video panel' | 'open performance' = 'video panel', open = true): Promise<Tracking> {
  // The demo face video ships with the app (public/rigs): a new user tries tracking without a video of their own.
  if (open && from === 'demo') await page.getByTestId('video-demo-select').selectOption('pexels-woman');
  else if (open) await page.getByTestId(from === 'video panel' ? 'video-file-input' : 'performance-file-input').setInputFiles(`${VIDEO}/${clip}`);
  await expect(page.getByTestId('video-message')).toContainText(`${frames} frames`, { timeout: 30_000 });
  // Picked as a performance, the video is the take's reference (not a take read as text), and the workflow bar,
  // always in view, offers to track it (issue 31 item 6).
  if (from === 'open performance') {
    await expect(page.getByTestId('performance-status')).toContainText('openface-test.csv: 68 points');
    await expect(page.getByTestId('notice-performance')).toHaveCount(0);
    await page.screenshot({ path: 'test-results/screenshots/video-as-performance.png' });
    await page.getByTestId('action-track').click();
  } else await page.getByTestId('video-track').click();
  await expect.poll(async () => (await tracking(page)).phase, { timeout: 600_000, intervals: [500] }).toMatch(/done|error|cancelled/);
  const state = await tracking(page);
  console.log(`tracking ${clip}: ${state.message}`);
  expect(state.phase).toBe('done');
  return state;
}

test('single_face.mp4: tracked to 468 points in every frame, bound by the shipped map, solved on facecap and Rocketbox: his smile on both', async ({ page }) => {
  test.setTimeout(600_000);
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  // The first screen says where a face video goes; "Open performance…" offers it.
  await expect(page.getByTestId('file-guide')).toContainText('a face video (.mp4, .mov, .webm)');
  expect(await page.getByTestId('performance-file-input').getAttribute('accept')).toMatch(/\.mp4.*\.mov.*\.webm/);
  const state = await trackClip(page, 'single_face.mp4', 72, 'open performance');
  // The take on screen is the video's tracking: nothing more to offer.
  await expect(page.getByTestId('action-track')).toHaveCount(0);
  expect(state.take).toMatchObject({ source: 'single_face.mediapipe.json', frames: 72, points: 468, layout: 'mediapipe-468' });
  expect(state.take!.fps).toBeCloseTo(30, 6);
  expect(state.take!.faceless).toEqual([]);
  expect(state.missing).toEqual([]);
  expect(state.message).toContain('a face in 72 (100.0%)');
  // One behaviour everywhere: `glissoir track` (its own Chromium, the tracker document top-level, no app around it)
  // gives the app's take to the last digit, frame for frame (its first 24 frames: the cost of a second tracker).
  const download = page.waitForEvent('download');
  await page.getByTestId('video-track-save').click();
  const appTake = JSON.parse(readFileSync(await (await download).path(), 'utf8')) as TakeLandmarks;
  const cliTake = JSON.parse((await trackVideoFile(`${VIDEO}/single_face.mp4`, { maxFrames: 24 })).json) as TakeLandmarks;
  expect(cliTake.frames).toHaveLength(24);
  const differing = cliTake.frames.map((f, i) => (JSON.stringify(f.faceLandmarks) === JSON.stringify(appTake.frames[i].faceLandmarks) ? -1 : i)).filter((i) => i >= 0);
  expect(differing, 'frames where the CLI\'s landmarks differ from the app\'s').toEqual([]);
  // The shipped map binds the 468 points to the demo rig: nothing placed by hand.
  await expect(page.getByTestId('bound-count')).toHaveText('468 / 468 bound', { timeout: 30_000 });
  // The points are drawn over the video.
  await expect.poll(async () => Number(await page.getByTestId('tracked-points').getAttribute('data-points'))).toBe(468);
  // His face at rest, then a broad symmetric smile (clip-targets.ts): on facecap, then on Rocketbox.
  await solve(page);
  checkTargets('facecap', await exportCurves(page), 'single_face');
  await page.getByTestId('demo-rig-select').selectOption('rocketbox-bones');
  await page.getByTestId('confirm-yes').click();
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01.glb', { timeout: 30_000 });
  await expect(page.getByTestId('bound-count')).toHaveText('468 / 468 bound', { timeout: 30_000 });
  await solve(page);
  checkTargets('rocketbox', await exportCurves(page), 'single_face');
  expect(errors).toEqual([]);
});

test('the tracker select keeps the face geometry as a named mode: single_face.mp4 tracked with it gives the metric mesh through Face Mesh\'s 63° camera', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await page.getByTestId('video-file-input').setInputFiles(`${VIDEO}/single_face.mp4`);
  await expect(page.getByTestId('video-message')).toContainText('72 frames', { timeout: 30_000 });
  await expect(page.getByTestId('video-track-mode')).toHaveValue('refined');
  await page.getByTestId('video-track-mode').selectOption('geometry');
  const state = await trackClip(page, 'single_face.mp4', 72, 'video panel', false);
  expect(state.take).toMatchObject({ frames: 72, points: 468, layout: 'mediapipe-468', camera: { verticalFovDegrees: 63 } });
  const download = page.waitForEvent('download');
  await page.getByTestId('video-track-save').click();
  const take = JSON.parse(readFileSync(await (await download).path(), 'utf8')) as { source: string; frames: { faceGeometry: unknown[] }[] };
  expect(take.source).toContain('face geometry');
  expect(take.frames.every((f) => f.faceGeometry.length === 1)).toBe(true);
  expect(errors).toEqual([]);
});

/** Seeks the timeline and waits until the video presented that frame and the points are drawn over it. */
async function showFrame(page: Page, frame: number): Promise<void> {
  await callHook(page, 'timeline', (t: { seek(f: number): void }, f: number) => t.seek(f), frame);
  await expect.poll(async () => {
    const v = await callHook(page, null, (g: { video(): { presented: { takeFrame: number } | null; seeking: boolean } | null }) => g.video());
    return !!v && !v.seeking && v.presented?.takeFrame === frame;
  }).toBe(true);
  await expect(page.getByTestId('tracked-points')).toHaveAttribute('data-frame', String(frame));
}

/** Roll (radians) of a head rotation quaternion, about the face's axis (export/head-angles.ts's convention). */
function roll([x, y, z, w]: number[]): number {
  return Math.atan2(2 * (x * y + z * w), 1 - 2 * (x * x + z * z));
}

/** Roll of the line through her outer eye corners (landmarks 33 → 263) in the picture, the same convention: Face
 * Mesh's own reading of her tilt, independent of our solve. */
function landmarkRoll(points: { x: number; y: number }[], width: number, height: number): number {
  const [a, b] = [points[33], points[263]];
  return Math.atan2(-(b.y - a.y) * height, (b.x - a.x) * width);
}

interface BlinkTimeline {
  frame(): number;
  seek(frame: number): void;
  keys(): number[];
  blendPending(): boolean;
  lastTeach(): { keys: number } | null;
  sliderNames(): string[];
  curvesSnapshot(): number[];
  removeKey(frame: number): void;
}
const BLINKS = ['eyeBlink_L', 'eyeBlink_R'];
/** Her eyes (docs/tracking.md): shut over 0–136 and 444–471, wide open over 148–284; she laughs over 290–420. */
const BLINK_RANGES: { label: string; range: [number, number]; shut: boolean }[] = [
  { label: 'shut', range: [0, 136], shut: true },
  { label: 'shut, head down', range: [444, 471], shut: true },
  { label: 'open', range: [148, 284], shut: false },
  { label: 'laughing', range: [290, 420], shut: false },
];

interface ExportedCurves {
  frameCount: number;
  sliders: { name: string; values: number[] }[];
  head: { rotation: number[][] };
  solve?: { unseenSliders?: string[]; robust?: { rejectedPoints: number; rejectedFrames: number }; identity?: { restFrames?: { zone: string; first: number; last: number }[] } };
}

/** Solves the take on screen with the defaults. */
async function solve(page: Page): Promise<void> {
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 300_000 });
}

/** The solved curves exported as JSON. */
async function exportCurves(page: Page): Promise<ExportedCurves> {
  await page.getByTestId('export-format').selectOption('json');
  const download = page.waitForEvent('download');
  await page.getByTestId('export-run').click();
  return JSON.parse(readFileSync(await (await download).path(), 'utf8')) as ExportedCurves;
}

/**
 * Issue 27 item 6's targets (web/src/tracking/clip-targets.ts): every figure printed; those that hold with the
 * default tracker asserted (docs/tracking.md's table gives the measured figures and the ones still short).
 */
const HOLDING: Record<TargetRig, string[]> = {
  facecap: [
    'eyeBlink_L mean over 8–90 (shut)',
    'eyeBlink_L mean over 452–471 (shut, head tilted)',
    'eyeBlink_L mean over 160–280 (open)',
    // With the map's lids and lips weighed 3× (mediapipe468-facecap.map.json, docs/tracking.md "The eyes"): the right
    // eye shut 0.506 over 8–90 (printed, not asserted: too near its 0.5) and 0.554 tilted (0.42 / 0.49 unweighted);
    // the left smile 0.414 (printed: too near its 0.4), the right 0.517.
    'eyeBlink_R mean over 452–471 (shut, head tilted)',
    'eyeBlink_R mean over 160–280 (open)',
    'mouthSmile_R mean over 290–420',
    '|mouthSmile_L − mouthSmile_R| over the laugh',
    'jawOpen mean over 290–380',
    'mouthFunnel max over the laugh',
    'mouthPucker max over the laugh',
    'jawLeft mean over the take',
    'jawRight mean over the take',
  ],
  rocketbox: [
    'eyeBlink_L mean over 8–90 (shut)',
    'eyeBlink_L mean over 452–471 (shut, head tilted)',
    'eyeBlink_L mean over 160–280 (open)',
    'eyeBlink_R mean over 8–90 (shut)',
    'eyeBlink_R mean over 452–471 (shut, head tilted)',
    'eyeBlink_R mean over 160–280 (open)',
    // Her mouth's rest taken in a run where neither eye is shut (identity.cpp rest_frames): 0.87 / 0.66 over the
    // laugh (0.27 / 0.07 with its rest in a run of her crying, docs/tracking.md "The face rests where no eye is shut").
    'mouthCornerUp_L mean over 290–420',
    'mouthCornerUp_R mean over 290–420',
    'jawOpen mean over 290–380',
    'sliders held unseen',
  ],
};
/** The same on single_face.mp4 (clip-targets.ts singleFaceTargets): every one, on both rigs (the default takes his
 * rest, frames 9–17, as the neutral). */
const SINGLE_FACE_SHORT: string[] = [];

function checkTargets(rig: TargetRig, curves: ExportedCurves, clip: 'pexels' | 'single_face' = 'pexels'): void {
  const curve = (name: string) => curves.sliders.find((s) => s.name === name)!.values;
  const targets = (clip === 'pexels' ? pexelsTargets : singleFaceTargets)(rig, curve, curves.solve?.unseenSliders?.length ?? 0);
  console.log(`issue 27 targets on ${clip}, ${rig} (${targets.filter((t) => t.holds).length} / ${targets.length} met):\n${describeTargets(targets)}`);
  const holding = clip === 'pexels' ? HOLDING[rig] : targets.map((t) => t.name).filter((n) => !SINGLE_FACE_SHORT.includes(n));
  for (const name of holding) {
    const target = targets.find((t) => t.name === name);
    expect(target, `${rig}: target ${name}`).toBeDefined();
    expect(target!.holds, `${rig}: ${name} ${target!.value} (${target!.bound})`).toBe(true);
  }
}

/** Mean of slider `name` over frames a..b (inclusive) of frame-major curves (n sliders a frame). */
function meanBlink(curves: number[], names: string[], name: string, [a, b]: [number, number]): number {
  const n = names.length, j = names.indexOf(name);
  let sum = 0;
  for (let t = a; t <= b; t++) sum += curves[t * n + j];
  return sum / (b - a + 1);
}

/**
 * Issue 28 item 6: one key at a shut-eye frame (40), both blinks set to 1 with the slider panel and keyed with K, in
 * the default correction mode; once the take is re-solved with what the key taught (states, not time), both blinks
 * over her shut frames and her open ones, with the default teaching and with `reach` (chosen in the teach select).
 * Every figure is printed; what holds is asserted (docs/corrections.md has the figures and what is short).
 */
async function blinkKey(page: Page, untaught: ExportedCurves): Promise<void> {
  const timeline = <T, A = undefined>(fn: (t: BlinkTimeline, arg: A) => T, arg?: A) => callHook(page, 'timeline', fn, arg);
  const pending = () => timeline((t) => t.blendPending());
  const frame = 40;
  await timeline((t, f) => t.seek(f), frame);
  await expect.poll(() => timeline((t) => t.frame())).toBe(frame);
  await expect.poll(pending, { timeout: 60_000 }).toBe(false);
  const names = await callHook(page, null, (g: { sliderNames(): string[] }) => g.sliderNames());
  for (const name of BLINKS) {
    // The slider panel's zones are folded by default: the blink's zone opened first, as a user would.
    const zone = page.getByTestId('slider-zone').filter({ has: page.locator(`[data-slider="${name}"]`) });
    if (!(await zone.evaluate((d) => (d as HTMLDetailsElement).open))) await zone.locator(':scope > summary').click();
    await page.locator(`[data-testid="slider-row"][data-slider="${name}"] input[type="range"]`).fill('1');
    await expect.poll(async () => (await callHook(page, null, (g: { sliderValues(): number[] }) => g.sliderValues()))[names.indexOf(name)]).toBeGreaterThan(0.999);
  }
  const defaultTeach = await page.getByTestId('correction-teach').inputValue();
  await page.keyboard.press('k');
  await expect.poll(() => timeline((t) => t.keys())).toEqual([frame]);
  // The instant blend, then the key teaches the solve and the take is re-solved: done when the taught take is shown.
  await expect.poll(async () => !(await pending()) && (await timeline((t) => t.lastTeach()))?.keys === 1, { timeout: 300_000, intervals: [500] }).toBe(true);
  const order = await timeline((t) => t.sliderNames());
  const figures = async (teach: string) => {
    const keyed = await timeline((t) => t.curvesSnapshot());
    const before = (name: string, [a, b]: [number, number]) => {
      const v = untaught.sliders.find((s) => s.name === name)!.values;
      return v.slice(a, b + 1).reduce((x, y) => x + y, 0) / (b - a + 1);
    };
    const rows = BLINK_RANGES.map((r) => ({ ...r, values: BLINKS.map((name) => ({ name, before: before(name, r.range), after: meanBlink(keyed, order, name, r.range) })) }));
    console.log(`one blink key at frame ${(await timeline((t) => t.keys())).join(', ')}, teach ${teach} (issue 28 item 6: >= 0.8 shut, <= 0.1 open; item 3: <= 0.15 open and laughing):\n` + rows.map((f) =>
      `  ${f.label} ${f.range.join('–')}: ${f.values.map((v) => `${v.name} ${v.before.toFixed(3)} → ${v.after.toFixed(3)}`).join(', ')}`).join('\n'));
    return (label: string, name: string) => rows.find((r) => r.label === label)!.values.find((v) => v.name === name)!.after;
  };
  const points = await figures(defaultTeach);
  // The default teaching closes her shut left eye; it lifts both open lids past the targets (docs/corrections.md).
  expect(points('shut', 'eyeBlink_L')).toBeGreaterThanOrEqual(0.8);
  expect(points('shut, head down', 'eyeBlink_L')).toBeGreaterThanOrEqual(0.8);

  const last = JSON.stringify(await timeline((t) => t.lastTeach()));
  await openFold(page, 'correction-settings');
  await page.getByTestId('correction-teach').selectOption('reach');
  await expect.poll(async () => !(await pending()) && JSON.stringify(await timeline((t) => t.lastTeach())) !== last, { timeout: 300_000, intervals: [500] }).toBe(true);
  const reach = await figures('reach');
  for (const name of BLINKS) {
    expect(reach('shut, head down', name), `${name} shut, head down`).toBeGreaterThanOrEqual(name === 'eyeBlink_L' ? 0.8 : 0.75);
    expect(reach('open', name), `${name} open`).toBeLessThanOrEqual(0.1);
  }
  expect(reach('shut', 'eyeBlink_L')).toBeGreaterThanOrEqual(0.8);
  expect(reach('shut', 'eyeBlink_R')).toBeGreaterThan(0.6);
  expect(reach('laughing', 'eyeBlink_L')).toBeLessThanOrEqual(0.15);
  expect(reach('laughing', 'eyeBlink_R')).toBeLessThanOrEqual(0.2);

  // `split`: the key's blink would hold her open frames half shut, so it is the expression's, taught where the
  // frames look like the key (a reach 1.5x reach's); what else the key says is her face, at every frame.
  const lastReach = JSON.stringify(await timeline((t) => t.lastTeach()));
  await page.getByTestId('correction-teach').selectOption('split');
  await expect.poll(async () => !(await pending()) && JSON.stringify(await timeline((t) => t.lastTeach())) !== lastReach, { timeout: 300_000, intervals: [500] }).toBe(true);
  const split = await figures('split');
  for (const name of BLINKS) {
    expect(split('open', name), `split: ${name} open`).toBeLessThanOrEqual(0.1);
    expect(split('shut', name), `split: ${name} shut`).toBeGreaterThanOrEqual(reach('shut', name) - 0.01);
  }
  expect(split('shut', 'eyeBlink_L')).toBeGreaterThanOrEqual(0.8);
  expect(split('shut, head down', 'eyeBlink_L')).toBeGreaterThanOrEqual(0.8);
  expect(split('shut, head down', 'eyeBlink_R')).toBeGreaterThanOrEqual(0.75);
  expect(split('laughing', 'eyeBlink_L')).toBeLessThanOrEqual(0.15);
  expect(split('laughing', 'eyeBlink_R')).toBeLessThanOrEqual(0.25);

  // The key at another shut-eye frame (70, her frown) with `split`: item 6's figures on both eyes (Node, 2026-12-24,
  // the map's lids and lips weighed 3: shut 0.984 / 0.833 and 0.974 / 0.876, open 0.067 / 0.027; `reach` there: the
  // right eye 0.765 over 0–136; docs/corrections.md).
  await timeline((t, f) => t.removeKey(f), frame);
  await expect.poll(async () => !(await pending()) && (await timeline((t) => t.lastTeach()))?.keys === 0, { timeout: 300_000, intervals: [500] }).toBe(true);
  const second = 70;
  await timeline((t, f) => t.seek(f), second);
  await expect.poll(() => timeline((t) => t.frame())).toBe(second);
  for (const name of BLINKS) {
    await page.locator(`[data-testid="slider-row"][data-slider="${name}"] input[type="range"]`).fill('1');
    await expect.poll(async () => (await callHook(page, null, (g: { sliderValues(): number[] }) => g.sliderValues()))[names.indexOf(name)]).toBeGreaterThan(0.999);
  }
  await page.keyboard.press('k');
  await expect.poll(() => timeline((t) => t.keys())).toEqual([second]);
  await expect.poll(async () => !(await pending()) && (await timeline((t) => t.lastTeach()))?.keys === 1, { timeout: 300_000, intervals: [500] }).toBe(true);
  const at70 = await figures('split, the key at frame 70');
  for (const name of BLINKS) {
    expect(at70('shut', name), `split at 70: ${name} shut`).toBeGreaterThanOrEqual(0.8);
    expect(at70('shut, head down', name), `split at 70: ${name} shut, head down`).toBeGreaterThanOrEqual(0.8);
    // Item 6: <= 0.1 (Node 0.067 / 0.027 since split reads the key's residual along the edit as the expression's).
    expect(at70('open', name), `split at 70: ${name} open`).toBeLessThanOrEqual(0.1);
  }
  expect(at70('laughing', 'eyeBlink_L')).toBeLessThanOrEqual(0.15);
  await page.getByTestId('correction-teach').selectOption(defaultTeach);
}

test('WolfgangLanger_Pexels.mp4: issue 27\'s targets on facecap and Rocketbox, her head tilt in the solved head rotation', async ({ page }) => {
  test.setTimeout(1_200_000);
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const state = await trackClip(page, 'WolfgangLanger_Pexels.mp4', 472, 'demo');
  expect(state.take).toMatchObject({ frames: 472, points: 468, faceless: [] });
  await expect(page.getByTestId('bound-count')).toHaveText('468 / 468 bound', { timeout: 30_000 });
  // The tracked points as saved (refined landmarks with the take's camera) for the tilt check below.
  const download = page.waitForEvent('download');
  await page.getByTestId('video-track-save').click();
  const takeText = readFileSync(await (await download).path(), 'utf8');
  // Kept for comparing two trackers' points (docs/tracking.md: the glue without eval gives the same digits).
  mkdirSync('test-results/tracking', { recursive: true });
  writeFileSync('test-results/tracking/WolfgangLanger_Pexels.mediapipe.json', takeText);
  const take = JSON.parse(takeText) as { imageWidth: number; imageHeight: number; camera: { verticalFovDegrees: number; estimatedFrom: string }; frames: { faceLandmarks: { x: number; y: number }[][] }[] };
  expect(take.frames).toHaveLength(472);
  // The same video tracked again (`glissoir track`, its own Chromium, beside this page's work) gives the same points
  // in every frame: each seek waits for its frame to be presented (tracker-frame.ts framePresented). Before that,
  // under load, Face Mesh was sometimes sent the frame before (docs/tracking.md Limits: frame 40 of this clip).
  const again = JSON.parse((await trackVideoFile(`${VIDEO}/WolfgangLanger_Pexels.mp4`)).json) as { frames: { faceLandmarks: unknown }[] };
  const differ = again.frames.map((f, i) => (JSON.stringify(f.faceLandmarks) === JSON.stringify(take.frames[i].faceLandmarks) ? -1 : i)).filter((i) => i >= 0);
  expect(differ, 'frames where a second tracking of the clip differs').toEqual([]);
  console.log(`the take's camera: ${take.camera.verticalFovDegrees}° vertical (${take.camera.estimatedFrom})`);

  // In sync by construction: take frame f shows video frame f (the picture the browser presented starts at the
  // file's time for frame f), over the whole clip — seeking, stepping, and after playing.
  const fps = 24000 / 1001;
  const presented = async (frame: number) => {
    await expect.poll(async () => {
      const v = await callHook(page, null, (g: { video(): { presented: { takeFrame: number; mediaTime: number | null } | null; seeking: boolean } | null }) => g.video());
      return v && !v.seeking && v.presented?.takeFrame === frame && v.presented.mediaTime !== null ? Math.round(v.presented.mediaTime * fps) : null;
    }, { timeout: 20_000 }).toBe(frame);
  };
  for (const frame of [0, 137, 300, 471]) {
    await callHook(page, 'timeline', (t: { seek(f: number): void }, f: number) => t.seek(f), frame);
    await presented(frame);
  }
  await callHook(page, 'timeline', (t: { seek(f: number): void }) => t.seek(200));
  await presented(200);
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('ArrowRight');
  await presented(201);
  await page.keyboard.press(' ');
  await expect.poll(() => callHook(page, 'timeline', (t: { frame(): number }) => t.frame()), { timeout: 20_000 }).toBeGreaterThan(230);
  await page.keyboard.press(' ');
  await presented(await callHook(page, 'timeline', (t: { frame(): number }) => t.frame()));

  await solve(page);
  // The tutorial's pictures (scripts/tutorial-screenshots.mjs copies them to docs/tutorial/): the tracked points over
  // her video beside the solved rig, then the video over the rig.
  await showFrame(page, 300);
  await page.screenshot({ path: 'test-results/tutorial/11-tracked.png' });
  await page.getByTestId('video-layout').selectOption('overlay');
  await showFrame(page, 300);
  await page.screenshot({ path: 'test-results/tutorial/12-overlay.png' });
  await page.getByTestId('video-layout').selectOption('split');
  // Looked at beside the video: her eyes shut (frame 60) and her laugh (frame 350), on facecap.
  for (const frame of [60, 350]) {
    await showFrame(page, frame);
    await page.screenshot({ path: `test-results/screenshots/pexels-facecap-${frame}.png` });
  }
  const curves = await exportCurves(page);
  expect(curves.frameCount).toBe(472);
  // Looked at frame by frame (every 4th frame, cropped to the eyes): her eyes are closed over frames 0–136 (a frown,
  // then a hand at her face from about 96) and from about 444 to the end (laughing, head down); wide open, looking
  // up, over 148–284; she laughs, broad and open-mouthed, over 290–420.
  checkTargets('facecap', curves);

  // Her head tilts one way around frames 400–436 and the other way at 452–471 (she laughs, head down to the side).
  // Face Mesh's points say by how much; the solve's head roll follows it in sign and rough size.
  const solved = curves.head.rotation.map(roll);
  const tracked = take.frames.map((f) => landmarkRoll(f.faceLandmarks[0], take.imageWidth, take.imageHeight));
  const deg = (r: number) => (r * 180) / Math.PI;
  for (const [a, b] of [[408, 432], [452, 471]] as const) {
    const s = deg(meanOver(solved, [a, b]));
    const t = deg(meanOver(tracked, [a, b]));
    console.log(`head roll over frames ${a}–${b}: solved ${s.toFixed(1)}°, her eye line in the picture ${t.toFixed(1)}°`);
    expect(Math.sign(s)).toBe(Math.sign(t));
    expect(Math.abs(s)).toBeGreaterThan(10);
    expect(Math.abs(s)).toBeGreaterThan(Math.abs(t) / 2);
    expect(Math.abs(s)).toBeLessThan(Math.abs(t) * 2);
  }

  await blinkKey(page, curves);

  // The same take on Rocketbox, bound by its shipped map.
  await page.getByTestId('demo-rig-select').selectOption('rocketbox-bones');
  await page.getByTestId('confirm-yes').click();
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01.glb', { timeout: 30_000 });
  await expect(page.getByTestId('bound-count')).toHaveText('468 / 468 bound', { timeout: 30_000 });
  await solve(page);
  const rocketbox = await exportCurves(page);
  expect(rocketbox.frameCount).toBe(472);
  checkTargets('rocketbox', rocketbox);
  // Where the solve took each zone's rest, said in the panel as in the curves file, which the user sees and can
  // replace by marking neutral frames: no zone's rest inside a stretch with her eyes shut (crying 0–136, laughing
  // 444–471), where Rocketbox's antagonists once made her mouth's rest (docs/tracking.md "The face rests where no eye
  // is shut").
  const rests = rocketbox.solve?.identity?.restFrames ?? [];
  console.log(`Rocketbox rest frames: ${rests.map((r) => `${r.zone} ${r.first}-${r.last}`).join(', ')}`);
  expect(rests.length).toBe(10);
  for (const r of rests) {
    expect(r.last, `${r.zone}'s rest ${r.first}-${r.last}`).toBeGreaterThan(136);
    expect(r.first, `${r.zone}'s rest ${r.first}-${r.last}`).toBeLessThan(444);
  }
  const lips = rests.find((r) => r.zone === 'outerLips')!;
  await expect(page.getByTestId('solve-rest-frames')).toContainText(`${lips.first}–${lips.last}: `);
  await expect(page.getByTestId('solve-rest-frames')).toContainText('outerLips');
  // Each run is a link to its first frame: the user looks at the face the solve took as her rest.
  await callHook(page, 'timeline', (t: { seek(f: number): void }) => t.seek(300));
  await expect.poll(() => callHook(page, 'timeline', (t: { frame(): number }) => t.frame())).toBe(300);
  await page.getByTestId('solve-rest-run').and(page.locator(`[data-first="${lips.first}"]`)).click();
  await expect.poll(() => callHook(page, 'timeline', (t: { frame(): number }) => t.frame())).toBe(lips.first);
  await page.getByTestId('solve-rest-frames').scrollIntoViewIfNeeded();
  await page.screenshot({ path: 'test-results/screenshots/pexels-rocketbox-rest-frames.png' });
  // Her laugh turns and tilts her head 32° from her neutral (frames 396-436): the pose follows it on a rig whose head
  // is 1.6 m from its origin. Held at 30° about that origin, the face was thrown 10-13 cm off its points and 5,690
  // points in 16 frames were rejected as glitches (now 67 in 17).
  expect(rocketbox.solve?.robust?.rejectedPoints).toBeLessThan(500);
  // Looked at beside the video: her eyes shut (frame 60) and her laugh (frame 350), on Rocketbox.
  for (const frame of [60, 350]) {
    await showFrame(page, frame);
    await page.screenshot({ path: `test-results/screenshots/pexels-rocketbox-${frame}.png` });
  }

  // What a user does where the rest frames' line names the wrong face: her face at rest, frames 150–175 (eyes open,
  // looking up, her mouth closed and still), marked with "Neutral here" at both ends and solved again. The marked
  // neutral is taken as it is (no rest line), and every target of the clip holds with it too (docs/tracking.md).
  await openFold(page, 'solve-settings');
  for (const frame of [150, 175]) {
    await callHook(page, 'timeline', (t: { seek(f: number): void }, f: number) => t.seek(f), frame);
    await expect.poll(() => callHook(page, 'timeline', (t: { frame(): number }) => t.frame())).toBe(frame);
    await page.getByTestId('solve-neutral-here').click();
  }
  await expect(page.getByTestId('solve-neutral-frames')).toHaveAttribute('data-first', '150');
  await expect(page.getByTestId('solve-neutral-frames')).toHaveAttribute('data-last', '175');
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-identity')).toHaveAttribute('data-mode', 'neutral-frames', { timeout: 300_000 });
  await expect(page.getByTestId('solve-rest-frames')).toHaveCount(0);
  const marked = await exportCurves(page);
  const markedTargets = pexelsTargets('rocketbox', (name) => marked.sliders.find((x) => x.name === name)!.values, marked.solve?.unseenSliders?.length ?? 0);
  console.log(`issue 27 targets on pexels, rocketbox, neutral marked at 150–175 (${markedTargets.filter((t) => t.holds).length} / ${markedTargets.length} met):\n${describeTargets(markedTargets)}`);
  for (const t of markedTargets) expect(t.holds, t.name).toBe(true);
  expect(errors).toEqual([]);
});

// face_noface.mov is not H.264 as its source said: its video track is HEVC (hvc1), which Debian's Chromium cannot
// decode (no picture at all). It is refused by name with what to do, and what was open stays open. Frames without
// a face are tested on the real tracked take with a gap (web/src/tracking/tracked-take.test.ts: missing, reported
// by range, the solve holding across them).
test('face_noface.mov: a video this browser cannot decode is refused with its codec named, and nothing open is lost', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await page.getByTestId('video-file-input').setInputFiles(`${VIDEO}/single_face.mp4`);
  await expect(page.getByTestId('video-message')).toContainText('72 frames', { timeout: 30_000 });
  await page.getByTestId('video-file-input').setInputFiles(`${VIDEO}/face_noface.mov`);
  await expect(page.getByTestId('video-message')).toContainText(
    'face_noface.mov: its video is HEVC (H.265) (hvc1), which this browser cannot decode',
    { timeout: 30_000 },
  );
  await expect(page.getByTestId('video-message')).toContainText('re-encode it as H.264 MP4');
  await expect(page.getByTestId('video-message')).toContainText('kept single_face.mp4');
  // The video that was open, and the take, are still there; tracking it still works.
  const take = (await tracking(page)).take!;
  expect(take.source).toBe('openface-test.csv');
  await expect(page.getByTestId('video-track')).toBeEnabled();
  expect(errors.filter((e) => !/face_noface|MEDIA_ERR|DEMUXER|PIPELINE/i.test(e))).toEqual([]);
});

// While the tracker works the page keeps answering (the timeline steps, the progress counts up with its frames/s),
// and cancel stops it: nothing is opened, the take on screen stays.
test('tracking shows its progress, leaves the page answering, and cancel keeps what is open', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await page.getByTestId('video-demo-select').selectOption('pexels-woman');
  await expect(page.getByTestId('video-message')).toContainText('472 frames', { timeout: 30_000 });
  await page.getByTestId('video-track').click();
  await expect(page.getByTestId('video-track-progress')).toContainText(/\d+ \/ 472 frames · [\d.]+ frames\/s/, { timeout: 60_000 });
  // The page answers: the arrow keys step the timeline while frames are being tracked.
  const frameNow = () => callHook(page, 'timeline', (t: { frame(): number }) => t.frame());
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  const before = await frameNow();
  await page.keyboard.press('ArrowRight');
  await expect.poll(frameNow).toBe(before + 1);
  expect((await tracking(page)).phase).toBe('tracking');
  await page.getByTestId('video-track-cancel').click();
  await expect.poll(async () => (await tracking(page)).phase, { timeout: 30_000 }).toBe('cancelled');
  await expect(page.getByTestId('video-track-message')).toContainText(/tracking cancelled after \d+ frames; nothing was opened/);
  expect((await tracking(page)).take?.source).toBe('openface-test.csv');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await expect(page.locator('iframe.tracker-frame')).toHaveCount(0);
  await expect(page.getByTestId('video-track')).toBeEnabled();
  expect(errors).toEqual([]);
});
