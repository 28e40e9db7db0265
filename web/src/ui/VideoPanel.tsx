import { useEffect, useRef, useState, type ChangeEvent } from 'react';
import { useStore } from 'zustand';
import { closeVideo, isVideoFile, openVideoFile } from '../app/video-controller';
import { startVideoAutosave } from '../app/video-autosave';
import { timelineStore } from '../store/timeline-store';
import { videoStore } from '../store/video-store';
import { VideoFollower } from '../video/video-follower';
import { videoFrameAt, type VideoSync } from '../video/video-sync';
import { useClock } from './TimelineTransport';
import { useFileDrop } from './use-file-drop';

/** The take's and the video's rates and the offset, as video-sync.ts takes them (null without a video or a take). */
function currentSync(): VideoSync | null {
  const v = videoStore.getState();
  const take = timelineStore.getState().take;
  if (!v.video || !take) return null;
  return { takeFps: take.fps, videoFps: v.fps, offsetFrames: v.offsetFrames, duration: v.video.duration };
}


/** The reference video on the stage, beside the rig (split) or over it (overlay), following the timeline's frame. */
export function VideoStage() {
  const video = useStore(videoStore, (s) => s.video);
  const layout = useStore(videoStore, (s) => s.layout);
  const opacity = useStore(videoStore, (s) => s.opacity);
  const element = useRef<HTMLVideoElement>(null);
  const [outside, setOutside] = useState(false);
  useEffect(() => {
    if (!video || !element.current) return;
    const follower = new VideoFollower(element.current, currentSync, () => setOutside(follower.outside));
    return () => follower.dispose();
  }, [video]);
  if (!video) return null;
  return (
    <div className={`video-stage ${layout}`} style={layout === 'overlay' ? { opacity } : undefined} data-testid="video-stage">
      <video ref={element} src={video.url} muted playsInline preload="auto" data-testid="reference-video" />
      {outside && <div className="video-outside">no video at this frame</div>}
    </div>
  );
}

/** Side panel: open or drop a video, line it up with the take (offset, rate), choose split or overlay. */
export function VideoPanel() {
  useEffect(() => void startVideoAutosave(), []);
  const video = useStore(videoStore, (s) => s.video);
  const fps = useStore(videoStore, (s) => s.fps);
  const offset = useStore(videoStore, (s) => s.offsetFrames);
  const layout = useStore(videoStore, (s) => s.layout);
  const opacity = useStore(videoStore, (s) => s.opacity);
  const message = useStore(videoStore, (s) => s.message);
  const take = useStore(timelineStore, (s) => s.take);
  const { frame } = useClock();
  const set = videoStore.getState().setSync;

  // A video file dropped anywhere opens here, before the rig drop zone sees it.
  useFileDrop(isVideoFile, (file) => void openVideoFile(file));

  const open = (event: ChangeEvent<HTMLInputElement>) => {
    const file = event.target.files?.[0];
    if (file) void openVideoFile(file);
    event.target.value = '';
  };
  const sync = video && take ? { takeFps: take.fps, videoFps: fps, offsetFrames: offset, duration: video.duration } : null;
  const shownFrame = sync ? videoFrameAt(frame, sync) : null;
  return (
    <section className="panel" aria-label="Reference video" data-testid="video-panel">
      <h2>Reference video</h2>
      <div className="row">
        <label className="file-button" title="Open the actor's video (MP4, WebM, MOV) to review the take against; or drop it on the page">
          {video ? 'Replace video…' : 'Open video…'}
          <input type="file" accept="video/*,.mp4,.webm,.mov,.m4v" onChange={open} data-testid="video-file-input" hidden />
        </label>
        {video && (
          <button type="button" onClick={() => closeVideo()} data-testid="video-close">
            close
          </button>
        )}
      </div>
      {video && (
        <>
          <div className="row">
            <label htmlFor="video-offset" title="The take frame the video's first frame shows (negative: the video starts before the take)">
              starts at take frame
            </label>
            <input id="video-offset" type="number" step={1} value={offset} onChange={(e) => Number.isFinite(Number(e.target.value)) && set({ offsetFrames: Math.round(Number(e.target.value)) })} data-testid="video-offset" />
          </div>
          <div className="row">
            <label htmlFor="video-fps" title="The video's frame rate (measured when it opened); the take's is its own">
              video fps
            </label>
            <input id="video-fps" type="number" min={1} step="any" value={fps} onChange={(e) => Number(e.target.value) > 0 && set({ fps: Number(e.target.value) })} data-testid="video-fps" />
          </div>
          <div className="row">
            <label htmlFor="video-layout">layout</label>
            <select id="video-layout" value={layout} onChange={(e) => set({ layout: e.target.value as 'split' | 'overlay' })} data-testid="video-layout">
              <option value="split">beside the rig</option>
              <option value="overlay">over the rig</option>
            </select>
          </div>
          {layout === 'overlay' && (
            <div className="row">
              <label htmlFor="video-opacity">opacity</label>
              <input id="video-opacity" type="range" min={0.1} max={1} step={0.05} value={opacity} onChange={(e) => set({ opacity: Number(e.target.value) })} />
            </div>
          )}
          <p className="report" data-testid="video-readout">
            {shownFrame !== null ? `take frame ${frame} shows video frame ${shownFrame} (${((shownFrame + 0.5) / fps).toFixed(3)} s)` : `take frame ${frame}: no video here`}
          </p>
        </>
      )}
      {message && (
        <p className={`report ${message.kind === 'error' ? 'error' : ''}`} data-testid="video-message">
          {message.text}
        </p>
      )}
    </section>
  );
}
