import { useEffect, useRef, useState, type ChangeEvent } from 'react';
import { useStore } from 'zustand';
import { cancelTracking, lastTrackedTakeOnScreen, trackReferenceVideo } from '../app/tracking-controller';
import { closeVideo, isVideoFile, listDemoVideos, openDemoVideo, openVideoFile, type DemoVideo } from '../app/video-controller';
import { startVideoAutosave } from '../app/video-autosave';
import { downloadFile } from '../export/download';
import { currentPerformance, performanceStore } from '../store/performance-store';
import { trackingStore } from '../store/tracking-store';
import { projectToImage } from '../tracking/camera-projection';
import type { TrackerMode } from '../tracking/tracker-protocol';
import { timelineStore } from '../store/timeline-store';
import { videoStore, videoSyncOf } from '../store/video-store';
import { VideoFollower } from '../video/video-follower';
import { videoFrameAt, type VideoSync } from '../video/video-sync';
import { useClock } from './TimelineTransport';
import { useFileDrop } from './use-file-drop';
import { FileButton } from './FileButton';

/** The take's and the video's rates and the offset, as video-sync.ts takes them (null without a video or a take). */
function currentSync(): VideoSync | null {
  const take = timelineStore.getState().take;
  return take ? videoSyncOf(videoStore.getState(), take.fps) : null;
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
      <div className="video-frame">
        <video ref={element} src={video.url} muted playsInline preload="auto" data-testid="reference-video" />
        <TrackedPointsOverlay />
      </div>
      {outside && <div className="video-outside">no video at this frame</div>}
    </div>
  );
}

/** The take's points at the timeline's frame, drawn over the video through the take's camera (tracked takes). */
function TrackedPointsOverlay() {
  const canvas = useRef<HTMLCanvasElement>(null);
  const show = useStore(trackingStore, (s) => s.showPoints);
  const performance = useStore(performanceStore, (s) => currentPerformance(s));
  const { frame } = useClock();
  const camera = performance?.camera;
  useEffect(() => {
    const c = canvas.current;
    if (!c || !performance || !camera) return;
    const width = c.clientWidth;
    const height = c.clientHeight;
    const ratio = window.devicePixelRatio || 1;
    c.width = Math.round(width * ratio);
    c.height = Math.round(height * ratio);
    const g = c.getContext('2d');
    if (!g) return;
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.clearRect(0, 0, width, height);
    const K = performance.pointNames.length;
    const t = Math.min(Math.max(0, Math.round(frame)), performance.frameCount - 1);
    g.fillStyle = 'rgba(80, 220, 255, 0.85)';
    let drawn = 0;
    for (let i = 0; i < K; i++) {
      const at = (t * K + i) * 3;
      const uv = projectToImage(camera, performance.positions[at], performance.positions[at + 1], performance.positions[at + 2]);
      if (!uv) continue;
      g.fillRect(uv[0] * width - 1, uv[1] * height - 1, 2, 2);
      drawn++;
    }
    c.dataset.points = String(drawn);
    c.dataset.frame = String(t);
  });
  if (!show || !camera) return null;
  return <canvas ref={canvas} className="tracked-points" data-testid="tracked-points" />;
}

/** Tracking the open video into a take: the button, the progress with frames/s and cancel, what was found. */
function TrackingControls() {
  const phase = useStore(trackingStore, (s) => s.phase);
  const frames = useStore(trackingStore, (s) => s.frames);
  const total = useStore(trackingStore, (s) => s.total);
  const rate = useStore(trackingStore, (s) => s.framesPerSecond);
  const message = useStore(trackingStore, (s) => s.message);
  const show = useStore(trackingStore, (s) => s.showPoints);
  const lastTake = useStore(trackingStore, (s) => s.lastTake);
  const camera = useStore(performanceStore, (s) => currentPerformance(s)?.camera);
  useStore(performanceStore, (s) => s.status);
  const busy = phase === 'loading' || phase === 'tracking';
  const mode = useStore(trackingStore, (s) => s.mode);
  const save = async () => {
    if (!lastTake) return;
    downloadFile(lastTake.file.name, 'application/json', new Uint8Array(await lastTake.file.arrayBuffer()));
  };
  return (
    <>
      <div className="row">
        <button
          type="button"
          disabled={busy}
          onClick={() => void trackReferenceVideo()}
          title="Track the face in every frame of this video (MediaPipe Face Mesh, in this browser: nothing is sent anywhere) and open it as the take, in sync with the video"
          data-testid="video-track"
        >
          Track face → take
        </button>
        <label title="refined: Face Mesh's refined landmarks (lids and lips), unprojected through a camera estimated for the take; face geometry: its metric mesh through its 63° camera">
          tracker{' '}
          <select value={mode} disabled={busy} onChange={(e) => trackingStore.getState().set({ mode: e.target.value as TrackerMode })} data-testid="video-track-mode">
            <option value="refined">refined landmarks</option>
            <option value="geometry">face geometry</option>
          </select>
        </label>
        {busy && (
          <button type="button" onClick={cancelTracking} data-testid="video-track-cancel">
            cancel
          </button>
        )}
        {lastTake && lastTrackedTakeOnScreen() && !busy && (
          <button type="button" onClick={() => void save()} title="Save the tracked points as MediaPipe JSON (opens again as a take)" data-testid="video-track-save">
            save points…
          </button>
        )}
      </div>
      {busy && (
        <p className="report" data-testid="video-track-progress">
          <progress max={total || 1} value={frames} /> {phase === 'loading' ? 'loading the tracker…' : `${frames} / ${total} frames · ${rate.toFixed(1)} frames/s`}
        </p>
      )}
      {message && (
        <p className={`report ${message.kind === 'error' ? 'error' : ''}`} data-testid="video-track-message">
          {message.text}
        </p>
      )}
      {camera && (
        <label className="row" title="Draw the take's points over the video, through the camera they were tracked with">
          <input type="checkbox" checked={show} onChange={(e) => trackingStore.getState().set({ showPoints: e.target.checked })} data-testid="video-points" />
          points over the video
        </label>
      )}
    </>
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

  const [demos, setDemos] = useState<DemoVideo[]>([]);
  useEffect(() => {
    listDemoVideos().then(setDemos, () => setDemos([]));
  }, []);

  // A video file dropped anywhere opens here, before the rig drop zone sees it.
  useFileDrop(isVideoFile, (file) => void openVideoFile(file));

  const open = (event: ChangeEvent<HTMLInputElement>) => {
    const file = event.target.files?.[0];
    if (file) void openVideoFile(file);
    event.target.value = '';
  };
  const sync = take ? videoSyncOf(videoStore.getState(), take.fps) : null;
  const shownFrame = sync ? videoFrameAt(frame, sync) : null;
  const shownTime = sync && shownFrame !== null ? (sync.frameTimes?.[shownFrame] ?? shownFrame / fps) : 0;
  return (
    <section className="panel" aria-label="Reference video" data-testid="video-panel">
      <h2>Reference video</h2>
      <div className="row">
        <FileButton accept="video/*,.mp4,.webm,.mov,.m4v" onChange={open} testId="video-file-input" title="Open the actor's video (MP4, WebM, MOV) to review the take against; or drop it on the page">
          {video ? 'Replace video…' : 'Open video…'}
        </FileButton>
        {!video && demos.length > 0 && (
          <select
            value=""
            onChange={(e) => {
              const demo = demos.find((d) => d.id === e.target.value);
              if (demo) void openDemoVideo(demo);
            }}
            title="A face video shipped with the app, to try tracking (credits in rigs/CREDITS.md)"
            aria-label="demo video"
            data-testid="video-demo-select"
          >
            <option value="">or a demo video…</option>
            {demos.map((d) => (
              <option key={d.id} value={d.id} title={d.credit}>
                {d.name}
              </option>
            ))}
          </select>
        )}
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
          <TrackingControls />
          <p className="report" data-testid="video-readout">
            {shownFrame !== null ? `take frame ${frame} shows video frame ${shownFrame} (${shownTime.toFixed(3)} s)` : `take frame ${frame}: no video here`}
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
