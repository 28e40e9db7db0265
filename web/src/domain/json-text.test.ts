import { describe, expect, it } from 'vitest';
import { jsonSyntaxPlace, parseJsonText } from './json-text';

describe('JSON text', () => {
  it('returns the parsed value', () => {
    expect(parseJsonText('{"a": [1, 2]}', () => new Error('unused'))).toEqual({ a: [1, 2] });
  });

  it('places a syntax error by line and column, without repeating the offset', () => {
    const text = '{\n  "format": "glissoir.map",\n  oops\n}';
    expect(() => parseJsonText(text, (place) => new Error(`m.json: not valid JSON (${place})`))).toThrow(/^m\.json: not valid JSON \(line 3, column 3: [^)]*\)$/);
    let place = '';
    try {
      JSON.parse(text);
    } catch (error) {
      place = jsonSyntaxPlace(text, error as Error);
    }
    expect(place).toMatch(/^line 3, column 3: /);
    expect(place).not.toMatch(/position/);
  });

  it('keeps a message that gives no position as it is', () => {
    expect(jsonSyntaxPlace('', new Error('Unexpected end of JSON input'))).toBe('Unexpected end of JSON input');
  });
});
