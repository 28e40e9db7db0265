// Loads a rig file (and its optional sidecar NAME.rig.json) into a Rig, in the browser and in Node alike.
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { buildRig } from './build-rig';
import { loadGltf, type LoadGltfOptions } from './load-gltf';
import type { Rig } from './rig-model';
import { parseRigDef } from './rig-def';

export interface LoadedRig {
  rig: Rig;
  gltf: GLTF;
  notes: string[];
}

export interface SidecarText {
  name: string;
  text: string;
}

/** The sidecar file name that goes with a rig file: face.glb → face.rig.json. */
export function sidecarNameFor(rigFile: string): string {
  return rigFile.replace(/\.(glb|gltf)$/i, '') + '.rig.json';
}

export async function loadRig(data: ArrayBuffer, fileName: string, sidecar?: SidecarText, options: LoadGltfOptions = {}): Promise<LoadedRig> {
  const { gltf, notes } = await loadGltf(data, fileName, options);
  const def = sidecar ? parseRigDef(sidecar.text, sidecar.name) : undefined;
  const rig = buildRig(gltf, fileName, def, sidecar?.name);
  return { rig, gltf, notes: [...notes, ...rig.notes] };
}
