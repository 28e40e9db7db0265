// The frames of an MP4 or QuickTime video, read from its sample tables: each picture's presentation time in
// seconds, in order. A <video> element gives neither the frame count nor the frame times, and tracking a video must
// visit every frame exactly once (issue 15: "the frame count matches the video's"), so they come from the file.
//
// ISO/IEC 14496-12 (QuickTime shares the layout): moov → trak (handler 'vide') → mdia → mdhd (timescale) and
// minf → stbl → stts (decode time deltas), ctts (composition offsets: B-frames are presented later than decoded);
// trak → edts → elst (the edit list: an empty edit delays the track, the first media edit's media_time is the decode
// time shown at its start). Framework-free, no DOM.

export interface VideoFrameTable {
  /** Presentation time of each frame, seconds, ascending. */
  times: Float64Array;
  /** The mean rate over the track, frames per second. */
  fps: number;
  /** The video track's sample entry (its codec: 'avc1' H.264, 'hvc1'/'hev1' HEVC, …), when the file says. */
  codec?: string;
}

const CODEC_NAMES: Record<string, string> = {
  avc1: 'H.264', avc3: 'H.264', hvc1: 'HEVC (H.265)', hev1: 'HEVC (H.265)', vp09: 'VP9', av01: 'AV1', mp4v: 'MPEG-4 Part 2',
  apch: 'ProRes', apcn: 'ProRes', apcs: 'ProRes', apco: 'ProRes', ap4h: 'ProRes 4444', jpeg: 'Motion JPEG',
};

/** "HEVC (H.265) (hvc1)" for a sample entry, for messages. */
export function codecName(codec: string): string {
  return CODEC_NAMES[codec] ? `${CODEC_NAMES[codec]} (${codec})` : codec;
}

function sampleEntryOf(view: DataView, stbl: Box): string | undefined {
  const stsd = child(view, stbl, 'stsd');
  if (!stsd || stsd.end - stsd.start < 16) return undefined;
  const at = stsd.start + 12;
  return String.fromCharCode(view.getUint8(at), view.getUint8(at + 1), view.getUint8(at + 2), view.getUint8(at + 3));
}

interface Box {
  type: string;
  start: number; // first byte of the payload
  end: number;
}

function* boxes(view: DataView, start: number, end: number): Generator<Box> {
  let at = start;
  while (at + 8 <= end) {
    let size = view.getUint32(at);
    const type = String.fromCharCode(view.getUint8(at + 4), view.getUint8(at + 5), view.getUint8(at + 6), view.getUint8(at + 7));
    let header = 8;
    if (size === 1) {
      if (at + 16 > end) return;
      size = Number(view.getBigUint64(at + 8));
      header = 16;
    } else if (size === 0) {
      size = end - at;
    }
    if (size < header || at + size > end) return; // truncated: stop at the last whole box
    yield { type, start: at + header, end: at + size };
    at += size;
  }
}

function child(view: DataView, parent: Box, type: string): Box | null {
  for (const box of boxes(view, parent.start, parent.end)) if (box.type === type) return box;
  return null;
}

function path(view: DataView, parent: Box, types: string[]): Box | null {
  let box: Box | null = parent;
  for (const type of types) {
    if (!box) return null;
    box = child(view, box, type);
  }
  return box;
}

function handlerOf(view: DataView, trak: Box): string {
  const hdlr = path(view, trak, ['mdia', 'hdlr']);
  if (!hdlr || hdlr.end - hdlr.start < 12) return '';
  const at = hdlr.start + 8;
  return String.fromCharCode(view.getUint8(at), view.getUint8(at + 1), view.getUint8(at + 2), view.getUint8(at + 3));
}

function timescaleOf(view: DataView, box: Box | null): number {
  if (!box || box.end - box.start < 4) return 0;
  const at = box.start + (view.getUint8(box.start) === 1 ? 20 : 12);
  return at + 4 <= box.end ? view.getUint32(at) : 0;
}

/** Runs of (count, value) from stts or ctts. Composition offsets are read signed in either version, as demuxers do:
 *  QuickTime writers store negative offsets in version 0 tables too. */
function runs(view: DataView, box: Box | null, signed: boolean): [number, number][] {
  if (!box || box.end - box.start < 8) return [];
  const count = view.getUint32(box.start + 4);
  const out: [number, number][] = [];
  for (let i = 0; i < count; i++) {
    const at = box.start + 8 + i * 8;
    if (at + 8 > box.end) break;
    out.push([view.getUint32(at), signed ? view.getInt32(at + 4) : view.getUint32(at + 4)]);
  }
  return out;
}

/** The edit list's effect: a delay (movie seconds) before the track, and the media time its first media edit shows. */
function editOf(view: DataView, trak: Box, movieTimescale: number): { delay: number; mediaStart: number } {
  const elst = path(view, trak, ['edts', 'elst']);
  if (!elst || elst.end - elst.start < 8) return { delay: 0, mediaStart: 0 };
  const version = view.getUint8(elst.start);
  const count = view.getUint32(elst.start + 4);
  const entry = version === 1 ? 20 : 12;
  let delay = 0;
  for (let i = 0; i < count; i++) {
    const at = elst.start + 8 + i * entry;
    if (at + entry > elst.end) break;
    const duration = version === 1 ? Number(view.getBigUint64(at)) : view.getUint32(at);
    const mediaTime = version === 1 ? Number(view.getBigInt64(at + 8)) : view.getInt32(at + 4);
    if (mediaTime === -1) {
      delay += movieTimescale > 0 ? duration / movieTimescale : 0;
      continue;
    }
    return { delay, mediaStart: mediaTime };
  }
  return { delay, mediaStart: 0 };
}

/** The first video track's frame times, or null when the bytes are not an MP4/QuickTime file with one. */
export function readVideoFrameTable(bytes: ArrayBuffer): VideoFrameTable | null {
  const view = new DataView(bytes);
  const file: Box = { type: '', start: 0, end: bytes.byteLength };
  const moov = child(view, file, 'moov');
  if (!moov) return null;
  const movieTimescale = timescaleOf(view, child(view, moov, 'mvhd'));
  for (const trak of boxes(view, moov.start, moov.end)) {
    if (trak.type !== 'trak' || handlerOf(view, trak) !== 'vide') continue;
    const timescale = timescaleOf(view, path(view, trak, ['mdia', 'mdhd']));
    const stbl = path(view, trak, ['mdia', 'minf', 'stbl']);
    if (!(timescale > 0) || !stbl) return null;
    const deltas = runs(view, child(view, stbl, 'stts'), false);
    const offsets = runs(view, child(view, stbl, 'ctts'), true);
    const count = deltas.reduce((n, [c]) => n + c, 0);
    // Every frame takes at least a byte of the file: a table claiming more is broken, not a long video.
    if (count === 0 || count > bytes.byteLength) return null;
    const { delay, mediaStart } = editOf(view, trak, movieTimescale);
    const times = new Float64Array(count);
    // Composition offsets run beside the samples (a shorter table leaves the rest at 0).
    const offset = new Float64Array(count);
    let at = 0;
    for (const [n, value] of offsets) for (let k = 0; k < n && at < count; k++) offset[at++] = value;
    let decode = 0;
    let sample = 0;
    for (const [n, delta] of deltas) {
      for (let k = 0; k < n; k++, sample++) {
        times[sample] = delay + (decode + offset[sample] - mediaStart) / timescale;
        decode += delta;
      }
    }
    times.sort();
    const span = count > 1 ? times[count - 1] - times[0] : 0;
    const fps = span > 0 ? (count - 1) / span : decode > 0 ? timescale / decode : 0;
    // Two frames at one time, or a rate that is no rate: tables that do not describe a playable video.
    if (!(fps > 0 && Number.isFinite(fps)) || !times.every(Number.isFinite)) return null;
    for (let i = 1; i < count; i++) if (!(times[i] > times[i - 1])) return null;
    const codec = sampleEntryOf(view, stbl);
    return { times, fps, ...(codec ? { codec } : {}) };
  }
  return null;
}

/**
 * The time to seek to for frame i: the middle of its presentation interval, so a seek lands inside that frame
 * whatever rounding the decoder applies (the last frame's interval is taken as long as the one before it).
 */
export function frameSeekTime(table: VideoFrameTable, i: number): number {
  const { times } = table;
  const next = i + 1 < times.length ? times[i + 1] : times[i] + (i > 0 ? times[i] - times[i - 1] : 1 / (table.fps || 30));
  return (times[i] + next) / 2;
}

/** The frames to track: the file's own, or (no sample tables) one per 1/fps over the duration. */
export function framesToTrack(table: VideoFrameTable | null, duration: number, fps: number): VideoFrameTable {
  if (table) return table;
  const count = Math.max(1, Math.floor(duration * fps + 1e-6));
  return { times: Float64Array.from({ length: count }, (_, i) => i / fps), fps };
}

/** What a tracker is handed for a video: the frames to track (the file's own, else spaced at `fps` over its
 * duration; the first `maxFrames`) and the time each is seeked to, the middle of its interval. The app and the CLI
 * both track from this, so their takes are the same frames seeked the same way. */
export interface VideoSeekPlan {
  frames: VideoFrameTable;
  seekTimes: number[];
}

export function videoSeekPlan(table: VideoFrameTable | null, duration: number, fps: number, maxFrames = Infinity): VideoSeekPlan {
  const frames = framesToTrack(table, duration, fps);
  const count = Math.min(frames.times.length, maxFrames);
  return { frames, seekTimes: Array.from({ length: count }, (_, i) => frameSeekTime(frames, i)) };
}
