// Makes a rig file loadable by our glTF loader set-up before three.js parses it, and says what it changed.
// Textures are shown where they can be decoded: PNG, JPEG and WebP in a browser (three's loader decodes them with
// the DOM's image decoders), KTX2 (KHR_texture_basisu) when the caller gives a KTX2 loader (the app's, with the
// transcoder from our own origin: ktx2-textures.ts). Elsewhere — Node: the CLI, batch, the tests — a texture is not
// needed to solve, so the textures are skipped (the materials keep their base colour) with a note naming each image,
// rather than failing the whole rig. The file's own bytes, images included, are what a baked GLB copies.
import { parseJsonText } from '../domain/json-text';
import { type GltfJson, isGlb, readGlb, writeGlb } from './glb-container';
import { describeImage, imageInfo, type ImageInfo } from './image-info';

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
const KTX2_EXTENSION = 'KHR_texture_basisu';
const DROPPABLE_EXTENSIONS = new Set([KTX2_EXTENSION]);

/** What the caller can decode (load-gltf.ts decides). */
export interface TextureDecoding {
  /** PNG, JPEG, WebP: a browser or a worker (three's loader needs `self.URL` and createImageBitmap or the DOM). */
  images: boolean;
  /** KTX2: a KTX2 loader was given. */
  ktx2: boolean;
}

export const NO_TEXTURE_DECODING: TextureDecoding = { images: false, ktx2: false };

export class RigFileError extends Error {}

export interface PreparedGltf {
  data: ArrayBuffer;
  notes: string[];
}

type Obj = Record<string, unknown>;

/** Removes every texture reference (`…Texture: { index }`, core or extension) under a material. */
function dropTextureRefs(node: Obj): void {
  for (const [key, value] of Object.entries(node)) {
    if (value === null || typeof value !== 'object') continue;
    if (/Texture$/.test(key) && typeof (value as Obj).index === 'number') delete node[key];
    else dropTextureRefs(value as Obj);
  }
}

function dropTextures(json: GltfJson): void {
  delete json.textures;
  delete json.images;
  delete json.samplers;
  for (const material of (json.materials as Obj[] | undefined) ?? []) dropTextureRefs(material);
  json.extensionsUsed = (json.extensionsUsed ?? []).filter((e) => !DROPPABLE_EXTENSIONS.has(e) && e !== 'EXT_texture_webp');
  json.extensionsRequired = (json.extensionsRequired ?? []).filter((e) => !DROPPABLE_EXTENSIONS.has(e) && e !== 'EXT_texture_webp');
}

/** Each image of the file, read from its buffer view or data: URI (an external file is named by its URI). */
function images(json: GltfJson, bin: Uint8Array | null): ImageInfo[] {
  const views = (json.bufferViews as Obj[] | undefined) ?? [];
  return ((json.images as Obj[] | undefined) ?? []).map((image) => {
    const mimeType = typeof image.mimeType === 'string' ? image.mimeType : undefined;
    const view = typeof image.bufferView === 'number' ? views[image.bufferView] : undefined;
    if (view && bin && (view.buffer ?? 0) === 0) {
      const offset = Number(view.byteOffset ?? 0);
      return imageInfo(bin.subarray(offset, offset + Number(view.byteLength)), mimeType);
    }
    const uri = typeof image.uri === 'string' ? image.uri : '';
    const data = /^data:([^;,]*)(;base64)?,(.*)$/s.exec(uri);
    if (data) {
      const bytes = data[2] ? Uint8Array.from(atob(data[3]), (c) => c.charCodeAt(0)) : new TextEncoder().encode(decodeURIComponent(data[3]));
      return imageInfo(bytes, data[1] || mimeType);
    }
    return { format: mimeType?.replace(/^image\//, '').toUpperCase() ?? (uri.split('.').pop() ?? 'unknown').toUpperCase(), width: null, height: null, bytes: 0 };
  });
}

/** "2 texture images (PNG 512×512, 301 KB; KTX2 1024×1024, 72 KB)". */
function listImages(found: ImageInfo[]): string {
  return `${found.length} texture image${found.length === 1 ? '' : 's'} (${found.map((i) => (i.bytes > 0 ? describeImage(i) : `${i.format}, external file`)).join('; ')})`;
}

/** Parses the container, checks the required extensions and skips the textures the caller cannot decode. */
export function prepareGltf(data: ArrayBuffer, fileName: string, decoding: TextureDecoding = NO_TEXTURE_DECODING): PreparedGltf {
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
  const found = images(json, bin);
  const ktx2 = ((json.textures as Obj[] | undefined) ?? []).some((t) => (t.extensions as Obj | undefined)?.[KTX2_EXTENSION] !== undefined);
  const skip = (found.length > 0 || ktx2) && (!decoding.images || (ktx2 && !decoding.ktx2));
  if (!skip) return { data, notes };
  dropTextures(json);
  notes.push(
    !decoding.images
      ? `${fileName}: skipped ${listImages(found)}: not decoded outside a browser, and a texture is not needed to solve; the materials keep their base colour (a baked GLB keeps the images)`
      : `${fileName}: skipped ${listImages(found)}: no KTX2 transcoder was given, the materials keep their base colour`,
  );
  if (bin === null && !isGlb(data)) {
    return { data: new TextEncoder().encode(JSON.stringify(json)).buffer as ArrayBuffer, notes };
  }
  return { data: writeGlb({ json, bin }), notes };
}