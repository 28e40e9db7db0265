import { RigDropZone } from './RigDropZone';
import { RigInfoPanel } from './RigInfoPanel';
import { RigPicker } from './RigPicker';
import { PerformancePicker } from './PerformancePicker';
import { ProjectPanel } from './ProjectPanel';
import { CorrespondencePanel } from './CorrespondencePanel';
import { SliderPanel } from './SliderPanel';
import { StatusBar } from './StatusBar';
import { CorrectionPanel } from './CorrectionPanel';
import { SolvePanel } from './SolvePanel';
import { ExportPanel } from './ExportPanel';
import { ViewerErrorBoundary } from './ViewerErrorBoundary';
import { ViewerPanel } from './ViewerPanel';
import { ConfirmDialog } from './ConfirmDialog';
import { HistoryButtons } from './HistoryButtons';
import { ImportDialog } from './ImportDialog';
import { ShortcutsHelp } from './ShortcutsHelp';
import { NoticeBar } from './NoticeBar';
import { WorkflowBar } from './WorkflowBar';
import { FileGuide } from './FileGuide';
import { VideoPanel, VideoStage } from './VideoPanel';
import { useStore } from 'zustand';
import { videoStore } from '../store/video-store';
import { TimelineStrip } from './TimelineStrip';
import { Splitter } from './Splitter';
import { layoutStore } from '../store/layout-store';
import { liveStore } from '../store/live-store';
import { LiveButton, LivePanel, LiveStage } from './LivePanel';

/** The rig, and the reference video beside it (split) or over it (overlay). */
function Stage() {
  const live = useStore(liveStore, (s) => s.stream !== null);
  const layout = useStore(videoStore, (s) => (live ? 'split' : s.video ? s.layout : 'none'));
  return (
    <div className={`stage stage-${layout}`} data-testid="stage">
      <NoticeBar />
      <ViewerErrorBoundary>
        <ViewerPanel />
      </ViewerErrorBoundary>
      {live ? <LiveStage /> : <VideoStage />}
    </div>
  );
}

export function App() {
  const sideWidth = useStore(layoutStore, (s) => s.sideWidth);
  const plotHeight = useStore(layoutStore, (s) => s.plotHeight);
  return (
    <div className="app" style={{ ['--side-width' as string]: `${sideWidth}px`, ['--plot-height' as string]: `${plotHeight}px` }}>
      <header className="top-bar">
        <h1>Glissoir</h1>
        <RigPicker />
        <PerformancePicker />
        <HistoryButtons />
        <LiveButton />
      </header>
      <main className="workspace">
        <Stage />
        <Splitter size="sideWidth" orientation="vertical" grow={-1} label="side panel width" />
        <aside className="side-panel">
          <LivePanel />
          <WorkflowBar />
          {/* In the order of the work: what each file opens, the project, the rig, the take's reference video (or the video to track
              into a take), binding the points, solving, correcting (the keys and the sliders that pose them), exporting. Each step's
              rarely needed settings are folded (Disclosure.tsx), so the panel is short enough to reach every step (e2e/layout.spec.ts). */}
          <FileGuide />
          <ProjectPanel />
          <RigInfoPanel />
          <VideoPanel />
          <CorrespondencePanel />
          <SolvePanel />
          <CorrectionPanel />
          <SliderPanel />
          <ExportPanel />
        </aside>
      </main>
      <Splitter size="plotHeight" orientation="horizontal" grow={-1} label="curve editor height" />
      <TimelineStrip />
      <StatusBar />
      <RigDropZone />
      <ConfirmDialog />
      <ImportDialog />
      <ShortcutsHelp />
    </div>
  );
}
