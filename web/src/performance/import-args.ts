// Command-line flags for importing a performance, shared by every CLI command that reads one
// (`glissoir performance`, the solve command): --performance P [--format F] [--units U] [--fps N] [--trim a:b]
// [--up AXIS] [--forward AXIS] [--fill-gaps none|linear] [--min-confidence C] [--keep-invalid].
import {
  type ImportOptions,
  LENGTH_UNITS,
  parseLengthUnit,
  parseSignedAxis,
  parseTrim,
  SIGNED_AXES,
} from './import-options';
import type { PerformanceFormat } from './raw-performance';

export const PERFORMANCE_FLAGS = {
  performance: { type: 'string' },
  format: { type: 'string' },
  units: { type: 'string' },
  fps: { type: 'string' },
  trim: { type: 'string' },
  up: { type: 'string' },
  forward: { type: 'string' },
  'fill-gaps': { type: 'string' },
  'min-confidence': { type: 'string' },
  'keep-invalid': { type: 'boolean' },
  'strip-prefix': { type: 'boolean' },
} as const;

export const PERFORMANCE_FLAGS_USAGE = `  --performance FILE     .csv (generic or OpenFace 2.x), .trc, .c3d or MediaPipe .json
  --format F             force generic-csv | openface-csv | trc | c3d | mediapipe-json
  --units mm|cm|m        the file's length unit (overrides the file)
  --fps N                frames per second (needed for a generic CSV without a time column)
  --trim A:B             keep original frame numbers A..B (either may be omitted)
  --up AXIS --forward AXIS   the file's up axis and face direction, e.g. --up +z --forward -y
  --fill-gaps none|linear    fill interior gaps (default none)
  --min-confidence C     OpenFace: rows below this confidence are missing (default 0.75)
  --keep-invalid         C3D: read samples flagged invalid when not (0, 0, 0)
  --strip-prefix         drop "Subject:" prefixes from marker names`;

/** node:util parseArgs takes "-y" after --up/--forward for a flag: glue such values on ("--forward=-y") first. */
export function joinAxisArguments(args: string[]): string[] {
  const out: string[] = [];
  for (let i = 0; i < args.length; i++) {
    if ((args[i] === '--up' || args[i] === '--forward') && /^-[xyzXYZ]$/.test(args[i + 1] ?? '')) {
      out.push(`${args[i]}=${args[i + 1]}`);
      i++;
    } else {
      out.push(args[i]);
    }
  }
  return out;
}

const FORMATS: Record<string, PerformanceFormat> = {
  'generic-csv': 'generic-csv',
  csv: 'generic-csv',
  'openface-csv': 'openface-csv',
  openface: 'openface-csv',
  trc: 'trc',
  c3d: 'c3d',
  'mediapipe-json': 'mediapipe-json',
  mediapipe: 'mediapipe-json',
};

type FlagValues = { [K in keyof typeof PERFORMANCE_FLAGS]?: (typeof PERFORMANCE_FLAGS)[K]['type'] extends 'boolean' ? boolean : string };

/** ImportOptions from parsed flags; throws naming the flag and its accepted values. */
export function importOptionsFromFlags(values: FlagValues): ImportOptions {
  const options: ImportOptions = {};
  if (values.format !== undefined) {
    const format = FORMATS[values.format.toLowerCase()];
    if (!format) throw new Error(`--format "${values.format}": expected one of ${Object.keys(FORMATS).join(', ')}`);
    options.format = format;
  }
  if (values.units !== undefined) {
    const unit = parseLengthUnit(values.units);
    if (!unit) throw new Error(`--units "${values.units}": expected ${LENGTH_UNITS.join(', ')}`);
    options.units = unit;
  }
  if (values.fps !== undefined) {
    const fps = Number(values.fps);
    if (!(fps > 0) || !Number.isFinite(fps)) throw new Error(`--fps "${values.fps}": expected a positive number`);
    options.fps = fps;
  }
  if (values.trim !== undefined) options.trim = parseTrim(values.trim);
  for (const key of ['up', 'forward'] as const) {
    const text = values[key];
    if (text === undefined) continue;
    const axis = parseSignedAxis(text);
    if (!axis) throw new Error(`--${key} "${text}": expected one of ${SIGNED_AXES.join(', ')}`);
    options[key] = axis;
  }
  const fill = values['fill-gaps'];
  if (fill !== undefined) {
    if (fill !== 'none' && fill !== 'linear') throw new Error(`--fill-gaps "${fill}": expected none or linear`);
    options.fillGaps = fill;
  }
  const confidence = values['min-confidence'];
  if (confidence !== undefined) {
    const c = Number(confidence);
    if (!(c >= 0 && c <= 1)) throw new Error(`--min-confidence "${confidence}": expected a number from 0 to 1`);
    options.minConfidence = c;
  }
  if (values['keep-invalid']) options.keepInvalidC3d = true;
  if (values['strip-prefix']) options.stripSubjectPrefix = true;
  return options;
}
