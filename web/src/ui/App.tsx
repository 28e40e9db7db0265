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
import { TimelineStrip } from './TimelineStrip';

export function App() {
  return (
    <div className="app">
      <header className="top-bar">
        <h1>Glissoir</h1>
        <RigPicker />
        <PerformancePicker />
        <HistoryButtons />
      </header>
      <main className="workspace">
        <ViewerErrorBoundary>
          <ViewerPanel />
        </ViewerErrorBoundary>
        <aside className="side-panel">
          {/* In the order of the work: the project, the rig, binding the points, solving, correcting (the keys and the
              sliders that pose them), exporting. */}
          <ProjectPanel />
          <RigInfoPanel />
          <CorrespondencePanel />
          <SolvePanel />
          <CorrectionPanel />
          <SliderPanel />
          <ExportPanel />
        </aside>
      </main>
      <TimelineStrip />
      <StatusBar />
      <RigDropZone />
      <ConfirmDialog />
      <ImportDialog />
      <ShortcutsHelp />
    </div>
  );
}
