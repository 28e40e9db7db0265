// The one entry point for performances: detect the format, read the file, then convert to the Performance
// convention (metres, Y up, face toward +Z), apply the frame rate, trim and, if asked, fill gaps. Every choice made
// on the user's behalf is recorded in Performance.conversion.
import type { Performance, PerformanceConversion } from '../domain/performance';
import { rotationToConvention, transformPoints } from './axes';
import { detectFormat } from './detect-format';
import { fillGapsLinear } from './fill-gaps';
import { IMPORT_DEFAULTS, type ImportOptions, type LengthUnit, METRES_PER_UNIT } from './import-options';
import { PerformanceFileError } from './performance-file-error';
import type { PerformanceFormat, RawPerformance } from './raw-performance';
import { readC3d } from './read-c3d';
import { readGenericCsv } from './read-generic-csv';
import { readMediaPipeJson } from './read-mediapipe-json';
import { readOpenFaceCsv } from './read-openface-csv';
import { readTrc } from './read-trc';
import { asText } from './text-cells';
import { trimFrames } from './trim-frames';

export type { ImportOptions } from './import-options';
export { PerformanceFileError } from './performance-file-error';

/** The unit assumed when neither the file nor the user gives one. */
const FORMAT_UNITS: Record<PerformanceFormat, LengthUnit> = {
  'generic-csv': 'm',
  'openface-csv': 'mm',
  trc: 'mm',
  c3d: 'mm',
  'mediapipe-json': 'm',
};

/** The rate assumed when neither the file nor the user gives one (null: the user must give it). */
const FORMAT_FPS: Record<PerformanceFormat, number | null> = {
  'generic-csv': null,
  'openface-csv': 30, // OpenFace's own default for image sequences
  trc: null,
  c3d: null,
  'mediapipe-json': null,
};

export function readRawPerformance(
  data: ArrayBuffer | string,
  fileName: string,
  options: ImportOptions = {},
): RawPerformance {
  const format = options.format ?? detectFormat(data, fileName);
  switch (format) {
    case 'generic-csv':
      return readGenericCsv(asText(data), fileName);
    case 'openface-csv':
      return readOpenFaceCsv(asText(data), fileName, options.minConfidence ?? IMPORT_DEFAULTS.minConfidence);
    case 'trc':
      return readTrc(asText(data), fileName);
    case 'c3d':
      if (typeof data === 'string') throw new PerformanceFileError(fileName, 'a C3D file is binary: pass its bytes, not text');
      return readC3d(data, fileName, { keepInvalid: options.keepInvalidC3d ?? IMPORT_DEFAULTS.keepInvalidC3d });
    case 'mediapipe-json':
      return readMediaPipeJson(asText(data), fileName);
    case null:
      throw new PerformanceFileError(
        fileName,
        'unknown performance format (expected .csv, .trc, .c3d or MediaPipe .json)',
      );
  }
}

export function importPerformance(
  data: ArrayBuffer | string,
  fileName: string,
  options: ImportOptions = {},
): Performance {
  let raw = readRawPerformance(data, fileName, options);
  const warnings = [...raw.warnings];
  if (raw.frameNumbers.length === 0) throw new PerformanceFileError(fileName, 'no frames: the file has no data rows');
  if (raw.pointNames.length === 0) throw new PerformanceFileError(fileName, 'no points: the file holds no 3D point');

  // Frame rate: the user's, else the file's, else the format's default.
  let fps: number;
  let fpsFrom: PerformanceConversion['fpsFrom'];
  if (options.fps !== undefined) {
    if (!(options.fps > 0) || !Number.isFinite(options.fps)) {
      throw new PerformanceFileError(fileName, `fps ${options.fps} must be a positive number`);
    }
    fps = options.fps;
    fpsFrom = 'option';
  } else if (raw.fps !== null) {
    fps = raw.fps;
    fpsFrom = 'file';
  } else if (raw.times && raw.times.length >= 2) {
    fps = rateFromTimes(raw, fileName);
    fpsFrom = 'file';
  } else if (FORMAT_FPS[raw.format] !== null) {
    fps = FORMAT_FPS[raw.format]!;
    fpsFrom = 'format';
    warnings.push(`no usable frame rate in the file: assuming ${fps} fps`);
  } else if (raw.frameNumbers.length === 1) {
    fps = 1; // a single pose: no rate to know, and none needed
    fpsFrom = 'format';
    warnings.push('one frame and no frame rate: 1 fps assumed');
  } else {
    const why = raw.format === 'generic-csv' ? 'the file has no time column' : 'the file states no frame rate';
    throw new PerformanceFileError(fileName, `no frame rate: ${why}; give fps`);
  }

  if (options.trim) raw = trimFrames(raw, fileName, options.trim);

  const unit = options.units ?? raw.units ?? FORMAT_UNITS[raw.format];
  let unitsFrom: PerformanceConversion['unitsFrom'] = options.units ? 'option' : raw.units ? 'file' : 'format';
  let unitName: string = unit;
  let metresPerUnit = METRES_PER_UNIT[unit];
  if (raw.nonMetricUnit) {
    if (options.units) warnings.push(`units ${options.units} ignored: ${raw.format} coordinates are not a length`);
    unitName = raw.nonMetricUnit.name;
    metresPerUnit = raw.nonMetricUnit.metresPerUnit;
    unitsFrom = 'format';
  }
  const up = options.up ?? raw.up;
  const forward = options.forward ?? raw.forward;
  const axesFrom: PerformanceConversion['axesFrom'] =
    options.up || options.forward ? 'option' : up && forward ? raw.axesFrom : 'unknown';
  const positions64 = raw.positions.slice();
  if (up && forward) {
    let rotation;
    try {
      rotation = rotationToConvention(up, forward);
    } catch (error) {
      throw new PerformanceFileError(fileName, (error as Error).message);
    }
    transformPoints(positions64, rotation, metresPerUnit);
  } else {
    transformPoints(positions64, [[1, 0, 0], [0, 1, 0], [0, 0, 1]], metresPerUnit);
    warnings.push(
      up || forward
        ? `only the ${up ? 'up' : 'forward'} axis is known: axes left as in the file; give both up and forward`
        : 'the file does not say which axis is up: axes left as in the file; give up and forward to convert',
    );
  }

  const P = raw.frameNumbers.length;
  const K = raw.pointNames.length;
  const positions = Float32Array.from(positions64);
  // A coordinate past float32's range (1e308 in a file) would become Infinity: refused, naming frame and point.
  for (let i = 0; i < positions.length; i++) {
    if (positions[i] === Infinity || positions[i] === -Infinity) {
      const s = Math.floor(i / 3);
      throw new PerformanceFileError(fileName, `coordinate ${positions64[i] / metresPerUnit} ${unitName} is too large for a performance (at most 3.4e38 m)`, {
        frame: raw.frameNumbers[Math.floor(s / K)],
        point: raw.pointNames[s % K],
      });
    }
  }
  const fillGaps = options.fillGaps ?? IMPORT_DEFAULTS.fillGaps;
  const filledSamples = fillGaps === 'linear' ? fillGapsLinear(positions, P, K) : 0;

  const conversion: PerformanceConversion = {
    format: raw.format,
    sourceUnits: unitName,
    unitsFrom,
    metresPerUnit,
    sourceUp: up,
    sourceForward: forward,
    axesFrom,
    fpsFrom,
    trim: options.trim ? { first: raw.frameNumbers[0], last: raw.frameNumbers[P - 1] } : null,
    gapFill: fillGaps,
    filledSamples,
    warnings,
  };
  return {
    source: fileName,
    pointNames: uniqueNames(options.stripSubjectPrefix ? stripPrefixes(raw.pointNames, fileName) : raw.pointNames),
    fps,
    frameCount: P,
    positions,
    frameNumbers: raw.frameNumbers,
    times: frameTimes(raw, fps, fpsFrom === 'option'),
    layout: raw.layout,
    conversion,
    ...(raw.camera ? { camera: raw.camera } : {}),
  };
}

/** Times: the file's own when it has them and the rate is not overridden; else start + frame offset / fps. */
function frameTimes(raw: RawPerformance, fps: number, rateOverridden: boolean): Float64Array {
  const P = raw.frameNumbers.length;
  if (raw.times && !rateOverridden) return raw.times;
  const f0 = raw.frameNumbers[0];
  const t0 = raw.times ? raw.times[0] : 0;
  return Float64Array.from({ length: P }, (_, t) => t0 + (raw.frameNumbers[t] - f0) / fps);
}

/** The rate from a time column: frames over elapsed time, checked to be increasing. */
function rateFromTimes(raw: RawPerformance, fileName: string): number {
  const times = raw.times!;
  for (let t = 1; t < times.length; t++) {
    if (!(times[t] > times[t - 1])) {
      throw new PerformanceFileError(
        fileName,
        `time ${times[t]} does not increase after ${times[t - 1]}; give fps to ignore the time column`,
        { frame: raw.frameNumbers[t] },
      );
    }
  }
  const span = raw.frameNumbers[times.length - 1] - raw.frameNumbers[0] || times.length - 1;
  // Written times are rounded (often to 6 decimals or fewer): keep the rate to 1/1000 fps, so 29.9999982 reads 30.
  return Math.round((span / (times[times.length - 1] - times[0])) * 1000) / 1000;
}

/** "Daphnee:ASISr" → "ASISr"; refuses when two subjects' markers would then share a name. */
function stripPrefixes(names: string[], fileName: string): string[] {
  const stripped = names.map((n) => n.replace(/^[^:]*:/, ''));
  const first = new Map<string, string>();
  stripped.forEach((n, i) => {
    const other = first.get(n);
    if (other !== undefined) {
      throw new PerformanceFileError(
        fileName,
        `"${other}" and "${names[i]}" are both "${n}" without their subject prefix: keep the prefixes`,
        { point: names[i] },
      );
    }
    first.set(n, names[i]);
  });
  return stripped;
}

/** Performance point names must be unique: a repeated name gets "#2", "#3"… */
function uniqueNames(names: string[]): string[] {
  const seen = new Map<string, number>();
  return names.map((n) => {
    const count = (seen.get(n) ?? 0) + 1;
    seen.set(n, count);
    return count === 1 ? n : `${n}#${count}`;
  });
}
