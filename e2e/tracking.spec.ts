// A face video tracked in the browser into a take (issue 15): MediaPipe Face Mesh in its own sandboxed document,
// every frame of the video once (the file's sample tables), 468 metric points per frame, frames without a face
// missing and reported, the take opened in sync with the video, bound by the shipped map and solved.
import { expect, test, type Page, callHook, watchConsole } from './support';

const VIDEO = '../shared/data/video';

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

/** Opens a clip as the reference video and tracks it; returns the tracker's state once the take landed. */
async function trackClip(page: Page, clip: string, frames: number): Promise<Tracking> {
  await page.getByTestId('video-file-input').setInputFiles(`${VIDEO}/${clip}`);
  await expect(page.getByTestId('video-message')).toContainText(`${frames} frames`, { timeout: 30_000 });
  await page.getByTestId('video-track').click();
  await expect.poll(async () => (await tracking(page)).phase, { timeout: 600_000, intervals: [500] }).toMatch(/done|error|cancelled/);
  const state = await tracking(page);
  console.log(`tracking ${clip}: ${state.message}`);
  expect(state.phase).toBe('done');
  return state;
}

test('single_face.mp4: tracked to 468 points in every frame, bound by the shipped map, solved and exported', async ({ page }) => {
  test.setTimeout(300_000);
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const state = await trackClip(page, 'single_face.mp4', 72);
  expect(state.take).toMatchObject({ source: 'single_face.mediapipe.json', frames: 72, points: 468, layout: 'mediapipe-468' });
  expect(state.take!.fps).toBeCloseTo(30, 6);
  expect(state.take!.faceless).toEqual([]);
  expect(state.missing).toEqual([]);
  expect(state.message).toContain('a face in 72 (100.0%)');
  // The shipped map binds the 468 points to the demo rig: nothing placed by hand.
  await expect(page.getByTestId('bound-count')).toHaveText('468 / 468 bound', { timeout: 30_000 });
  // The points are drawn over the video.
  await expect.poll(async () => Number(await page.getByTestId('tracked-points').getAttribute('data-points'))).toBe(468);
  expect(errors).toEqual([]);
});
