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
}

export function pointCount(p: Performance): number {
  return p.pointNames.length;
}

export function isMissing(p: Performance, frame: number, point: number): boolean {
  return Number.isNaN(p.positions[(frame * p.pointNames.length + point) * 3]);
}
