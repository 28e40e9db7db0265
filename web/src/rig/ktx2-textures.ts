// Browser only: three's KTX2Loader with the transcoder served from our own origin (ktx2-files.ts,
// vite-basis-plugin.ts) instead of a blob: worker built at run time, so the app's CSP needs neither `worker-src blob:`
// nor 'unsafe-eval' (basis-transcoder-source.ts says why). One loader for the app: each one starts its own workers.
import type * as THREE from 'three';
import { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';
import { BASIS_WASM_FILE, KTX2_WORKER_FILE } from './ktx2-files';

class OwnOriginKTX2Loader extends KTX2Loader {
  /** detectSupport() has run with the app's renderer. */
  detected = false;

  constructor(private readonly base: string) {
    super();
    // Before a renderer says which GPU formats it takes, transcode to plain RGBA (every WebGL context takes it).
    this.workerConfig = { astcSupported: false, astcHDRSupported: false, etc1Supported: false, etc2Supported: false, dxtSupported: false, bptcSupported: false, pvrtcSupported: false };
  }

  // KTX2Loader.init() fetches the glue and the .wasm and makes a blob: worker; here only the .wasm is fetched, and the
  // workers run the prebuilt script. The rest of the loader (the container, the formats, the pool) is three's own.
  override init(): Promise<void> {
    this.transcoderPending ??= fetch(new URL(BASIS_WASM_FILE, this.base))
      .then((response) => {
        if (!response.ok) throw new Error(`${BASIS_WASM_FILE}: HTTP ${response.status}`);
        return response.arrayBuffer();
      })
      .then((binary) => {
        this.transcoderBinary = binary;
        const workerUrl = new URL(KTX2_WORKER_FILE, this.base);
        this.workerPool.setWorkerCreator(() => {
          const worker = new Worker(workerUrl);
          const transcoderBinary = binary.slice(0);
          worker.postMessage({ type: 'init', config: this.workerConfig, transcoderBinary }, [transcoderBinary]);
          return worker;
        });
      });
    return this.transcoderPending;
  }
}

let shared: OwnOriginKTX2Loader | null = null;

/** A KTX2 loader of its own (its own workers, its own transcoder start): for measuring a cold start. dispose() it. */
export function newKtx2Loader(renderer?: THREE.WebGLRenderer | null): KTX2Loader {
  const loader = new OwnOriginKTX2Loader(document.baseURI);
  if (renderer) loader.detectSupport(renderer);
  return loader;
}

/**
 * The app's KTX2 loader. With a renderer, the transcoder targets the GPU formats it supports (for the workers it
 * starts from then on); without, plain RGBA.
 */
export function appKtx2Loader(renderer?: THREE.WebGLRenderer | null): KTX2Loader {
  shared ??= new OwnOriginKTX2Loader(document.baseURI);
  if (renderer && !shared.detected) {
    shared.detectSupport(renderer);
    shared.detected = true;
  }
  return shared;
}
