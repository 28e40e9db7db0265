// Reads slider curves from a file by its kind: a glissoir.curves JSON (with its correction keys and solve record;
// curves/curves-json.ts) or our curves CSV. Used by the CLI's export and the app's "open curves".
import type { CorrectionKeyRecord, SolveRecord } from '../curves/curves';
import { documentToSliderCurves } from '../curves/slider-curves-bridge';
import { readCurvesCsv } from './curves-csv';
import { parseCurves } from '../curves/curves-json';
import type { SliderCurves } from './slider-curves';

export interface CurvesFile {
  curves: SliderCurves;
  corrections: CorrectionKeyRecord[];
  solve: SolveRecord;
}

export function readCurvesFile(fileName: string, text: string): CurvesFile {
  if (/\.csv$/i.test(fileName)) return { curves: readCurvesCsv(text, fileName), corrections: [], solve: {} };
  const doc = parseCurves(text, fileName);
  return { curves: documentToSliderCurves(doc), corrections: doc.corrections, solve: doc.solve };
}
