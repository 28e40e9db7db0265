import { beforeEach, describe, expect, it } from 'vitest';
import { correctionsStore, undoLabel } from './corrections-store';
import { DEFAULT_CORRECTION_MODE } from '../solver/glissoir-api';

describe('corrections store', () => {
  beforeEach(() => correctionsStore.getState().reset());

  it('keeps keys sorted by frame, one per frame', () => {
    const s = correctionsStore.getState();
    s.setKey(40, [0.5, 0]);
    s.setKey(10, [0.1, 0]);
    s.setKey(40, [0.7, 0]);
    const keys = correctionsStore.getState().keys;
    expect(keys.map((k) => k.frame)).toEqual([10, 40]);
    expect(keys[1].values[0]).toBe(0.7);
  });

  it('undoes and redoes every named edit', () => {
    const s = correctionsStore.getState();
    s.setKey(5, [1]);
    s.moveKey(5, 9);
    s.setSettings({ widthFrames: 20 });
    s.removeKey(9);
    expect(undoLabel(correctionsStore.getState())).toBe('delete key at frame 9');
    s.undo();
    expect(correctionsStore.getState().keys.map((k) => k.frame)).toEqual([9]);
    s.undo();
    expect(correctionsStore.getState().settings.widthFrames).toBe(10);
    s.undo();
    expect(correctionsStore.getState().keys.map((k) => k.frame)).toEqual([5]);
    s.redo();
    expect(correctionsStore.getState().keys.map((k) => k.frame)).toEqual([9]);
    s.setKey(1, [0]); // a new edit drops the redo branch
    expect(correctionsStore.getState().future).toEqual([]);
  });

  it('refuses settings out of range, naming them', () => {
    const s = correctionsStore.getState();
    expect(() => s.setSettings({ threshold: 0 })).toThrow(/threshold must be in \(0, 1\]/);
    expect(() => s.setSettings({ widthFrames: -1 })).toThrow(/mask width/);
    expect(() => s.setSettings({ mode: 'replace' as never })).toThrow(/mode must be blend or offset, got replace/);
    expect(correctionsStore.getState().settings.mode).toBe(DEFAULT_CORRECTION_MODE);
    s.setSettings({ mode: 'blend' });
    expect(correctionsStore.getState().settings.mode).toBe('blend');
    s.undo();
    expect(correctionsStore.getState().settings.mode).toBe(DEFAULT_CORRECTION_MODE);
    expect(() => s.setKey(-1, [0])).toThrow(/frame must be/);
  });

  it('loads a file\'s keys and settings in one change, never an empty key set in between, history dropped', () => {
    const s = correctionsStore.getState();
    s.setKey(7, [0.2, 0]);
    const seen: number[][] = [];
    const stop = correctionsStore.subscribe((state) => seen.push(state.keys.map((k) => k.frame)));
    s.load(
      [
        { frame: 40, values: Float64Array.of(0.9, 0) },
        { frame: 7, values: Float64Array.of(0.3, 0) },
      ],
      { mode: 'blend', threshold: 0.4, widthFrames: 6, radiusScale: 0.5, teach: 'off' },
    );
    stop();
    expect(seen).toEqual([[7, 40]]);
    const state = correctionsStore.getState();
    expect(state.keys[0].values[0]).toBe(0.3);
    expect(state.settings.widthFrames).toBe(6);
    expect(state.past).toEqual([]);
    expect(state.future).toEqual([]);
  });
});
