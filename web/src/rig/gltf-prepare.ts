// Makes a rig file loadable by our glTF loader set-up before three.js parses it, and says what it changed.
// We ship the meshopt decoder but no Basis/KTX2 transcoder: a texture is not needed to retarget, so KTX2 textures
// are dropped (the material keeps its base colour) rather than failing the whole rig.
import { parseJsonText } from '../domain/json-text';
import { type GltfJson, isGlb, readGlb, writeGlb } from './glb-container';

export const SUPPORTED_EXTENSIONS = new Set([
  'KHR_mesh_quantization',
  'EXT_meshopt_compression',
  'KHR_materials_unlit',
  'KHR_texture_transform',
  'KHR_materials_emissive_strength',
  'KHR_materials_ior',
  'KHR_materials_specular',
  'KHR_materials_clearcoat',
  'KHR_materials_sheen',
  'KHR_materials_transmission',
  'KHR_materials_volume',
  'EXT_texture_webp',
]);
const DROPPABLE_EXTENSIONS = new Set(['KHR_texture_basisu']);

export class RigFileError extends Error {}

export interface PreparedGltf {
  data: ArrayBuffer;
  notes: string[];
}

type Obj = Record<string, unknown>;

function dropTextures(json: GltfJson): number {
  const textures = (json.textures as Obj[] | undefined) ?? [];
  const count = textures.length;
  delete json.textures;
  delete json.images;
  delete json.samplers;
  for (const material of (json.materials as Obj[] | undefined) ?? []) {
    const pbr = material.pbrMetallicRoughness as Obj | undefined;
    if (pbr) {
      delete pbr.baseColorTexture;
      delete pbr.metallicRoughnessTexture;
    }
    delete material.normalTexture;
    delete material.occlusionTexture;
    delete material.emissiveTexture;
  }
  return count;
}

/** Parses the container, checks the required extensions and drops what we cannot decode. */
export function prepareGltf(data: ArrayBuffer, fileName: string): PreparedGltf {
  let json: GltfJson;
  let bin: Uint8Array | null = null;
  if (isGlb(data)) {
    ({ json, bin } = readGlb(data, fileName));
  } else {
    const text = new TextDecoder().decode(new Uint8Array(data));
    if (!text.trimStart().startsWith('{')) {
      throw new RigFileError(`${fileName}: neither a GLB (binary glTF) nor a glTF JSON file`);
    }
    json = parseJsonText(text, (place) => new RigFileError(`${fileName}: not valid glTF JSON (${place})`)) as GltfJson;
  }
  if (!json.asset || typeof json.asset.version !== 'string' || !json.asset.version.startsWith('2.')) {
    throw new RigFileError(`${fileName}: asset.version must be "2.x" (glTF 2.0); found ${JSON.stringify(json.asset?.version)}`);
  }
  const notes: string[] = [];
  const required = json.extensionsRequired ?? [];
  const unsupported = required.filter((e) => !SUPPORTED_EXTENSIONS.has(e) && !DROPPABLE_EXTENSIONS.has(e));
  if (unsupported.length > 0) {
    throw new RigFileError(`${fileName}: requires unsupported glTF extension(s) ${unsupported.join(', ')}`);
  }
  const uses = new Set([...(json.extensionsUsed ?? []), ...required]);
  if ([...DROPPABLE_EXTENSIONS].some((e) => uses.has(e))) {
    const dropped = dropTextures(json);
    json.extensionsUsed = (json.extensionsUsed ?? []).filter((e) => !DROPPABLE_EXTENSIONS.has(e));
    json.extensionsRequired = required.filter((e) => !DROPPABLE_EXTENSIONS.has(e));
    notes.push(`dropped ${dropped} KTX2 texture(s): no Basis transcoder is bundled, the face keeps its base colour`);
    if (bin === null && !isGlb(data)) {
      return { data: new TextEncoder().encode(JSON.stringify(json)).buffer as ArrayBuffer, notes };
    }
    return { data: writeGlb({ json, bin }), notes };
  }
  return { data, notes };
}
