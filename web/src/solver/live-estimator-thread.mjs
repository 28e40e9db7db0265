// The entry of the live identity estimator's worker thread (live-estimator-node.ts). A worker starts as plain Node,
// without the tsx loader the CLI's main thread runs under (or Vitest's transform), so it registers tsx itself, then
// loads the TypeScript thread.
import { register } from 'tsx/esm/api';

register();
await import('./live-estimator-thread.ts');
