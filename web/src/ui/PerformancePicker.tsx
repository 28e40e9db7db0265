import { useEffect, useMemo, useState, type ChangeEvent } from 'react';
import { useStore } from 'zustand';
import { performanceController, type DemoPerformance } from '../app/performance-controller';
import { projectController } from '../app/project-controller';
import { isVideoFile, openVideoFile } from '../app/video-controller';
import { useFileDrop } from './use-file-drop';
import { currentPerformance, performanceStore } from '../store/performance-store';
import type { Performance } from '../domain/performance';
import { dropoutStatistics } from '../performance/dropout-statistics';
import { FileButton } from './FileButton';

const PERFORMANCE_FILE = /\.(csv|trc|c3d|json)$/i;
/** What "Open performance…" offers: the take files, and face videos (opened as the reference video, to track). */
const PERFORMANCE_ACCEPT = '.csv,.trc,.c3d,.json,.mp4,.m4v,.mov,.webm';
const isPerformanceFile = (f: File) => PERFORMANCE_FILE.test(f.name) && !/\.rig\.json$/i.test(f.name) && !/\.map\.json$/i.test(f.name);

/** "3.3% of samples missing (most: Unlabeled1, 99%)", or null for a complete take. */
function dropoutSummary(p: Performance): string | null {
  const d = dropoutStatistics(p);
  if (d.missingSamples === 0) return null;
  const worst = d.perPoint.reduce((a, b) => (b.fraction > a.fraction ? b : a));
  const pct = (x: number) => `${Number((100 * x).toPrecision(2))}%`;
  return `${pct(d.missingSamples / Math.max(1, d.frames * d.points))} of samples missing (most: ${worst.name}, ${pct(worst.fraction)})`;
}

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
  // What the tracking lost, said on import (the worst point by name): the solve skips missing samples.
  const dropout = useMemo(() => (status.state === 'loaded' ? dropoutSummary(status.performance) : null), [status]);
  let statusText = '';
  if (status.state === 'loading') statusText = `loading ${status.name}…`;
  if (status.state === 'loaded') statusText = `${status.performance.source}: ${status.performance.pointNames.length} points, ${status.performance.frameCount} frames${dropout ? `, ${dropout}` : ''}`;
  if (status.state === 'error') statusText = `${status.message} — ${status.previous ? `kept ${status.previous.source}` : 'no performance loaded'}`;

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
    // A face video is no take yet: it opens as the reference video of the take on screen, and the workflow bar
    // offers to track it into a take (issue 31 item 6); read as a take it showed its bytes.
    if (file && isVideoFile(file)) void openVideoFile(file);
    else if (file) void projectController.openPerformanceFile(file).then(() => setSelected(shownDemoId()));
    event.target.value = '';
  };

  return (
    <div className="performance-picker">
      <label>
        Performance{' '}
        {/* Cut to fit the top bar (app.css): the whole name is its tooltip. */}
        <select value={selected} onChange={chooseDemo} data-testid="demo-performance-select" title={demos.find((p) => p.id === selected)?.name ?? shown?.source ?? ''}>
          <option value="">{selected ? '' : (shown?.source ?? '—')}</option>
          {demos.map((p) => (
            <option key={p.id} value={p.id}>
              {p.name}
            </option>
          ))}
        </select>
      </label>
      <FileButton accept={PERFORMANCE_ACCEPT} onChange={openFile} testId="performance-file-input" title="A tracked take (OpenFace or generic CSV, TRC, C3D, MediaPipe JSON), or a face video (MP4, MOV, WebM) to track into one">
        Open performance…
      </FileButton>
      {/* Cut to fit the bar: the whole line is its tooltip, and an error is also shown in full over the stage. */}
      <span data-testid="performance-status" className={`performance-status ${status.state === 'error' ? 'error' : 'muted'}`} title={statusText}>
        {statusText}
      </span>
    </div>
  );
}
