// Typed arrays to and from base64 (little-endian, as every platform the app runs on stores them), for the bulk
// arrays of a project file. Chunked so a 100,000-frame take (tens of MB) never builds one giant argument list.
const CHUNK = 0x8000;

export function bytesToBase64(bytes: Uint8Array): string {
  const parts: string[] = [];
  for (let i = 0; i < bytes.length; i += CHUNK) parts.push(String.fromCharCode(...bytes.subarray(i, i + CHUNK)));
  return btoa(parts.join(''));
}

/** Decodes base64; throws a plain message (the caller adds the JSON pointer) on anything that is not base64. */
export function base64ToBytes(text: string): Uint8Array {
  let binary: string;
  try {
    binary = atob(text);
  } catch {
    throw new Error('is not base64');
  }
  const out = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) out[i] = binary.charCodeAt(i);
  return out;
}

type Typed = Float32Array | Float64Array | Int32Array;

export function typedToBase64(array: Typed): string {
  return bytesToBase64(new Uint8Array(array.buffer, array.byteOffset, array.byteLength));
}

function decode<T extends Typed>(text: string, size: number, make: (buffer: ArrayBuffer) => T, expected: number, what: string): T {
  const bytes = base64ToBytes(text);
  if (bytes.length % size !== 0) throw new Error(`holds ${bytes.length} bytes, not a whole number of ${what} (expected ${expected})`);
  if (bytes.length !== expected * size) throw new Error(`holds ${bytes.length / size} ${what}, expected ${expected}`);
  return make(bytes.buffer as ArrayBuffer);
}

export const base64ToFloat32 = (text: string, expected: number) => decode(text, 4, (b) => new Float32Array(b), expected, 'float32 values');
export const base64ToFloat64 = (text: string, expected: number) => decode(text, 8, (b) => new Float64Array(b), expected, 'float64 values');
export const base64ToInt32 = (text: string, expected: number) => decode(text, 4, (b) => new Int32Array(b), expected, 'int32 values');
