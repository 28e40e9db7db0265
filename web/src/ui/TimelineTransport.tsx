import { useEffect, useRef, useState, useSyncExternalStore } from 'react';
import { useStore } from 'zustand';
import { openShortcutsHelp } from './ShortcutsHelp';
import { TrackLegend } from './CurveEditor';
import { slidersStore } from '../store/sliders-store';
import { shownSliders } from './corrections-shown';
import { revertFrame, setKeyAtCurrentFrame } from '../timeline/timeline-controller';
import { playbackClock, timelineStore } from '../store/timeline-store';
import { formatFps, formatTimecode, parseFrameEntry } from '../timeline/timecode';

const subscribeClock = (onChange: () => void) => playbackClock.subscribe(onChange);

/** The current frame and play state, re-rendering only this small component on a clock tick. */
export function useClock(): { frame: number; playing: boolean } {
  const frame = useSyncExternalStore(subscribeClock, () => playbackClock.frame);
  const playing = useSyncExternalStore(subscribeClock, () => playbackClock.playing);
  return { frame, playing };
}

/**
 * The current frame as a field: type a frame number and Enter (or leave the field) goes there; Escape puts the
 * current frame back. While the field has the focus its arrows are its own (key-focus.ts: a text field).
 */
function FrameField({ frame, frameCount }: { frame: number; frameCount: number }) {
  const [text, setText] = useState(String(frame));
  const [editing, setEditing] = useState(false);
  // Escape blurs the field: that blur must not go to the frame typed.
  const cancelled = useRef(false);
  useEffect(() => {
    if (!editing) setText(String(frame));
  }, [frame, editing]);
  const go = () => {
    const to = parseFrameEntry(text, frameCount);
    setEditing(false);
    if (to === null) return setText(String(playbackClock.frame));
    playbackClock.pause();
    playbackClock.seek(to);
    setText(String(to));
  };
  return (
    <input
      className="frame-field"
      type="text"
      inputMode="numeric"
      value={text}
      size={Math.max(3, String(frameCount - 1).length)}
      aria-label="Frame number: type one and press Enter to go there"
      title="Type a frame number and press Enter to go there"
      data-testid="frame-field"
      onFocus={(e) => (setEditing(true), e.currentTarget.select())}
      onChange={(e) => (setEditing(true), setText(e.target.value))}
      onBlur={() => (cancelled.current ? (cancelled.current = false) : go())}
      onKeyDown={(e) => {
        if (e.key === 'Enter') {
          go();
          e.currentTarget.blur();
        } else if (e.key === 'Escape') {
          cancelled.current = true;
          setEditing(false);
          setText(String(playbackClock.frame));
          e.currentTarget.blur();
        }
        e.stopPropagation();
      }}
    />
  );
}

function FrameReadout() {
  const { frame } = useClock();
  const take = useStore(timelineStore, (s) => s.take);
  if (!take) return null;
  return (
    <>
      <span className="frame" data-testid="timeline-frame" data-frame={frame}>
        frame <FrameField frame={frame} frameCount={take.frameCount} /> / {take.frameCount - 1}
      </span>
      <span className="timecode" data-testid="timeline-timecode" title={`timecode at ${formatFps(take.fps)} fps`}>
        {formatTimecode(frame, take.fps, Math.max(0, take.startTime))}
      </span>
    </>
  );
}

function PlayButton() {
  const { playing } = useClock();
  return (
    <button type="button" onClick={() => playbackClock.toggle()} title="Play / pause (Space)" data-testid="timeline-play" aria-pressed={playing}>
      {playing ? '❚❚' : '▶'}
    </button>
  );
}

/**
 * The artist's pose not keyed yet (issue 31 item 5), like Maya's channel box: which sliders hold it over frame steps,
 * and the two ways out, key it here or discard it.
 */
function UnkeyedPose() {
  const unkeyed = useStore(shownSliders, (s) => s.unkeyed);  // a key takes it with its re-blend (corrections-shown.ts)
  const sliders = useStore(slidersStore, (s) => s.sliders);
  if (!unkeyed.length) return null;
  const names = unkeyed.map((i) => sliders[i]?.name ?? `#${i}`);
  const shown = names.length <= 2 ? names.join(', ') : `${names.slice(0, 2).join(', ')} +${names.length - 2}`;
  return (
    <span className="unkeyed-pose" data-testid="unkeyed-pose" data-count={names.length} title={`A pose not keyed yet, kept on these sliders over frame steps: ${names.join(', ')}. K keys it at the current frame; discard puts the curves back.`}>
      ● unkeyed: {shown}
      <button type="button" onClick={() => setKeyAtCurrentFrame()} data-testid="unkeyed-key">
        key (K)
      </button>
      <button type="button" onClick={() => revertFrame()} data-testid="unkeyed-discard">
        discard
      </button>
    </span>
  );
}

/** Transport row: play/pause, step, frame and timecode, and the viewer's display toggles. */
export function TimelineTransport() {
  const take = useStore(timelineStore, (s) => s.take);
  const showPoints = useStore(timelineStore, (s) => s.showPoints);
  const showResiduals = useStore(timelineStore, (s) => s.showResiduals);
  const residuals = useStore(timelineStore, (s) => s.residuals);
  return (
    <div className="timeline-transport">
      <button type="button" onClick={() => playbackClock.seek(0)} title="First frame (Home)">|◀</button>
      <button type="button" onClick={() => playbackClock.step(-1)} title="Previous frame (←, Shift: 10)">◀</button>
      <PlayButton />
      <button type="button" onClick={() => playbackClock.step(1)} title="Next frame (→, Shift: 10)">▶|</button>
      <FrameReadout />
      {take && <span className="muted take-source" title={`${take.fps} frames per second · ${take.source}`}>{formatFps(take.fps)} fps · {take.source}</span>}
      <UnkeyedPose />
      <TrackLegend />
      <label title="Show the tracked points and the fitted rig points together">
        <input type="checkbox" checked={showPoints} onChange={(e) => timelineStore.getState().setShowPoints(e.target.checked)} data-testid="timeline-show-points" />
        tracked + fitted points
      </label>
      <label title="Residual colours: the current frame's points coloured by their fit residual (how far each tracked point is from the rig's fitted point)">
        <input type="checkbox" checked={showResiduals} disabled={!residuals} onChange={(e) => timelineStore.getState().setShowResiduals(e.target.checked)} />
        colour by fit error
      </label>
      <button type="button" onClick={() => timelineStore.getState().resetView()} title="Show the whole take">fit view</button>
      <button type="button" onClick={() => openShortcutsHelp()} title="Keys and gestures (?)" aria-label="Keys and gestures" data-testid="help-open">
        ?
      </button>
    </div>
  );
}
