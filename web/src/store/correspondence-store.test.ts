import { describe, expect, it } from 'vitest';
import type { EditableMap } from '../correspondence/map-editor';
import { bindPoint } from '../correspondence/map-editor';
import { correspondenceStore } from './correspondence-store';

const empty: EditableMap = { zones: [{ id: 'jaw', label: 'Jaw', closed: false }], points: [{ name: 'P0', zone: 'jaw', vertex: null }] };

describe('correspondence store', () => {
  it('keeps named edits for undo, and a reset forgets them', () => {
    const store = correspondenceStore.getState();
    store.resetMap(empty);
    const bound = bindPoint(empty, 'P0', { mesh: '#2', primitive: 0, vertex: 7 });
    store.editMap('bind P0', bound);
    expect(correspondenceStore.getState().map).toBe(bound);
    expect(correspondenceStore.getState().history.map((h) => h.label)).toEqual(['bind P0']);
    correspondenceStore.getState().undo();
    expect(correspondenceStore.getState().map).toBe(empty);
    expect(correspondenceStore.getState().message?.text).toBe('undid: bind P0');
    correspondenceStore.getState().editMap('bind P0', bound);
    correspondenceStore.getState().resetMap(null);
    expect(correspondenceStore.getState().history).toEqual([]);
  });
});
