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

export type ImportResponse = { id: number; performance: Performance } | { id: number; error: string };

const scope = self as unknown as DedicatedWorkerGlobalScope;

scope.onmessage = (event: MessageEvent<ImportRequest>) => {
  const { id, data, fileName, options } = event.data;
  try {
    const performance = importPerformance(data, fileName, options);
    const transfer = [performance.positions.buffer, performance.frameNumbers.buffer, performance.times.buffer];
    scope.postMessage({ id, performance } satisfies ImportResponse, transfer as Transferable[]);
  } catch (error) {
    scope.postMessage({ id, error: error instanceof Error ? error.message : String(error) } satisfies ImportResponse);
  }
};
