import { useStore } from 'zustand';
import { projectController } from '../app/project-controller';
import { shownHistory } from './corrections-shown';

/**
 * The app's one undo and redo (every edit: bindings, keys, settings, a take or rig opened), with what they would do;
 * a key edit's label shows with its re-blend (corrections-shown.ts).
 */
export function HistoryButtons() {
  const undoLabel = useStore(shownHistory, (s) => s.past.at(-1)?.label ?? null);
  const redoLabel = useStore(shownHistory, (s) => s.future[0]?.label ?? null);
  return (
    <div className="history-buttons" role="group" aria-label="Undo and redo">
      <button type="button" disabled={!undoLabel} onClick={() => projectController.step('undo')} data-testid="history-undo" title={undoLabel ? `Undo ${undoLabel} (Ctrl+Z)` : 'Nothing to undo'}>
        {undoLabel ? `undo: ${undoLabel}` : 'undo'}
      </button>
      <button type="button" disabled={!redoLabel} onClick={() => projectController.step('redo')} data-testid="history-redo" title={redoLabel ? `Redo ${redoLabel} (Ctrl+Shift+Z or Ctrl+Y)` : 'Nothing to redo'}>
        {redoLabel ? `redo: ${redoLabel}` : 'redo'}
      </button>
    </div>
  );
}
