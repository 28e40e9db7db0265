// Frame numbers and timecodes at a take's frame rate. SMPTE-style non-drop timecode: the frame field counts at the
// nominal (rounded) rate, so 29.97 fps is labelled as 30 — what DCCs and Live Link Face display.

export interface Timecode {
  hours: number;
  minutes: number;
  seconds: number;
  frames: number;
  /** Fraction of a frame, [0, 1): Live Link Face's ".mmm" sub-frame. */
  subframe: number;
}

/** Nominal frame rate used for the timecode's frame field (≥ 1). */
export function nominalRate(fps: number): number {
  if (!(fps > 0) || !Number.isFinite(fps)) throw new Error(`timecode: frame rate must be positive, got ${fps}`);
  return Math.max(1, Math.round(fps));
}

/** Timecode of a time in seconds (≥ 0) at a frame rate. */
export function timecodeAt(seconds: number, fps: number): Timecode {
  const rate = nominalRate(fps);
  if (!(seconds >= 0)) throw new Error(`timecode: time must be ≥ 0 s, got ${seconds}`);
  // Count frames at the true rate, label them at the nominal one; the epsilon absorbs t = k/fps round-off.
  const exact = seconds * fps + 1e-6;
  const whole = Math.floor(exact);
  const subframe = Math.max(0, exact - whole - 1e-6);
  const frames = whole % rate;
  const totalSeconds = Math.floor(whole / rate);
  return {
    hours: Math.floor(totalSeconds / 3600),
    minutes: Math.floor(totalSeconds / 60) % 60,
    seconds: totalSeconds % 60,
    frames,
    subframe,
  };
}

const pad = (n: number, width = 2) => String(n).padStart(width, '0');

/** "HH:MM:SS:FF" for frame index `frame` of a take at `fps` starting at `startSeconds`. */
export function formatTimecode(frame: number, fps: number, startSeconds = 0): string {
  nominalRate(fps);
  const tc = timecodeAt(startSeconds + frame / fps, fps);
  return `${pad(tc.hours)}:${pad(tc.minutes)}:${pad(tc.seconds)}:${pad(tc.frames)}`;
}

/** Live Link Face's "HH:MM:SS:FF.mmm": the timecode plus the sub-frame fraction in thousandths. */
export function formatLiveLinkTimecode(seconds: number, fps: number): string {
  const tc = timecodeAt(seconds, fps);
  const milli = Math.min(999, Math.round(tc.subframe * 1000));
  return `${pad(tc.hours)}:${pad(tc.minutes)}:${pad(tc.seconds)}:${pad(tc.frames)}.${pad(milli, 3)}`;
}
