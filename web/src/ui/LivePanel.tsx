// Live mode's controls (issue 29): start and stop the camera, pick one, capture the actor's neutral, record (R), the
// figures (frames/s, latency camera frame → rig drawn, the solve's time), what went wrong and the way back to the
// workspace; and the recordings a reload or crash interrupted, to open as takes or discard. LiveStage shows the
// camera with its tracked points beside the rig.
import { useEffect, useRef } from 'react';
import { useStore } from 'zustand';
import { liveController } from '../app/live-controller';
import { discardRecording, refreshInterrupted, restoreRecording } from '../app/live-recorder';
import { liveStore } from '../store/live-store';
import { projectToImage } from '../tracking/camera-projection';

export function LiveButton() {
  const phase = useStore(liveStore, (s) => s.phase);
  const on = phase !== 'off';
  return (
    <button
      type="button"
      className={on ? 'live-on' : undefined}
      onClick={() => void (on ? liveController.stop() : liveController.start())}
      title={on ? 'Leave live mode: back to the workspace (the take, curves and keys are as they were)' : 'Live: a camera drives the rig in real time; record a take (R)'}
      data-testid="live-toggle"
    >
      {on ? 'Leave live' : 'Live camera'}
    </button>
  );
}

export function LivePanel() {
  const phase = useStore(liveStore, (s) => s.phase);
  const message = useStore(liveStore, (s) => s.message);
  const figures = useStore(liveStore, (s) => s.figures);
  const cameras = useStore(liveStore, (s) => s.cameras);
  const deviceId = useStore(liveStore, (s) => s.deviceId);
  const capture = useStore(liveStore, (s) => s.capture);
  const identity = useStore(liveStore, (s) => s.identity);
  const recording = useStore(liveStore, (s) => s.recording);
  const interrupted = useStore(liveStore, (s) => s.interrupted);
  useEffect(() => void refreshInterrupted(), []);
  if (phase === 'off' && interrupted.length === 0) return null;
  const running = phase === 'capturing' || phase === 'live';
  return (
    <section className="panel live-panel" aria-label="Live" data-testid="live-panel" data-phase={phase}>
      <h2>Live</h2>
      {message && (
        <p className={message.kind === 'error' ? 'error' : 'note'} data-testid="live-message" role={message.kind === 'error' ? 'alert' : undefined}>
          {message.text}
        </p>
      )}
      {phase === 'error' && (
        <div className="row">
          <button type="button" onClick={() => void liveController.stop()} data-testid="live-back">
            Back to the workspace
          </button>
          <button type="button" onClick={() => void liveController.start()} data-testid="live-retry">
            Try again
          </button>
        </div>
      )}
      {running && (
        <>
          <div className="row">
            {cameras.length > 1 && (
              <select
                value={deviceId ?? ''}
                aria-label="camera"
                data-testid="live-camera"
                onChange={(e) => {
                  const id = e.target.value;
                  void liveController.stop().then(() => liveController.start(id));
                }}
              >
                {cameras.map((c) => (
                  <option key={c.deviceId} value={c.deviceId}>
                    {c.label}
                  </option>
                ))}
              </select>
            )}
            <button type="button" onClick={() => liveController.captureNeutral()} disabled={capture?.neutral === true} title="Hold a neutral face for about a second: it becomes the identity the live solve uses (as Neutral here offline)" data-testid="live-capture-neutral">
              {capture?.neutral ? `Capturing… ${capture.frames}/${capture.needed}` : 'Capture neutral'}
            </button>
            <button type="button" onClick={() => void liveController.toggleRecording()} disabled={recording.state === 'saving'} className={recording.state === 'recording' ? 'recording' : undefined} title="R: start or stop recording the camera and the tracked points; stopped, the recording opens as a take with its video" data-testid="live-record">
              {recording.state === 'recording' ? `Stop recording (R) ${recording.frames} frames, ${recording.seconds.toFixed(1)} s` : recording.state === 'saving' ? 'Saving…' : 'Record (R)'}
            </button>
          </div>
          <dl className="live-figures" data-testid="live-figures" data-fps={figures.trackFps.toFixed(2)} data-latency={figures.latencyMedianMs.toFixed(0)} data-solved={figures.framesSolved}>
            <dt>tracking</dt>
            <dd>{figures.trackFps.toFixed(1)} frames/s ({figures.trackMs.toFixed(0)} ms a frame)</dd>
            <dt>latency</dt>
            <dd>{figures.latencyMedianMs.toFixed(0)} ms camera → rig drawn (last {figures.latencyMs.toFixed(0)})</dd>
            <dt>solve</dt>
            <dd>{figures.solveMs.toFixed(2)} ms a frame{figures.filtered ? ', temporal filter' : ''}</dd>
            <dt>frames</dt>
            <dd>
              {figures.framesSolved} solved, {figures.framesWithoutFace} without a face; identity: {identity === 'neutral' ? 'captured neutral' : identity === 'stream' ? 'the frames so far' : 'capturing…'}
            </dd>
          </dl>
        </>
      )}
      {interrupted.length > 0 && (
        <div className="live-interrupted" data-testid="live-interrupted">
          <p className="note">A recording was interrupted (a reload or a crash); what was recorded is kept:</p>
          {interrupted.map((r) => (
            <div className="row" key={r.id}>
              <span>
                {r.name}: {r.frames} frames, {r.seconds.toFixed(1)} s
              </span>
              <button type="button" onClick={() => void restoreRecording(r.id)} data-testid="live-restore">
                Open as take
              </button>
              <button type="button" onClick={() => void discardRecording(r.id)} data-testid="live-discard">
                Discard
              </button>
            </div>
          ))}
        </div>
      )}
    </section>
  );
}

/** The camera beside the rig while live, with the tracked points over it. */
export function LiveStage() {
  const stream = useStore(liveStore, (s) => s.stream);
  const video = useRef<HTMLVideoElement>(null);
  const canvas = useRef<HTMLCanvasElement>(null);
  useEffect(() => {
    if (video.current) video.current.srcObject = stream;
  }, [stream]);
  useEffect(
    () =>
      liveController.onPoints((points, width, height, verticalFovDegrees) => {
        const c = canvas.current;
        if (!c) return;
        const w = c.clientWidth;
        const h = c.clientHeight;
        const ratio = window.devicePixelRatio || 1;
        if (c.width !== Math.round(w * ratio)) c.width = Math.round(w * ratio);
        if (c.height !== Math.round(h * ratio)) c.height = Math.round(h * ratio);
        const g = c.getContext('2d');
        if (!g) return;
        g.setTransform(ratio, 0, 0, ratio, 0, 0);
        g.clearRect(0, 0, w, h);
        let drawn = 0;
        if (points && width > 0) {
          const camera = { imageWidth: width, imageHeight: height, verticalFovDegrees };
          g.fillStyle = 'rgba(80, 220, 255, 0.85)';
          for (let i = 0; i < points.length; i += 3) {
            const uv = projectToImage(camera, points[i], points[i + 1], points[i + 2]);
            if (!uv) continue;
            g.fillRect(uv[0] * w - 1, uv[1] * h - 1, 2, 2);
            drawn++;
          }
        }
        c.dataset.points = String(drawn);
      }),
    [],
  );
  if (!stream) return null;
  return (
    <div className="video-stage split live-stage" data-testid="live-stage">
      <div className="video-frame">
        <video ref={video} muted playsInline autoPlay data-testid="live-video" />
        <canvas ref={canvas} className="tracked-points" data-testid="live-points" />
      </div>
    </div>
  );
}
