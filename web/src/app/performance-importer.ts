// Where the app imports performances: in a Web Worker (performance/import.worker.ts) when the platform has one, so
// a long take never freezes the tab; directly otherwise (Node: the tests). Both run the same importPerformance.
import type { Performance } from '../domain/performance';
import { importPerformance } from '../performance/import-performance';
import type { ImportResponse } from '../performance/import.worker';

export type PerformanceImporter = (data: ArrayBuffer, fileName: string) => Promise<Performance>;

export const importInProcess: PerformanceImporter = async (data, fileName) => importPerformance(data, fileName);

export function workerImporter(): PerformanceImporter {
  let worker: Worker | null = null;
  let nextId = 1;
  const pending = new Map<number, { resolve: (p: Performance) => void; reject: (e: Error) => void }>();
  const start = (): Worker => {
    const w = new Worker(new URL('../performance/import.worker.ts', import.meta.url), { type: 'module' });
    w.onmessage = (event: MessageEvent<ImportResponse>) => {
      const entry = pending.get(event.data.id);
      if (!entry) return;
      pending.delete(event.data.id);
      if ('error' in event.data) entry.reject(new Error(event.data.error));
      else entry.resolve(event.data.performance);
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
  return (data, fileName) =>
    new Promise<Performance>((resolve, reject) => {
      worker ??= start();
      const id = nextId++;
      pending.set(id, { resolve, reject });
      worker.postMessage({ id, data, fileName }, [data]);
    });
}

export function defaultImporter(): PerformanceImporter {
  return typeof Worker === 'undefined' ? importInProcess : workerImporter();
}
