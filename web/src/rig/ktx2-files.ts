// Where the app serves the KTX2 (Basis Universal) transcoder, relative to the page: emitted into the build and
// answered by the dev server (vite-basis-plugin.ts), precached by the service worker like every file of the build.
export const BASIS_DIR = 'basis/';
/** A classic worker script: three's KTX2Loader worker with the transcoder's glue, made eval-free (basis-transcoder-source.ts). */
export const KTX2_WORKER_FILE = `${BASIS_DIR}ktx2-transcoder.js`;
/** three's basis_transcoder.wasm, unchanged. */
export const BASIS_WASM_FILE = `${BASIS_DIR}basis_transcoder.wasm`;
