// The take's reference video (framework-free zustand store): the file as opened (name, content hash, bytes kept for
// the autosave), what the browser read of it, and how it lines up with the take (video/video-sync.ts).
import { createStore } from 'zustand/vanilla';
import type { VideoFrameTable } from '../video/mp4-frames';
import type { VideoSync } from '../video/video-sync';

export type VideoLayout = 'split' | 'overlay';

export interface ReferenceVideo {
  name: string;
  sha256: string;
  type: string;
  bytes: ArrayBuffer;
  /** An object URL of the bytes, for the <video> element (revoked when the video is replaced). */
  url: string;
  duration: number;
  width: number;
  height: number;
  /** The frames' presentation times from the file's sample tables (MP4/QuickTime), or null (video/mp4-frames.ts). */
  frameTable: VideoFrameTable | null;
}

export interface VideoState {
  video: ReferenceVideo | null;
  /** The video's frame rate: measured when it opened (video-controller.ts), or set by the user. */
  fps: number;
  /** The take frame the video's first frame shows. */
  offsetFrames: number;
  layout: VideoLayout;
  /** Overlay: the video's opacity over the rig. */
  opacity: number;
  message: { kind: 'info' | 'error'; text: string } | null;
  /** A project's video not open yet: its sync applies when the file with that SHA-256 is opened. */
  pending: { name: string; sha256: string; fps: number; offsetFrames: number; layout?: VideoLayout; opacity?: number } | null;
  setVideo(video: ReferenceVideo | null, fps?: number): void;
  setSync(sync: Partial<Pick<VideoState, 'fps' | 'offsetFrames' | 'layout' | 'opacity'>>): void;
  setMessage(message: VideoState['message']): void;
}

/** The take's and the video's rates and the offset, as video-sync.ts takes them (null without a video). The file's
 *  frame times count while the rate is the file's own; a rate the user typed over it is taken as it is. */
export function videoSyncOf(v: VideoState, takeFps: number): VideoSync | null {
  if (!v.video) return null;
  const table = v.video.frameTable;
  const frameTimes = table && Math.abs(table.fps - v.fps) <= 1e-6 * table.fps ? table.times : null;
  return { takeFps, videoFps: v.fps, offsetFrames: v.offsetFrames, duration: v.video.duration, frameTimes };
}

export const videoStore = createStore<VideoState>()((set, get) => ({
  video: null,
  fps: 30,
  offsetFrames: 0,
  layout: 'split',
  opacity: 0.5,
  message: null,
  pending: null,
  setVideo: (video, fps) => {
    const old = get().video;
    if (old && old.url !== video?.url && typeof URL.revokeObjectURL === 'function') URL.revokeObjectURL(old.url);
    set({ video, ...(fps ? { fps } : {}) });
  },
  setSync: (sync) => set(sync),
  setMessage: (message) => set({ message }),
}));
