// C3D, the motion-capture standard (c3d.org, "The C3D File Format User Guide"): a 512-byte header, a parameter
// section, then per frame the points (X, Y, Z, residual word) and the analog samples. We read the points and skip
// the analog block, whose size we still honour to find the next frame.
//
// - Storage: POINT:SCALE < 0 means float data (coordinates as written), > 0 means int16 × scale.
// - The residual word: negative = invalid sample (missing); else low byte × |scale| is the residual, high byte the
//   camera mask. In float files the word is stored as a float holding the integer.
// - Only the first POINT:USED labels name points (Eb015*.c3d carry 48 labels for 26 points).
// - Axes: Y_SCREEN is up; the face is taken to look toward the viewer of that screen view, X_SCREEN × Y_SCREEN.
import { C3dNumbers, PROCESSOR_CODES } from './c3d-numbers';
import { type C3dParameters, readC3dParameters } from './c3d-parameters';
import { parseLengthUnit, parseSignedAxis } from './import-options';
import { towardScreenViewer } from './axes';
import { PerformanceFileError } from './performance-file-error';
import type { RawPerformance } from './raw-performance';

const BLOCK = 512;

export interface C3dReadOptions {
  /** Read coordinates of samples flagged invalid when they are not (0, 0, 0). */
  keepInvalid: boolean;
}

/** What a C3D holds beyond the points, for tests and the CLI. */
export interface C3dDetails {
  processor: string;
  storage: 'integer' | 'float';
  firstFrame: number;
  lastFrame: number;
  analogPerFrame: number;
  /** Samples whose residual word is negative. */
  invalidSamples: number;
  /** Residual of each sample in file units (NaN when invalid), frame-major [t * K + i]. */
  residuals: Float32Array;
  /** Camera mask byte of each sample. */
  cameraMasks: Uint8Array;
  descriptions: string[];
  groups: string[];
}

export function readC3d(data: ArrayBuffer, file: string, options: C3dReadOptions): RawPerformance & { c3d: C3dDetails } {
  const bytes = new Uint8Array(data);
  const fail = (message: string, frame?: number): never => {
    throw new PerformanceFileError(file, message, frame === undefined ? {} : { frame });
  };
  if (bytes.length < BLOCK) fail(`${bytes.length} bytes is shorter than a C3D header (512 bytes)`);
  if (bytes[1] !== 0x50) fail(`not a C3D file: byte 2 is 0x${bytes[1].toString(16)}, expected 0x50`);
  const parameterStart = (bytes[0] - 1) * BLOCK;
  if (bytes[0] < 2 || parameterStart + 4 > bytes.length) fail(`the parameter section (block ${bytes[0]}) is outside the file`);
  const processorCode = bytes[parameterStart + 3];
  const processor = PROCESSOR_CODES[processorCode];
  if (!processor) fail(`unknown processor type ${processorCode} (expected 84 Intel, 85 DEC or 86 MIPS)`);
  const n = new C3dNumbers(bytes, processor);
  const parameterBlocks = bytes[parameterStart + 2];
  let parameters: C3dParameters;
  try {
    parameters = readC3dParameters(n, parameterStart + 4, Math.min(bytes.length, parameterStart + parameterBlocks * BLOCK));
  } catch (error) {
    return fail((error as Error).message);
  }

  // Header words (1-based word w at byte 2(w-1)).
  const headerPoints = n.uint16(2);
  const analogPerFrame = n.uint16(4);
  const firstFrame = n.uint16(6);
  let lastFrame = n.uint16(8);
  const headerScale = n.float32(12);
  const headerDataStart = n.uint16(16);
  const headerRate = n.float32(20);
  const warnings: string[] = [];

  const used = parameters.number('POINT:USED');
  const pointCount = headerPoints;
  if (used !== undefined && (used & 0xffff) !== headerPoints) {
    warnings.push(`POINT:USED is ${used} but the header says ${headerPoints} points: using the header`);
  }
  const scale = parameters.number('POINT:SCALE') ?? headerScale;
  if (Math.sign(scale) !== Math.sign(headerScale) && headerScale !== 0) {
    warnings.push(`POINT:SCALE ${scale} and the header scale ${headerScale} disagree on integer/float: using the header`);
  }
  const isFloat = (headerScale !== 0 ? headerScale : scale) < 0;
  const dataStartBlock = (parameters.number('POINT:DATA_START') ?? headerDataStart) & 0xffff;
  const dataStart = (dataStartBlock - 1) * BLOCK;
  const statedRate = parameters.number('POINT:RATE') ?? headerRate;
  // A rate that is not a finite number (a damaged float) is no rate: the user gives fps.
  const rate = statedRate > 0 && Number.isFinite(statedRate) ? statedRate : 0;
  if (statedRate !== rate) warnings.push(`POINT:RATE ${statedRate} is not a usable frame rate: give fps`);

  // Frame count: the header's 16-bit words; POINT:FRAMES covers longer takes written with last = 65535.
  const framesParam = parameters.number('POINT:FRAMES');
  let frameCount = lastFrame - firstFrame + 1;
  if (framesParam !== undefined) {
    const fromParam = framesParam < 0 ? framesParam + 65536 : framesParam;
    if (fromParam > frameCount && lastFrame === 65535) {
      frameCount = fromParam;
      lastFrame = firstFrame + frameCount - 1;
    }
  }
  if (frameCount <= 0) fail(`no frames: the header's frame range is ${firstFrame}–${lastFrame}`);

  const wordBytes = isFloat ? 4 : 2;
  const frameBytes = (pointCount * 4 + analogPerFrame) * wordBytes;
  if (dataStartBlock < 2 || dataStart > bytes.length) fail(`the data section (block ${dataStartBlock}) is outside the file`);
  const availableFrames = frameBytes > 0 ? Math.floor((bytes.length - dataStart) / frameBytes) : frameCount;
  if (availableFrames < frameCount) {
    fail(
      `the file is cut off: it holds ${availableFrames} of the ${frameCount} frames the header announces ` +
        `(${firstFrame}–${lastFrame}); frame ${firstFrame + availableFrames} is incomplete or missing`,
      firstFrame + availableFrames,
    );
  }

  // Labels: POINT:LABELS, then LABELS2, LABELS3… for more than 255 points; only the first POINT:USED count.
  const labels: string[] = [];
  const descriptions: string[] = [];
  for (let i = 1; labels.length < pointCount; i++) {
    const more = parameters.strings(i === 1 ? 'POINT:LABELS' : `POINT:LABELS${i}`);
    if (!more) break;
    labels.push(...more);
    descriptions.push(...(parameters.strings(i === 1 ? 'POINT:DESCRIPTIONS' : `POINT:DESCRIPTIONS${i}`) ?? []));
  }
  const pointNames: string[] = [];
  for (let i = 0; i < pointCount; i++) {
    const label = labels[i]?.trim();
    pointNames.push(label ? label : `Point${i + 1}`);
  }
  if (labels.length < pointCount) warnings.push(`only ${labels.length} labels for ${pointCount} points: the rest are named Point<n>`);

  const units = parameters.string('POINT:UNITS');
  const unit = units === undefined ? null : parseLengthUnit(units);
  if (units === undefined) warnings.push('POINT:UNITS is missing: give units (assuming mm, the C3D default)');
  else if (unit === null) warnings.push(`POINT:UNITS "${units}" is not mm, cm or m: give units (assuming mm)`);

  const xScreen = parseSignedAxis(parameters.string('POINT:X_SCREEN') ?? '');
  const yScreen = parseSignedAxis(parameters.string('POINT:Y_SCREEN') ?? '');
  const screenKnown = xScreen !== null && yScreen !== null && xScreen[1] !== yScreen[1];

  const K = pointCount;
  const positions = new Float64Array(frameCount * K * 3);
  const residuals = new Float32Array(frameCount * K);
  const cameraMasks = new Uint8Array(frameCount * K);
  const absScale = Math.abs(scale);
  let invalidSamples = 0;
  let keptInvalid = 0;
  let nonFiniteSamples = 0;
  for (let t = 0; t < frameCount; t++) {
    const frameStart = dataStart + t * frameBytes;
    for (let k = 0; k < K; k++) {
      const at = frameStart + k * 4 * wordBytes;
      let x: number, y: number, z: number, word: number;
      if (isFloat) {
        x = n.float32(at);
        y = n.float32(at + 4);
        z = n.float32(at + 8);
        word = Math.trunc(n.float32(at + 12));
      } else {
        // Rounded to float32 like the float files: Eb015pi then equals the DEC float Eb015vr exactly.
        x = Math.fround(n.int16(at) * scale);
        y = Math.fround(n.int16(at + 2) * scale);
        z = Math.fround(n.int16(at + 4) * scale);
        word = n.int16(at + 6);
      }
      const s = t * K + k;
      const invalid = word < 0;
      if (invalid) invalidSamples++;
      // A float coordinate that is NaN or infinite (a damaged file) makes the sample missing, and is reported.
      const finite = Number.isFinite(x) && Number.isFinite(y) && Number.isFinite(z);
      if (!finite) nonFiniteSamples++;
      const keep = finite && (!invalid || (options.keepInvalid && (x !== 0 || y !== 0 || z !== 0)));
      if (invalid && keep) keptInvalid++;
      positions[s * 3] = keep ? x : Number.NaN;
      positions[s * 3 + 1] = keep ? y : Number.NaN;
      positions[s * 3 + 2] = keep ? z : Number.NaN;
      residuals[s] = invalid ? Number.NaN : (word & 0xff) * absScale;
      cameraMasks[s] = invalid ? 0 : (word >> 8) & 0xff;
    }
  }
  if (invalidSamples === frameCount * K && !options.keepInvalid) {
    warnings.push(
      `no valid samples: all ${invalidSamples} residual words are negative (flagged invalid); ` +
        'import with keepInvalidC3d (--keep-invalid) to read the coordinates anyway',
    );
  } else if (keptInvalid > 0) {
    warnings.push(`${keptInvalid} samples flagged invalid were kept because keepInvalidC3d is set`);
  }
  if (nonFiniteSamples > 0) warnings.push(`${nonFiniteSamples} samples have a coordinate that is not a finite number: treated as missing`);

  return {
    format: 'c3d',
    pointNames,
    positions,
    frameNumbers: Int32Array.from({ length: frameCount }, (_, t) => firstFrame + t),
    // C3D frame 1 is at t = 0.
    times: rate > 0 ? Float64Array.from({ length: frameCount }, (_, t) => (firstFrame - 1 + t) / rate) : null,
    fps: rate > 0 ? rate : null,
    units: unit,
    up: screenKnown ? yScreen : null,
    forward: screenKnown ? towardScreenViewer(xScreen!, yScreen!) : null,
    axesFrom: screenKnown ? 'file' : 'unknown',
    warnings,
    c3d: {
      processor,
      storage: isFloat ? 'float' : 'integer',
      firstFrame,
      lastFrame,
      analogPerFrame,
      invalidSamples,
      residuals,
      cameraMasks,
      descriptions,
      groups: [...parameters.groups],
    },
  };
}
