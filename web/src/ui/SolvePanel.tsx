import { useStore } from 'zustand';
import { correspondenceStore } from '../store/correspondence-store';
import { timelineStore, type NeutralMethod, type SolveMethod } from '../store/timeline-store';
import { cancelSolve, solveReadiness, startSolve } from '../timeline/solve-controller';
import { LabelledSelect } from './LabelledSelect';
import { useAppStore } from './use-app-store';
import { performanceStore } from '../store/performance-store';
import './Timeline.css';

const NEUTRALS: Record<NeutralMethod, string> = {
  mean: 'global mean',
  'mean-zones': 'per-zone mean',
  rbf: 'global RBF',
  'rbf-zones': 'per-zone RBF (thesis best)',
};
const METHODS: Record<SolveMethod, string> = { fast: 'fast (bounded LSQ)', reference: 'thesis reference' };

function ZoneWeights() {
  const map = useStore(correspondenceStore, (s) => s.map);
  const weights = useStore(timelineStore, (s) => s.solveSettings.zoneWeights);
  if (!map) return null;
  const used = map.zones.filter((z) => map.points.some((p) => p.vertex && p.zone === z.id));
  return (
    <details>
      <summary className="muted">zone weights</summary>
      {used.map((z) => (
        <div className="row" key={z.id}>
          <label htmlFor={`zone-weight-${z.id}`}>{z.label}</label>
          <input
            id={`zone-weight-${z.id}`}
            type="number"
            min={0}
            step={0.1}
            value={weights[z.id] ?? 1}
            onChange={(e) => {
              const v = Number(e.target.value);
              if (v >= 0) timelineStore.getState().setSolveSettings({ zoneWeights: { ...weights, [z.id]: v } });
            }}
          />
        </div>
      ))}
    </details>
  );
}

/** Side panel: solve the loaded take on the loaded rig through the worker, with progress, speed and cancel. */
export function SolvePanel() {
  const settings = useStore(timelineStore, (s) => s.solveSettings);
  const status = useStore(timelineStore, (s) => s.solve);
  const set = timelineStore.getState().setSolveSettings;
  // Re-render when any input changes, so the button's readiness message is current.
  useAppStore((s) => s.rig);
  useAppStore((s) => s.solver);
  useStore(performanceStore, (s) => s.status);
  useStore(correspondenceStore, (s) => s.map);
  const readiness = solveReadiness();
  const running = status.state === 'running';

  return (
    <section className="panel" aria-label="Solve" data-testid="solve-panel">
      <h2>Solve</h2>
      <LabelledSelect id="solve-neutral" label="neutral" labels={NEUTRALS} value={settings.neutral} disabled={running} onChange={(neutral) => set({ neutral })} />
      <LabelledSelect id="solve-method" label="optimiser" labels={METHODS} value={settings.method} disabled={running} onChange={(method) => set({ method })} testId="solve-method" />
      <div className="row">
        <label htmlFor="solve-realign" title="Per-frame, per-zone realignment every N iterations (0: never)">realign every</label>
        <input id="solve-realign" type="number" min={0} step={1} value={settings.realignEvery} disabled={running} onChange={(e) => Number(e.target.value) >= 0 && set({ realignEvery: Math.round(Number(e.target.value)) })} />
      </div>
      <div className="row">
        <label htmlFor="solve-smoothing" title="Temporal smoothing between neighbouring frames (fast optimiser): solved frame by frame, then both ways in 4 sweeps so the curves do not lag">smoothing</label>
        <input id="solve-smoothing" type="number" min={0} step={0.05} value={settings.smoothness} disabled={running || settings.method !== 'fast'} onChange={(e) => Number(e.target.value) >= 0 && set({ smoothness: Number(e.target.value) })} />
      </div>
      <div className="row">
        <label htmlFor="solve-refine-neutral" title="Beyond the thesis: after the solve, move the actor's neutral by the solve's mean residual and solve again, this many times (fast optimiser)">refine neutral</label>
        <input id="solve-refine-neutral" type="number" min={0} max={10} step={1} value={settings.refineNeutral} disabled={running || settings.method !== 'fast'} onChange={(e) => Number(e.target.value) >= 0 && set({ refineNeutral: Math.min(10, Math.round(Number(e.target.value))) })} data-testid="solve-refine-neutral" />
      </div>
      <ZoneWeights />
      <div className="row">
        <button type="button" disabled={running || readiness !== null} onClick={() => void startSolve()} data-testid="solve-start" title={readiness ?? 'Solve the take'}>
          Solve
        </button>
        <button type="button" disabled={!running} onClick={() => cancelSolve()} data-testid="solve-cancel">
          Cancel
        </button>
      </div>
      {readiness && !running && <p className="report">{readiness}</p>}
      {running && (
        <div data-testid="solve-progress">
          <div className="progress" role="progressbar" aria-valuemin={0} aria-valuemax={status.total} aria-valuenow={status.done}>
            <div style={{ width: `${(100 * status.done) / Math.max(1, status.total)}%` }} />
          </div>
          <p className="report">
            {status.phase}: {status.done} / {status.total} frames · {status.framesPerSecond.toFixed(0)} frames/s
          </p>
        </div>
      )}
      {status.state === 'done' && (
        <p className="report" data-testid="solve-summary">
          {status.summary.frames} frames in {status.summary.seconds.toFixed(2)} s ({status.summary.framesPerSecond.toFixed(0)} frames/s, {status.summary.method})
          {'\n'}energy {status.summary.energyFixed.toPrecision(4)} (fixed target), {status.summary.energyRealigned.toPrecision(4)} (realigned)
        </p>
      )}
      {status.state === 'cancelled' && <p className="report">cancelled; the previous curves are kept</p>}
      {status.state === 'error' && (
        <p className="report error" role="alert" data-testid="solve-error">
          {status.message}
        </p>
      )}
    </section>
  );
}
