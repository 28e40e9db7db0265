// Reading and writing glissoir.curves JSON (docs/formats-curves.md). Read = JSON syntax (line and column) ->
// JSON Schema (ajv; the JSON pointer of the field) -> consistency (value counts, ranges, names, frames), each error
// naming the file and the place.
import Ajv from 'ajv';
import { CURVES_FORMAT, CURVES_VERSION, type CorrectionKeyRecord, type CurvesDocument } from './curves';
import { CURVES_SCHEMA } from './curves-schema';

export class CurvesFileError extends Error {}

const ajv = new Ajv({ allErrors: true, strict: false });
const validate = ajv.compile(CURVES_SCHEMA);

function syntaxPlace(text: string, error: Error): string {
  const m = /position (\d+)/.exec(error.message);
  if (!m) return error.message;
  const at = Number(m[1]);
  const before = text.slice(0, at).split('\n');
  return `line ${before.length}, column ${before[before.length - 1].length + 1}: ${error.message}`;
}

interface StoredCurves {
  format: string;
  version: number;
  fps: number;
  frameCount: number;
  startTime?: number;
  sliders: { name: string; min: number; max: number; values: number[] }[];
  corrections?: CorrectionKeyRecord[];
  solve?: Record<string, unknown>;
}

export function parseCurves(text: string, fileName: string): CurvesDocument {
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (error) {
    throw new CurvesFileError(`${fileName}: not valid JSON (${syntaxPlace(text, error as Error)})`);
  }
  if (!validate(json)) {
    const e = validate.errors![0];
    const where = e.instancePath || '/';
    const detail = e.keyword === 'const' ? `must be ${JSON.stringify((e.params as { allowedValue: unknown }).allowedValue)}` : e.message;
    throw new CurvesFileError(`${fileName}: ${where}: ${detail}`);
  }
  const stored = json as StoredCurves;
  const names = new Set<string>();
  stored.sliders.forEach((s, j) => {
    if (names.has(s.name)) throw new CurvesFileError(`${fileName}: /sliders/${j}/name: slider "${s.name}" appears twice`);
    names.add(s.name);
    if (!(s.max >= s.min)) throw new CurvesFileError(`${fileName}: /sliders/${j}: max ${s.max} is below min ${s.min}`);
    if (s.values.length !== stored.frameCount)
      throw new CurvesFileError(`${fileName}: /sliders/${j}/values: ${s.values.length} values for ${stored.frameCount} frames (slider "${s.name}")`);
  });
  (stored.corrections ?? []).forEach((c, i) => {
    if (c.frame >= stored.frameCount)
      throw new CurvesFileError(`${fileName}: /corrections/${i}/frame: frame ${c.frame} is outside the take (0..${stored.frameCount - 1})`);
    for (const name of Object.keys(c.values))
      if (!names.has(name)) throw new CurvesFileError(`${fileName}: /corrections/${i}/values: unknown slider "${name}"`);
  });
  return {
    fps: stored.fps,
    frameCount: stored.frameCount,
    startTime: stored.startTime ?? 0,
    sliders: stored.sliders.map((s) => ({ name: s.name, min: s.min, max: s.max, values: Float64Array.from(s.values) })),
    corrections: stored.corrections ?? [],
    solve: stored.solve ?? {},
  };
}

/** Values are written with 6 significant digits (sliders are unitless, ~1e-6 is far below what a rig shows). */
export function serializeCurves(doc: CurvesDocument): string {
  const round = (v: number) => Number(v.toPrecision(6));
  const sliders = doc.sliders.map((s) => `    {"name": ${JSON.stringify(s.name)}, "min": ${s.min}, "max": ${s.max}, "values": [${Array.from(s.values, round).join(',')}]}`);
  const head = {
    format: CURVES_FORMAT,
    version: CURVES_VERSION,
    fps: doc.fps,
    frameCount: doc.frameCount,
    startTime: doc.startTime,
  };
  const headText = JSON.stringify(head).slice(1, -1).replace(/,"/g, ', "');
  return `{${headText},\n  "sliders": [\n${sliders.join(',\n')}\n  ],\n  "corrections": ${JSON.stringify(doc.corrections)},\n  "solve": ${JSON.stringify(doc.solve)}\n}\n`;
}
