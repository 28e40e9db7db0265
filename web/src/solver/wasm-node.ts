// Loads the WASM solver under Node (the CLI and Vitest). Node's fetch() cannot read a file path, so the binary is
// read from disk and handed to the glue; plain Node ESM lacks the `require`/`__dirname` the glue expects.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { GlissoirApi } from './glissoir-api';

export const WASM_BUILD_DIR = join(dirname(fileURLToPath(import.meta.url)), '..', 'wasm-build');

export async function loadGlissoirNode(): Promise<GlissoirApi> {
  const g = globalThis as Record<string, unknown>;
  g.require ??= createRequire(import.meta.url);
  g.__dirname ??= WASM_BUILD_DIR;
  const wasmPath = join(WASM_BUILD_DIR, 'glissoir.wasm');
  let wasmBinary: Uint8Array;
  try {
    wasmBinary = readFileSync(wasmPath);
  } catch {
    throw new Error(`${wasmPath} is missing: run "npm test" or "node scripts/setup.mjs" to build the WASM module`);
  }
  const { default: createGlissoirModule } = await import('../wasm-build/glissoir.js');
  const raw = await createGlissoirModule({ wasmBinary, print: () => {}, printErr: (t) => process.stderr.write(`${t}\n`) });
  return new GlissoirApi(raw);
}
