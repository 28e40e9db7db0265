import { useStore } from 'zustand';
import { progressLine } from '../timeline/solve-progress';
import { correspondenceStore } from '../store/correspondence-store';
import { SOLVE_DEFAULTS, playbackClock, timelineStore, type IdentityMode, type NeutralMethod, type SolveMethod, type SolveSummary } from '../store/timeline-store';
import type { TemporalModelName } from '../solver/glissoir-api';
import { cancelSolve, solveReadiness, solveStaleness, startSolve } from '../timeline/solve-controller';
import { fitSentence } from '../timeline/fit-words';
import { coverageWarning, identityNote, markNeutralFrame, neutralFramesLabel, restRuns, unseenNote } from '../timeline/solve-notes';
import { Disclosure } from './Disclosure';
import { LabelledSelect } from './LabelledSelect';
import { settingsNote } from './settings-note';
import { useAppStore } from './use-app-store';
import { identityOf } from './use-store-identity';
import { performanceStore } from '../store/performance-store';
import { useClock } from './TimelineTransport';
import './Timeline.css';

// The default first; then the thesis' four (§3.3.1), each of which averages frames of the take.
const NEUTRALS: Record<NeutralMethod, string> = {
  actor: "the actor's own face, found from the take (default)",
  mean: 'the average of all frames',
  'mean-zones': 'the average of all frames, per face zone',
  rbf: 'the frames nearest rest',
  'rbf-zones': 'the frames nearest rest, per face zone',
};
// How the 'actor' neutral estimates the actor's identity offset (core/identity.h).
// Short, so the row stays one line; the label's tooltip says what each does.
const IDENTITIES: Record<IdentityMode, string> = {
  auto: 'automatic (from the take)',
  envelope: 'from the frames at rest',
  residual: 'only what no slider explains',
  smooth: 'a smooth difference',
  rest: 'from each zone\'s rest frames',
  none: "none: the actor is the rig's face",
};
const IDENTITY_TITLE = [
  "How the actor's neutral face is told from the rig's (an offset added to the rig's neutral):",
  'automatic (auto): none when the take fits the rig as it is, from the frames at rest otherwise;',
  'from the frames at rest (envelope): every slider rests at some frame of the take;',
  'only what no slider explains (residual);',
  'a smooth difference (smooth): the difference of faces is smooth and large-scale;',
  "from each zone's rest frames (rest): the mouth's rest where the mouth moves least, the eyes' where they do;",
  "none: the rig's own neutral.",
  'Marked neutral frames take precedence: their mean shape is the offset.',
].join('\n');
const METHODS: Record<SolveMethod, string> = { fast: 'fast (default)', reference: "the thesis' method (slow, every frame together)" };
// The technical names, in the tooltips (issue 31 item 12: the words shown say what each does for the user).
const NEUTRAL_TITLE = [
  "The actor's face at rest, which every frame is measured against:",
  "the actor's own face (actor): the rig's neutral plus the actor's identity, estimated from the take;",
  "the average of all frames (thesis §3.3.1: global mean), per face zone (per-zone mean);",
  "the frames nearest rest (thesis: global RBF), per face zone (per-zone RBF, the thesis' best).",
].join('\n');
// What each smoothing model does for the user; the technical name (core/temporal.h) is in the tooltip.
const TEMPORALS: Record<TemporalModelName, string> = {
  coupled: 'sliders moving together',
  directional: 'each direction alone',
  global: "one weight (the thesis')",
};
const TEMPORAL_TITLE = [
  'How the smoothing weighs a slider change between frames, against the tracking noise the solve measured:',
  "sliders moving together (coupled): how the sliders move together, learned from the take (EM), so a well-seen jaw keeps its fast motion and a barely seen slider is averaged over more frames;",
  'each direction alone (directional, the default): the same per direction of the sliders, each on its own (a re-solve after a key 4.5x faster than coupled);',
  "one weight (global): the thesis' smoothing term, the weight above for every slider.",
].join('\n');
const METHOD_TITLE = 'fast: bounded least squares per frame (fast LSQ), then smoothing over frames; the thesis\' method: its reference optimiser (Algorithms 1-2), every frame of the take solved together — for comparisons';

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
            value={weights[z.id] ?? z.weight ?? 1}
            title={weights[z.id] === undefined && z.weight !== undefined ? "the map's weight for this zone; another value here overrides it" : undefined}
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

/**
 * "Neutral here": the artist marks frames where the actor's face is at rest; with the 'actor' neutral the identity
 * is then their mean shape. Its own component, so the clock's ticks re-render only this row.
 */
function NeutralFrames({ disabled }: { disabled: boolean }) {
  const { frame } = useClock();
  const frames = useStore(timelineStore, (s) => s.solveSettings.neutralFrames);
  const take = useStore(timelineStore, (s) => s.take);
  const set = timelineStore.getState().setSolveSettings;
  const mark = () => {
    playbackClock.pause();
    set({ neutralFrames: markNeutralFrame(frames, playbackClock.frame) });
  };
  return (
    <div className="row">
      <button
        type="button"
        disabled={disabled || !take}
        onClick={mark}
        data-testid="solve-neutral-here"
        title={`Mark frame ${frame} as one where the actor's face is at rest; press again at another frame to mark the range between. The actor's identity is then the mean shape of these frames.`}
      >
        Neutral here
      </button>
      {frames ? (
        <>
          <span data-testid="solve-neutral-frames" data-first={frames[0]} data-last={frames[1]}>
            {neutralFramesLabel(frames)}
          </span>
          <button type="button" disabled={disabled} onClick={() => set({ neutralFrames: null })} data-testid="solve-neutral-clear" title="Forget the marked neutral frames">
            Clear
          </button>
        </>
      ) : (
        <span className="muted">no neutral frames marked</span>
      )}
    </div>
  );
}

/**
 * Temporal smoothing between neighbouring frames: solved frame by frame, then both ways in sweeps so the curves do
 * not lag. 'auto' (the default) follows the tracking noise the actor's identity estimation measures; unticking it
 * starts the number from the value the last solve used.
 */
function Smoothing({ disabled, solved }: { disabled: boolean; solved: number | undefined }) {
  const smoothness = useStore(timelineStore, (s) => s.solveSettings.smoothness);
  const set = timelineStore.getState().setSolveSettings;
  const auto = smoothness === 'auto';
  return (
    <div className="row">
      <label htmlFor="solve-smoothing" title="Temporal smoothing between neighbouring frames (fast optimiser): solved frame by frame, then both ways in 4 sweeps so the curves do not lag">
        smoothing
      </label>
      <input
        id="solve-smoothing"
        type="number"
        min={0}
        step={0.05}
        value={auto ? (solved !== undefined ? Number(solved.toFixed(3)) : '') : smoothness}
        placeholder="auto"
        disabled={disabled || auto}
        onChange={(e) => e.target.value !== '' && Number(e.target.value) >= 0 && set({ smoothness: Number(e.target.value) })}
      />
      <label title="Smoothing from the tracking noise the solve measures: none on a clean take, more on a noisy one (the actor neutral)">
        <input type="checkbox" checked={auto} disabled={disabled} onChange={(e) => set({ smoothness: e.target.checked ? 'auto' : Number((solved ?? 0).toFixed(3)) })} data-testid="solve-smoothing-auto" />
        auto
      </label>
    </div>
  );
}

/** The plain-words lines under the energies: what the identity estimation found, what the map cannot see. */
function SummaryNotes({ summary }: { summary: SolveSummary }) {
  const identity = identityNote(summary);
  const unseen = unseenNote(summary.unseenSliders);
  const rests = restRuns(summary);
  return (
    <>
      {identity && (
        <span data-testid="solve-identity" data-mode={summary.identity!.mode} title={`The actor's neutral face as an offset from the rig's: RMS over the tracked points (identity mode: ${summary.identity!.mode})`}>
          {'\n'}
          {identity}
        </span>
      )}
      {rests.length > 0 && (
        <span data-testid="solve-rest-frames" title="Where the solve took each zone's rest, the actor's face there: a rest taken in an expression is read as the actor's face. Click a run to look at it; mark neutral frames (Neutral here) to give the rest instead.">
          {'\n'}rest taken at frames{' '}
          {rests.map((run, i) => (
            <span key={run.label}>
              {i > 0 ? '; ' : ''}
              <button type="button" className="link" onClick={() => playbackClock.seek(run.first)} data-testid="solve-rest-run" data-first={run.first} title={`Go to frame ${run.first}, the start of this run`}>
                {run.label}
              </button>
              : {run.zones.join(', ')}
            </span>
          ))}
        </span>
      )}
      {summary.smoothness ? (
        <span data-testid="solve-smoothing-used" title="The temporal smoothing this solve used (with 'auto': from the tracking noise it measured)">
          {'\n'}smoothing {summary.smoothness.toFixed(3)}
        </span>
      ) : null}
      {unseen && (
        <span data-testid="solve-unseen" data-count={summary.unseenSliders!.length} title={`The tracked points barely move when these sliders move; they are held near rest: ${summary.unseenSliders!.join(', ')}`}>
          {'\n'}
          {unseen}
        </span>
      )}
    </>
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
  useStore(timelineStore, (s) => identityOf(s.solved));  // by identity: never holding it (use-store-identity.ts)
  const readiness = solveReadiness();
  const stale = solveStaleness();
  const running = status.state === 'running';
  // Too few points bound for the rig: the fit figure would look good and mean nothing, so the warning replaces it.
  const coverage = status.state === 'done' ? coverageWarning(status.summary) : null;
  // The fit of the curves shown (after keys too), as a share of the face: the engineer's energies are in the tooltip.
  const residuals = useStore(timelineStore, (s) => s.residuals);
  const fit = status.state === 'done' && residuals && !coverage ? fitSentence(residuals, status.summary.faceWidth ?? 0) : null;

  return (
    <section className="panel" aria-label="Solve" data-testid="solve-panel">
      <h2>Solve</h2>
      {/* The settings a first solve never needs, folded away (issue 31 item 12): the solve's button and its result stay near the top. */}
      <Disclosure id="solve-settings" title="solve settings" note={settingsNote(settings, SOLVE_DEFAULTS)} tooltip="The rest face, the actor's identity, the optimiser, following the head, smoothing, zone weights">
        <LabelledSelect id="solve-neutral" label="rest face" labels={NEUTRALS} value={settings.neutral} disabled={running} onChange={(neutral) => set({ neutral })} testId="solve-neutral" title={NEUTRAL_TITLE} />
        {settings.neutral === 'actor' && (
          <>
            <LabelledSelect
              id="solve-identity"
              label="identity"
              labels={IDENTITIES}
              value={settings.identity}
              disabled={running}
              onChange={(identity) => set({ identity })}
              testId="solve-identity-mode"
              title={IDENTITY_TITLE}
            />
            <NeutralFrames disabled={running} />
          </>
        )}
        <LabelledSelect id="solve-method" label="solver" labels={METHODS} value={settings.method} disabled={running} onChange={(method) => set({ method })} testId="solve-method" title={METHOD_TITLE} />
        <div className="row">
          <label htmlFor="solve-realign" title="Follow the head's motion zone by zone: per-frame, per-zone realignment every N iterations (thesis §3.3.2; 0: never)">follow the head every</label>
          <input id="solve-realign" type="number" min={0} step={1} value={settings.realignEvery} disabled={running} onChange={(e) => Number(e.target.value) >= 0 && set({ realignEvery: Math.round(Number(e.target.value)) })} />
        </div>
        <Smoothing disabled={running || settings.method !== 'fast'} solved={status.state === 'done' ? status.summary.smoothness : undefined} />
        <LabelledSelect
          id="solve-temporal"
          label="smoothing by"
          labels={TEMPORALS}
          value={settings.temporal}
          disabled={running || settings.method !== 'fast'}
          onChange={(temporal) => set({ temporal })}
          testId="solve-temporal"
          title={TEMPORAL_TITLE}
        />
        <div className="row">
          <label htmlFor="solve-refine-neutral" title="Refine neutral (beyond the thesis): after the solve, move the actor's neutral by the solve's mean residual and solve again, this many times (fast optimiser only)">re-solve with a better rest face</label>
          <input id="solve-refine-neutral" type="number" min={0} max={10} step={1} value={settings.refineNeutral} disabled={running || settings.method !== 'fast'} onChange={(e) => Number(e.target.value) >= 0 && set({ refineNeutral: Math.min(10, Math.round(Number(e.target.value))) })} data-testid="solve-refine-neutral" />
        </div>
        <ZoneWeights />
      </Disclosure>
      <div className="row">
        <button type="button" disabled={running || readiness !== null} onClick={() => void startSolve()} data-testid="solve-start" title={readiness ?? 'Solve the take'}>
          {stale ? 'Solve again' : 'Solve'}
        </button>
        <button type="button" disabled={!running} onClick={() => cancelSolve()} data-testid="solve-cancel">
          Cancel
        </button>
      </div>
      {readiness && !running && <p className="report">{readiness}</p>}
      {stale && !running && (
        <p className="report warning" role="status" data-testid="solve-stale">
          out of date: {stale}; solve again
        </p>
      )}
      {coverage && !stale && (
        <p className="report warning" role="alert" data-testid="solve-coverage">
          {coverage}
        </p>
      )}
      {running && (
        <div data-testid="solve-progress">
          <div className="progress" role="progressbar" aria-valuemin={0} aria-valuemax={status.total} aria-valuenow={status.done}>
            <div style={{ width: `${(100 * status.done) / Math.max(1, status.total)}%` }} />
          </div>
          <p className="report" data-testid="solve-progress-line">
            {progressLine(status)}
          </p>
        </div>
      )}
      {status.state === 'done' && (
        <p
          className="report"
          data-testid="solve-summary"
          title={`energy ${status.summary.energyFixed.toPrecision(4)} (fixed target), ${status.summary.energyRealigned.toPrecision(4)} (realigned), ${status.summary.iterations} iterations`}
        >
          {status.summary.frames} frames in {status.summary.seconds.toFixed(2)} s ({status.summary.framesPerSecond.toFixed(0)} frames/s, {status.summary.method})
          {fit && `\n${fit}`}
          <SummaryNotes summary={status.summary} />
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
