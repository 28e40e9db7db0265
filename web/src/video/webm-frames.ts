// A WebM (Matroska) file's video frame times, from its blocks: what mp4-frames.ts reads from an MP4's sample tables,
// for the files the browser's MediaRecorder writes (a live recording, app/live-recorder.ts), so that such a video is
// locked to its take frame for frame too (video-sync.ts). MediaRecorder's WebM is "live": the Segment and its
// Clusters may have an unknown size and there are no Cues, so the file is read as a flat run of elements, entering
// the masters that hold what is needed. Framework-free.
import type { VideoFrameTable } from './mp4-frames';

const EBML = 0x1a45dfa3;
const SEGMENT = 0x18538067;
const INFO = 0x1549a966;
const TIMECODE_SCALE = 0x2ad7b1;
const TRACKS = 0x1654ae6b;
const TRACK_ENTRY = 0xae;
const TRACK_NUMBER = 0xd7;
const TRACK_TYPE = 0x83;
const CODEC_ID = 0x86;
const CLUSTER = 0x1f43b675;
const CLUSTER_TIMECODE = 0xe7;
const SIMPLE_BLOCK = 0xa3;
const BLOCK_GROUP = 0xa0;
const BLOCK = 0xa1;
/** Masters entered rather than skipped. */
const ENTERED = new Set([SEGMENT, INFO, TRACKS, TRACK_ENTRY, CLUSTER, BLOCK_GROUP]);

/** A variable-length integer at `at`: its value (the length marker removed unless `keepMarker`) and its length. */
function vint(bytes: Uint8Array, at: number, keepMarker: boolean): { value: number; length: number; unknown: boolean } | null {
  const first = bytes[at];
  if (first === undefined || first === 0) return null;
  let length = 1;
  while (!(first & (0x80 >> (length - 1)))) length++;
  if (at + length > bytes.length) return null;
  let value = keepMarker ? first : first & (0xff >> length);
  let allOnes = value === (0xff >> length);
  for (let i = 1; i < length; i++) {
    value = value * 256 + bytes[at + i];
    allOnes &&= bytes[at + i] === 0xff;
  }
  return { value, length, unknown: !keepMarker && allOnes };
}

function unsigned(bytes: Uint8Array, at: number, size: number): number {
  let v = 0;
  for (let i = 0; i < size; i++) v = v * 256 + bytes[at + i];
  return v;
}

/** The video track's frame times (seconds, ascending, from the first frame's 0 on), or null when the bytes are not a
 * WebM/Matroska file with a video track. */
export function readWebmFrameTable(buffer: ArrayBuffer): VideoFrameTable | null {
  const bytes = new Uint8Array(buffer);
  const head = vint(bytes, 0, true);
  if (!head || head.value !== EBML) return null;
  let scale = 1e6; // nanoseconds per timecode unit, Matroska's default
  let cluster = 0;
  let videoTrack = -1;
  let codec: string | undefined;
  let entry: { number: number; type: number; codec?: string } | null = null;
  const ticks: number[] = [];
  const endEntry = () => {
    if (entry && entry.type === 1 && videoTrack < 0) {
      videoTrack = entry.number;
      codec = entry.codec;
    }
    entry = null;
  };
  let at = 0;
  while (at < bytes.length) {
    const id = vint(bytes, at, true);
    if (!id) break;
    const size = vint(bytes, at + id.length, false);
    if (!size) break;
    const data = at + id.length + size.length;
    // A TrackEntry's children come right after it: the next entry or the first cluster ends it.
    if (id.value === CLUSTER) endEntry();
    if (id.value === TRACK_ENTRY) {
      endEntry();
      entry = { number: -1, type: 0 };
    }
    if (ENTERED.has(id.value)) {
      at = data;
      continue;
    }
    if (size.unknown) return null; // only the masters above may have an unknown size
    const end = data + size.value;
    if (end > bytes.length) break; // a file cut mid-element (a recording cut by a crash): what came before stands
    switch (id.value) {
      case TIMECODE_SCALE:
        scale = unsigned(bytes, data, size.value);
        break;
      case TRACK_NUMBER:
        if (entry) entry.number = unsigned(bytes, data, size.value);
        break;
      case TRACK_TYPE:
        if (entry) entry.type = unsigned(bytes, data, size.value);
        break;
      case CODEC_ID:
        if (entry) entry.codec = new TextDecoder().decode(bytes.subarray(data, end)).replace(/\0+$/, '');
        break;
      case CLUSTER_TIMECODE:
        endEntry();
        cluster = unsigned(bytes, data, size.value);
        break;
      case SIMPLE_BLOCK:
      case BLOCK: {
        endEntry();
        const track = vint(bytes, data, false);
        if (!track || track.value !== videoTrack) break;
        const rel = (bytes[data + track.length] << 8) | bytes[data + track.length + 1];
        ticks.push(cluster + (rel >= 0x8000 ? rel - 0x10000 : rel));
        break;
      }
    }
    at = end;
  }
  endEntry();
  if (videoTrack < 0 || ticks.length === 0) return null;
  ticks.sort((a, b) => a - b);
  const times = Float64Array.from(ticks, (t) => ((t - ticks[0]) * scale) / 1e9);
  const span = times[times.length - 1] - times[0];
  const fps = times.length > 1 && span > 0 ? (times.length - 1) / span : 30;
  return { times, fps, codec: codec ? codec.replace(/^V_/, '').toLowerCase() : undefined };
}
