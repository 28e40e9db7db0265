// Test helper: the shared real data (../shared/data next to the checkout), read as ArrayBuffers.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

export const SHARED_DATA = join(__dirname, '..', '..', '..', '..', 'shared', 'data');

export function readShared(relativePath: string): ArrayBuffer {
  const b = readFileSync(join(SHARED_DATA, relativePath));
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
}

export function readSharedText(relativePath: string): string {
  return readFileSync(join(SHARED_DATA, relativePath), 'utf-8');
}
