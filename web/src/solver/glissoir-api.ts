// Typed wrapper over the raw WASM module (C ABI in wasm/src/api/glissoir_api.h). Platform-free: the caller passes
// in a module it created (solver.worker.ts in the browser, wasm-node.ts under Node).
// Heap views are re-taken after every call that may grow memory, and results are copied out before freeing.
import type { GlissoirRawModule } from '../wasm-build/glissoir.js';

export interface SimilarityFit {
  /** 3x3 rotation, column-major. */
  rotation: Float64Array;
  scale: number;
  translation: [number, number, number];
}

export class GlissoirApi {
  constructor(readonly raw: GlissoirRawModule) {}

  version(): string {
    return this.raw.UTF8ToString(this.raw._gl_version());
  }

  buildInfo(): string {
    return this.raw.UTF8ToString(this.raw._gl_build_info());
  }

  /** Copies doubles into a fresh heap block; the caller frees it. */
  allocF64(values: ArrayLike<number>): number {
    const ptr = this.raw._malloc(values.length * 8);
    this.raw.HEAPF64.set(values, ptr / 8);
    return ptr;
  }

  readF64(ptr: number, count: number): Float64Array {
    return this.raw.HEAPF64.slice(ptr / 8, ptr / 8 + count);
  }

  /** Similarity Procrustes of src onto dst (K points as xyz triples). Null when the fit is undefined. */
  fitSimilarity(src: ArrayLike<number>, dst: ArrayLike<number>, allowScale = true): SimilarityFit | null {
    const k = src.length / 3;
    const srcPtr = this.allocF64(src);
    const dstPtr = this.allocF64(dst);
    const outPtr = this.raw._malloc(13 * 8);
    try {
      const status = this.raw._gl_fit_similarity(srcPtr, dstPtr, 0, k, allowScale ? 1 : 0, outPtr);
      if (status !== 0) return null;
      const out = this.readF64(outPtr, 13);
      return { rotation: out.slice(0, 9), scale: out[9], translation: [out[10], out[11], out[12]] };
    } finally {
      this.raw._free(srcPtr);
      this.raw._free(dstPtr);
      this.raw._free(outPtr);
    }
  }
}
