import { useEffect, useRef, useState } from 'react';
import { appController } from '../app/app-controller';
import { RigViewer } from '../viewer/rig-viewer';

/** Hosts the framework-free RigViewer; reports WebGL failure or a lost context as a message. */
export function ViewerPanel() {
  const host = useRef<HTMLDivElement>(null);
  const [failure, setFailure] = useState<string | null>(null);

  useEffect(() => {
    if (!host.current) return;
    let viewer: RigViewer;
    try {
      viewer = new RigViewer(host.current);
    } catch (error) {
      setFailure(error instanceof Error ? error.message : String(error));
      return;
    }
    viewer.onContextLost = () => setFailure('the WebGL context was lost (the GPU process restarted); reload the page');
    appController.attachViewer(viewer);
    return () => {
      appController.attachViewer(null);
      viewer.dispose();
    };
  }, []);

  return (
    <div className="viewer" ref={host} data-testid="viewer">
      {!failure && (
        <button type="button" className="viewer-frame" onClick={() => appController.viewer?.reframe()} title="Frame the face and the tracked points again (F)" data-testid="viewer-frame">
          frame view (F)
        </button>
      )}
      {failure && (
        <div className="viewer-message" role="alert" data-testid="viewer-error">
          The 3D view cannot be shown: {failure}
        </div>
      )}
    </div>
  );
}
