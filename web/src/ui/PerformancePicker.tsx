import { useEffect, useState, type ChangeEvent } from 'react';
import { useStore } from 'zustand';
import { performanceController, type DemoPerformance } from '../app/performance-controller';
import { projectController } from '../app/project-controller';
import { useFileDrop } from './use-file-drop';
import { currentPerformance, performanceStore } from '../store/performance-store';

const PERFORMANCE_FILE = /\.(csv|trc|c3d|json)$/i;
const isPerformanceFile = (f: File) => PERFORMANCE_FILE.test(f.name) && !/\.rig\.json$/i.test(f.name) && !/\.map\.json$/i.test(f.name);

/** The picker's value for the take on screen: its demo id, or '' for a user's file. */
function shownDemoId(): string {
  return performanceController.demo && currentPerformance(performanceStore.getState()) ? performanceController.demo.id : '';
}

/**
 * Header control: choose a demo performance or open / drop a tracking file (OpenFace, generic CSV, TRC, C3D…). Over
 * solved curves or keys the project controller asks first; every replacement is undoable.
 */
export function PerformancePicker() {
  const [demos, setDemos] = useState<DemoPerformance[]>([]);
  const [selected, setSelected] = useState('');
  const status = useStore(performanceStore, (s) => s.status);
  const shown = useStore(performanceStore, (s) => currentPerformance(s));

  useEffect(() => {
    performanceController
      .listDemoPerformances()
      .then((list) => {
        setDemos(list.performances);
        const initial = list.performances.find((p) => p.id === list.default);
        if (initial) {
          setSelected(initial.id);
          void performanceController.loadDemoPerformance(initial);
        }
      })
      .catch((error: Error) => console.warn(`demo performances unavailable: ${error.message}`));
  }, []);

  // Tracking files dropped anywhere on the page are taken here, before the rig drop zone sees them.
  useFileDrop(isPerformanceFile, (file) => void projectController.openPerformanceFile(file).then(() => setSelected(shownDemoId())));

  // The picker names the take on screen once a load is over: the new one, or the one kept (a refused file, a
  // declined replacement), or the one an undo brought back.
  useEffect(() => {
    if (status.state !== 'loading') setSelected(shownDemoId());
  }, [status, shown]);

  const chooseDemo = (event: ChangeEvent<HTMLSelectElement>) => {
    const entry = demos.find((p) => p.id === event.target.value);
    setSelected(event.target.value);
    // Declined (or refused): the picker shows the take still on screen.
    if (entry) void projectController.openDemoPerformance(entry).then(() => setSelected(shownDemoId()));
  };
  const openFile = (event: ChangeEvent<HTMLInputElement>) => {
    const file = event.target.files?.[0];
    if (file) void projectController.openPerformanceFile(file).then(() => setSelected(shownDemoId()));
    event.target.value = '';
  };

  return (
    <div className="performance-picker">
      <label>
        Performance{' '}
        <select value={selected} onChange={chooseDemo} data-testid="demo-performance-select">
          <option value="">{selected ? '' : (shown?.source ?? '—')}</option>
          {demos.map((p) => (
            <option key={p.id} value={p.id}>
              {p.name}
            </option>
          ))}
        </select>
      </label>
      <label className="file-button">
        Open performance…
        <input type="file" accept=".csv,.trc,.c3d,.json" onChange={openFile} data-testid="performance-file-input" hidden />
      </label>
      <span data-testid="performance-status" className={`performance-status ${status.state === 'error' ? 'error' : 'muted'}`} title={status.state === 'error' ? status.message : undefined}>
        {status.state === 'loading' && `loading ${status.name}…`}
        {status.state === 'loaded' && `${status.performance.source}: ${status.performance.pointNames.length} points, ${status.performance.frameCount} frames`}
        {status.state === 'error' && `${status.message} — ${status.previous ? `kept ${status.previous.source}` : 'no performance loaded'}`}
      </span>
    </div>
  );
}
