// The autosave database (IndexedDB): the last session, in three records written only when they change — the rig
// (a user's rig file keeps its bytes: a reload cannot read the user's disk again, so storing them is the only way it
// restores the user's own rig; a demo rig is fetched again by id), the performance (decoded, typed arrays as they
// are), and the editable state (map, settings, keys, results). Structured clone stores typed arrays directly, so a
// 100,000-frame take is not turned into JSON on every change.
import type { Performance } from '../domain/performance';
import { SOLVE_DEFAULTS, type SolveSummary } from '../store/timeline-store';
import type { ProjectDocument, RigReference } from './project-document';

/**
 * Typed arrays above this size go to the database as Blobs: making a Blob is one memory copy, whereas a put() of the
 * array itself structured-clones it on the main thread (a 100,000-frame take is 80 MB of positions and 40 MB per
 * curves set — hundreds of ms of a frozen tab on each write).
 */
const BLOB_BYTES = 1 << 20;

type Packed = { __typed: 'Float32Array' | 'Float64Array' | 'Int32Array' | 'ArrayBuffer'; blob: Blob };
const TYPED = { Float32Array, Float64Array, Int32Array } as const;

/** Replaces big typed arrays (in plain objects and arrays, a few levels deep) by Blobs. */
export function pack(value: unknown, depth = 0): unknown {
  if (value instanceof ArrayBuffer) return value.byteLength < BLOB_BYTES ? value : ({ __typed: 'ArrayBuffer', blob: new Blob([value]) } satisfies Packed);
  if (ArrayBuffer.isView(value)) {
    const name = value.constructor.name as Packed['__typed'];
    if (value.byteLength < BLOB_BYTES || !(name in TYPED)) return value;
    return { __typed: name, blob: new Blob([value as unknown as ArrayBufferView<ArrayBuffer>]) } satisfies Packed;
  }
  if (depth > 6 || value === null || typeof value !== 'object') return value;
  if (Array.isArray(value)) return value.length > 10_000 ? value : value.map((v) => pack(v, depth + 1));
  if (Object.getPrototypeOf(value) !== Object.prototype) return value; // a Blob, a Date…: stored as it is
  return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, pack(v, depth + 1)]));
}

export async function unpack(value: unknown, depth = 0): Promise<unknown> {
  if (depth > 6 || value === null || typeof value !== 'object' || ArrayBuffer.isView(value)) return value;
  const packed = value as Partial<Packed>;
  if (packed.__typed && packed.blob instanceof Blob) {
    const bytes = await packed.blob.arrayBuffer();
    return packed.__typed === 'ArrayBuffer' ? bytes : new TYPED[packed.__typed](bytes);
  }
  if (Array.isArray(value)) return value.length > 10_000 ? value : Promise.all(value.map((v) => unpack(v, depth + 1)));
  if (value instanceof ArrayBuffer || Object.getPrototypeOf(value) !== Object.prototype) return value;
  const entries = await Promise.all(Object.entries(value).map(async ([k, v]) => [k, await unpack(v, depth + 1)] as const));
  return Object.fromEntries(entries);
}

const DB_NAME = 'glissoir';
const STORE = 'session';
const DB_VERSION = 1;

export interface StoredRig {
  reference: RigReference;
  /** The rig file's bytes, for a user's rig (kind "file"); absent for a demo rig. */
  bytes?: ArrayBuffer;
}

type Results = NonNullable<ProjectDocument['results']>;
/** The 'results' record: the solve, without the corrected curves (those change with every key). */
export type StoredResults = { solved: Results['solved']; residuals: Results['residuals']; rejected?: Results['rejected'] };
/** The 'state' record as stored: the results split off, the corrected curves kept. */
type StoredState = Omit<StoredSession['state'], 'results'> & { results?: unknown; corrected?: Results['corrected'] };

function merge(results: StoredResults | null, corrected: Results['corrected']): ProjectDocument['results'] {
  return results ? { ...results, corrected } : null;
}

/** Splits a session's state into the small 'state' record and the 'results' record. */
export function splitState(state: StoredSession['state']): { state: StoredState; results: StoredResults | null } {
  const { results, ...rest } = state;
  return { state: { ...rest, corrected: results?.corrected ?? null }, results: results ? { solved: results.solved, residuals: results.residuals, ...(results.rejected ? { rejected: results.rejected } : {}) } : null };
}

/**
 * How the take was being reviewed, kept over a reload (not in the project file): the curves shown and the last
 * solve's summary, whose face width the fit error is said in (issue 31 item 12: after a reload it fell back to rig
 * units, and the selection to the default).
 */
export interface StoredReview {
  selected: string[];
  summary: SolveSummary | null;
}

export interface StoredSession {
  rig: StoredRig | null;
  /** file: the take's own file, when the take came from one (a bundle saved after a reload holds it again). */
  performance: { demo: string | null; performance: Performance; file?: { name: string; bytes: ArrayBuffer } } | null;
  state: Omit<ProjectDocument, 'rig' | 'performance'> & { savedAt: string; review?: StoredReview };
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
/** The open database, once it is: lets a page that is going away write without awaiting anything. */
let opened: IDBDatabase | null = null;
const database = () =>
  (db ??= open().then((d) => {
    opened = d;
    return d;
  }));

function done(tx: IDBTransaction): Promise<void> {
  return new Promise((resolve, reject) => {
    tx.oncomplete = () => resolve();
    // The DOMException's name is kept: a QuotaExceededError is told apart from other failures (isQuotaError).
    tx.onerror = () => reject(Object.assign(new Error(`autosave: ${tx.error?.message ?? 'write failed'}`), { name: tx.error?.name ?? 'Error' }));
    // Quota exceeded lands here: the caller reports it, the session in memory is untouched.
    tx.onabort = () => reject(Object.assign(new Error(`autosave: ${tx.error?.message ?? 'write aborted'}`), { name: tx.error?.name ?? 'AbortError' }));
  });
}

/** The reference video: its bytes (a reload cannot read the user's disk again) and how it lines up with the take. */
export interface StoredVideo {
  name: string;
  sha256: string;
  type: string;
  bytes: ArrayBuffer;
  fps: number;
  offsetFrames: number;
  layout: 'split' | 'overlay';
  opacity: number;
}

export interface SessionRecords {
  video?: StoredVideo | null;
  rig?: StoredRig;
  performance?: StoredSession['performance'];
  state?: StoredState;
  results?: StoredResults | null;
}

/** Writes the given records (only those present) in one transaction. */
export async function writeSession(records: SessionRecords): Promise<void> {
  const tx = (await database()).transaction(STORE, 'readwrite');
  const store = tx.objectStore(STORE);
  for (const [key, value] of Object.entries(records)) store.put(pack(value), key);
  await done(tx);
}

/** The browser refused a write for want of storage (IndexedDB's QuotaExceededError). */
export function isQuotaError(error: unknown): boolean {
  const e = error as { name?: string; message?: string } | null;
  return !!e && (e.name === 'QuotaExceededError' || /quota/i.test(e.message ?? ''));
}

/** About how many bytes a record takes: its typed arrays and buffers (the rest is small). */
export function recordBytes(value: unknown, depth = 0): number {
  if (value instanceof ArrayBuffer) return value.byteLength;
  if (ArrayBuffer.isView(value)) return value.byteLength;
  if (value instanceof Blob) return value.size;
  if (depth > 6 || value === null || typeof value !== 'object') return typeof value === 'string' ? value.length : 8;
  let sum = 0;
  for (const v of Array.isArray(value) ? value.slice(0, 10_000) : Object.values(value)) sum += recordBytes(v, depth + 1);
  return sum;
}

export type RecordKey = keyof SessionRecords;

/**
 * Writes the records one transaction each, smallest first, when writing them together was refused for want of
 * storage: what fits is kept, and a record that does not fit is deleted, so that a reload never pairs the new state
 * with an older take, rig or solve. Returns the records that could not be written, with their sizes.
 */
export async function writeRecordsApart(records: SessionRecords): Promise<{ key: RecordKey; bytes: number; error: Error }[]> {
  const failed: { key: RecordKey; bytes: number; error: Error }[] = [];
  const entries = (Object.entries(records) as [RecordKey, unknown][]).map(([key, value]) => ({ key, value, bytes: recordBytes(value) }));
  entries.sort((a, b) => a.bytes - b.bytes);
  for (const { key, value, bytes } of entries) {
    try {
      await writeSession({ [key]: value } as SessionRecords);
    } catch (error) {
      failed.push({ key, bytes, error: error as Error });
    }
  }
  if (failed.length) {
    const tx = (await database()).transaction(STORE, 'readwrite');
    for (const f of failed) tx.objectStore(STORE).delete(f.key);
    await done(tx);
  }
  return failed;
}

/** The site's storage quota and use, in bytes, as far as the browser says (null when it does not). */
export async function storageEstimate(): Promise<{ quota: number; usage: number } | null> {
  try {
    const { quota, usage } = await navigator.storage.estimate();
    return quota !== undefined && usage !== undefined ? { quota, usage } : null;
  } catch {
    return null;
  }
}

/**
 * Writes now, synchronously up to the put() calls (for pagehide: nothing may wait for a later task); false when the
 * database is not open yet.
 */
export function writeSessionNow(records: SessionRecords): boolean {
  if (!opened) return false;
  const tx = opened.transaction(STORE, 'readwrite');
  const store = tx.objectStore(STORE);
  for (const [key, value] of Object.entries(records)) store.put(pack(value), key);
  tx.commit?.();
  return true;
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
  const [rig, performance, state, results] = await Promise.all([get('rig'), get('performance'), get('state'), get('results')]).then((r) => Promise.all(r.map((v) => unpack(v))));
  if (!state) return null;
  // Results live in their own record (written only after a solve); the corrected curves stay with the keys.
  if (results !== undefined) (state as StoredSession['state']).results = merge(results as StoredResults | null, (state as StoredState).corrected ?? null);
  delete (state as StoredState).corrected;
  // Settings added later (refineNeutral, identity, neutralFrames) take their defaults in a session saved before them.
  const stored = state as StoredSession['state'];
  if (stored.solveSettings) stored.solveSettings = { ...SOLVE_DEFAULTS, ...stored.solveSettings };
  return { rig: (rig as StoredRig | undefined) ?? null, performance: (performance as StoredSession['performance'] | undefined) ?? null, state: state as StoredSession['state'] };
}

/** The reference video record, or null (none stored, or closed). */
export async function readVideoRecord(): Promise<StoredVideo | null> {
  const tx = (await database()).transaction(STORE, 'readonly');
  const r = tx.objectStore(STORE).get('video');
  const value = await new Promise<unknown>((resolve, reject) => {
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(new Error(`autosave: cannot read video: ${r.error?.message}`));
  });
  return ((await unpack(value)) as StoredVideo | undefined) ?? null;
}

export async function clearSession(): Promise<void> {
  const tx = (await database()).transaction(STORE, 'readwrite');
  tx.objectStore(STORE).clear();
  await done(tx);
}
