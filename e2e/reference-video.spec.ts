// The actor's reference video beside the take: opened from a file, its rate measured, shown beside the rig or over
// it, and on the take's frame exactly — paused, each frame the timeline shows is the video frame that covers it (the
// picture the browser presented, read with requestVideoFrameCallback); playing, both run; an offset moves it; a
// reload brings it back from the autosave; a file the browser cannot play is refused by name, the video kept.
import { readFileSync } from 'node:fs';
import { expect, test, type Page, callHook, watchConsole } from './support';

const CLIP = '../shared/data/video/WolfgangLanger_Pexels.mp4';

interface VideoState {
  presented: { takeFrame: number; mediaTime: number | null } | null;
  outside: boolean;
  currentTime: number;
  paused: boolean;
  seeking: boolean;
}
const videoState = (page: Page) => callHook(page, null, (g: { video(): VideoState | null }) => g.video());
const seek = (page: Page, frame: number) => callHook(page, 'timeline', (t: { seek(f: number): void }, f: number) => t.seek(f), frame);

/** Waits until the video presented the picture for take frame `frame`, and returns its video frame index. */
async function presentedFrame(page: Page, frame: number, fps: number): Promise<number> {
  await expect.poll(async () => {
    const s = await videoState(page);
    return s && !s.seeking && s.presented?.takeFrame === frame && s.presented.mediaTime !== null;
  }, { timeout: 20_000 }).toBe(true);
  const s = (await videoState(page))!;
  // mediaTime is the start (presentation time) of the frame shown: k / fps, to rounding.
  return Math.round(s.presented!.mediaTime! * fps);
}

test('the reference video follows the take frame by frame, with an offset, split or overlay, and survives a reload', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await page.getByTestId('video-file-input').setInputFiles(CLIP);
  await expect(page.getByTestId('video-message')).toContainText('WolfgangLanger_Pexels.mp4: 640×360, 19.69 s', { timeout: 30_000 });
  // The rate and the frames come from the file's sample tables (24000/1001 fps, 472 frames).
  await expect(page.getByTestId('video-message')).toContainText('23.976 fps, 472 frames');
  const fps = Number(await page.getByTestId('video-fps').inputValue());
  expect(fps).toBeCloseTo(24000 / 1001, 6);
  await expect(page.getByTestId('stage')).toHaveClass(/stage-split/);
  // Beside the video the head is still a good size at 1280x800 (issue 31 item 12: it was about 130 px wide).
  const faceWidth = async () => (await callHook(page, null, (h: { faceRect(): { width: number } | null }) => h.faceRect()))!.width;
  await expect(async () => {
    const a = await faceWidth();
    await page.waitForFunction(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true)))));
    expect(Math.abs(a - (await faceWidth()))).toBeLessThan(0.5);
  }).toPass({ timeout: 30_000 });
  console.log(`the head beside the video: ${(await faceWidth()).toFixed(0)} px wide`);
  expect(await faceWidth()).toBeGreaterThan(170);
  await page.screenshot({ path: 'test-results/screenshots/video-beside.png' });

  // Paused: each take frame shows the video frame that covers it (the take is 30 fps, offset 0).
  const expected = (frame: number, offset: number) => Math.floor(((frame - offset) / 30) * fps + 1e-9);
  for (const frame of [50, 51, 0, 99]) {
    await seek(page, frame);
    expect(await presentedFrame(page, frame, fps)).toBe(expected(frame, 0));
  }
  // Stepping with the arrow keys.
  await seek(page, 20);
  await presentedFrame(page, 20, fps);
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('ArrowRight');
  expect(await presentedFrame(page, 21, fps)).toBe(expected(21, 0));

  // An offset: the video's first frame at take frame 10; before it, no picture.
  await page.getByTestId('video-offset').fill('10');
  await seek(page, 60);
  expect(await presentedFrame(page, 60, fps)).toBe(expected(60, 10));
  await seek(page, 5);
  await expect.poll(async () => (await videoState(page))?.outside).toBe(true);
  await expect(page.getByTestId('video-stage')).toContainText('no video at this frame');

  // Playing runs the video; pausing puts it on the timeline's frame.
  await seek(page, 10);
  await page.locator('body').click({ position: { x: 5, y: 5 } }); // out of the offset field: Space is the transport's
  await page.keyboard.press(' ');
  await expect.poll(async () => (await videoState(page))?.paused).toBe(false);
  await page.keyboard.press(' ');
  const stopped = await callHook(page, 'timeline', (t: { frame(): number }) => t.frame());
  expect(await presentedFrame(page, stopped, fps)).toBe(expected(stopped, 10));
  await page.screenshot({ path: 'test-results/screenshots/video-split.png' });

  await page.getByTestId('video-layout').selectOption('overlay');
  await expect(page.getByTestId('stage')).toHaveClass(/stage-overlay/);
  await page.screenshot({ path: 'test-results/screenshots/video-overlay.png' });

  // A reload brings the video back from the autosave, with its offset and layout.
  await callHook(page, null, (g: { flushVideoAutosave(): Promise<void> }) => g.flushVideoAutosave());
  await page.reload();
  await expect(page.getByTestId('video-message')).toContainText('WolfgangLanger_Pexels.mp4', { timeout: 30_000 });
  await expect(page.getByTestId('video-offset')).toHaveValue('10');
  await expect(page.getByTestId('video-layout')).toHaveValue('overlay');

  // The project file names the video by content, with its offset; opened where the video is not open, it says so,
  // and the video opened then takes the project's offset and rate.
  const download = page.waitForEvent('download');
  await page.getByTestId('project-save').click();
  const text = await (await (await download).createReadStream()).toArray().then((chunks) => Buffer.concat(chunks).toString('utf8'));
  const saved = JSON.parse(text);
  expect(saved.video).toMatchObject({ name: 'WolfgangLanger_Pexels.mp4', offsetFrames: 10, fps, layout: 'overlay' });
  expect(saved.video.sha256).toMatch(/^[0-9a-f]{64}$/);
  await page.getByTestId('video-close').click();
  await page.getByTestId('project-file-input').setInputFiles({ name: 'with-video.glissoir.json', mimeType: 'application/json', buffer: Buffer.from(text) });
  await expect(page.getByTestId('project-message')).toContainText("the project's reference video WolfgangLanger_Pexels.mp4 is not open");
  await page.getByTestId('video-file-input').setInputFiles(CLIP);
  await expect(page.getByTestId('video-message')).toContainText('offset and rate from the project', { timeout: 30_000 });
  await expect(page.getByTestId('video-offset')).toHaveValue('10');

  // Not a video the browser can play: refused by name, the open one kept.
  const bytes = readFileSync(CLIP).subarray(0, 4000);
  await page.getByTestId('video-file-input').setInputFiles({ name: 'cut.mp4', mimeType: 'video/mp4', buffer: Buffer.from(bytes) });
  await expect(page.getByTestId('video-message')).toContainText('cut.mp4:', { timeout: 30_000 });
  await expect(page.getByTestId('video-message')).toContainText('kept WolfgangLanger_Pexels.mp4');
  expect(errors).toEqual([]);
});
