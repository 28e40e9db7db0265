import { useEffect, useRef, useState } from 'react';
import { useStore } from 'zustand';
import { appController } from '../app/app-controller';
import { appStore } from '../store/app-store';
import { RigViewer } from '../viewer/rig-viewer';

/** Hosts the framework-free RigViewer; reports WebGL failure or a lost context as a message. */
export function ViewerPanel() {
  const host = useRef<HTMLDivElement>(null);
  const [failure, setFailure] = useState<string | null>(null);
  const showPoints = useStore(appStore, (s) => s.showViewerPoints);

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
        <div className="viewer-tools">
          <button
            type="button"
            aria-pressed={showPoints}
            onClick={() => appStore.getState().setShowViewerPoints(!showPoints)}
            title="Show or hide the tracked points and bindings over the rig (P)"
            data-testid="viewer-points"
          >
            {showPoints ? 'hide points (P)' : 'show points (P)'}
          </button>
          <button type="button" onClick={() => appController.viewer?.reframe()} title="Frame the face and the tracked points again (F)" data-testid="viewer-frame">
            frame view (F)
          </button>
        </div>
      )}
      {failure && (
        <div className="viewer-message" role="alert" data-testid="viewer-error">
          The 3D view cannot be shown: {failure}
        </div>
      )}
    </div>
  );
}
