// Test helper: the shared real data (../shared/data next to the checkout), read as ArrayBuffers.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { readArrayBuffer } from '../node/read-array-buffer';

export const SHARED_DATA = join(__dirname, '..', '..', '..', '..', 'shared', 'data');

export function readShared(relativePath: string): ArrayBuffer {
  return readArrayBuffer(join(SHARED_DATA, relativePath));
}

export function readSharedText(relativePath: string): string {
  return readFileSync(join(SHARED_DATA, relativePath), 'utf-8');
}
