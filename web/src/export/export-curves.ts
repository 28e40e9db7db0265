// One entry point for every export format, shared by the app's Export panel and the CLI: curves in, a named file
// and a report out (what was written, keys per frame and the largest error when reduced, notes).
import type { Rig } from '../rig/rig-model';
import { LIVE_LINK_ROTATIONS } from './arkit-names';
import { writeCurvesCsv } from './curves-csv';
import { bakeAnimationGlb } from './glb-bake';
import { expandKeys, reduceKeys, type KeyReduction } from './key-reduction';
import { writeLiveLinkCsv } from './livelink-csv';
import type { SliderCurves } from './slider-curves';

export const EXPORT_FORMATS = ['json', 'csv', 'glb', 'livelink'] as const;
export type ExportFormat = (typeof EXPORT_FORMATS)[number];

export function isExportFormat(value: string): value is ExportFormat {
  return (EXPORT_FORMATS as readonly string[]).includes(value);
}

export interface ExportRig {
  /** The rig file's bytes, as loaded (the GLB export appends to them). */
  data: ArrayBuffer;
  fileName: string;
  model: Rig;
}

export interface ExportInput {
  curves: SliderCurves;
  /** Needed by the GLB export. */
  rig?: ExportRig | null;
  /** Key reduction tolerance per slider (slider units); null or undefined: dense. */
  reduceTolerance?: number | null;
  /** The glissoir.curves JSON document for these curves (the curves module's writer); needed by the JSON export. */
  writeJson?: (curves: SliderCurves, reduction: KeyReduction | null) => string;
  /** Base name of the file to write, without extension. */
  baseName: string;
}

export interface ExportReport {
  format: ExportFormat;
  frames: number;
  sliders: number;
  bytes: number;
  /** Present when the export was reduced. */
  reduction: { tolerance: number; totalKeys: number; keysPerFrame: number; maxError: number; maxErrorAt: KeyReduction['maxErrorAt'] } | null;
  notes: string[];
}

export interface ExportedFile {
  fileName: string;
  mimeType: string;
  data: Uint8Array;
  report: ExportReport;
}

const EXTENSION: Record<ExportFormat, string> = { json: '.curves.json', csv: '.csv', glb: '.glb', livelink: '.livelink.csv' };
const MIME: Record<ExportFormat, string> = { json: 'application/json', csv: 'text/csv', glb: 'model/gltf-binary', livelink: 'text/csv' };

/** The dense curves that a reduction stands for (what an engine plays back from the keys). */
export function reducedCurves(curves: SliderCurves, reduction: KeyReduction): SliderCurves {
  const n = curves.sliderNames.length;
  const values = new Float64Array(curves.values.length);
  reduction.keys.forEach((keys, j) => {
    const dense = expandKeys(keys, curves.frameCount);
    for (let t = 0; t < curves.frameCount; t++) values[t * n + j] = dense[t];
  });
  return { ...curves, values };
}

export function exportCurves(format: ExportFormat, input: ExportInput): ExportedFile {
  const { curves } = input;
  const tolerance = input.reduceTolerance ?? null;
  if (tolerance !== null && !(tolerance >= 0)) throw new Error(`export: --reduce tolerance must be ≥ 0, got ${tolerance}`);
  const reduction = tolerance === null ? null : reduceKeys(curves, tolerance);
  const notes: string[] = [];
  let data: Uint8Array;
  const text = (s: string) => new TextEncoder().encode(s);
  switch (format) {
    case 'json': {
      if (!input.writeJson) throw new Error('export: no glissoir.curves writer was given for the JSON export');
      // Dense per-frame values as the format requires; with a reduction, those of the reduced curves.
      data = text(input.writeJson(reduction ? reducedCurves(curves, reduction) : curves, reduction));
      break;
    }
    case 'csv':
      // A CSV is dense by nature: with a reduction, it holds the reduced curves resampled at every frame.
      data = text(writeCurvesCsv(reduction ? reducedCurves(curves, reduction) : curves));
      if (reduction) notes.push('CSV rows are the reduced curves sampled at every frame');
      break;
    case 'livelink': {
      const result = writeLiveLinkCsv(reduction ? reducedCurves(curves, reduction) : curves);
      data = text(result.text);
      if (result.unmapped.length) notes.push(`${result.unmapped.length} non-ARKit slider(s) left out: ${result.unmapped.slice(0, 6).join(', ')}${result.unmapped.length > 6 ? ', …' : ''}`);
      if (result.missing.length) notes.push(`ARKit shape(s) with no slider, written as 0: ${result.missing.join(', ')}`);
      const zero = LIVE_LINK_ROTATIONS.filter((column) => !result.derivedRotations.includes(column));
      if (result.derivedRotations.includes('LeftEyeYaw')) notes.push('eye yaw and pitch derived from the eyeLook sliders');
      notes.push(`rotation column(s) written as 0: ${zero.join(', ')}`);
      break;
    }
    case 'glb': {
      if (!input.rig) throw new Error('export: the GLB export needs the rig file');
      const baked = bakeAnimationGlb(input.rig.data, input.rig.fileName, input.rig.model, curves, { reduction });
      data = new Uint8Array(baked.data);
      notes.push(`${baked.channels} animation channel(s), ${baked.samples} key(s) each`, ...baked.notes);
      break;
    }
  }
  return {
    fileName: `${input.baseName}${EXTENSION[format]}`,
    mimeType: MIME[format],
    data,
    report: {
      format,
      frames: curves.frameCount,
      sliders: curves.sliderNames.length,
      bytes: data.byteLength,
      reduction: reduction && {
        tolerance: reduction.tolerance,
        totalKeys: reduction.totalKeys,
        keysPerFrame: reduction.keysPerFrame,
        maxError: reduction.maxError,
        maxErrorAt: reduction.maxErrorAt,
      },
      notes,
    },
  };
}
