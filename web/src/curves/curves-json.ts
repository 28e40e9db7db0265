// Reading and writing glissoir.curves JSON (docs/formats-curves.md). Read = JSON syntax (line and column) ->
// JSON Schema (the JSON pointer of the field) -> consistency (value counts, ranges, names, frames), each error
// naming the file and the place. The schema check is ajv's standalone validator generated ahead of time from
// CURVES_SCHEMA (generate-curves-validator.ts): the built app's CSP forbids eval, which ajv's compile needs.
// Values keep 9 significant digits, so that the round trip holds to 1e-6 for any slider range (6 digits lose up to
// 5e-6 once |v| >= 1).
import { parseJsonText } from '../domain/json-text';
import type { KeyReduction } from '../export/key-reduction';
import type { SliderCurves } from '../export/slider-curves';
import { CURVES_FORMAT, CURVES_VERSION, type CorrectionKeyRecord, type CurvesDocument, type SolveRecord } from './curves';
import validateCurves from './curves-validate.generated.js';
import { sliderCurvesToDocument } from './slider-curves-bridge';

export class CurvesFileError extends Error {}

interface StoredCurves {
  fps: number;
  frameCount: number;
  startTime?: number;
  sliders: { name: string; min: number; max: number; values: number[] }[];
  corrections?: CorrectionKeyRecord[];
  solve?: Record<string, unknown>;
  head?: { rotation: number[][] };
}

/** Reads a glissoir.curves file; errors name the file and the JSON pointer (or line and column) of the problem. */
export function parseCurves(text: string, fileName: string): CurvesDocument {
  const json = parseJsonText(text, (place) => new CurvesFileError(`${fileName}: not valid JSON (${place})`));
  if (!validateCurves(json)) {
    const e = validateCurves.errors![0];
    const detail = e.keyword === 'const' ? `must be ${JSON.stringify((e.params as { allowedValue: unknown }).allowedValue)}` : e.message;
    throw new CurvesFileError(`${fileName}: ${e.instancePath || '/'}: ${detail}`);
  }
  const stored = json as StoredCurves;
  // JSON Schema's "number" lets 1e999 through as Infinity: every number of a curves file must be finite.
  const infinite = nonFiniteNumber(stored, '');
  if (infinite) throw new CurvesFileError(`${fileName}: ${infinite}: not a finite number`);
  const names = new Set<string>();
  stored.sliders.forEach((s, j) => {
    if (names.has(s.name)) throw new CurvesFileError(`${fileName}: /sliders/${j}/name: slider "${s.name}" appears twice`);
    names.add(s.name);
    if (!(s.max >= s.min)) throw new CurvesFileError(`${fileName}: /sliders/${j}: max ${s.max} is below min ${s.min}`);
    if (s.values.length !== stored.frameCount) {
      throw new CurvesFileError(`${fileName}: /sliders/${j}/values: ${s.values.length} values for ${stored.frameCount} frames (slider "${s.name}")`);
    }
  });
  (stored.corrections ?? []).forEach((c, i) => {
    if (c.frame >= stored.frameCount) {
      throw new CurvesFileError(`${fileName}: /corrections/${i}/frame: frame ${c.frame} is outside the take (0..${stored.frameCount - 1})`);
    }
    for (const name of Object.keys(c.values)) {
      if (!names.has(name)) throw new CurvesFileError(`${fileName}: /corrections/${i}/values: unknown slider "${name}"`);
    }
  });
  const rotation = stored.head?.rotation;
  if (rotation && rotation.length !== stored.frameCount) {
    throw new CurvesFileError(`${fileName}: /head/rotation: ${rotation.length} rotations for ${stored.frameCount} frames`);
  }
  rotation?.forEach((q, t) => {
    if (!(Math.abs(Math.hypot(...q) - 1) < 1e-3)) throw new CurvesFileError(`${fileName}: /head/rotation/${t}: not a unit quaternion`);
  });
  return {
    fps: stored.fps,
    frameCount: stored.frameCount,
    startTime: stored.startTime ?? 0,
    sliders: stored.sliders.map((s) => ({ name: s.name, min: s.min, max: s.max, values: Float64Array.from(s.values) })),
    corrections: stored.corrections ?? [],
    solve: (stored.solve ?? {}) as SolveRecord,
    ...(rotation ? { head: Float64Array.from(rotation.flat()) } : {}),
  };
}

/** The JSON pointer of the first number that is not finite in parsed JSON, or null. */
function nonFiniteNumber(value: unknown, pointer: string): string | null {
  if (typeof value === 'number') return Number.isFinite(value) ? null : pointer;
  if (Array.isArray(value)) {
    // Index loops, and a pointer built only for what is not a plain number: a values array may be a million long.
    for (let i = 0; i < value.length; i++) {
      const v: unknown = value[i];
      if (typeof v === 'number' ? !Number.isFinite(v) : v && typeof v === 'object') {
        const found = nonFiniteNumber(v, `${pointer}/${i}`);
        if (found) return found;
      }
    }
  } else if (value && typeof value === 'object') {
    for (const key in value) {
      const found = nonFiniteNumber((value as Record<string, unknown>)[key], `${pointer}/${key}`);
      if (found) return found;
    }
  }
  return null;
}

const round = (v: number) => Number(v.toPrecision(9));

/** One slider per line, so a diff of two solves reads slider by slider. */
export function serializeCurves(doc: CurvesDocument): string {
  const head = JSON.stringify({ format: CURVES_FORMAT, version: CURVES_VERSION, fps: doc.fps, frameCount: doc.frameCount, startTime: doc.startTime });
  const sliders = doc.sliders.map(
    (s) => `    {"name": ${JSON.stringify(s.name)}, "min": ${s.min}, "max": ${s.max}, "values": [${Array.from(s.values, round).join(',')}]}`,
  );
  const rotations = doc.head
    ? `,\n  "head": {"rotation": [${Array.from({ length: doc.frameCount }, (_, t) => `[${Array.from(doc.head!.subarray(4 * t, 4 * t + 4), round).join(',')}]`).join(',')}]}`
    : '';
  return `{${head.slice(1, -1)},\n  "sliders": [\n${sliders.join(',\n')}\n  ],\n  "corrections": ${JSON.stringify(doc.corrections)},\n  "solve": ${JSON.stringify(doc.solve)}${rotations}\n}\n`;
}

/** The exporters' dense curves as a glissoir.curves file, with the key reduction (if any) in the solve record. */
export function writeCurvesJson(curves: SliderCurves, reduction: KeyReduction | null, corrections: CorrectionKeyRecord[], solve: SolveRecord): string {
  const record: SolveRecord = { ...solve };
  if (reduction) {
    record.keyReduction = { tolerance: reduction.tolerance, totalKeys: reduction.totalKeys, keysPerFrame: reduction.keysPerFrame, maxError: reduction.maxError };
  }
  const doc = sliderCurvesToDocument(curves, record);
  doc.corrections = corrections;
  return serializeCurves(doc);
}
