import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { bindPoint, createMap, unbindPoint } from '../correspondence/map-editor';
import { medianNeutral } from '../correspondence/neutral';
import { importPerformance } from '../performance/import-performance';
import { correctionsStore } from '../store/corrections-store';
import { correspondenceStore } from '../store/correspondence-store';
import { SOLVE_DEFAULTS, timelineStore } from '../store/timeline-store';
import { clearHistory, historyShortcut, historyStore, recordSwap, redo, redoLabel, redoStep, startEditHistory, swapInProgress, undo, undoLabel, undoStep } from './edit-history';

const csv = readFileSync(join(__dirname, '..', '..', '..', 'public', 'rigs', 'openface-test.csv'), 'utf8');
const performance = importPerformance(csv, 'openface-test.csv');
const vertex = (v: number) => ({ mesh: 'head', primitive: 0, vertex: v });

describe('app-wide edit history', () => {
  beforeAll(() => {
    startEditHistory();
    correspondenceStore.getState().resetMap(createMap(performance, 'facecap.glb', medianNeutral(performance)));
    correctionsStore.getState().reset();
    clearHistory();
  });

  it('undoes and redoes bindings, keys and settings across stores, in the order they were made, with their labels', () => {
    const name = performance.pointNames[36];
    const c = correspondenceStore.getState();
    c.editMap(`bind ${name}`, bindPoint(c.map!, name, vertex(100)));
    correctionsStore.getState().setKey(12, [0.5, 0.25]);
    timelineStore.getState().setSolveSettings({ neutral: 'mean' });
    correspondenceStore.getState().editMap(`bind ${performance.pointNames[37]}`, bindPoint(correspondenceStore.getState().map!, performance.pointNames[37], vertex(101)));
    expect(historyStore.getState().past.map((e) => e.label)).toEqual([`bind ${name}`, 'set key at frame 12', 'set neutral to mean', `bind ${performance.pointNames[37]}`]);

    expect(undo()).toBe(`bind ${performance.pointNames[37]}`);
    expect(correspondenceStore.getState().map!.points[37].vertex).toBeNull();
    expect(undoLabel()).toBe('set neutral to mean');
    expect(undo()).toBe('set neutral to mean');
    expect(timelineStore.getState().solveSettings.neutral).toBe(SOLVE_DEFAULTS.neutral);
    expect(undo()).toBe('set key at frame 12');
    expect(correctionsStore.getState().keys).toEqual([]);
    // The store's own history was restored with it: its Undo button has nothing of the undone key left.
    expect(correctionsStore.getState().past).toEqual([]);
    expect(correspondenceStore.getState().map!.points[36].vertex).toEqual(vertex(100));
    expect(redoLabel()).toBe('set key at frame 12');
    expect(redo()).toBe('set key at frame 12');
    expect(correctionsStore.getState().keys.map((k) => k.frame)).toEqual([12]);
    expect(redo()).toBe('set neutral to mean');
    expect(timelineStore.getState().solveSettings.neutral).toBe('mean');
    // A new edit drops what could be redone.
    correspondenceStore.getState().editMap(`unbind ${name}`, unbindPoint(correspondenceStore.getState().map!, name));
    expect(historyStore.getState().future).toEqual([]);
    expect(undoLabel()).toBe(`unbind ${name}`);
  });

  it("records a panel's own Undo as an edit, so the app history stays true", () => {
    correctionsStore.getState().setKey(30, [1, 1]);
    correctionsStore.getState().undo();
    expect(undoLabel()).toBe('undo set key at frame 30');
    undo();
    expect(correctionsStore.getState().keys.map((k) => k.frame)).toContain(30);
  });

  it('merges a slider drag into one edit; a new take clears the history', () => {
    clearHistory();
    for (const s of [0.2, 0.3, 0.4]) timelineStore.getState().setSolveSettings({ smoothness: s });
    expect(historyStore.getState().past.map((e) => e.label)).toEqual(['set smoothness to 0.4']);
    undo();
    expect(timelineStore.getState().solveSettings.smoothness).toBe(SOLVE_DEFAULTS.smoothness);
    const other = importPerformance(readFileSync(join(__dirname, '..', '..', '..', 'public', 'rigs', 'facecap-track-97.csv'), 'utf8'), 'facecap-track-97.csv');
    timelineStore.getState().setSolveSettings({ smoothness: 0.5 });
    correspondenceStore.getState().resetMap(createMap(other, 'facecap.glb', medianNeutral(other)));
    expect(historyStore.getState().past).toEqual([]);
  });

  it('names each marking of neutral frames (presses are not merged); a new take forgets them without an edit', () => {
    timelineStore.getState().setTake({ frameCount: 100, fps: 30, startTime: 0, source: 'a.csv' });
    clearHistory();
    timelineStore.getState().setSolveSettings({ neutralFrames: [12, 12] });
    timelineStore.getState().setSolveSettings({ neutralFrames: [12, 20] });
    expect(historyStore.getState().past.map((e) => e.label)).toEqual(['mark neutral frame 12', 'mark neutral frames 12–20']);
    timelineStore.getState().setSolveSettings({ neutralFrames: null });
    expect(undoLabel()).toBe('clear neutral frames');
    undo();
    expect(timelineStore.getState().solveSettings.neutralFrames).toEqual([12, 20]);
    timelineStore.getState().setTake({ frameCount: 50, fps: 30, startTime: 0, source: 'b.csv' });
    expect(timelineStore.getState().solveSettings.neutralFrames).toBeNull();
    expect(undoLabel()).toBe('mark neutral frames 12–20');
    timelineStore.getState().setTake(null);
  });

  it('knows its shortcuts', () => {
    const k = (key: string, mods: Partial<KeyboardEvent> = {}) => historyShortcut({ key, ctrlKey: false, metaKey: false, shiftKey: false, altKey: false, ...mods });
    expect(k('z', { ctrlKey: true })).toBe('undo');
    expect(k('z', { metaKey: true })).toBe('undo');
    expect(k('Z', { ctrlKey: true, shiftKey: true })).toBe('redo');
    expect(k('y', { ctrlKey: true })).toBe('redo');
    expect(k('z')).toBeNull();
  });

  it('records a project swap as one edit: the stores changing meanwhile are its own, undo and redo run its restores', async () => {
    clearHistory();
    correctionsStore.getState().setKey(3, [0.1, 0.2]);
    const calls: string[] = [];
    // The swap clears the keys and the map (what a new take does); none of that is recorded on its own.
    const recorded = await recordSwap('open take other.csv', async () => {
      expect(swapInProgress()).toBe(true);
      correctionsStore.getState().reset();
      correspondenceStore.getState().resetMap(null);
      return { undo: async () => void calls.push('undo'), redo: async () => void calls.push('redo') };
    });
    expect(recorded).toBe(true);
    expect(swapInProgress()).toBe(false);
    expect(historyStore.getState().past.map((e) => e.label)).toEqual(['set key at frame 3', 'open take other.csv']);
    const step = undoStep();
    expect(step.label).toBe('open take other.csv');
    // While it restores, nothing else is undone.
    expect(undoStep().label).toBeNull();
    await step.done;
    expect(calls).toEqual(['undo']);
    expect(redoLabel()).toBe('open take other.csv');
    await redoStep().done;
    expect(calls).toEqual(['undo', 'redo']);
    // A load that did not land (refused, declined) records nothing.
    expect(await recordSwap('open take broken.csv', async () => null)).toBe(false);
    expect(undoLabel()).toBe('open take other.csv');
  });
});
