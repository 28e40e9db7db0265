// Live mode for real (issue 29 items 1-3), in the 'live-camera' project (playwright.config.ts): Chromium's fake camera
// plays a stretch of the Pexels clip made into a .y4m by ffmpeg (e2e/live-camera.setup.ts). Face Mesh tracks each
// camera frame in the tracker document, the worker solves each as it arrives, and the rig moves; a recording opens
// as a take with its video, frame for frame, and its offline solve is what the live solve followed; a reload
// mid-recording keeps it; a refused camera is said, with the way back.
import { spawnSync } from 'node:child_process';
import { mkdirSync, writeFileSync } from 'node:fs';
import { expect, test, type Page, callHook, watchConsole } from './support';
import { LIVE_CLIP } from './live-camera-file';
import { correlation } from '../web/src/tracking/truth-score';

interface LiveHook {
  phase: string;
  message: string | null;
  identity: string | null;
  tracker: string;
  camera: { verticalFovDegrees: number; from: string; frames: number } | null;
  figures: { trackFps: number; latencyMs: number; latencyMedianMs: number; trackMs: number; solveMs: number; framesTracked: number; framesSolved: number; framesWithoutFace: number; filtered: boolean };
  recording: { state: string; frames: number; seconds: number };
  interrupted: { name: string; frames: number }[];
  frames: { index: number; recorded: number; captureTime: number; drawnAt: number | null; filtered: boolean; identityUpdates: number; sliders: Record<string, number> }[];
  viewerPoints: { framesDrawn: number; noseTip: [number, number, number] | null; takePointsShown: boolean };
}
const SLIDERS = ['jawOpen', 'eyeBlink_L', 'eyeBlink_R'];
const live = (page: Page) => callHook(page, null, (g: { live(s: string[]): LiveHook }, s: string[]) => g.live(s), SLIDERS);

/** Waits for the recording to open as a take, answering yes if the app asks before replacing the take on screen. */
async function takeOpened(page: Page): Promise<void> {
  await expect.poll(async () => {
    const confirm = page.getByTestId('confirm-yes');
    if (await confirm.isVisible().catch(() => false)) await confirm.click();
    return (await live(page)).message ?? '';
  }, { timeout: 60_000, intervals: [250] }).toContain('opened as a take with its video, frame for frame');
}

async function startLive(page: Page): Promise<void> {
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 60_000 });
  await expect(page.getByTestId('live-toggle')).toBeEnabled();
  await page.getByTestId('live-toggle').click();
  await expect(page.getByTestId('live-panel')).toHaveAttribute('data-phase', 'live', { timeout: 120_000 });
}

test.describe('with the camera allowed', () => {
  test.use({ permissions: ['camera'] });

  test('live mode tracks and solves the fake camera; a recording opens as a take in sync with its video, solved offline', async ({ page }) => {
    test.setTimeout(420_000);
    const errors = watchConsole(page);
    await startLive(page);
    await expect.poll(async () => (await live(page)).figures.framesSolved, { timeout: 60_000 }).toBeGreaterThan(5);
    // The points over the camera picture, the rig moved by the solve.
    await expect.poll(async () => Number(await page.getByTestId('live-points').getAttribute('data-points')), { timeout: 30_000 }).toBeGreaterThan(400);
    // And in the viewer, in the take's place: the live frames' points, moving from frame to frame.
    const before = (await live(page)).viewerPoints;
    expect(before.takePointsShown).toBe(false);
    expect(before.noseTip).not.toBeNull();
    await expect.poll(async () => (await live(page)).viewerPoints.framesDrawn, { timeout: 60_000 }).toBeGreaterThan(before.framesDrawn + 2);
    const after = (await live(page)).viewerPoints;
    expect(Math.hypot(...after.noseTip!.map((v, a) => v - before.noseTip![a]))).toBeGreaterThan(0);
    mkdirSync('test-results/screenshots', { recursive: true });
    await page.screenshot({ path: 'test-results/screenshots/live.png' });

    // The stream's temporal model fitted on its own frames (the directional filter, core/temporal.h T11: from its
    // 30th frame) before recording: until then each frame is anchored in the capture's global metric, which at this
    // machine's 1-5 frames/s lags the jaw. Replayed in Node (a run's capture and recorded frames, the clip's frames
    // streamed before R), jawOpen r against the offline solve rises with the frames streamed first: 0.87 after 10,
    // 0.96 after 25, 0.98-0.99 after 30 or more (docs/tracking.md "Live"). How many came before R was the machine's
    // load (0.76-0.97 over five clean-clone runs); a state, not a time, fixes it.
    await expect.poll(async () => (await live(page)).figures.filtered, { timeout: 240_000, intervals: [500] }).toBe(true);
    // R records one loop of the clip, R stops: the take and its video open.
    await page.locator('body').click({ position: { x: 5, y: 5 } });
    await page.keyboard.press('r');
    await expect.poll(async () => (await live(page)).recording.state, { timeout: 10_000 }).toBe('recording');
    // One loop of the clip at least, and 40 frames whatever this machine's
    // tracking rate: the comparison below is frame by frame on the frames recorded, so the rate does not matter.
    await expect.poll(async () => {
      const r = (await live(page)).recording;
      return r.seconds > LIVE_CLIP.seconds && r.frames >= 40;
    }, { timeout: 240_000, intervals: [500] }).toBe(true);
    await page.keyboard.press('r');
    await takeOpened(page);
    const state = await live(page);
    const figures = state.figures;
    console.log(
      `live on the fake camera (software WebGL): tracking ${figures.trackFps.toFixed(1)} frames/s (${figures.trackMs.toFixed(0)} ms a frame), ` +
        `latency camera → rig drawn median ${figures.latencyMedianMs.toFixed(0)} ms, solve ${figures.solveMs.toFixed(2)} ms a frame, ${figures.framesSolved} solved, ${figures.framesWithoutFace} without a face`,
    );
    expect(figures.latencyMedianMs).toBeGreaterThan(0);
    const tracked = await callHook(page, null, (g: { tracking(): { take: { frames: number; points: number; camera: object | null; source: string } | null } }) => g.tracking());
    expect(tracked.take).toMatchObject({ points: 468 });
    // Live mode tracks as a video is tracked (the refined landmarks, DEFAULT_TRACKER_MODE) through a camera estimated
    // on its first capture, and the recording is a refined take through that camera (the same points).
    // The rolling identity's re-estimates ran on the worker's live helper, off the frame path.
    const updates = Math.max(0, ...state.frames.map((f) => f.identityUpdates));
    console.log(
      `live tracker ${state.tracker}, the live camera ${JSON.stringify(state.camera)}; the recording: ${state.message}; ` +
        `${updates} re-estimates of the identity applied`,
    );
    expect(state.tracker).toBe('refined');
    expect(state.camera?.verticalFovDegrees).toBeGreaterThan(0);
    expect(state.message).toContain(`refined landmarks through live mode's ${state.camera?.verticalFovDegrees}° camera`);
    expect(updates).toBeGreaterThan(0);
    const frames = tracked.take!.frames;
    expect(frames).toBeGreaterThan(20);

    // The video, read by ffmpeg's own parser: as many frames as the take, at the frame times the app locked it by.
    const video = (await callHook(page, null, (g: { referenceVideo(): { name: string; frameTimes: number[] | null; fps: number; offsetFrames: number; base64: string } | null }) => g.referenceVideo()))!;
    expect(video.name).toMatch(/^live-.*\.webm$/);
    expect(video.frameTimes).toHaveLength(frames);
    expect(video.offsetFrames).toBe(0);
    mkdirSync('test-results/live', { recursive: true });
    writeFileSync(`test-results/live/${video.name}`, Buffer.from(video.base64, 'base64'));
    const probe = spawnSync('ffprobe', ['-v', 'error', '-select_streams', 'v:0', '-show_entries', 'frame=pts_time', '-of', 'csv=p=0', `test-results/live/${video.name}`], { encoding: 'utf8' });
    expect(probe.status, probe.stderr).toBe(0);
    const ffTimes = probe.stdout.trim().split('\n').map(Number);
    expect(ffTimes).toHaveLength(frames);
    ffTimes.forEach((t, i) => expect(Math.abs(t - ffTimes[0] - video.frameTimes![i])).toBeLessThan(0.0015));

    // Capture neutral: the next second's frames become the identity the live solve uses. (Not before the recording:
    // the clip has no second of neutral face to hold: she speaks throughout.)
    expect(state.identity).toBe('stream');
    await page.getByTestId('live-capture-neutral').click();
    await expect.poll(async () => (await live(page)).identity, { timeout: 120_000 }).toBe('neutral');
    // Back to the workspace: the recorded take with its video beside the rig.
    await page.getByTestId('live-toggle').click();
    await expect(page.getByTestId('live-stage')).toHaveCount(0);
    expect((await live(page)).viewerPoints).toMatchObject({ framesDrawn: 0, noseTip: null, takePointsShown: true });
    await expect(page.getByTestId('reference-video')).toBeVisible();
    // In sync: take frame f shows the video's frame f.
    // (The recording's very last frame is left out: Chromium, seeking a MediaRecorder WebM past its last frame's
    // start, sometimes presents nothing; see docs/tracking.md "Live".)
    for (const frame of [0, Math.floor(frames / 2), frames - 2]) {
      await callHook(page, 'timeline', (t: { seek(f: number): void }, f: number) => t.seek(f), frame);
      let last: unknown = null;
      await expect
        .poll(async () => {
          const v = await callHook(page, null, (g: { video(): { presented: { takeFrame: number; mediaTime: number | null } | null; seeking: boolean } | null }) => g.video());
          last = v;
          return v && !v.seeking && v.presented?.takeFrame === frame && v.presented.mediaTime !== null ? Math.abs(v.presented.mediaTime - video.frameTimes![frame]) < 0.002 : null;
        }, { timeout: 20_000 })
        .toBe(true)
        .catch((error: Error) => {
          throw new Error(`take frame ${frame} (video frame time ${video.frameTimes![frame]}): the video shows ${JSON.stringify(last)}; ${error.message}`);
        });
    }

    // The full offline solve of the recording, against what the live solve showed on the same frames.
    await page.getByTestId('solve-start').click();
    await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 300_000 });
    const names = await callHook(page, 'timeline', (t: { sliderNames(): string[] }) => t.sliderNames());
    const values = await callHook(page, 'timeline', (t: { curvesSnapshot(): number[] }) => t.curvesSnapshot());
    const n = names.length;
    const liveFrames = state.frames.filter((f) => f.recorded >= 0 && f.recorded < frames);
    expect(liveFrames.length).toBeGreaterThan(frames * 0.8);
    expect(liveFrames.every((f) => f.filtered), 'every recorded frame solved with the stream\'s own model').toBe(true);
    const report: Record<string, { r: number; liveMean: number; offlineMean: number; offlineStd: number }> = {};
    for (const slider of SLIDERS) {
      const j = names.indexOf(slider);
      const a = liveFrames.map((f) => f.sliders[slider]);
      const b = liveFrames.map((f) => values[f.recorded * n + j]);
      const mean = b.reduce((s, v) => s + v, 0) / b.length;
      report[slider] = { r: correlation(a, b), liveMean: a.reduce((s, v) => s + v, 0) / a.length, offlineMean: mean, offlineStd: Math.sqrt(b.reduce((s, v) => s + (v - mean) ** 2, 0) / b.length) };
    }
    console.log(`live against the offline solve of the recording (${liveFrames.length} frames): ${JSON.stringify(report)}`);
    writeFileSync('test-results/live/figures.json', JSON.stringify({ figures, frames, liveFrames: liveFrames.length, report }, null, 1));
    // The run's points and live curves, to replay it in Node.
    const points = await callHook(page, null, (g: { livePoints(): unknown }) => g.livePoints());
    writeFileSync('test-results/live/run.json', JSON.stringify({ points, names, offline: values, live: liveFrames.map((f) => ({ recorded: f.recorded, sliders: f.sliders })) }));
    // The clip moves the jaw (she speaks) and the lids (she blinks): the live rig follows them as the offline solve
    // of the same frames does. Measured (2026-12-24, docs/tracking.md "Live"), with the refined landmarks through
    // live mode's camera (the take through the same): jawOpen r 0.89, eyeBlink_L 0.96, eyeBlink_R 0.97 (live jawOpen
    // mean 0.042 against 0.030 offline); with the take re-estimating its camera (45° against live's 63°) jawOpen fell
    // to 0.75; with the face geometry before, two runs gave 0.99 / 0.98, 0.95 / 0.97, 0.95 / 0.98. The jaw barely
    // moves over this stretch (its offline std 0.022), so its r is the weakest; a wrong live solve gives -0.57-0.51
    // (Face Mesh's points bound by the OpenFace map).
    for (const slider of SLIDERS) expect(report[slider].r, `${slider} live against offline`).toBeGreaterThan(0.8);
    await page.screenshot({ path: 'test-results/screenshots/live-recorded.png' });
    expect(errors).toEqual([]);
  });

  test('a reload mid-recording keeps what was recorded: it opens as a take on the next load', async ({ page }) => {
    test.setTimeout(300_000);
    await startLive(page);
    await page.getByTestId('live-record').click();
    // Past two of the video's one-second chunks and a few frames' points in IndexedDB.
    // (Frames as well as seconds: the points go to IndexedDB every 5 frames, and on a loaded machine 3 s may hold
    // two frames.)
    await expect.poll(async () => {
      const r = (await live(page)).recording;
      return r.seconds > 3 && r.frames >= 11;
    }, { timeout: 120_000, intervals: [500] }).toBe(true);
    const before = (await live(page)).recording.frames;
    await page.reload();
    await expect(page.getByTestId('live-interrupted')).toBeVisible({ timeout: 60_000 });
    const kept = (await live(page)).interrupted;
    expect(kept).toHaveLength(1);
    expect(kept[0].frames).toBeGreaterThan(4);
    expect(kept[0].frames).toBeLessThanOrEqual(before + 5);
    await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 60_000 });
    await page.getByTestId('live-restore').click();
    await takeOpened(page);
    const take = await callHook(page, null, (g: { tracking(): { take: { frames: number; faceless: number[] } | null } }) => g.tracking());
    const video = (await callHook(page, null, (g: { referenceVideo(): { frameTimes: number[] | null } | null }) => g.referenceVideo()))!;
    console.log(`a reload after ${before} recorded frames: ${kept[0].frames} frames' points kept, the take ${take.take?.frames} frames (${take.take?.faceless.length} without points)`);
    expect(take.take!.frames).toBe(video.frameTimes!.length);
    expect(take.take!.frames).toBeGreaterThan(2);
    await expect(page.getByTestId('live-interrupted')).toHaveCount(0);
  });
});

test('a refused camera permission is said, with the way back to the workspace', async ({ browser }) => {
  const context = await browser.newContext(); // no camera permission granted: the browser refuses it
  const page = await context.newPage();
  try {
    await page.goto('/');
    await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 60_000 });
    await page.getByTestId('live-toggle').click();
    await expect(page.getByTestId('live-message')).toContainText('Camera permission was refused', { timeout: 30_000 });
    await expect(page.getByTestId('live-message')).toContainText('Your take, curves and keys are as they were');
    await page.screenshot({ path: 'test-results/screenshots/live-refused.png' });
    await page.getByTestId('live-back').click();
    await expect(page.getByTestId('live-panel')).toHaveCount(0);
    await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
    await expect(page.getByTestId('live-toggle')).toHaveText('Live camera');
  } finally {
    await context.close();
  }
});
