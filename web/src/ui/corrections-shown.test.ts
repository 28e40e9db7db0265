import { afterEach, describe, expect, it, vi } from 'vitest';
import { correctionsStore } from '../store/corrections-store';
import { historyStore } from '../project/edit-history';
import { slidersStore } from '../store/sliders-store';
import { timelineStore } from '../store/timeline-store';
import { HOLD_MS, shownCorrections, shownHistory, shownSliders, shownTimeline } from './corrections-shown';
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
  it('holds the rest of what a key changes on screen with it: the unkeyed cue, the undo label, the curves shown', async () => {
    slidersStore.getState().setUnkeyed([3]);
    await flush();
    expect(shownSliders.getState().unkeyed).toEqual([3]);
    const heard: string[] = [];
    const stops = [shownSliders.subscribe(() => heard.push('sliders')), shownHistory.subscribe(() => heard.push('history')), shownTimeline.subscribe(() => heard.push('timeline'))];
    // K: the key, its sync (blend pending), the pose taken, the history entry, the keyed curve brought into view.
    correctionsStore.getState().setKey(30, [0.5]);
    correctionsStore.getState().setBlendPending(true);
    slidersStore.getState().setUnkeyed([]);
    historyStore.setState({ past: [{ label: 'set key at frame 30', before: null as never, after: null as never, at: 0 }], future: [] });
    timelineStore.getState().setSelected(['jawOpen']);
    await flush();
    expect(shownSliders.getState().unkeyed).toEqual([3]);
    expect(shownHistory.getState().past).toHaveLength(0);
    expect(shownTimeline.getState().selected).not.toEqual(['jawOpen']);
    expect(heard).toEqual([]);
    // The reply: all shown together, the live stores unchanged meanwhile.
    correctionsStore.getState().setBlendPending(false);
    await flush();
    expect(shownSliders.getState().unkeyed).toEqual([]);
    expect(shownHistory.getState().past.map((e) => e.label)).toEqual(['set key at frame 30']);
    expect(shownTimeline.getState().selected).toEqual(['jawOpen']);
    expect(heard.sort()).toEqual(['history', 'sliders', 'timeline']);
    // With no re-blend pending, a change shows at once (a slider posed, an unrelated edit).
    slidersStore.getState().setUnkeyed([5]);
    await flush();
    expect(shownSliders.getState().unkeyed).toEqual([5]);
    stops.forEach((stop) => stop());
    historyStore.setState({ past: [], future: [] });
    slidersStore.getState().setUnkeyed([]);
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
