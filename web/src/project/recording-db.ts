// A live recording as it is made (issue 29 item 2), in IndexedDB: the video's chunks as MediaRecorder hands them
// over (every second) and each tracked frame's face geometry as it comes, so that a reload or a crash mid-recording
// keeps what was recorded up to then; the app offers it back on the next load (app/live-recorder.ts). A finished
// recording that became a take is deleted. Its own database, apart from the autosave's (project/autosave-db.ts).

const DB_NAME = 'glissoir-recordings';
const DB_VERSION = 1;
const RECORDINGS = 'recordings';
const CHUNKS = 'chunks';
const FRAMES = 'frames';

export interface RecordingMeta {
  id: string;
  /** Date.now() at its start. */
  startedAt: number;
  name: string;
  width: number;
  height: number;
  mimeType: string;
}

export interface RecordedFrame {
  /** The recording's frame (its video's frame with the same index). */
  index: number;
  /** Seconds since the recording's first frame, on the page's clock. */
  time: number;
  /** The face geometry (tracker mode 'geometry'), or null. */
  mesh: Float32Array | null;
  pose: Float32Array | null;
  /** The refined landmarks (tracker mode 'refined', the default: 468 × 3 normalised), or null; absent in a
   * recording made before live mode tracked them. */
  landmarks?: Float32Array | null;
  /** The live camera the landmarks were solved through (estimated on live mode's first capture, then fixed), when
   * it was fixed by then: the take is unprojected through it. */
  camera?: { verticalFovDegrees: number; from: string } | null;
}

export interface StoredRecording {
  meta: RecordingMeta;
  chunks: Blob[];
  frames: RecordedFrame[];
}

function request<T>(r: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error ?? new Error('IndexedDB request failed'));
  });
}

function done(tx: IDBTransaction): Promise<void> {
  return new Promise((resolve, reject) => {
    tx.oncomplete = () => resolve();
    tx.onerror = () => reject(tx.error ?? new Error('IndexedDB transaction failed'));
    tx.onabort = () => reject(tx.error ?? new Error('IndexedDB transaction aborted'));
  });
}

let opening: Promise<IDBDatabase> | null = null;

function open(): Promise<IDBDatabase> {
  opening ??= new Promise((resolve, reject) => {
    const r = indexedDB.open(DB_NAME, DB_VERSION);
    r.onupgradeneeded = () => {
      const db = r.result;
      if (!db.objectStoreNames.contains(RECORDINGS)) db.createObjectStore(RECORDINGS, { keyPath: 'id' });
      if (!db.objectStoreNames.contains(CHUNKS)) db.createObjectStore(CHUNKS);
      if (!db.objectStoreNames.contains(FRAMES)) db.createObjectStore(FRAMES);
    };
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => {
      opening = null;
      reject(r.error ?? new Error('IndexedDB: the recordings database did not open'));
    };
  });
  return opening;
}

export async function beginRecording(meta: RecordingMeta): Promise<void> {
  const db = await open();
  const tx = db.transaction(RECORDINGS, 'readwrite');
  tx.objectStore(RECORDINGS).put(meta);
  await done(tx);
}

export async function addChunk(id: string, seq: number, chunk: Blob): Promise<void> {
  const db = await open();
  const tx = db.transaction(CHUNKS, 'readwrite');
  tx.objectStore(CHUNKS).put(chunk, [id, seq]);
  await done(tx);
}

export async function addFrames(id: string, frames: RecordedFrame[]): Promise<void> {
  if (frames.length === 0) return;
  const db = await open();
  const tx = db.transaction(FRAMES, 'readwrite');
  for (const f of frames) tx.objectStore(FRAMES).put(f, [id, f.index]);
  await done(tx);
}

/** The recordings kept (unfinished ones: a finished recording is deleted once it became a take), oldest first. */
export async function listRecordings(): Promise<RecordingMeta[]> {
  const db = await open();
  const all = (await request(db.transaction(RECORDINGS).objectStore(RECORDINGS).getAll())) as RecordingMeta[];
  return all.sort((a, b) => a.startedAt - b.startedAt);
}

export async function loadRecording(id: string): Promise<StoredRecording | null> {
  const db = await open();
  const tx = db.transaction([RECORDINGS, CHUNKS, FRAMES]);
  const range = IDBKeyRange.bound([id, -Infinity], [id, Infinity]);
  const [meta, chunks, frames] = await Promise.all([
    request(tx.objectStore(RECORDINGS).get(id)) as Promise<RecordingMeta | undefined>,
    request(tx.objectStore(CHUNKS).getAll(range)) as Promise<Blob[]>,
    request(tx.objectStore(FRAMES).getAll(range)) as Promise<RecordedFrame[]>,
  ]);
  if (!meta) return null;
  // Keys sort by [id, seq] and [id, index]: the chunks and the frames come in order.
  return { meta, chunks, frames };
}

export async function deleteRecording(id: string): Promise<void> {
  const db = await open();
  const tx = db.transaction([RECORDINGS, CHUNKS, FRAMES], 'readwrite');
  const range = IDBKeyRange.bound([id, -Infinity], [id, Infinity]);
  tx.objectStore(RECORDINGS).delete(id);
  tx.objectStore(CHUNKS).delete(range);
  tx.objectStore(FRAMES).delete(range);
  await done(tx);
}
