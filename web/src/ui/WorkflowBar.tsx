import { useStore } from 'zustand';
import { boundCount } from '../correspondence/map-editor';
import { correctionsStore } from '../store/corrections-store';
import { correspondenceStore } from '../store/correspondence-store';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { timelineStore } from '../store/timeline-store';
import { solveReadiness, startSolve } from '../timeline/solve-controller';
import { setKeyAtCurrentFrame } from '../timeline/timeline-controller';
import { useClock } from './TimelineTransport';
import { useAppStore } from './use-app-store';

type Step = 'bind' | 'solve' | 'correct' | 'export';

const PANELS: Record<Step, string> = { bind: 'correspondence-panel', solve: 'solve-panel', correct: 'correction-panel', export: 'export-panel' };

function show(step: Step): void {
  document.querySelector(`[data-testid="${PANELS[step]}"]`)?.scrollIntoView({ block: 'start', behavior: 'smooth' });
}

/**
 * The workflow at the top of the side panel, always in view: rig → take → bind → solve → correct → export, each
 * step's state, a click scrolls to its panel, and the next step's primary action is here (Solve, Set key, Export),
 * so no step needs a scroll to find it at 1280×800.
 */
export function WorkflowBar() {
  const rig = useAppStore((s) => s.rig);
  useAppStore((s) => s.solver);
  const take = useStore(performanceStore, (s) => currentPerformance(s));
  const map = useStore(correspondenceStore, (s) => s.map);
  const solve = useStore(timelineStore, (s) => s.solve);
  const solved = useStore(timelineStore, (s) => s.solved);
  const keys = useStore(correctionsStore, (s) => s.keys);
  const { frame } = useClock();
  const bound = map ? boundCount(map) : 0;
  const readiness = solveReadiness();
  const running = solve.state === 'running';
  let next: Step = 'export';
  if (!map || bound < 3) next = 'bind';
  else if (!solved) next = 'solve';
  else if (keys.length === 0) next = 'correct';
  const steps: { step: Step; label: string; done: boolean }[] = [
    { step: 'bind', label: map ? `bind ${bound}/${map.points.length}` : 'bind', done: !!map && bound === map.points.length },
    { step: 'solve', label: running ? `solving ${Math.round((100 * solve.done) / Math.max(1, solve.total))}%` : 'solve', done: !!solved },
    { step: 'correct', label: keys.length ? `correct (${keys.length} key${keys.length === 1 ? '' : 's'})` : 'correct', done: keys.length > 0 },
    { step: 'export', label: 'export', done: false },
  ];
  return (
    <nav className="workflow-bar" aria-label="Workflow" data-testid="workflow-bar">
      <div className="workflow-facts muted">
        {rig.state === 'loaded' ? rig.rig.name : 'no rig'} · {take ? `${take.source} (${take.frameCount} frames)` : 'no take'}
      </div>
      <ol className="workflow-steps">
        {steps.map((s) => (
          <li key={s.step}>
            <button type="button" className={`${s.done ? 'done' : ''} ${s.step === next ? 'next' : ''}`} onClick={() => show(s.step)} data-testid={`step-${s.step}`}>
              {s.done ? '✓ ' : ''}
              {s.label}
            </button>
          </li>
        ))}
      </ol>
      <div className="workflow-action">
        {next === 'bind' && (
          <button type="button" className="primary" onClick={() => (correspondenceStore.getState().setBindMode(true), show('bind'))} data-testid="action-bind">
            Bind points (B)
          </button>
        )}
        {next === 'solve' && (
          <button type="button" className="primary" disabled={running || readiness !== null} title={readiness ?? 'Solve the take'} onClick={() => void startSolve()} data-testid="action-solve">
            {running ? 'solving…' : 'Solve'}
          </button>
        )}
        {(next === 'correct' || next === 'export') && solved && (
          <button type="button" className={next === 'correct' ? 'primary' : ''} onClick={() => setKeyAtCurrentFrame()} title="Key the sliders' pose at the current frame (K)" data-testid="action-key">
            {keys.some((k) => k.frame === frame) ? 'Re-key' : 'Set key'} at {frame} (K)
          </button>
        )}
        {next === 'export' && (
          <button type="button" className="primary" onClick={() => show('export')} data-testid="action-export">
            Export…
          </button>
        )}
        {readiness && next === 'solve' && !running && <span className="muted">{readiness}</span>}
      </div>
    </nav>
  );
}
