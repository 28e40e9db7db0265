// A file read whole as an ArrayBuffer, which the rig loaders and performance importers take: for the CLI, the
// scripts and the tests (node only; the app reads File objects).
import { readFileSync } from 'node:fs';

export function readArrayBuffer(path: string): ArrayBuffer {
  const b = readFileSync(path);
  // A small Buffer is a view on node's shared pool: copy out exactly its bytes.
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
}
