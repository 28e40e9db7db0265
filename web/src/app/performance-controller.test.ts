import { afterEach, describe, expect, it, vi } from 'vitest';
import { readArrayBuffer } from '../node/read-array-buffer';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { PerformanceController, type DemoPerformance } from './performance-controller';

const PUBLIC_RIGS = new URL('../../../public/rigs/', import.meta.url);
const demo = (id: string, file: string): DemoPerformance => ({ id, name: id, file, credit: '' });

describe('PerformanceController', () => {
  afterEach(() => vi.unstubAllGlobals());

  it('lets the newest choice win when an earlier load finishes after it', async () => {
    // The start-up take answers slowly; the user's later choice answers at once.
    const bytes = (file: string) => readArrayBuffer(new URL(file, PUBLIC_RIGS).pathname);
    vi.stubGlobal('fetch', async (url: string) => {
      const file = url.replace('rigs/', '');
      if (file === 'openface-test.csv') await new Promise((r) => setTimeout(r, 200));
      return { ok: true, status: 200, arrayBuffer: async () => bytes(file) };
    });
    const controller = new PerformanceController();
    const first = controller.loadDemoPerformance(demo('openface-test', 'openface-test.csv'));
    const second = controller.loadDemoPerformance(demo('facecap-track-97', 'facecap-track-97.csv'));
    await Promise.all([first, second]);
    const shown = currentPerformance(performanceStore.getState());
    expect(shown?.source).toBe('facecap-track-97.csv');
    expect(shown?.pointNames).toHaveLength(97);
    expect(controller.demo?.id).toBe('facecap-track-97');
  });

  it('drops a load still in flight once a performance was set another way', async () => {
    vi.stubGlobal('fetch', async () => {
      await new Promise((r) => setTimeout(r, 100));
      return { ok: true, status: 200, arrayBuffer: async () => readArrayBuffer(new URL('openface-test.csv', PUBLIC_RIGS).pathname) };
    });
    const controller = new PerformanceController();
    performanceStore.getState().setStatus({ state: 'none' });
    const pending = controller.loadDemoPerformance(demo('openface-test', 'openface-test.csv'));
    controller.supersedePendingLoads();
    await pending;
    expect(performanceStore.getState().status.state).toBe('loading'); // the superseding owner sets it; the stale load did not
  });
});
