// A performance: K tracked 3D points over P frames (METHOD.md "Performance", tensor Ṽ of shape 3 x K x P),
// whatever file it came from. Free of React and three.js; produced by the importers in web/src/performance/.
//
// Conventions after import: metres, right-handed, Y up, the face looking toward +Z where the source's axes are
// known (importers convert camera frames such as OpenFace's Y-down). A missing sample is NaN in all three
// coordinates.

export interface Performance {
  /** Where it came from (file name), for messages. */
  source: string;
  /** Point names, K of them, unique. */
  pointNames: string[];
  /** Frames per second (given by the file or by the user). */
  fps: number;
  /** P */
  frameCount: number;
  /** Frame-major positions: frame t, point i, axis a at [(t * K + i) * 3 + a]. NaN marks a missing sample. */
  positions: Float32Array;
  /** Original frame numbers from the file (P), kept for messages and round trips. */
  frameNumbers: Int32Array;
  /** Time of each frame in seconds (P), starting wherever the file starts. */
  times: Float64Array;
  /** Known layout of the points, if recognised (e.g. "openface-68", "mediapipe-478"). */
  layout?: string;
  /** What the importer read and converted (units, axes, rate, trim, gap filling); absent when built in code. */
  conversion?: PerformanceConversion;
  /** The camera the points are in, when they are a video's (a face geometry take, read-mediapipe-json.ts): the
   *  points project onto the video's picture through it, to be drawn over the reference video. */
  camera?: PerformanceCamera;
}

/** A pinhole camera at the origin looking down −Z, Y up (the performance's own axes and metres). */
export interface PerformanceCamera {
  imageWidth: number;
  imageHeight: number;
  verticalFovDegrees: number;
}

/** The record of an import, so a user can see what was assumed and what was changed (docs/formats.md). */
export interface PerformanceConversion {
  /** Source format: "generic-csv", "openface-csv", "trc", "c3d", "mediapipe-json". */
  format: string;
  /** Length unit of the file's coordinates ("mm", "cm", "m", or "image-width" for MediaPipe). */
  sourceUnits: string;
  unitsFrom: 'file' | 'option' | 'format';
  /** Factor applied to the file's coordinates to get metres. */
  metresPerUnit: number;
  /** The file's up axis and the direction the face looks, as signed axes ("+z", "-y"); null when unknown. */
  sourceUp: string | null;
  sourceForward: string | null;
  axesFrom: 'file' | 'option' | 'format' | 'unknown';
  fpsFrom: 'file' | 'option' | 'format';
  /** Inclusive range of original frame numbers kept, or null when the whole take was kept. */
  trim: { first: number; last: number } | null;
  gapFill: 'none' | 'linear';
  /** Samples filled by gap filling (0 when gapFill is "none"). */
  filledSamples: number;
  /** What the importer noticed and worked around (header/row disagreements, assumed rates, …). */
  warnings: string[];
}

export function pointCount(p: Performance): number {
  return p.pointNames.length;
}

export function isMissing(p: Performance, frame: number, point: number): boolean {
  return Number.isNaN(p.positions[(frame * p.pointNames.length + point) * 3]);
}
