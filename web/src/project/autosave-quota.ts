// What the user is told when the browser's storage cannot hold part of the autosave (issue 31 item 14): which part
// was not saved, how large it is, what the site may store, what does come back after a reload and what does not,
// and that nothing on screen is lost. Framework-free: project-controller.ts writes the records, this says it.
import type { RecordKey } from './autosave-db';

export interface UnsavedRecord {
  key: RecordKey;
  bytes: number;
}

export interface UnsavedContext {
  /** The take's and the rig's names, for the sentence. */
  take: string | null;
  rig: string | null;
  keys: number;
}

const MB = (bytes: number) => `${(bytes / 1e6).toFixed(1)} MB`;

function what(r: UnsavedRecord, c: UnsavedContext): string {
  switch (r.key) {
    case 'performance':
      return `the take${c.take ? ` ${c.take}` : ''} (${MB(r.bytes)})`;
    case 'results':
      return `the solved curves (${MB(r.bytes)})`;
    case 'rig':
      return `the rig${c.rig ? ` ${c.rig}` : ''} (${MB(r.bytes)})`;
    case 'state':
      return `the map, settings and keys (${MB(r.bytes)})`;
    default:
      return `${r.key} (${MB(r.bytes)})`;
  }
}

/**
 * The autosave's message when some records did not fit. A take that did not fit takes its curves and keys with it
 * (they mean nothing on another take), so the sentence says those will not come back after a reload either.
 */
export function unsavedMessage(failed: UnsavedRecord[], estimate: { quota: number; usage: number } | null, c: UnsavedContext): string {
  const names = failed.map((r) => what(r, c));
  // The browser's estimate, when it agrees that the record did not fit (Chromium's quota override, DevTools' "custom
  // storage quota", refuses the write while estimate() still reports the disk's quota: figures that would say there
  // was room are left out).
  const largest = Math.max(...failed.map((r) => r.bytes));
  const agrees = estimate && estimate.quota - estimate.usage < largest;
  const room = agrees ? ` (${MB(estimate.quota)} allowed for this site, ${MB(estimate.usage)} used)` : '';
  const keys = failed.some((r) => r.key === 'state' || r.key === 'performance');
  const lost: string[] = [];
  if (failed.some((r) => r.key === 'rig')) lost.push('the rig');
  if (failed.some((r) => r.key === 'performance')) lost.push('the take', 'its curves');
  else if (failed.some((r) => r.key === 'results')) lost.push('the solved curves (solve again)');
  if (keys && c.keys > 0) lost.push(`the ${c.keys} correction key${c.keys === 1 ? '' : 's'}`);
  if (failed.some((r) => r.key === 'state')) lost.push('the map and settings');
  const kept = ['the rig', 'the map and settings'].filter((k) => !lost.includes(k));
  const and = (xs: string[]) => (xs.length < 2 ? xs.join('') : `${xs.slice(0, -1).join(', ')} and ${xs[xs.length - 1]}`);
  return (
    `not autosaved: ${and(names)} — the browser's storage for this site is full${room}. ` +
    `Nothing on screen is lost; after a reload ${and(lost)} would not come back${kept.length ? ` (${and(kept)} would)` : ''}: ` +
    `save the project (Save project…) to keep everything.`
  );
}
