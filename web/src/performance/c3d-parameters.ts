// The C3D parameter section: groups and parameters, walked record by record with each record's own
// offset-to-next field rather than by adding up the sizes we expect. Facial-Sing.c3d's POINT:LABELS record, for
// one, has no description-length byte: its offset ends right after the data, and a reader that sums sizes fails.
import type { C3dNumbers } from './c3d-numbers';

export interface C3dParameter {
  group: string;
  name: string;
  /** -1 char, 1 byte, 2 int16, 4 float. */
  type: number;
  dims: number[];
  /** Byte offset of the data in the file. */
  dataOffset: number;
}

export class C3dParameters {
  private readonly byKey = new Map<string, C3dParameter>();
  readonly groups = new Set<string>();

  constructor(
    private readonly numbers: C3dNumbers,
    parameters: C3dParameter[],
    groups: string[],
  ) {
    for (const p of parameters) if (!this.byKey.has(`${p.group}:${p.name}`)) this.byKey.set(`${p.group}:${p.name}`, p);
    for (const g of groups) this.groups.add(g);
  }

  get(key: string): C3dParameter | undefined {
    return this.byKey.get(key.toUpperCase());
  }

  /** Every element as a number (bytes unsigned, int16 signed, floats), or undefined when absent or char. */
  numbersOf(key: string): number[] | undefined {
    const p = this.get(key);
    if (!p || p.type === -1) return undefined;
    const count = p.dims.reduce((a, b) => a * b, 1);
    const out: number[] = [];
    for (let i = 0; i < count; i++) {
      const at = p.dataOffset + i * Math.abs(p.type);
      out.push(p.type === 1 ? this.numbers.uint8(at) : p.type === 2 ? this.numbers.int16(at) : this.numbers.float32(at));
    }
    return out;
  }

  number(key: string): number | undefined {
    return this.numbersOf(key)?.[0];
  }

  /** A char parameter as strings (dims [length, count] or [length]), decoded as Latin-1 and right-trimmed. */
  strings(key: string): string[] | undefined {
    const p = this.get(key);
    if (!p || p.type !== -1) return undefined;
    const length = p.dims[0] ?? 1;
    const count = p.dims.slice(1).reduce((a, b) => a * b, 1);
    const out: string[] = [];
    for (let i = 0; i < count; i++) {
      const start = p.dataOffset + i * length;
      out.push(LATIN1.decode(this.numbers.bytes.subarray(start, start + length)).replace(/[\s\0]+$/, ''));
    }
    return out;
  }

  string(key: string): string | undefined {
    return this.strings(key)?.[0];
  }
}

const LATIN1 = new TextDecoder('latin1');

/** Walks the records from `start` to `end` (bytes). Throws with the byte offset when a record runs past the end. */
export function readC3dParameters(numbers: C3dNumbers, start: number, end: number): C3dParameters {
  const groupNames = new Map<number, string>();
  const pending: { groupId: number; parameter: C3dParameter }[] = [];
  let at = start;
  while (at + 2 <= end) {
    const nameLength = Math.abs(numbers.int8(at)); // negative: locked
    const groupId = numbers.int8(at + 1);
    if (nameLength === 0 || groupId === 0) break;
    const name = LATIN1.decode(numbers.bytes.subarray(at + 2, at + 2 + nameLength)).toUpperCase();
    const offsetField = at + 2 + nameLength;
    if (offsetField + 2 > end) throw new Error(`parameter record at byte ${at} runs past the parameter section`);
    const next = numbers.uint16(offsetField);
    const recordEnd = next === 0 ? end : offsetField + next;
    if (groupId < 0) {
      groupNames.set(-groupId, name);
    } else {
      const type = numbers.int8(offsetField + 2);
      const dimCount = numbers.uint8(offsetField + 3);
      const dims: number[] = [];
      for (let d = 0; d < dimCount; d++) dims.push(numbers.uint8(offsetField + 4 + d));
      const dataOffset = offsetField + 4 + dimCount;
      const size = Math.abs(type) * dims.reduce((a, b) => a * b, 1);
      if (![-1, 1, 2, 4].includes(type)) throw new Error(`parameter ${name} at byte ${at} has unknown type ${type}`);
      if (dataOffset + size > numbers.length) throw new Error(`parameter ${name} at byte ${at} runs past the end of the file`);
      pending.push({ groupId, parameter: { group: '', name, type, dims, dataOffset } });
    }
    if (next === 0) break;
    at = recordEnd;
  }
  const parameters = pending.map(({ groupId, parameter }) => ({
    ...parameter,
    group: groupNames.get(groupId) ?? `GROUP${groupId}`,
  }));
  return new C3dParameters(numbers, parameters, [...groupNames.values()]);
}
