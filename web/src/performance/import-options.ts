// The choices a user can make when importing a performance. Every default is written here and documented in
// docs/formats.md; each override is recorded in Performance.conversion.
import type { PerformanceFormat } from './raw-performance';

export type LengthUnit = 'mm' | 'cm' | 'm';
export type SignedAxis = '+x' | '-x' | '+y' | '-y' | '+z' | '-z';
export type GapFill = 'none' | 'linear';

export interface ImportOptions {
  /** Force a format instead of detecting it from the file name and content. */
  format?: PerformanceFormat;
  /** Override the file's length unit (or supply it when the file has none). */
  units?: LengthUnit;
  /** The file's up axis, overriding what the file says. */
  up?: SignedAxis;
  /** The direction the face looks in the file's axes, overriding what the file says. */
  forward?: SignedAxis;
  /** Frames per second, overriding the file's rate (needed when a generic CSV has no time column). */
  fps?: number;
  /** Keep only original frame numbers first..last (inclusive); either end may be omitted. */
  trim?: { first?: number; last?: number };
  /** Fill interior gaps of each point ('linear'), or leave missing samples as NaN ('none', the default). */
  fillGaps?: GapFill;
  /** OpenFace: rows whose confidence is below this are missing (success = 0 rows always are). */
  minConfidence?: number;
  /** Drop a "Subject:" prefix from point names (Vicon's C3D labels with SUBJECTS:USES_PREFIXES = 1). */
  stripSubjectPrefix?: boolean;
  /** C3D: read the coordinates of samples whose residual word is negative (flagged invalid) when they are not all 0. */
  keepInvalidC3d?: boolean;
}

export const IMPORT_DEFAULTS = {
  fillGaps: 'none' as GapFill,
  /** OpenFace's own tracking-success threshold is 0.75 confidence (its FaceAnalyser skips AUs below it). */
  minConfidence: 0.75,
  keepInvalidC3d: false,
};

export const LENGTH_UNITS: readonly LengthUnit[] = ['mm', 'cm', 'm'];
export const SIGNED_AXES: readonly SignedAxis[] = ['+x', '-x', '+y', '-y', '+z', '-z'];

export const METRES_PER_UNIT: Record<LengthUnit, number> = { mm: 0.001, cm: 0.01, m: 1 };

/** Reads a unit as written in files ("mm", "MM", " millimeters") or returns null. */
export function parseLengthUnit(text: string): LengthUnit | null {
  const t = text.trim().toLowerCase();
  if (t === 'mm' || t === 'millimeter' || t === 'millimeters' || t === 'millimetre' || t === 'millimetres') return 'mm';
  if (t === 'cm' || t === 'centimeter' || t === 'centimeters' || t === 'centimetre' || t === 'centimetres') return 'cm';
  if (t === 'm' || t === 'meter' || t === 'meters' || t === 'metre' || t === 'metres') return 'm';
  return null;
}

/** Reads "+y", "y", "-Z", "Y+" style axes or returns null. */
export function parseSignedAxis(text: string): SignedAxis | null {
  const t = text.trim().toLowerCase();
  const m = /^([+-]?)([xyz])([+-]?)$/.exec(t);
  if (!m || (m[1] && m[3])) return null;
  const sign = m[1] || m[3] || '+';
  return `${sign}${m[2]}` as SignedAxis;
}

/** Parses "a:b", "a:" or ":b" (original frame numbers, inclusive). */
export function parseTrim(text: string): { first?: number; last?: number } {
  const m = /^\s*(-?\d+)?\s*:\s*(-?\d+)?\s*$/.exec(text);
  if (!m || (m[1] === undefined && m[2] === undefined)) {
    throw new Error(`trim "${text}": expected FIRST:LAST frame numbers (either may be omitted), e.g. 100:400`);
  }
  const first = m[1] === undefined ? undefined : Number(m[1]);
  const last = m[2] === undefined ? undefined : Number(m[2]);
  if (first !== undefined && last !== undefined && last < first) {
    throw new Error(`trim "${text}": the last frame ${last} is before the first frame ${first}`);
  }
  return { first, last };
}
