// The entry of a `glissoir batch` worker thread. A worker starts as plain Node, without the tsx loader the CLI's
// main thread runs under (or Vitest's transform), so it registers tsx itself, then loads the TypeScript worker.
import { register } from 'tsx/esm/api';

register();
await import('./batch-worker.ts');
