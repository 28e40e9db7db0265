// What a format reader returns: the file's numbers in the file's own units and axes, before import-performance.ts
// converts units and axes, applies the frame rate, trims and fills gaps.
import type { LengthUnit, SignedAxis } from './import-options';

export type PerformanceFormat = 'generic-csv' | 'openface-csv' | 'trc' | 'c3d' | 'mediapipe-json';

export interface RawPerformance {
  format: PerformanceFormat;
  pointNames: string[];
  /** Frame-major, [(t * K + i) * 3 + a], in the file's units and axes; NaN marks a missing sample. Float64 so
   *  that cross-checks between formats (C3D against TRC) are not limited by float32 rounding. */
  positions: Float64Array;
  frameNumbers: Int32Array;
  /** Times in seconds as written in the file, or null when the file has none. */
  times: Float64Array | null;
  /** Frame rate stated by the file, or null. */
  fps: number | null;
  /** Length unit stated by the file, or null. */
  units: LengthUnit | null;
  /** Up axis and face direction stated by the file (C3D X_SCREEN/Y_SCREEN) or fixed by the format (OpenFace). */
  up: SignedAxis | null;
  forward: SignedAxis | null;
  axesFrom: 'file' | 'format' | 'unknown';
  layout?: string;
  /** For coordinates that are not a length (MediaPipe's image-width units): the unit's name and size in metres. */
  nonMetricUnit?: { name: string; metresPerUnit: number };
  /** The video camera the points are in (Face Mesh geometry), when known. */
  camera?: import('../domain/performance').PerformanceCamera;
  /** Things the reader noticed and worked around. */
  warnings: string[];
}
