// Reads slider curves from a file by its kind: a glissoir.curves JSON (engineer A's reader, web/src/curves/) or
// our curves CSV. Used by the CLI's export and the app's "open curves".
import { readCurvesCsv } from './curves-csv';
import type { SliderCurves } from './slider-curves';

export function readCurvesFile(fileName: string, text: string): SliderCurves {
  if (/\.csv$/i.test(fileName)) return readCurvesCsv(text, fileName);
  throw new Error(`${fileName}: reading glissoir.curves JSON needs web/src/curves (not available yet)`);
}
