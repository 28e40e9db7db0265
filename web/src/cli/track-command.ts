// `glissoir track VIDEO --out TAKE.json [--max-frames N] [--fps F]`: a face video tracked headless by the app's own
// tracker (track-video.ts), the take written as the MediaPipe JSON with face geometry the app saves; prints one JSON
// object (frames, faces, the frames without a face, frames/s), progress on stderr.
import { existsSync, writeFileSync } from 'node:fs';
import { basename, dirname, resolve } from 'node:path';
import { parseArgs } from 'node:util';
import { describeRanges } from '../tracking/tracked-take';
import { DEFAULT_TRACKER_MODE, TRACKER_MODES, type TrackerMode } from '../tracking/tracker-protocol';
import { trackVideoFile } from './track-video';

export const TRACK_USAGE = `usage: glissoir track VIDEO --out TAKE.json [--tracker refined|geometry] [--max-frames N] [--fps F]
  VIDEO            a face video Chromium decodes: H.264 MP4 or QuickTime (its sample tables give every frame), WebM
  --out FILE       the take: MediaPipe JSON with face geometry, as the app's tracker saves it (open it in the app,
                   or give it to glissoir solve --performance)
  --tracker MODE   refined (the default): Face Mesh's refined landmarks (lids, lips) unprojected through a camera
                   estimated for the take; geometry: its face geometry through its 63° camera (docs/tracking.md)
  --max-frames N   track only the first N frames
  --fps F          the rate of a video without sample tables (WebM); MP4 and QuickTime give their own`;

/** A whole number ≥ 1 from a flag, or undefined when the flag is absent. */
function positive(flag: string, text: string | undefined, integer: boolean): number | undefined {
  if (text === undefined) return undefined;
  const value = Number(text);
  if (!(value > 0 && Number.isFinite(value)) || (integer && !Number.isInteger(value))) throw new Error(`--${flag} "${text}": expected a ${integer ? 'whole ' : ''}number > 0`);
  return value;
}

/** Progress on stderr, every 5 s and at the end. */
export function trackProgress(name: string): (frames: number, total: number, framesPerSecond: number) => void {
  let last = 0;
  return (frames, total, framesPerSecond) => {
    const now = performance.now();
    if (frames < total && now - last < 5000) return;
    last = now;
    process.stderr.write(`glissoir track: ${name}: ${frames} / ${total} frames · ${framesPerSecond.toFixed(1)} frames/s\n`);
  };
}

export async function trackCommand(args: string[]): Promise<number> {
  let parsed;
  try {
    parsed = parseArgs({
      args,
      options: { out: { type: 'string' }, 'max-frames': { type: 'string' }, fps: { type: 'string' }, tracker: { type: 'string' }, help: { type: 'boolean' } },
      strict: true,
      allowPositionals: true,
    });
    if (parsed.values.help) {
      process.stdout.write(`${TRACK_USAGE}\n`);
      return 0;
    }
    if (parsed.positionals.length !== 1) throw new Error(parsed.positionals.length ? `one video at a time (got ${parsed.positionals.length})` : 'give the video to track');
    if (!parsed.values.out) throw new Error('--out is required');
  } catch (error) {
    process.stderr.write(`glissoir track: ${(error as Error).message}\n${TRACK_USAGE}\n`);
    return 2;
  }
  const { values, positionals } = parsed;
  let maxFrames, fps;
  try {
    maxFrames = positive('max-frames', values['max-frames'], true);
    fps = positive('fps', values.fps, false);
  } catch (error) {
    process.stderr.write(`glissoir track: ${(error as Error).message}\n${TRACK_USAGE}\n`);
    return 2;
  }
  const mode = (values.tracker ?? DEFAULT_TRACKER_MODE) as TrackerMode;
  if (!TRACKER_MODES.includes(mode)) {
    process.stderr.write(`glissoir track: --tracker "${values.tracker}": expected ${TRACKER_MODES.join(' or ')}\n${TRACK_USAGE}\n`);
    return 2;
  }
  const video = positionals[0];
  const out = resolve(values.out!);
  // Said before tracking, not after: a long video is not tracked for nothing.
  if (!existsSync(dirname(out))) {
    process.stderr.write(`glissoir track: --out ${values.out}: no folder ${dirname(out)}\n`);
    return 2;
  }
  const result = await trackVideoFile(video, { maxFrames, fps, mode, onProgress: trackProgress(basename(video)) });
  writeFileSync(out, result.json);
  const share = (100 * result.faces) / result.frames;
  const gaps = result.missing.length ? `; no face in frames ${describeRanges(result.missing)}` : '';
  process.stderr.write(`glissoir track: tracked ${result.frames} frames of ${basename(video)} in ${result.trackSeconds.toFixed(1)} s (${result.framesPerSecond.toFixed(1)} frames/s); a face in ${result.faces} (${share.toFixed(1)}%)${gaps}\n`);
  const round = (v: number, digits: number) => Number(v.toFixed(digits));
  const report = {
    video,
    out,
    tracker: mode,
    frames: result.frames,
    faces: result.faces,
    noFace: result.missing,
    width: result.width,
    height: result.height,
    fps: round(result.fps, 6),
    loadSeconds: round(result.loadSeconds, 2),
    trackSeconds: round(result.trackSeconds, 2),
    framesPerSecond: round(result.framesPerSecond, 2),
  };
  process.stdout.write(`${JSON.stringify(report)}\n`);
  return 0;
}
