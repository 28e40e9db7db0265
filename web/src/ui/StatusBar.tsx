import { useStore } from 'zustand';
import { projectStore } from '../project/project-store';
import { useAppStore } from './use-app-store';

export function StatusBar() {
  const solver = useAppStore((s) => s.solver);
  const rig = useAppStore((s) => s.rig);
  const project = useStore(projectStore, (s) => s.message);
  let solverText = 'solver starting…';
  // The build is for bug reports: in the tooltip, not in the artist's way.
  if (solver.state === 'ready') solverText = 'solver ready';
  if (solver.state === 'error') solverText = `solver error: ${solver.message}`;
  let rigText = 'no rig';
  if (rig.state === 'loading') rigText = `loading ${rig.name}…`;
  if (rig.state === 'loaded') rigText = `${rig.rig.name}: ${rig.rig.vertices} vertices, ${rig.rig.morphTargets} morph targets, ${rig.rig.joints} joints`;
  if (rig.state === 'error') rigText = rig.message;
  return (
    <footer className="status-bar">
      <span data-testid="solver-status" className={`status-${solver.state}`} title={solver.state === 'ready' ? `glissoir ${solver.info.version} (${solver.info.build})` : undefined}>
        {solverText}
      </span>
      {project && (
        <span data-testid="status-project" className={project.kind === 'error' ? 'status-error' : 'muted'} title={project.text}>
          {project.text}
        </span>
      )}
      <span data-testid="rig-status" className={rig.state === 'error' ? 'status-error' : ''} title={rigText}>
        {rigText}
      </span>
    </footer>
  );
}
