import { useStore } from 'zustand';
import { CORRECTION_MODES, type CorrectionMode, type TeachMode } from '../solver/glissoir-api';
import { CORRECTION_DEFAULTS, correctionsStore, type CorrectionSettings } from '../store/corrections-store';
import { shownCorrections } from './corrections-shown';
import { playbackClock, timelineStore } from '../store/timeline-store';
import { revertFrame, setKeyAtCurrentFrame } from '../timeline/timeline-controller';
import { Disclosure } from './Disclosure';
import { LabelledSelect } from './LabelledSelect';
import { settingsNote } from './settings-note';
import { useClock } from './TimelineTransport';
import './Timeline.css';

function SettingInput({ field, label, min, max, step, title }: { field: Exclude<keyof CorrectionSettings, 'mode' | 'teach'>; label: string; min: number; max?: number; step: number; title: string }) {
  const value = useStore(correctionsStore, (s) => s.settings[field]);
  return (
    <div className="row">
      <label htmlFor={`correction-${field}`} title={title}>
        {label}
      </label>
      <input
        id={`correction-${field}`}
        type="number"
        min={min}
        max={max}
        step={step}
        value={value}
        data-testid={`correction-${field}`}
        onChange={(e) => {
          const v = Number(e.target.value);
          try {
            correctionsStore.getState().setSettings({ [field]: v });
          } catch {
            // An out-of-range value is left in the box and not applied; the store names the limit.
          }
        }}
      />
    </div>
  );
}

const MODE_TITLES: Record<CorrectionMode, string> = {
  offset: "Each frame a key reaches keeps its own solve and gains the key's correction (key values minus the solve at the key)",
  blend: "The thesis' blend: each frame a key reaches takes the key's slider values in place of its own solve",
};

// What each does for the user; the mode's name (offset, blend) is in the tooltip.
const MODE_LABELS: Record<CorrectionMode, string> = {
  offset: "adds the key's change to each frame",
  blend: "puts the key's values on each frame",
};

const TEACH_TITLES: Record<TeachMode, string> = {
  reach: "The keys teach the actor's face at every frame, and the expression the key edited only at the frames that look like the key where the edit moved points (a blink key closes shut eyes and leaves open eyes open); the take is then re-solved",
  split: "The keys teach the actor's face at every frame where the key frame holds the sliders at the take's rest (a bias every frame shares), and the expression the key frame makes only at the frames that look like the key; the take is then re-solved",
  points: "The keys teach the solve the actor's face at their frames (its offset from the rig at every tracked point, at every frame, the edited expression included); the take is then re-solved with it",
  sliders: "The keys teach only the part of the actor's face along the sliders' directions (what the take alone cannot tell from an expression); the take is then re-solved",
  off: 'The keys correct the frames they reach; the solve itself stays as it is',
};

// What each does for the user; the mode's name (points, reach, split, sliders, off) is in the tooltip.
const TEACH_LABELS: Record<TeachMode, string> = {
  points: "learn the actor's face everywhere",
  reach: "learn the face everywhere, the expression where it looks alike",
  split: 'learn the face everywhere, split from the expression first',
  sliders: 'learn it along the sliders only',
  off: 'correct the frames only',
};

function TeachSelect() {
  const teach = useStore(correctionsStore, (s) => s.settings.teach);
  return (
    <LabelledSelect
      id="correction-teach"
      label="keys also"
      labels={TEACH_LABELS}
      value={teach}
      title={`${TEACH_TITLES[teach]} (teach mode: ${teach})`}
      testId="correction-teach"
      onChange={(v) => correctionsStore.getState().setSettings({ teach: v })}
    />
  );
}

/** What the last edit did: the frames it moved and by how much, and what the keys taught (the key track draws it). */
function EditSummary() {
  const moved = useStore(shownCorrections, (s) => s.moved);
  const teach = useStore(shownCorrections, (s) => s.lastTeach);
  const teaching = useStore(shownCorrections, (s) => s.teachPending && !s.blendPending);
  if (teaching) return <p className="report" data-testid="correction-teach-pending">re-solving the take with what the keys taught…</p>;
  if (!moved) return null;
  let frames = 0;
  let max = 0;
  for (const m of moved) {
    if (m > 1e-6) frames++;
    max = Math.max(max, m);
  }
  return (
    <p className="report" data-testid="correction-moved">
      last edit moved {frames} frame{frames === 1 ? '' : 's'}
      {frames > 0 ? ` (at most ${max.toFixed(3)})` : ''}
      {teach && teach.keys > 0 ? ` · taught by ${teach.keys} key${teach.keys === 1 ? '' : 's'}, re-solved in ${teach.solverMs.toFixed(0)} ms` : ''}
    </p>
  );
}

function ModeSelect() {
  const mode = useStore(correctionsStore, (s) => s.settings.mode);
  return (
    <div className="row">
      <label htmlFor="correction-mode" title={`${MODE_TITLES[mode]} (correction mode: ${mode})`}>
        a key
      </label>
      <select
        id="correction-mode"
        value={mode}
        title={`${MODE_TITLES[mode]} (correction mode: ${mode})`}
        data-testid="correction-mode"
        onChange={(e) => correctionsStore.getState().setSettings({ mode: e.target.value as CorrectionMode })}
      >
        {CORRECTION_MODES.map((m) => (
          <option key={m} value={m} title={`${MODE_TITLES[m]} (${m})`}>
            {MODE_LABELS[m]}
          </option>
        ))}
      </select>
    </div>
  );
}

/** How far and how a key corrects the take (thesis §3.4), under one fold; its note says whether they are the defaults. */
function CorrectionSettingsSection() {
  const settings = useStore(correctionsStore, (s) => s.settings);
  return (
    <Disclosure id="correction-settings" title="how keys correct the take" note={settingsNote(settings, CORRECTION_DEFAULTS)} tooltip="Correction mode, what the keys teach the solve, the RBF threshold, mask width and radius (thesis §3.4)">
      <ModeSelect />
      <TeachSelect />
      <SettingInput field="threshold" label="frames alike from" min={0.01} max={1} step={0.05} title="Threshold: the RBF activation (0 to 1) a frame must reach to some key to be corrected; higher corrects only the frames most like a key" />
      <SettingInput field="widthFrames" label="fade over (frames)" min={0} step={1} title="Mask width: the full width at half maximum of the Gaussian smoothing the mask, in frames (thesis: 10), so a correction fades in and out" />
      <SettingInput field="radiusScale" label="how far a key spreads" min={0.05} step={0.05} title="RBF radius: the width of each key's radial basis function, as a multiple of the median distance from its frame to all frames (thesis §3.4)" />
    </Disclosure>
  );
}

/**
 * Correction keyframes (thesis §3.4): pose the rig with the slider panel and set a key at the current frame (K); the
 * solver blends every key over the take. Keys are listed (jump to, re-key, delete), edits can be undone.
 */
export function CorrectionPanel() {
  // Whether there are curves, not the curves (use-store-identity.ts).
  const curves = useStore(timelineStore, (s) => s.curves !== null);
  const keys = useStore(shownCorrections, (s) => s.keys);
  const influence = useStore(shownCorrections, (s) => s.influence);
  const lastBlendMs = useStore(shownCorrections, (s) => s.lastBlendMs);
  const solverMs = useStore(shownCorrections, (s) => s.lastSolverBlendMs);
  const redrawMs = useStore(shownCorrections, (s) => s.lastRedrawMs);
  const blendError = useStore(shownCorrections, (s) => s.blendError);
  const pending = useStore(shownCorrections, (s) => s.blendPending);
  const teachPending = useStore(shownCorrections, (s) => s.teachPending);
  const { frame } = useClock();
  const store = correctionsStore.getState();
  const corrected = (f: number) => influence.find((i) => i.frame === f)?.runs.reduce((sum, [a, b]) => sum + b - a + 1, 0) ?? 0;

  return (
    // data-blend: 'pending' until the curves shown are final for the last edit (its re-blend, then the take re-solved
    // with what the keys taught); data-teach: 'pending' while only the re-solve is.
    <section
      className="panel"
      aria-label="Correction keys"
      data-testid="correction-panel"
      data-blend={pending || teachPending ? 'pending' : 'current'}
      data-teach={teachPending ? 'pending' : 'current'}
    >
      <h2>Correction keys</h2>
      {!curves && <p className="muted">Solve a take first; then pose the rig at a frame and set a key (K).</p>}
      <div className="row">
        <button type="button" disabled={!curves} onClick={() => setKeyAtCurrentFrame()} title="Key the slider panel's values at the current frame (K)" data-testid="correction-set-key">
          {keys.some((k) => k.frame === frame) ? 'Re-key' : 'Set key'} at {frame}
        </button>
        <button type="button" disabled={!curves} onClick={() => revertFrame()} title="Put the curves' values back on the sliders">
          revert sliders
        </button>
      </div>
      <div className="row">
        {/* The figure of the last key edit; the blend a solve runs with no key is not one. */}
        {pending && <span className="muted" data-testid="correction-blend-pending">re-blending…</span>}
        {!pending && lastBlendMs !== null && keys.length > 0 && (
          <span className="muted" data-testid="correction-blend-ms">
            {redrawMs !== null ? `re-blended and redrawn in ${redrawMs.toFixed(0)} ms` : `re-blend ${lastBlendMs.toFixed(1)} ms`}
            {solverMs !== null ? ` (solver ${solverMs.toFixed(1)} ms)` : ''}
          </span>
        )}
      </div>
      {blendError && <p className="error" role="alert">{blendError}</p>}
      <ul className="key-list" data-testid="correction-keys">
        {keys.map((k) => (
          <li key={k.frame} className={k.frame === frame ? 'current' : undefined} data-frame={k.frame}>
            <span className="grow">
              frame {k.frame} <span className="muted">· {corrected(k.frame)} frames</span>
            </span>
            <button type="button" onClick={() => playbackClock.seek(k.frame)} title="Jump to this key">
              go
            </button>
            <button type="button" onClick={() => store.removeKey(k.frame)} title="Delete this key" aria-label={`delete key at frame ${k.frame}`}>
              ✕
            </button>
          </li>
        ))}
      </ul>
      <EditSummary />
      {/* How a key reaches the take: settings an edit rarely needs, folded away (issue 31 item 12). */}
      <CorrectionSettingsSection />
    </section>
  );
}
