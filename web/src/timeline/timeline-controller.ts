// Wires the timeline outside React: the playback clock drives the rig through the sliders store (so the viewer and
// the slider panel show the frame), follows and leads the performance store's frame (the point cloud's scrubber),
// and turns the keyboard into transport and correction actions. React components only call these functions.
import { focusKind, homeResetsView } from '../app/key-focus';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { slidersStore } from '../store/sliders-store';
import { correctionsStore } from '../store/corrections-store';
import { playbackClock, timelineStore } from '../store/timeline-store';
import { PlaybackDriver, type SliderSink } from './playback-driver';

let namesFor: unknown = null;
let names: string[] = [];

const sliderSink: SliderSink = {
  names: () => {
    const sliders = slidersStore.getState().sliders;
    if (namesFor !== sliders) {
      names = sliders.map((s) => s.name);
      namesFor = sliders;
    }
    return names;
  },
  current: () => slidersStore.getState().values,
  write: (values) => slidersStore.getState().setValues(values),
  setUnkeyed: (sliders) => slidersStore.getState().setUnkeyed(sliders),
  // Not while live mode drives the sliders (holdTimelineForLive): the camera's pose is not the curves'.
  rest: () => {
    if (!liveHeld) slidersStore.getState().reset();
  },
};

let driver: PlaybackDriver | null = null;
let started = false;

/** Starts the wiring once (idempotent); returns nothing to dispose: it lives as long as the page. */
export function startTimeline(): void {
  if (started) return;
  started = true;
  driver = new PlaybackDriver(playbackClock, sliderSink, (frame) => {
    // Keep the point cloud on the same frame, without echoing back.
    if (performanceStore.getState().frame !== frame) performanceStore.getState().setFrame(frame);
  });
  timelineStore.subscribe((state, previous) => {
    if (state.curves !== previous.curves) driver?.setCurves(state.curves);
  });
  // A slider moved by the artist joins the unkeyed pose at once (its cue shows before the next frame step).
  slidersStore.subscribe((state, previous) => {
    if (state.values !== previous.values && !liveHeld) driver?.notePose();
  });
  // A frame chosen elsewhere (the point cloud's own scrubber) moves the playhead.
  performanceStore.subscribe((state, previous) => {
    if (state.frame !== previous.frame && state.frame !== playbackClock.frame) playbackClock.seek(state.frame);
    const performance = currentPerformance(state);
    if (performance && performance !== currentPerformance(previous)) {
      timelineStore.getState().setTake({
        frameCount: performance.frameCount,
        fps: performance.fps,
        startTime: performance.times[0] ?? 0,
        source: performance.source,
      });
      correctionsStore.getState().reset();
    }
  });
  const performance = currentPerformance(performanceStore.getState());
  if (performance && !timelineStore.getState().take) {
    timelineStore.getState().setTake({ frameCount: performance.frameCount, fps: performance.fps, startTime: performance.times[0] ?? 0, source: performance.source });
  }
}

/** The sliders store's current values in the curves' slider order (what a correction key records). */
export function currentValuesInCurveOrder(): Float64Array | null {
  const curves = timelineStore.getState().curves;
  if (!curves) return null;
  const { sliders, values } = slidersStore.getState();
  const index = new Map(sliders.map((s, i) => [s.name, i]));
  return Float64Array.from(curves.sliderNames, (name, j) => {
    const i = index.get(name);
    return i === undefined ? curves.values[playbackClock.frame * curves.sliderNames.length + j] : values[i];
  });
}

/** K: a correction key at the current frame with the slider panel's values. */
export function setKeyAtCurrentFrame(): boolean {
  const values = currentValuesInCurveOrder();
  if (!values) return false;
  playbackClock.pause();
  const frame = playbackClock.frame;
  // Show the curves the key changes, so its effect is in view.
  const { solved, selected } = timelineStore.getState();
  if (solved) {
    const n = solved.sliderNames.length;
    const changed = solved.sliderNames.filter((name, j) => Math.abs(values[j] - solved.values[frame * n + j]) > 0.01 && !selected.includes(name));
    if (changed.length) timelineStore.getState().setSelected([...changed, ...selected]);
  }
  correctionsStore.getState().setKey(frame, values);
  // The pose is the key's now: the next frame shows the curves.
  driver?.dropPose();
  return true;
}

let liveHeld: Float64Array | null = null;

/**
 * Live mode drives the sliders from the camera (app/live-controller.ts): while it does, playback pauses and the
 * values it writes are not the artist's pose; when it ends, the sliders go back to what they were before, so an
 * unkeyed pose the artist had is still there, and nothing on the timeline changed.
 */
export function holdTimelineForLive(on: boolean): void {
  if (on && !liveHeld) {
    playbackClock.pause();
    liveHeld = Float64Array.from(slidersStore.getState().values);
  } else if (!on && liveHeld) {
    const before = liveHeld;
    liveHeld = null;
    if (before.length === slidersStore.getState().sliders.length) slidersStore.getState().setValues(before);
  }
}

/** Re-applies the curves at the current frame to the rig, discarding the unkeyed pose. */
export function revertFrame(): void {
  driver?.discardPose();
}

/** What has the keyboard: text entry keeps every key; a slider keeps arrows and space but not K or undo. */
/**
 * Space: play/pause; ←/→: step (Shift: 10 frames); Home (unless the pointer is over the 3D view)/End; K: set a key; Ctrl+Z / Ctrl+Shift+Z: undo/redo — with
 * any control focused except a text field (the control's own use of the key is prevented).
 */
export function handleTimelineKey(event: KeyboardEvent): boolean {
  const focus = focusKind(event.target);
  if (focus === 'text' || !timelineStore.getState().take) return false;
  const mod = event.ctrlKey || event.metaKey;
  if (event.key === ' ' && !mod) playbackClock.toggle();
  else if (event.key === 'ArrowRight' && !mod) playbackClock.step(event.shiftKey ? 10 : 1);
  else if (event.key === 'ArrowLeft' && !mod) playbackClock.step(event.shiftKey ? -10 : -1);
  else if (event.key === 'Home' && !homeResetsView()) playbackClock.seek(0);
  else if (event.key === 'End') playbackClock.seek(playbackClock.frameCount - 1);
  else if ((event.key === 'k' || event.key === 'K') && !mod) setKeyAtCurrentFrame();
  else if (mod && (event.key === 'z' || event.key === 'Z')) {
    if (event.shiftKey) correctionsStore.getState().redo();
    else correctionsStore.getState().undo();
  } else if (mod && event.key === 'y') correctionsStore.getState().redo();
  else return false;
  event.preventDefault();
  return true;
}
