// The GLB binary container (glTF 2.0 §4.4): a 12-byte header, a JSON chunk and an optional BIN chunk.
// Reading and re-writing it lets us patch a rig's JSON (drop a texture we cannot decode) before three.js sees it.
import { parseJsonText } from '../domain/json-text';

const GLB_MAGIC = 0x46546c67; // 'glTF'
const CHUNK_JSON = 0x4e4f534a; // 'JSON'
const CHUNK_BIN = 0x004e4942; // 'BIN\0'

export interface GlbParts {
  json: GltfJson;
  bin: Uint8Array | null;
}

/** The subset of the glTF JSON this code reads or patches; everything else is carried through untouched. */
export interface GltfJson {
  asset?: { version?: string; generator?: string };
  extensionsUsed?: string[];
  extensionsRequired?: string[];
  [key: string]: unknown;
}

export class GlbFormatError extends Error {}

export function isGlb(data: ArrayBuffer): boolean {
  return data.byteLength >= 12 && new DataView(data).getUint32(0, true) === GLB_MAGIC;
}

export function readGlb(data: ArrayBuffer, fileName: string): GlbParts {
  const view = new DataView(data);
  if (!isGlb(data)) throw new GlbFormatError(`${fileName}: not a GLB file (no 'glTF' magic at byte 0)`);
  const version = view.getUint32(4, true);
  if (version !== 2) throw new GlbFormatError(`${fileName}: GLB version ${version}, only version 2 is supported`);
  const length = view.getUint32(8, true);
  if (length > data.byteLength) {
    throw new GlbFormatError(`${fileName}: truncated GLB (header says ${length} bytes, file has ${data.byteLength})`);
  }
  let offset = 12;
  let json: GltfJson | null = null;
  let bin: Uint8Array | null = null;
  while (offset + 8 <= length) {
    const chunkLength = view.getUint32(offset, true);
    const chunkType = view.getUint32(offset + 4, true);
    const start = offset + 8;
    if (start + chunkLength > length) {
      throw new GlbFormatError(`${fileName}: truncated GLB chunk at byte ${offset} (${chunkLength} bytes declared)`);
    }
    if (chunkType === CHUNK_JSON) {
      const text = new TextDecoder().decode(new Uint8Array(data, start, chunkLength));
      json = parseJsonText(text, (place) => new GlbFormatError(`${fileName}: the GLB's JSON chunk is not valid JSON (${place})`)) as GltfJson;
    } else if (chunkType === CHUNK_BIN && bin === null) {
      bin = new Uint8Array(data, start, chunkLength);
    }
    offset = start + chunkLength;
  }
  if (!json) throw new GlbFormatError(`${fileName}: the GLB has no JSON chunk`);
  return { json, bin };
}

function padded(length: number): number {
  return (length + 3) & ~3;
}

export function writeGlb(parts: GlbParts): ArrayBuffer {
  const jsonBytes = new TextEncoder().encode(JSON.stringify(parts.json));
  const jsonLength = padded(jsonBytes.length);
  const binLength = parts.bin ? padded(parts.bin.length) : 0;
  const total = 12 + 8 + jsonLength + (parts.bin ? 8 + binLength : 0);
  const out = new ArrayBuffer(total);
  const view = new DataView(out);
  const bytes = new Uint8Array(out);
  view.setUint32(0, GLB_MAGIC, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonLength, true);
  view.setUint32(16, CHUNK_JSON, true);
  bytes.set(jsonBytes, 20);
  bytes.fill(0x20, 20 + jsonBytes.length, 20 + jsonLength); // JSON chunk pads with spaces
  if (parts.bin) {
    const at = 20 + jsonLength;
    view.setUint32(at, binLength, true);
    view.setUint32(at + 4, CHUNK_BIN, true);
    bytes.set(parts.bin, at + 8);
  }
  return out;
}
