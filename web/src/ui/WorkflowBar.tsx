import { useStore } from 'zustand';
import type { RigStatus } from '../store/app-store';
import { boundCount } from '../correspondence/map-editor';
import { shownCorrections } from './corrections-shown';
import { correspondenceStore } from '../store/correspondence-store';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { timelineStore } from '../store/timeline-store';
import { solveReadiness, solveStaleness, startSolve } from '../timeline/solve-controller';
import { coverageWarning } from '../timeline/solve-notes';
import { setKeyAtCurrentFrame } from '../timeline/timeline-controller';
import { lastTrackedTakeOnScreen, trackReferenceVideo } from '../app/tracking-controller';
import { trackingStore } from '../store/tracking-store';
import { videoStore } from '../store/video-store';
import { useClock } from './TimelineTransport';
import { useAppStore } from './use-app-store';
import { identityOf } from './use-store-identity';

type Step = 'bind' | 'solve' | 'correct' | 'export';

/** The rig on screen: a refused file keeps the one loaded before (issue 31 item 3), so the header names that one. */
function rigName(rig: RigStatus): string {
  if (rig.state === 'loaded') return rig.rig.name;
  if (rig.state === 'error' && rig.previous) return rig.previous.name;
  if (rig.state === 'loading') return `loading ${rig.name}…`;
  return 'no rig';
}

const PANELS: Record<Step, string> = { bind: 'correspondence-panel', solve: 'solve-panel', correct: 'correction-panel', export: 'export-panel' };

/**
 * Scrolls the side panel to a panel, its top just below this bar: the bar is sticky, and scrolled to the panel's very
 * top it covered the panel's heading and first row (Correspondence's count and Bind button).
 */
function scrollToPanel(testId: string): void {
  const panel = document.querySelector<HTMLElement>(`[data-testid="${testId}"]`);
  if (!panel) return;
  panel.style.scrollMarginTop = `${document.querySelector<HTMLElement>('[data-testid="workflow-bar"]')?.offsetHeight ?? 0}px`;
  panel.scrollIntoView({ block: 'start', behavior: 'smooth' });
}

function show(step: Step): void {
  scrollToPanel(PANELS[step]);
}

/**
 * The video path (issue 31 item 6): a face video open (picked as a performance, dropped, or opened in its panel) is
 * the take's reference, and tracking it makes it the take; offered here until the take on screen is its tracking.
 */
function VideoAction() {
  const video = useStore(videoStore, (s) => s.video);
  const phase = useStore(trackingStore, (s) => s.phase);
  const frames = useStore(trackingStore, (s) => s.frames);
  const total = useStore(trackingStore, (s) => s.total);
  useStore(trackingStore, (s) => s.lastTake);
  useStore(performanceStore, (s) => s.status);
  if (!video || lastTrackedTakeOnScreen()) return null;
  const busy = phase === 'loading' || phase === 'tracking';
  return (
    <div className="workflow-action" data-testid="workflow-video">
      <button
        type="button"
        disabled={busy}
        onClick={() => void trackReferenceVideo()}
        title={`Track the face in every frame of ${video.name} (in this browser) and open it as the take, in sync with the video`}
        data-testid="action-track"
      >
        {busy ? `tracking ${phase === 'loading' ? '…' : `${frames}/${total}`}` : 'Track this video → take'}
      </button>
      <button type="button" className="link muted" onClick={() => scrollToPanel('video-panel')}>
        {video.name}: the reference video
      </button>
    </div>
  );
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
  // Whether there is a solve, renders when it is replaced (the staleness below reads it), never holds it (use-store-identity.ts).
  useStore(timelineStore, (s) => identityOf(s.solved));
  const solved = useStore(timelineStore, (s) => s.solved !== null);
  useStore(timelineStore, (s) => s.solveSettings);
  const keys = useStore(shownCorrections, (s) => s.keys);  // with its re-blend (corrections-shown.ts)
  const { frame } = useClock();
  const bound = map ? boundCount(map) : 0;
  const readiness = solveReadiness();
  const running = solve.state === 'running';
  // Curves out of date (an input changed since), or a solve of too few points for the rig: not done.
  const stale = running ? null : solveStaleness();
  const coverage = solve.state === 'done' && solved && !stale ? coverageWarning(solve.summary) : null;
  let next: Step = 'export';
  if (!map || bound < 3 || (coverage && bound < map.points.length)) next = 'bind';
  else if (!solved || stale) next = 'solve';
  else if (keys.length === 0) next = 'correct';
  const steps: { step: Step; label: string; done: boolean }[] = [
    { step: 'bind', label: map ? `bind ${bound}/${map.points.length}` : 'bind', done: !!map && bound === map.points.length },
    {
      step: 'solve',
      label: running ? `solving ${Math.round((100 * solve.done) / Math.max(1, solve.total))}%` : stale ? 'solve (out of date)' : coverage ? 'solve ⚠' : 'solve',
      done: !!solved && !stale && !coverage,
    },
    { step: 'correct', label: keys.length ? `correct (${keys.length} key${keys.length === 1 ? '' : 's'})` : 'correct', done: keys.length > 0 },
    { step: 'export', label: 'export', done: false },
  ];
  return (
    <nav className="workflow-bar" aria-label="Workflow" data-testid="workflow-bar">
      <div className="workflow-facts muted">
        {rigName(rig)} · {take ? `${take.source} (${take.frameCount} frames)` : 'no take'}
      </div>
      <ol className="workflow-steps">
        {steps.map((s) => (
          <li key={s.step}>
            <button type="button" className={`${s.done ? 'done' : ''} ${s.step === next ? 'next' : ''}`} onClick={() => show(s.step)} title={`${s.done ? 'done: ' : ''}${s.label}`} data-testid={`step-${s.step}`}>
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
          <button type="button" className="primary" disabled={running || readiness !== null} title={readiness ?? stale ?? 'Solve the take'} onClick={() => void startSolve()} data-testid="action-solve">
            {running ? 'solving…' : stale ? 'Solve again' : 'Solve'}
          </button>
        )}
        {stale && next === 'solve' && <span className="warning" data-testid="workflow-stale">out of date: {stale}</span>}
        {coverage && (
          <span className="warning" data-testid="workflow-coverage" title={coverage}>
            {coverage.split(';')[0]}
          </span>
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
      <VideoAction />
    </nav>
  );
}
