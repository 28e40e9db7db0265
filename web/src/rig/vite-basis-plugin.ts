// Vite plugin: serves and builds the KTX2 transcoder beside the app (ktx2-files.ts): the worker script made by
// basis-transcoder-source.ts and three's basis_transcoder.wasm, copied from node_modules (never committed). The dev
// server answers the same paths from memory; in the build they are plain files, so the service worker precaches them.
// The build also drops KTX2Loader's own default URLs of three's glue and .wasm (`new URL(…, import.meta.url)`, which
// Vite would copy into assets/): our loader never fetches them, and three's glue needs eval.
import type { Plugin } from 'vite';
import { basisTranscoderWasm, ktx2WorkerScript } from './basis-transcoder-source';
import { BASIS_WASM_FILE, KTX2_WORKER_FILE } from './ktx2-files';

export function basisTranscoderPlugin(): Plugin {
  let script: string | null = null;
  // What is served and emitted: path in the build, content type, bytes.
  const files: { path: string; type: string; source: () => string | Buffer }[] = [
    { path: KTX2_WORKER_FILE, type: 'text/javascript', source: () => (script ??= ktx2WorkerScript()) },
    { path: BASIS_WASM_FILE, type: 'application/wasm', source: basisTranscoderWasm },
  ];
  return {
    name: 'glissoir-basis-transcoder',
    enforce: 'pre',
    transform(code, id) {
      if (!id.replace(/\\/g, '/').endsWith('three/examples/jsm/loaders/KTX2Loader.js')) return null;
      const defaults = /new URL\( '\.\.\/libs\/basis\/basis_transcoder\.(wasm|js)', import\.meta\.url \)\.toString\(\)/g;
      const out = code.replace(defaults, "''");
      if (out === code) throw new Error(`${id}: KTX2Loader's default transcoder URLs not found (three updated?): see vite-basis-plugin.ts`);
      return { code: out, map: null };
    },
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        const file = files.find((f) => (req.url ?? '').split('?')[0].endsWith(`/${f.path}`));
        if (!file) return next();
        res.setHeader('Content-Type', file.type);
        res.end(file.source());
      });
    },
    generateBundle() {
      for (const file of files) this.emitFile({ type: 'asset', fileName: file.path, source: file.source() });
    },
  };
}
