// The reference video beyond the browser's storage quota: the autosave's write fails as IndexedDB fails then
// (a QuotaExceededError), and the video stays open with a message that names it, its size, what the site may store
// and what the project file keeps. (Chromium's DevTools quota override has no effect on these machines, so the
// browser test cannot reach this path; the storage is replaced here, the rest is the app's own code.)
import { afterEach, describe, expect, it, vi } from 'vitest';

vi.mock('../project/autosave-db', () => ({
  readVideoRecord: async () => null,
  writeSession: async () => {
    throw Object.assign(new Error('autosave: The quota has been exceeded.'), { name: 'QuotaExceededError' });
  },
}));

describe('the reference video and the storage quota', () => {
  afterEach(() => vi.unstubAllGlobals());

  it('keeps the video open and says it will not come back after a reload, with the quota in numbers', async () => {
    vi.stubGlobal('navigator', { storage: { estimate: async () => ({ quota: 1_000_000, usage: 310_000 }) } });
    const { videoStore } = await import('../store/video-store');
    const { flushVideoAutosave } = await import('./video-autosave');
    const bytes = new ArrayBuffer(1_632_292);
    videoStore.getState().setVideo({ name: 'WolfgangLanger_Pexels.mp4', sha256: 'c'.repeat(64), type: 'video/mp4', bytes, url: 'blob:x', duration: 19.69, width: 640, height: 360, frameTable: null }, 23.976);
    await flushVideoAutosave();
    expect(videoStore.getState().video?.bytes).toBe(bytes);
    expect(videoStore.getState().message).toEqual({
      kind: 'error',
      text: "WolfgangLanger_Pexels.mp4 (1.6 MB) stays open, but the browser's storage would not keep it for a reload: its storage is full (1.0 MB allowed for this site, 0.3 MB used); the project file keeps its name and sync",
    });
  });
});
