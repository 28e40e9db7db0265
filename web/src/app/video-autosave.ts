// The reference video in the autosave: its bytes and its sync are written (a moment after they change) to their own
// record, so a reload brings the video back like a user's rig; a video too large for the browser's storage stays open
// and says it will not come back. Restored once at start-up.
import { readVideoRecord, writeSession } from '../project/autosave-db';
import { videoStore, type VideoState } from '../store/video-store';
import { openVideoBytes } from './video-controller';

const DELAY_MS = 400;
let timer: ReturnType<typeof setTimeout> | null = null;
let written: { bytes: ArrayBuffer | null; sync: string } = { bytes: null, sync: '' };
let started = false;

const syncOf = (s: VideoState) => JSON.stringify([s.fps, s.offsetFrames, s.layout, s.opacity]);

async function write(): Promise<void> {
  const s = videoStore.getState();
  const sync = syncOf(s);
  const bytes = s.video?.bytes ?? null;
  if (bytes === written.bytes && sync === written.sync) return;
  try {
    await writeSession({ video: s.video ? { name: s.video.name, sha256: s.video.sha256, type: s.video.type, bytes: s.video.bytes, fps: s.fps, offsetFrames: s.offsetFrames, layout: s.layout, opacity: s.opacity } : null });
    written = { bytes, sync };
  } catch (error) {
    const mb = ((bytes?.byteLength ?? 0) / 1e6).toFixed(1);
    const e = error as Error & { name?: string };
    const why = e.name === 'QuotaExceededError' || /quota/i.test(e.message) ? await quotaText() : e.message;
    videoStore.getState().setMessage({ kind: 'error', text: `${s.video?.name ?? 'the video'} (${mb} MB) stays open, but the browser's storage would not keep it for a reload: ${why}` });
  }
}

/** "storage is full (1.0 MB allowed for this site, 0.3 MB used)", as far as the browser says. */
async function quotaText(): Promise<string> {
  try {
    const { quota, usage } = await navigator.storage.estimate();
    if (quota !== undefined && usage !== undefined) return `its storage is full (${(quota / 1e6).toFixed(1)} MB allowed for this site, ${(usage / 1e6).toFixed(1)} MB used); the project file keeps its name and sync`;
  } catch {
    // no estimate: the plain message below
  }
  return "its storage is full; the project file keeps the video's name and sync";
}

/** Restores the stored video (if any), then writes every change. */
export async function startVideoAutosave(): Promise<void> {
  if (started) return;
  started = true;
  try {
    const stored = await readVideoRecord();
    if (stored && !videoStore.getState().video) {
      await openVideoBytes(stored.bytes, stored.name, stored.type, { fps: stored.fps, offsetFrames: stored.offsetFrames });
      videoStore.getState().setSync({ layout: stored.layout, opacity: stored.opacity });
      written = { bytes: videoStore.getState().video?.bytes ?? null, sync: syncOf(videoStore.getState()) };
    }
  } catch (error) {
    videoStore.getState().setMessage({ kind: 'error', text: `could not restore the reference video: ${(error as Error).message}` });
  }
  videoStore.subscribe(() => {
    if (timer) clearTimeout(timer);
    timer = setTimeout(() => {
      timer = null;
      void write();
    }, DELAY_MS);
  });
}

/** Resolves when what is on screen is stored (tests). */
export async function flushVideoAutosave(): Promise<void> {
  if (timer) clearTimeout(timer);
  timer = null;
  await write();
}
