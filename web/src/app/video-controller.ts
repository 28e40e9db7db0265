// Opens the reference video: reads the file, hashes it (the project names it by content), lets the browser read its
// metadata (a file it cannot play is refused with its name and what failed, and the video already open stays), and
// measures its frame rate from the frames the browser presents (requestVideoFrameCallback: the media times of
// consecutive frames), since a <video> element does not say it.
import { sha256Hex } from '../project/content-hash';
import type { VideoReference } from '../project/project-document';
import { videoStore, type ReferenceVideo } from '../store/video-store';
import { readWebmFrameTable } from '../video/webm-frames';
import { codecName, readVideoFrameTable } from '../video/mp4-frames';

const VIDEO_FILE = /\.(mp4|m4v|webm|mov|mkv|ogv)$/i;
/** The rates cameras record at; a measured rate snaps to the nearest within 2%. */
const COMMON_RATES = [23.976, 24, 25, 29.97, 30, 48, 50, 59.94, 60, 90, 100, 120];

export function isVideoFile(file: File): boolean {
  return VIDEO_FILE.test(file.name) || file.type.startsWith('video/');
}

function mimeOf(name: string, given: string): string {
  if (given) return given;
  if (/\.webm$/i.test(name)) return 'video/webm';
  if (/\.mov$/i.test(name)) return 'video/quicktime';
  return 'video/mp4';
}

/** The metadata the browser reads, or an error naming what failed. */
function probe(url: string, name: string): Promise<{ duration: number; width: number; height: number; element: HTMLVideoElement }> {
  return new Promise((resolve, reject) => {
    const element = document.createElement('video');
    element.muted = true;
    element.preload = 'auto';
    element.playsInline = true;
    const fail = () => {
      const code = element.error?.code;
      const why = code === 4 ? 'this browser cannot play its format or codec' : code === 3 ? 'its data could not be decoded' : `the browser could not read it${element.error?.message ? ` (${element.error.message})` : ''}`;
      reject(new Error(`${name}: ${why}`));
    };
    element.onerror = fail;
    element.onloadedmetadata = () => {
      // Infinity: a WebM MediaRecorder wrote (no duration in its header); its frame times give it (openVideoBytes).
      if (!(element.duration > 0)) return reject(new Error(`${name}: the video has no duration the browser can read`));
      if (!element.videoWidth) return reject(new Error(`${name}: no picture (an audio-only file?)`));
      resolve({ duration: element.duration, width: element.videoWidth, height: element.videoHeight, element });
    };
    element.src = url;
  });
}

/** The video's rate from the media times of the frames presented over a short muted play; null when unknown. */
export async function measureFrameRate(element: HTMLVideoElement, frames = 12): Promise<number | null> {
  if (typeof element.requestVideoFrameCallback !== 'function') return null;
  const times: number[] = [];
  const done = new Promise<void>((resolve) => {
    const onFrame = (_now: number, meta: VideoFrameCallbackMetadata) => {
      times.push(meta.mediaTime);
      if (times.length >= frames) return resolve();
      element.requestVideoFrameCallback(onFrame);
    };
    element.requestVideoFrameCallback(onFrame);
    setTimeout(resolve, 3000); // a video that will not play: give up on measuring
  });
  try {
    await element.play();
  } catch {
    return null;
  }
  await done;
  element.pause();
  const steps = times.slice(1).map((t, i) => t - times[i]).filter((d) => d > 1e-4);
  if (steps.length < 3) return null;
  const step = Math.min(...steps); // a dropped frame doubles a step; the shortest is one frame
  const rate = 1 / step;
  const near = COMMON_RATES.find((r) => Math.abs(r - rate) / r < 0.02);
  return near ?? Math.round(rate * 100) / 100;
}

/** Opens `bytes` as the reference video; refused (an error naming the file) without touching the one open. */
export async function openVideoBytes(bytes: ArrayBuffer, name: string, type = '', sync?: { fps?: number; offsetFrames?: number }): Promise<ReferenceVideo> {
  const mime = mimeOf(name, type);
  const url = URL.createObjectURL(new Blob([bytes], { type: mime }));
  try {
    // The sample tables first: they name the codec when the browser cannot show the picture.
    const table = readVideoFrameTable(bytes) ?? readWebmFrameTable(bytes);
    const [sha256, meta] = await Promise.all([
      sha256Hex(bytes),
      probe(url, name).catch((error: Error) => {
        throw table?.codec && !/^avc/.test(table.codec)
          ? new Error(`${name}: its video is ${codecName(table.codec)}, which this browser cannot decode (it shows no picture); re-encode it as H.264 MP4, e.g. ffmpeg -i ${name} -c:v libx264 -crf 18 out.mp4`)
          : error;
      }),
    ]);
    // The project that named this video gives its rate and offset; else the rate is measured.
    const pending = videoStore.getState().pending;
    const named = pending && pending.sha256 === sha256 ? pending : null;
    // The file's own frame times when it has sample tables (exact, variable rates too); else the presented frames'.
    const fps = sync?.fps ?? named?.fps ?? table?.fps ?? (await measureFrameRate(meta.element)) ?? 30;
    meta.element.removeAttribute('src');
    meta.element.load();
    // A WebM from MediaRecorder (a live recording) says no duration (Infinity): its last frame's end is it.
    if (!Number.isFinite(meta.duration) && !table?.times.length) throw new Error(`${name}: the video has no duration the browser can read`);
    const duration = Number.isFinite(meta.duration) ? meta.duration : table!.times[table!.times.length - 1] + 1 / table!.fps;
    const video: ReferenceVideo = { name, sha256, type: mime, bytes, url, duration, width: meta.width, height: meta.height, frameTable: table };
    videoStore.getState().setVideo(video, fps);
    if (sync?.offsetFrames !== undefined) videoStore.getState().setSync({ offsetFrames: sync.offsetFrames });
    if (named) {
      videoStore.getState().setSync({ offsetFrames: named.offsetFrames, ...(named.layout ? { layout: named.layout } : {}), ...(named.opacity !== undefined ? { opacity: named.opacity } : {}) });
      videoStore.setState({ pending: null });
    }
    const how = sync?.fps ? '' : named ? ', offset and rate from the project' : table ? `, ${table.times.length} frames` : ' (measured)';
    videoStore.getState().setMessage({ kind: 'info', text: `${name}: ${meta.width}×${meta.height}, ${duration.toFixed(2)} s, ${Number(fps.toFixed(3))} fps${how}` });
    return video;
  } catch (error) {
    URL.revokeObjectURL(url);
    throw error;
  }
}

/** A video file picked or dropped: opened, or refused with a message (the video already open stays). */
export async function openVideoFile(file: File): Promise<boolean> {
  try {
    await openVideoBytes(await file.arrayBuffer(), file.name, file.type);
    return true;
  } catch (error) {
    const open = videoStore.getState().video;
    videoStore.getState().setMessage({ kind: 'error', text: `${(error as Error).message}${open ? ` — kept ${open.name}` : ''}` });
    return false;
  }
}

/** A face video shipped with the app (public/rigs/index.json `videos`): to try tracking without one's own. */
export interface DemoVideo {
  id: string;
  name: string;
  file: string;
  credit: string;
}

export async function listDemoVideos(): Promise<DemoVideo[]> {
  const response = await fetch('rigs/index.json');
  if (!response.ok) throw new Error(`rigs/index.json: HTTP ${response.status}`);
  return ((await response.json()) as { videos?: DemoVideo[] }).videos ?? [];
}

/** A demo video fetched and opened like a file (refused with a message, the open one kept). */
export async function openDemoVideo(entry: DemoVideo): Promise<boolean> {
  try {
    const response = await fetch(`rigs/${entry.file}`);
    if (!response.ok) throw new Error(`rigs/${entry.file}: HTTP ${response.status}`);
    return await openVideoFile(new File([await response.arrayBuffer()], entry.file, { type: 'video/mp4' }));
  } catch (error) {
    videoStore.getState().setMessage({ kind: 'error', text: (error as Error).message });
    return false;
  }
}

export function closeVideo(): void {
  videoStore.getState().setVideo(null);
  videoStore.getState().setMessage(null);
}

/**
 * A project's reference video: its sync applied when that video (same SHA-256) is open; else kept until the user
 * opens it. Returns a note for the user then (null when nothing is missing).
 */
export function applyVideoReference(ref: VideoReference): string | null {
  const s = videoStore.getState();
  if (s.video?.sha256 === ref.sha256) {
    s.setSync({ fps: ref.fps, offsetFrames: ref.offsetFrames, ...(ref.layout ? { layout: ref.layout } : {}), ...(ref.opacity !== undefined ? { opacity: ref.opacity } : {}) });
    return null;
  }
  videoStore.setState({ pending: ref });
  return `the project's reference video ${ref.name} is not open: open it (Reference video → Open video…) and its offset and rate come with it`;
}

/** The open video as the project names it, or null. */
export function videoReference(): VideoReference | null {
  const s = videoStore.getState();
  return s.video ? { name: s.video.name, sha256: s.video.sha256, fps: s.fps, offsetFrames: s.offsetFrames, layout: s.layout, opacity: s.opacity } : null;
}
