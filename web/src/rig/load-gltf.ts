// Loads a glTF rig into a three.js scene, in the browser and in Node alike (the CLI and the tests use the same
// code). Beyond three's GLTFLoader: the meshopt decoder, and the caller's KTX2 loader where it has one (the app's:
// ktx2-textures.ts); see gltf-prepare.ts for the textures skipped where they cannot be decoded.
import { GLTFLoader, type GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';
import { prepareGltf, RigFileError } from './gltf-prepare';

export interface LoadedGltf {
  gltf: GLTF;
  notes: string[];
}

export interface LoadGltfOptions {
  /** Transcodes KTX2 (KHR_texture_basisu) textures; without one they are skipped with a note. */
  ktx2Loader?: KTX2Loader | null;
}

/**
 * Whether three's GLTFLoader can decode images (PNG, JPEG, WebP) here: it reaches for `self.URL` and
 * createImageBitmap (or the DOM's Image). True in a browser's page or worker, false under Node.
 */
export function canDecodeImages(): boolean {
  return typeof self !== 'undefined' && typeof self.URL === 'function' && (typeof createImageBitmap === 'function' || typeof document !== 'undefined');
}

export async function loadGltf(data: ArrayBuffer, fileName: string, options: LoadGltfOptions = {}): Promise<LoadedGltf> {
  const images = canDecodeImages();
  const ktx2Loader = images ? (options.ktx2Loader ?? null) : null;
  const prepared = prepareGltf(data, fileName, { images, ktx2: ktx2Loader !== null });
  await MeshoptDecoder.ready;
  const loader = new GLTFLoader();
  loader.setMeshoptDecoder(MeshoptDecoder);
  if (ktx2Loader) loader.setKTX2Loader(ktx2Loader);
  const gltf = await new Promise<GLTF>((resolve, reject) => {
    loader.parse(prepared.data, '', resolve, (error: unknown) => {
      const message = error instanceof Error ? error.message : String(error);
      reject(new RigFileError(`${fileName}: ${message.replace(/^THREE\.GLTFLoader: /, '')}`));
    });
  });
  return { gltf, notes: prepared.notes };
}
