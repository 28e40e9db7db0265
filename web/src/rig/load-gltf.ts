// Loads a glTF rig into a three.js scene, in the browser and in Node alike (the CLI and the tests use the same
// code). Only the meshopt decoder is needed beyond three's GLTFLoader; see gltf-prepare.ts for what is dropped.
import { GLTFLoader, type GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';
import { prepareGltf, RigFileError } from './gltf-prepare';

export interface LoadedGltf {
  gltf: GLTF;
  notes: string[];
}

export async function loadGltf(data: ArrayBuffer, fileName: string): Promise<LoadedGltf> {
  const prepared = prepareGltf(data, fileName);
  await MeshoptDecoder.ready;
  const loader = new GLTFLoader();
  loader.setMeshoptDecoder(MeshoptDecoder);
  const gltf = await new Promise<GLTF>((resolve, reject) => {
    loader.parse(prepared.data, '', resolve, (error: unknown) => {
      const message = error instanceof Error ? error.message : String(error);
      reject(new RigFileError(`${fileName}: ${message.replace(/^THREE\.GLTFLoader: /, '')}`));
    });
  });
  return { gltf, notes: prepared.notes };
}
