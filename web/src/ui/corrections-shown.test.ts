import { afterEach, describe, expect, it, vi } from 'vitest';
import { correctionsStore } from '../store/corrections-store';
import { HOLD_MS, shownCorrections } from './corrections-shown';
import { identityOf } from './use-store-identity';

const flush = () => new Promise<void>((resolve) => queueMicrotask(resolve));

describe('shownCorrections', () => {
  afterEach(() => {
    vi.useRealTimers();
    correctionsStore.getState().reset();
    correctionsStore.getState().setBlendPending(false);
  });

  it('shows a key edit with its re-blend: held while the blend is pending, shown when it lands', async () => {
    let renders = 0;
    const stop = shownCorrections.subscribe(() => renders++);
    correctionsStore.getState().setKey(10, [0.5]);
    correctionsStore.getState().setBlendPending(true);  // what the edit's sync does, in the edit's own task
    await flush();
    expect(shownCorrections.getState().keys).toHaveLength(0);
    expect(renders).toBe(0);
    correctionsStore.getState().setBlendPending(false);  // the reply's task
    await flush();
    expect(shownCorrections.getState().keys.map((k) => k.frame)).toEqual([10]);
    expect(renders).toBe(1);
    stop();
  });

  it('shows an edit whose re-blend does not come within HOLD_MS anyway, and any other change at once', async () => {
    vi.useFakeTimers();
    correctionsStore.getState().setKey(20, [0.25]);
    correctionsStore.getState().setBlendPending(true);
    await flush();
    expect(shownCorrections.getState().keys).toHaveLength(0);
    vi.advanceTimersByTime(HOLD_MS + 1);
    expect(shownCorrections.getState().keys.map((k) => k.frame)).toEqual([20]);
    correctionsStore.getState().setBlendPending(false);
    correctionsStore.getState().setRedrawMs(12);
    await flush();
    expect(shownCorrections.getState().lastRedrawMs).toBe(12);
  });
});

describe('identityOf', () => {
  it('numbers an object by identity (0 for none), without keeping it', () => {
    const a = new Float64Array(4), b = new Float64Array(4);
    expect(identityOf(a)).toBe(identityOf(a));
    expect(identityOf(a)).not.toBe(identityOf(b));
    expect(identityOf(null)).toBe(0);
  });
});
