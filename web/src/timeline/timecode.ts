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

/**
 * A frame rate as people write it: at most three decimals, trailing zeros dropped ("23.976", "30", "29.97"); a
 * take's rate read off its timestamps is often 23.976024 (issue 31 item 12).
 */
export function formatFps(fps: number): string {
  return String(Number(fps.toFixed(3)));
}

/**
 * The frame a typed entry asks for, in [0, frameCount - 1], or null when it is not a number. Rounded: a frame is a
 * whole number; a number past either end goes to that end.
 */
export function parseFrameEntry(text: string, frameCount: number): number | null {
  const value = Number(text.trim());
  if (text.trim() === '' || !Number.isFinite(value)) return null;
  return Math.max(0, Math.min(Math.max(0, frameCount - 1), Math.round(value)));
}
