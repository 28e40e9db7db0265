// Where the app imports performances: in a Web Worker (performance/import.worker.ts) when the platform has one, so
// a long take never freezes the tab; directly otherwise (Node: the tests). Both run the same importPerformance.
// The file's bytes come back with the answer (transferred both ways, never copied): a file that leaves a question
// open (its axes, its rate: import-questions.ts) is imported again with the user's answers.
import type { Performance } from '../domain/performance';
import type { ImportOptions } from '../performance/import-options';
import { importPerformance } from '../performance/import-performance';
import type { ImportResponse } from '../performance/import.worker';

/** The take, or the import's error (naming the file, line, frame…), and the file's bytes back. */
export interface ImportResult {
  performance: Performance | null;
  error: string | null;
  data: ArrayBuffer;
}

export type PerformanceImporter = (data: ArrayBuffer, fileName: string, options?: ImportOptions) => Promise<ImportResult>;

export const importInProcess: PerformanceImporter = async (data, fileName, options) => {
  try {
    return { performance: importPerformance(data, fileName, options), error: null, data };
  } catch (error) {
    return { performance: null, error: error instanceof Error ? error.message : String(error), data };
  }
};

export function workerImporter(): PerformanceImporter {
  let worker: Worker | null = null;
  let nextId = 1;
  const pending = new Map<number, { resolve: (r: ImportResult) => void; reject: (e: Error) => void }>();
  const start = (): Worker => {
    const w = new Worker(new URL('../performance/import.worker.ts', import.meta.url), { type: 'module' });
    w.onmessage = (event: MessageEvent<ImportResponse>) => {
      const entry = pending.get(event.data.id);
      if (!entry) return;
      pending.delete(event.data.id);
      const r = event.data;
      entry.resolve('error' in r ? { performance: null, error: r.error, data: r.data } : { performance: r.performance, error: null, data: r.data });
    };
    w.onerror = (event) => {
      // A crashed import worker fails what it held and is started again for the next file.
      const message = event.message ? `performance import failed: ${event.message}` : 'performance import worker failed to load';
      for (const entry of pending.values()) entry.reject(new Error(message));
      pending.clear();
      w.terminate();
      worker = null;
    };
    return w;
  };
  return (data, fileName, options) =>
    new Promise<ImportResult>((resolve, reject) => {
      worker ??= start();
      const id = nextId++;
      pending.set(id, { resolve, reject });
      worker.postMessage({ id, data, fileName, options }, [data]);
    });
}

export function defaultImporter(): PerformanceImporter {
  return typeof Worker === 'undefined' ? importInProcess : workerImporter();
}
