/// <reference lib="webworker" />
// Imports a performance off the main thread: a long take (a 100,000-frame CSV is ~180 MB of text) parses for
// seconds, which must not freeze the tab. A thin shell over importPerformance; the result's typed arrays are
// transferred back, an error comes back as its message (which names the file, line, column or frame).
import { importPerformance } from './import-performance';
import type { ImportOptions } from './import-options';
import type { Performance } from '../domain/performance';

export interface ImportRequest {
  id: number;
  data: ArrayBuffer;
  fileName: string;
  options?: ImportOptions;
}

/** data: the request's bytes, transferred back (a file re-imported with the user's answers is not read again). */
export type ImportResponse = { id: number; performance: Performance; data: ArrayBuffer } | { id: number; error: string; data: ArrayBuffer };

const scope = self as unknown as DedicatedWorkerGlobalScope;

scope.onmessage = (event: MessageEvent<ImportRequest>) => {
  const { id, data, fileName, options } = event.data;
  try {
    const performance = importPerformance(data, fileName, options);
    const transfer = [performance.positions.buffer, performance.frameNumbers.buffer, performance.times.buffer, data];
    scope.postMessage({ id, performance, data } satisfies ImportResponse, transfer as Transferable[]);
  } catch (error) {
    scope.postMessage({ id, error: error instanceof Error ? error.message : String(error), data } satisfies ImportResponse, [data]);
  }
};
