// Mutations of real files for the readers' property-based tests (readers.fuzz.test.ts): truncation at every kind of
// boundary, flipped bytes, extreme numbers, emptied and duplicated names, other encodings and line ends, a million
// columns, extreme values in binary header fields. A mutation is a plain object, so a failing case prints as data and
// replays from its seed; a position is drawn as a free integer, taken modulo the file's length and moved on to the
// next place the mutation applies to (a line start, a number, a name), so the same mutation fits any file and shrinks
// toward the first place.
import fc from 'fast-check';

/** A field of a binary header (C3D), where a 'field' mutation writes an extreme value. */
export interface BinaryField {
  offset: number;
  type: 'int8' | 'uint8' | 'int16' | 'uint16' | 'float32';
  littleEndian: boolean;
  what: string;
}

export type Mutation =
  | { kind: 'truncate'; boundary: 'line' | 'field' | 'byte' | 'number'; at: number }
  | { kind: 'flip'; at: number[]; xor: number }
  | { kind: 'number'; scope: 'header' | 'any'; at: number; value: string }
  | { kind: 'name'; how: 'empty' | 'duplicate' | 'blank'; at: number; from: number }
  | { kind: 'line'; op: 'delete' | 'duplicate' | 'swap'; at: number; with: number }
  | { kind: 'line-ends'; to: 'crlf' | 'cr' | 'lf' | 'mixed' }
  | { kind: 'encoding'; to: 'utf8-bom' | 'utf16le-bom' | 'utf16be-bom' | 'utf16le' | 'latin1' | 'nul' }
  | { kind: 'columns'; where: 'line-end' | 'after-bracket'; at: number; count: number; cell: string }
  | { kind: 'field'; at: number; value: number };

/** Numbers that readers must refuse or pass on as they are: not-a-number, overflows, counts past every range. */
export const EXTREME_NUMBERS = [
  'NaN', 'nan', '-nan', 'Infinity', '-Infinity', 'inf', '1e308', '-1e308', '1e999', '-1e999', '1e-320', '0', '-0', '-1',
  '2147483648', '-2147483649', '1e20', '99999999999999999999', '4294967296', '0.5', '', '1,5', '0x10', '1e', '--1',
] as const;

/** Values for binary fields: zero, one, the signed and unsigned limits, and floats that are not finite or tiny. */
export const EXTREME_FIELD_VALUES = [0, 1, 2, -1, 255, 0x7f, 0x80, 0x7fff, 0x8000, 0xffff, -0x8000, NaN, Infinity, -Infinity, 1e38, -1e38, 1e-40, 3.4e38] as const;

const position = fc.nat();

export function mutationArbitrary(options: { binary: boolean }): fc.Arbitrary<Mutation> {
  const kinds: fc.Arbitrary<Mutation>[] = [
    fc.record({ kind: fc.constant('truncate' as const), boundary: fc.constantFrom('line', 'field', 'byte', 'number'), at: position }),
    fc.record({ kind: fc.constant('flip' as const), at: fc.array(position, { minLength: 1, maxLength: 4 }), xor: fc.integer({ min: 1, max: 255 }) }),
    fc.record({ kind: fc.constant('number' as const), scope: fc.constantFrom('header', 'any'), at: position, value: fc.constantFrom(...EXTREME_NUMBERS) }),
    fc.record({ kind: fc.constant('name' as const), how: fc.constantFrom('empty', 'duplicate', 'blank'), at: position, from: position }),
    fc.record({ kind: fc.constant('line' as const), op: fc.constantFrom('delete', 'duplicate', 'swap'), at: position, with: position }),
    fc.record({ kind: fc.constant('line-ends' as const), to: fc.constantFrom('crlf', 'cr', 'lf', 'mixed') }),
    fc.record({ kind: fc.constant('encoding' as const), to: fc.constantFrom('utf8-bom', 'utf16le-bom', 'utf16be-bom', 'utf16le', 'latin1', 'nul') }),
    fc.record({
      kind: fc.constant('columns' as const),
      where: fc.constantFrom('line-end', 'after-bracket'),
      at: position,
      // A million is rare here (each costs a few MB of text); the fuzz test also tries it on each reader's first file.
      count: fc.oneof({ arbitrary: fc.constant(3), weight: 6 }, { arbitrary: fc.constant(1000), weight: 3 }, { arbitrary: fc.constant(1_000_000), weight: 1 }),
      cell: fc.constantFrom('0', '', 'p_x', 'NaN'),
    }),
  ];
  if (options.binary) kinds.push(fc.record({ kind: fc.constant('field' as const), at: position, value: fc.constantFrom(...EXTREME_FIELD_VALUES) }));
  return fc.oneof(...kinds);
}

/** One to three mutations, applied in order. */
export function mutationsArbitrary(options: { binary: boolean }): fc.Arbitrary<Mutation[]> {
  return fc.array(mutationArbitrary(options), { minLength: 1, maxLength: 3 });
}

export interface MutationContext {
  /** Byte length of the header, where 'number' mutations with scope 'header' apply (default: the first line). */
  headerEnd?: (bytes: Uint8Array) => number;
  /** The binary header fields of the file, for 'field' mutations. */
  fields?: (bytes: Uint8Array) => BinaryField[];
}

export function applyMutations(bytes: Uint8Array, mutations: Mutation[], context: MutationContext = {}): Uint8Array {
  return mutations.reduce((b, m) => applyMutation(b, m, context), bytes);
}

// Bytes as a Latin-1 string and back, one character per byte (Buffer's latin1, not TextDecoder's, which is
// windows-1252): text edits never re-encode what they do not touch.
const toText = (bytes: Uint8Array) => Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength).toString('latin1');
const toBytes = (text: string) => new Uint8Array(Buffer.from(text, 'latin1'));

/**
 * The [start, end] of the first match of `pattern` at or after `at` (taken modulo the length of the range), wrapping
 * round to the range's start; undefined when nothing matches. Scanning from a drawn offset, rather than listing every
 * match, keeps a mutation cheap on a file of a few MB.
 */
function spot(text: string, pattern: RegExp, at: number, end = text.length): [number, number] | undefined {
  const re = new RegExp(pattern.source, 'g');
  for (const from of [end > 0 ? at % end : 0, 0]) {
    re.lastIndex = from;
    const m = re.exec(text);
    if (m && m.index < end) return [m.index, m.index + m[0].length];
  }
  return undefined;
}

/** [start, end) of the line that holds offset `at` (modulo the length), terminator included. */
function lineAt(text: string, at: number): [number, number] {
  const p = text.length ? at % text.length : 0;
  const before = p === 0 ? -1 : Math.max(text.lastIndexOf('\n', p - 1), text.lastIndexOf('\r', p - 1));
  const next = spot(text, /\r\n|\n|\r/, p);
  const end = next && next[0] >= p ? next[1] : text.length;
  return [before + 1, end];
}

export function applyMutation(bytes: Uint8Array, m: Mutation, context: MutationContext = {}): Uint8Array {
  const binaryOnly = m.kind === 'flip' || m.kind === 'field' || m.kind === 'encoding' || (m.kind === 'truncate' && m.boundary === 'byte');
  const text = binaryOnly ? '' : toText(bytes);
  switch (m.kind) {
    case 'truncate': {
      if (m.boundary === 'byte') return bytes.slice(0, bytes.length ? m.at % bytes.length : 0);
      if (m.boundary === 'line') return bytes.slice(0, lineAt(text, m.at)[0]);
      const pattern = m.boundary === 'field' ? /[,\t ]/ : /\d(?=[\d.eE])|\.(?=\d)/;
      const cut = spot(text, pattern, m.at);
      return cut ? bytes.slice(0, cut[1]) : bytes;
    }
    case 'flip': {
      if (bytes.length === 0) return bytes;
      const out = bytes.slice();
      for (const at of m.at) out[at % out.length] ^= m.xor;
      return out;
    }
    case 'number': {
      const end = m.scope === 'header' ? (context.headerEnd?.(bytes) ?? lineAt(text, 0)[1]) : text.length;
      const number = spot(text, /[+-]?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?/, m.at, end);
      return number ? toBytes(text.slice(0, number[0]) + m.value + text.slice(number[1])) : bytes;
    }
    case 'name': {
      const NAME = /[A-Za-z_][\w.:#-]*/;
      const name = spot(text, NAME, m.at);
      if (!name) return bytes;
      const other = spot(text, NAME, m.from)!;
      const replacement = m.how === 'empty' ? '' : m.how === 'blank' ? ' '.repeat(name[1] - name[0]) : text.slice(other[0], other[1]);
      return toBytes(text.slice(0, name[0]) + replacement + text.slice(name[1]));
    }
    case 'line': {
      const [s, e] = lineAt(text, m.at);
      if (m.op === 'delete') return toBytes(text.slice(0, s) + text.slice(e));
      if (m.op === 'duplicate') return toBytes(text.slice(0, e) + text.slice(s, e) + text.slice(e));
      const [s2, e2] = lineAt(text, m.with);
      if (s2 === s) return bytes;
      const [x, y] = s < s2 ? [[s, e], [s2, e2]] : [[s2, e2], [s, e]];
      return toBytes(text.slice(0, x[0]) + text.slice(y[0], y[1]) + text.slice(x[1], y[0]) + text.slice(x[0], x[1]) + text.slice(y[1]));
    }
    case 'line-ends': {
      let i = 0;
      const ends = { crlf: () => '\r\n', cr: () => '\r', lf: () => '\n', mixed: () => ['\n', '\r\n', '\r'][i++ % 3] };
      return toBytes(text.replace(/\r\n|\n|\r/g, ends[m.to]));
    }
    case 'encoding':
      return reencode(bytes, m.to);
    case 'columns': {
      if (m.where === 'after-bracket') {
        const bracket = spot(text, /\[/, m.at);
        return bracket ? toBytes(text.slice(0, bracket[1]) + `${m.cell || '0'},`.repeat(m.count) + text.slice(bracket[1])) : bytes;
      }
      const separator = text.includes('\t') && !text.includes(',') ? '\t' : ',';
      const end = spot(text, /\r\n|\n|\r/, m.at)?.[0] ?? text.length;
      return toBytes(text.slice(0, end) + (separator + m.cell).repeat(m.count) + text.slice(end));
    }
    case 'field': {
      const fields = context.fields?.(bytes) ?? [];
      const field = fields[m.at % fields.length];
      if (!field) return bytes;
      const out = bytes.slice();
      const view = new DataView(out.buffer);
      const size = { int8: 1, uint8: 1, int16: 2, uint16: 2, float32: 4 }[field.type];
      if (field.offset + size > out.length) return bytes;
      const v = m.value;
      const int = Number.isFinite(v) ? Math.trunc(v) : 0;
      if (field.type === 'float32') view.setFloat32(field.offset, v, field.littleEndian);
      else if (field.type === 'int8' || field.type === 'uint8') view.setUint8(field.offset, int & 0xff);
      else view.setUint16(field.offset, int & 0xffff, field.littleEndian);
      return out;
    }
  }
}

function reencode(bytes: Uint8Array, to: Extract<Mutation, { kind: 'encoding' }>['to']): Uint8Array {
  const utf16 = (littleEndian: boolean, bom: boolean) => {
    const text = new TextDecoder('utf-8').decode(bytes);
    const units = (bom ? '\uFEFF' : '') + text;
    const out = new Uint8Array(units.length * 2);
    const view = new DataView(out.buffer);
    for (let i = 0; i < units.length; i++) view.setUint16(2 * i, units.charCodeAt(i), littleEndian);
    return out;
  };
  switch (to) {
    case 'utf8-bom':
      return concat(new Uint8Array([0xef, 0xbb, 0xbf]), bytes);
    case 'utf16le-bom':
      return utf16(true, true);
    case 'utf16be-bom':
      return utf16(false, true);
    case 'utf16le':
      return utf16(true, false);
    case 'latin1': {
      // Letters as Latin-1 accented bytes, which are not valid UTF-8 on their own.
      const out = bytes.slice();
      for (let i = 0; i < out.length; i++) if (out[i] === 0x65 /* e */) out[i] = 0xe9;
      return out;
    }
    case 'nul':
      return concat(bytes.slice(0, bytes.length >> 1), new Uint8Array(16), bytes.slice(bytes.length >> 1));
  }
}

function concat(...parts: Uint8Array[]): Uint8Array {
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const p of parts) {
    out.set(p, at);
    at += p.length;
  }
  return out;
}

/** The mutations as one line each, for a failure report. */
export function describeMutations(mutations: Mutation[]): string {
  return mutations.map((m) => JSON.stringify(m)).join(' then ');
}
