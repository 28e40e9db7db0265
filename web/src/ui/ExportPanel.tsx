import { useState } from 'react';
import { useStore } from 'zustand';
import { appController } from '../app/app-controller';
import { downloadFile } from '../export/download';
import { exportCurves, type ExportFormat, type ExportReport } from '../export/export-curves';
import { curvesJsonWriter, importCurvesFile } from '../timeline/curves-document';
import { correctionsSynced } from '../timeline/solve-controller';
import { timelineStore } from '../store/timeline-store';
import { Disclosure } from './Disclosure';
import { LabelledSelect } from './LabelledSelect';
import './Timeline.css';
import { FileButton } from './FileButton';

const LABELS: Record<ExportFormat, string> = {
  json: 'glissoir.curves JSON',
  csv: 'CSV (one column per slider)',
  glb: 'GLB with baked animation',
  livelink: 'Live Link Face CSV (ARKit rigs)',
};

function describe(report: ExportReport): string {
  const lines = [`${report.format}: ${report.frames} frames × ${report.sliders} sliders, ${(report.bytes / 1024).toFixed(1)} KiB`];
  if (report.reduction) {
    const r = report.reduction;
    lines.push(
      `reduced at ${r.tolerance}: ${r.totalKeys} keys, ${r.keysPerFrame.toFixed(3)} keys per slider-frame, largest error ${r.maxError.toExponential(2)}` +
        (r.maxErrorAt ? ` (${r.maxErrorAt.slider}, frame ${r.maxErrorAt.frame})` : ''),
    );
  }
  return [...lines, ...report.notes].join('\n');
}

/** Side panel: export the shown (corrected) curves in any format, optionally key-reduced; open curves back. */
export function ExportPanel() {
  // Whether there are curves, not the curves: a component holding them keeps a superseded generation alive (use-store-identity.ts).
  const hasCurves = useStore(timelineStore, (s) => s.curves !== null);
  const take = useStore(timelineStore, (s) => s.take);
  const [format, setFormat] = useState<ExportFormat>('json');
  const [reduce, setReduce] = useState(false);
  const [tolerance, setTolerance] = useState(0.005);
  const [message, setMessage] = useState<{ kind: 'info' | 'error'; text: string } | null>(null);

  const run = async () => {
    // A key edit still re-blending in the worker would leave the file with the new key but the old curves.
    await correctionsSynced();
    const curves = timelineStore.getState().curves;
    if (!curves) return;
    try {
      const rig = appController.rig;
      const base = (take?.source ?? rig?.name ?? 'take').replace(/\.[^.]+$/, '');
      const file = exportCurves(format, {
        curves,
        rig: rig ? { data: rig.data, fileName: rig.name, model: rig.model } : null,
        reduceTolerance: reduce ? tolerance : null,
        writeJson: curvesJsonWriter(),
        baseName: base,
      });
      downloadFile(file.fileName, file.mimeType, file.data);
      setMessage({ kind: 'info', text: `${file.fileName}\n${describe(file.report)}` });
    } catch (error) {
      setMessage({ kind: 'error', text: error instanceof Error ? error.message : String(error) });
    }
  };

  const open = async (file: File | undefined) => {
    if (!file) return;
    try {
      const note = importCurvesFile(file.name, await file.text());
      setMessage({ kind: 'info', text: note });
    } catch (error) {
      setMessage({ kind: 'error', text: error instanceof Error ? error.message : String(error) });
    }
  };

  return (
    <section className="panel" aria-label="Export" data-testid="export-panel">
      <h2>Export</h2>
      <LabelledSelect id="export-format" label="format" labels={LABELS} value={format} onChange={setFormat} testId="export-format" />
      <div className="row">
        <label>
          <input type="checkbox" checked={reduce} onChange={(e) => setReduce(e.target.checked)} /> reduce keys
        </label>
        <label title="largest error allowed per slider (slider units)">
          within <input type="number" min={0} step={0.001} value={tolerance} disabled={!reduce} onChange={(e) => setTolerance(Number(e.target.value))} />
        </label>
      </div>
      <div className="row">
        <button type="button" onClick={() => void run()} disabled={!hasCurves} data-testid="export-run">
          Export
        </button>
        <FileButton accept=".json,.csv" onChange={(e) => void open(e.target.files?.[0])} testId="curves-open" title="Open a glissoir.curves JSON or a curves CSV onto the timeline">
          open curves…
        </FileButton>
      </div>
      {/* Folded: only a studio with its own FBX rig needs it (issue 31 item 12). */}
      <Disclosure id="export-fbx" title="FBX onto your studio's rig">
        <p className="report" data-testid="export-fbx-hint">
          FBX onto your studio's own rig is made through Blender, which the app cannot run: export the glissoir.curves
          JSON, then <code>npx glissoir export --format fbx --rig RIG.fbx --curves C.json --out OUT.fbx</code>
          (docs/export.md).
        </p>
      </Disclosure>
      {message && (
        <p className={message.kind === 'error' ? 'report error' : 'report'} data-testid="export-report" role={message.kind === 'error' ? 'alert' : undefined}>
          {message.text}
        </p>
      )}
    </section>
  );
}
