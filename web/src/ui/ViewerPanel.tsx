import { useEffect, useRef, useState } from 'react';
import { useStore } from 'zustand';
import { appController } from '../app/app-controller';
import { headMotionNode } from '../app/head-motion';
import { appStore } from '../store/app-store';
import { timelineStore } from '../store/timeline-store';
import { RigViewer } from '../viewer/rig-viewer';

/** Hosts the framework-free RigViewer; reports WebGL failure or a lost context as a message. */
export function ViewerPanel() {
  const host = useRef<HTMLDivElement>(null);
  const [failure, setFailure] = useState<string | null>(null);
  const showPoints = useStore(appStore, (s) => s.showViewerPoints);
  const showHead = useStore(appStore, (s) => s.showHeadMotion);
  useStore(appStore, (s) => s.rig);
  // The head-motion toggle, when the curves carry the head's rotation and the rig has a head to turn (issue 31 item 4).
  const hasHead = useStore(timelineStore, (s) => !!s.curves?.head);
  const headNode = hasHead && appController.rig ? headMotionNode(appController.rig.model) : null;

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
          {headNode && (
            <button
              type="button"
              aria-pressed={showHead}
              onClick={() => appStore.getState().setShowHeadMotion(!showHead)}
              title={`Turn the head with the actor's head rotation the solve found at each frame (on ${headNode.reason}, as the GLB export bakes it), or keep it still`}
              data-testid="viewer-head"
            >
              {showHead ? 'head motion: on' : 'head motion: off'}
            </button>
          )}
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
