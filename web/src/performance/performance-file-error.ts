// Bad input to an importer: the message always names the file and, where it applies, the line, column, frame,
// field or point, so the user can open the file at the right place.
export interface ErrorLocation {
  line?: number;
  column?: number;
  frame?: number;
  field?: string;
  point?: string;
}

export class PerformanceFileError extends Error {
  readonly file: string;
  readonly location: ErrorLocation;

  constructor(file: string, message: string, location: ErrorLocation = {}) {
    super(`${file}: ${describeLocation(location)}${message}`);
    this.name = 'PerformanceFileError';
    this.file = file;
    this.location = location;
  }
}

function describeLocation(at: ErrorLocation): string {
  const parts: string[] = [];
  if (at.line !== undefined) parts.push(`line ${at.line}`);
  if (at.column !== undefined) parts.push(`column ${at.column}${at.field ? ` (${at.field})` : ''}`);
  else if (at.field !== undefined) parts.push(`field ${at.field}`);
  if (at.frame !== undefined) parts.push(`frame ${at.frame}`);
  if (at.point !== undefined) parts.push(`point ${at.point}`);
  return parts.length ? `${parts.join(', ')}: ` : '';
}
