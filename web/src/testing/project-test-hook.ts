// window.__glissoir.project: the project file, autosave, app-wide history and solver supervisor, for e2e tests.
import { projectController } from '../app/project-controller';
import { solverSupervisor } from '../app/solver-supervisor';
import { historyStore } from '../project/edit-history';
import { projectStore } from '../project/project-store';

export function projectTestApi() {
  return {
    /** The project as a .glissoir.json text (what Save writes). */
    text: () => projectController.projectText(),
    open: (text: string, fileName: string) => projectController.openProjectText(text, fileName),
    /** Resolves when the start-up restore of the last session is over. */
    ready: () => projectController.ready,
    /** Writes the pending autosave now (instead of after its debounce). */
    flushAutosave: () => projectController.autosave(),
    autosave: () => projectStore.getState().autosave,
    message: () => projectStore.getState().message,
    undoLabels: () => historyStore.getState().past.map((e) => e.label),
    redoLabels: () => historyStore.getState().future.map((e) => e.label),
    undo: () => projectController.step('undo'),
    redo: () => projectController.step('redo'),
    crashSolver: () => solverSupervisor.crashForTest(),
    supervisor: () => ({ ...solverSupervisor.stats }),
  };
}
