import { useEffect, type ChangeEvent } from 'react';
import { useStore } from 'zustand';
import { projectController } from '../app/project-controller';
import { PROJECT_EXTENSION } from '../project/project-io';
import { projectStore } from '../project/project-store';
import './ProjectPanel.css';

/** Side panel: save / open a project file, autosave state (the app-wide undo and redo are in the top bar). */
export function ProjectPanel() {
  useEffect(() => projectController.start(), []);
  const message = useStore(projectStore, (s) => s.message);
  const autosave = useStore(projectStore, (s) => s.autosave);

  const open = (event: ChangeEvent<HTMLInputElement>) => {
    const file = event.target.files?.[0];
    if (file) void projectController.openProjectFile(file);
    event.target.value = '';
  };
  let autosaveText = '';
  if (autosave.state === 'restoring') autosaveText = 'restoring last session…';
  if (autosave.state === 'saved') autosaveText = `autosaved ${new Date(autosave.at).toLocaleTimeString()}`;
  if (autosave.state === 'error') autosaveText = `autosave failed: ${autosave.message}`;

  return (
    <section className="panel project-panel" aria-label="Project" data-testid="project-panel">
      <h2>Project</h2>
      <div className="project-row">
        <button type="button" onClick={() => void projectController.saveProjectFile()} data-testid="project-save" title={`Save the whole project as one ${PROJECT_EXTENSION} file`}>
          Save project
        </button>
        <label className="file-button" title={`Open a ${PROJECT_EXTENSION} project`}>
          Open project…
          <input type="file" accept=".json" onChange={open} data-testid="project-file-input" hidden />
        </label>
      </div>
      <span data-testid="autosave-status" className={autosave.state === 'error' ? 'error' : 'muted'}>
        {autosaveText}
      </span>
      <span data-testid="project-message" className={message?.kind === 'error' ? 'error' : 'muted'}>
        {message?.text}
      </span>
    </section>
  );
}
