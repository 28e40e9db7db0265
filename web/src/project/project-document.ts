// What a project is, decoded (the stores' own types): the rig it uses, the performance, the correspondence map, the
// solve settings, the correction keys and settings, and the solve's results. project-io.ts turns it into a
// .glissoir.json file and back. Free of React and three.js.
import type { EditableMap } from '../correspondence/map-editor';
import type { Performance } from '../domain/performance';
import type { SliderCurves } from '../export/slider-curves';
import type { CorrectionKey, CorrectionSettings } from '../store/corrections-store';
import type { SolveSettings } from '../store/timeline-store';

/**
 * The rig by reference, never its bytes: a demo rig is fetched again by id; a user's rig file must be opened again
 * (or found in the autosave database, which keeps its bytes) and must have the same SHA-256.
 */
export interface RigReference {
  kind: 'demo' | 'file';
  /** Demo id in rigs/index.json (kind "demo"). */
  id?: string;
  name: string;
  sha256: string;
  /** The NAME.rig.json the rig was opened with (a user's rig; a demo rig's sidecar comes with it). */
  sidecar?: { name: string; text: string };
}

/** The take's reference video, by name and SHA-256, and how it lines up with the take (store/video-store.ts). */
export interface VideoReference {
  name: string;
  sha256: string;
  fps: number;
  offsetFrames: number;
  layout?: 'split' | 'overlay';
  opacity?: number;
}

export interface ProjectDocument {
  rig: RigReference | null;
  /** The performance is embedded (its decoded points), so a project opens without the original take file. */
  performance: { demo: string | null; performance: Performance } | null;
  map: EditableMap | null;
  solveSettings: SolveSettings;
  corrections: { settings: CorrectionSettings; keys: CorrectionKey[] };
  /**
   * The solve's results: the automatic curves and, when keys were blended, the corrected ones (what is exported),
   * kept so a reopened project exports the same file before the solver has re-blended anything.
   */
  results: { solved: SliderCurves; residuals: Float32Array | null; rejected?: Int32Array | null; corrected: { values: Float64Array; mask: Float32Array | null } | null } | null;
  /** Absent: the document says nothing of a video (an older file, the autosave, which keeps the video itself). */
  video?: VideoReference | null;
}
