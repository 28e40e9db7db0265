import { useEffect, type ChangeEvent } from 'react';
import { useStore } from 'zustand';
import { bundleController } from '../app/bundle-controller';
import { projectController } from '../app/project-controller';
import { BUNDLE_EXTENSION } from '../bundle/bundle-manifest';
import { PROJECT_EXTENSION } from '../project/project-io';
import { projectStore } from '../project/project-store';
import { bundleNotesStore } from '../store/bundle-notes-store';
import './ProjectPanel.css';
import { FileButton } from './FileButton';

/** Side panel: save / open a project file, autosave state (the app-wide undo and redo are in the top bar). */
export function ProjectPanel() {
  useEffect(() => projectController.start(), []);
  const message = useStore(projectStore, (s) => s.message);
  const autosave = useStore(projectStore, (s) => s.autosave);
  const notes = useStore(bundleNotesStore, (s) => s.notes);

  /** The file picked by an input, handed to `take`; the input cleared so the same file can be picked again. */
  const picked = (take: (file: File) => Promise<boolean>) => (event: ChangeEvent<HTMLInputElement>) => {
    const file = event.target.files?.[0];
    if (file) void take(file);
    event.target.value = '';
  };
  let autosaveText = '';
  if (autosave.state === 'restoring') autosaveText = 'restoring last session…';
  if (autosave.state === 'saved') autosaveText = `autosaved ${new Date(autosave.at).toLocaleTimeString()}`;
  if (autosave.state === 'error') autosaveText = autosave.unsaved ? autosave.message : `autosave failed: ${autosave.message}`;

  return (
    <section className="panel project-panel" aria-label="Project" data-testid="project-panel">
      <h2>Project</h2>
      <div className="project-row">
        <button type="button" onClick={() => void projectController.saveProjectFile()} data-testid="project-save" title={`Save the whole project as one ${PROJECT_EXTENSION} file`}>
          Save project
        </button>
        <FileButton accept=".json" onChange={picked((f) => projectController.openProjectFile(f))} testId="project-file-input" title={`Open a ${PROJECT_EXTENSION} project`}>
          Open project…
        </FileButton>
      </div>
      <div className="project-row">
        <button type="button" onClick={() => void bundleController.saveBundle()} data-testid="bundle-save" title={`Save the project with its rig, take and video as one ${BUNDLE_EXTENSION} (to send to a partner)`}>
          Save bundle…
        </button>
        <FileButton accept=".zip" onChange={picked((f) => bundleController.openBundleFile(f))} testId="bundle-file-input" title={`Open a ${BUNDLE_EXTENSION} bundle (or drop it on the app)`}>
          Open bundle…
        </FileButton>
        <FileButton
          accept=".zip,.json"
          onChange={picked((f) => bundleController.importCorrectionsFile(f))}
          testId="corrections-import-input"
          title="Take only the correction keys of a partner's bundle or project for this take (merged by frame; on a frame keyed on both sides the partner's key wins; undoable)"
        >
          Import corrections…
        </FileButton>
      </div>
      <details className="bundle-notes" open={notes !== ''}>
        <summary>notes for the partner{notes ? ' (in the bundle)' : ''}</summary>
        <textarea
          value={notes}
          onChange={(e) => bundleNotesStore.getState().setNotes(e.target.value)}
          rows={3}
          placeholder="What to fix, what was done: saved in the next bundle, shown when it is opened"
          aria-label="notes for the partner"
          data-testid="bundle-notes"
        />
      </details>
      <span data-testid="autosave-status" className={autosave.state === 'error' ? 'error' : 'muted'}>
        {autosaveText}
      </span>
      <span data-testid="project-message" className={message?.kind === 'error' ? 'error' : 'muted'}>
        {message?.text}
      </span>
    </section>
  );
}
