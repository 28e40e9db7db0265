// The autosave database (IndexedDB): the last session, in three records written only when they change — the rig
// (a user's rig file keeps its bytes: a reload cannot read the user's disk again, so storing them is the only way it
// restores the user's own rig; a demo rig is fetched again by id), the performance (decoded, typed arrays as they
// are), and the editable state (map, settings, keys, results). Structured clone stores typed arrays directly, so a
// 100,000-frame take is not turned into JSON on every change.
import type { Performance } from '../domain/performance';
import type { ProjectDocument, RigReference } from './project-document';

const DB_NAME = 'glissoir';
const STORE = 'session';
const DB_VERSION = 1;

export interface StoredRig {
  reference: RigReference;
  /** The rig file's bytes, for a user's rig (kind "file"); absent for a demo rig. */
  bytes?: ArrayBuffer;
}

export interface StoredSession {
  rig: StoredRig | null;
  performance: { demo: string | null; performance: Performance } | null;
  state: Omit<ProjectDocument, 'rig' | 'performance'> & { savedAt: string };
}

function open(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    const request = indexedDB.open(DB_NAME, DB_VERSION);
    request.onupgradeneeded = () => request.result.createObjectStore(STORE);
    request.onsuccess = () => resolve(request.result);
    request.onerror = () => reject(new Error(`autosave database: ${request.error?.message ?? 'cannot open'}`));
    request.onblocked = () => reject(new Error('autosave database: blocked by another tab'));
  });
}

let db: Promise<IDBDatabase> | null = null;
const database = () => (db ??= open());

function done(tx: IDBTransaction): Promise<void> {
  return new Promise((resolve, reject) => {
    tx.oncomplete = () => resolve();
    tx.onerror = () => reject(new Error(`autosave: ${tx.error?.message ?? 'write failed'}`));
    // Quota exceeded lands here: the caller reports it, the session in memory is untouched.
    tx.onabort = () => reject(new Error(`autosave: ${tx.error?.message ?? 'write aborted'}`));
  });
}

/** Writes the given records (only those present) in one transaction. */
export async function writeSession(records: Partial<StoredSession>): Promise<void> {
  const tx = (await database()).transaction(STORE, 'readwrite');
  const store = tx.objectStore(STORE);
  for (const [key, value] of Object.entries(records)) store.put(value, key);
  await done(tx);
}

export async function readSession(): Promise<StoredSession | null> {
  const tx = (await database()).transaction(STORE, 'readonly');
  const store = tx.objectStore(STORE);
  const get = (key: string) =>
    new Promise<unknown>((resolve, reject) => {
      const r = store.get(key);
      r.onsuccess = () => resolve(r.result);
      r.onerror = () => reject(new Error(`autosave: cannot read ${key}: ${r.error?.message}`));
    });
  const [rig, performance, state] = await Promise.all([get('rig'), get('performance'), get('state')]);
  if (!state) return null;
  return { rig: (rig as StoredRig | undefined) ?? null, performance: (performance as StoredSession['performance'] | undefined) ?? null, state: state as StoredSession['state'] };
}

export async function clearSession(): Promise<void> {
  const tx = (await database()).transaction(STORE, 'readwrite');
  tx.objectStore(STORE).clear();
  await done(tx);
}
