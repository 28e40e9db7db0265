// Line and cell splitting shared by the text readers (CSV, TRC), and the one strict number parser they all use:
// an empty cell or NaN is a missing value, anything else must be a decimal number.
import { PerformanceFileError } from './performance-file-error';

/** Text from bytes or a string; accepts UTF-8 with or without a BOM. */
export function asText(data: ArrayBuffer | string): string {
  const text = typeof data === 'string' ? data : new TextDecoder('utf-8').decode(data);
  return text.charCodeAt(0) === 0xfeff ? text.slice(1) : text;
}

/** Lines without their terminators (LF, CRLF or lone CR); a final newline does not make an extra empty line. */
export function splitLines(text: string): string[] {
  const lines = text.split(/\r\n|\n|\r/);
  if (lines.length > 0 && lines[lines.length - 1] === '') lines.pop();
  return lines;
}

const DECIMAL = /^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$/;

/** A coordinate cell: a number, or NaN when the cell is empty or says NaN. Throws naming line and column. */
export function parseCoordinate(cell: string, file: string, line: number, column: number, field: string): number {
  const t = cell.trim();
  if (t === '' || /^[+-]?nan$/i.test(t)) return Number.NaN;
  if (!DECIMAL.test(t)) {
    throw new PerformanceFileError(file, `"${t}" is not a number`, { line, column, field });
  }
  return finite(t, file, line, column, field);
}

/** A decimal that overflows a double (1e999) is refused: it would pass on as Infinity. */
function finite(t: string, file: string, line: number, column: number, field: string): number {
  const value = Number(t);
  if (!Number.isFinite(value)) throw new PerformanceFileError(file, `${t} is out of range`, { line, column, field });
  return value;
}

/** A cell that must hold a number (frame number, time, confidence). */
export function parseRequiredNumber(cell: string, file: string, line: number, column: number, field: string): number {
  const t = cell.trim();
  if (t === '') throw new PerformanceFileError(file, 'empty cell where a number is required', { line, column, field });
  if (!DECIMAL.test(t)) throw new PerformanceFileError(file, `"${t}" is not a number`, { line, column, field });
  return finite(t, file, line, column, field);
}

/** A cell that must hold an integer (frame numbers). */
export function parseRequiredInteger(cell: string, file: string, line: number, column: number, field: string): number {
  const value = parseRequiredNumber(cell, file, line, column, field);
  if (!Number.isInteger(value)) {
    throw new PerformanceFileError(file, `"${cell.trim()}" is not a whole frame number`, { line, column, field });
  }
  // Frame numbers are stored as int32: a larger one would wrap round silently.
  if (Math.abs(value) > 0x7fffffff) {
    throw new PerformanceFileError(file, `frame number ${cell.trim()} is out of range (at most ±2147483647)`, { line, column, field });
  }
  return value;
}
