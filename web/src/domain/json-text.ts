// JSON text read with its syntax errors placed by line and column, so that every file reader's message can say
// where a hand-edited file broke ("broken.json: not valid JSON (line 3, column 3: Unexpected token o)").
// Free of React and three.js.

/** "line L, column C: what" for a JSON.parse error whose message gives a position; else the message as it is. */
export function jsonSyntaxPlace(text: string, error: Error): string {
  const position = /position (\d+)/.exec(error.message);
  if (!position) return error.message;
  const offset = Number(position[1]);
  const before = text.slice(0, offset);
  const line = before.split('\n').length;
  const column = offset - before.lastIndexOf('\n');
  return `line ${line}, column ${column}: ${error.message.replace(/ in JSON at position \d+.*$/, '')}`;
}

/** JSON.parse(text); on a syntax error throws what `fail` makes of its place (see jsonSyntaxPlace). */
export function parseJsonText(text: string, fail: (place: string) => Error): unknown {
  try {
    return JSON.parse(text);
  } catch (error) {
    throw fail(jsonSyntaxPlace(text, error as Error));
  }
}
