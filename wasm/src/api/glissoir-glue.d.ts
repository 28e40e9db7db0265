// Hand-written declarations for the emscripten glue (web/src/wasm-build/glissoir.js), copied beside it by the
// WASM build. Only what the TypeScript side uses is declared; the C functions are those of glissoir_api.h.
export interface GlissoirRawModule {
  HEAPU8: Uint8Array;
  HEAP32: Int32Array;
  HEAPF32: Float32Array;
  HEAPF64: Float64Array;
  UTF8ToString(ptr: number, maxBytes?: number): string;
  stringToUTF8(str: string, ptr: number, maxBytes: number): void;
  lengthBytesUTF8(str: string): number;
  _malloc(bytes: number): number;
  _free(ptr: number): void;
  [cFunction: `_gl_${string}`]: (...args: number[]) => number;
}

export interface GlissoirModuleOptions {
  wasmBinary?: ArrayBuffer | Uint8Array;
  locateFile?: (path: string, prefix: string) => string;
  print?: (text: string) => void;
  printErr?: (text: string) => void;
}

declare function createGlissoirModule(options?: GlissoirModuleOptions): Promise<GlissoirRawModule>;
export default createGlissoirModule;
