// What a glTF image is, read from its first bytes without decoding it (no DOM, no codec): the format and, where the
// header says it, the size. For the notes that tell which textures were shown or skipped.

export interface ImageInfo {
  format: 'PNG' | 'JPEG' | 'WebP' | 'KTX2' | string;
  width: number | null;
  height: number | null;
  bytes: number;
}

const KTX2_MAGIC = [0xab, 0x4b, 0x54, 0x58, 0x20, 0x32, 0x30, 0xbb];

function jpegSize(b: Uint8Array, view: DataView): [number, number] | null {
  // Walk the markers to the first start-of-frame (SOF0–SOF15 but DHT C4, JPG C8, DAC CC): height then width.
  let at = 2;
  while (at + 9 < b.length && b[at] === 0xff) {
    const marker = b[at + 1];
    const length = view.getUint16(at + 2);
    if (marker >= 0xc0 && marker <= 0xcf && marker !== 0xc4 && marker !== 0xc8 && marker !== 0xcc) return [view.getUint16(at + 7), view.getUint16(at + 5)];
    at += 2 + length;
  }
  return null;
}

function webpSize(b: Uint8Array, view: DataView): [number, number] | null {
  const chunk = String.fromCharCode(...b.subarray(12, 16));
  if (chunk === 'VP8 ' && b.length >= 30) return [view.getUint16(26, true) & 0x3fff, view.getUint16(28, true) & 0x3fff];
  if (chunk === 'VP8L' && b.length >= 25) {
    const bits = view.getUint32(21, true);
    return [(bits & 0x3fff) + 1, ((bits >> 14) & 0x3fff) + 1];
  }
  if (chunk === 'VP8X' && b.length >= 30) return [1 + (b[24] | (b[25] << 8) | (b[26] << 16)), 1 + (b[27] | (b[28] << 8) | (b[29] << 16))];
  return null;
}

/** The image's format from its signature (else the declared MIME type), and its size from its header. */
export function imageInfo(bytes: Uint8Array, mimeType?: string): ImageInfo {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const starts = (sig: number[]) => sig.every((x, i) => bytes[i] === x);
  let format: string = mimeType?.replace(/^image\//, '').toUpperCase() ?? 'unknown';
  let size: [number, number] | null = null;
  if (starts([0x89, 0x50, 0x4e, 0x47]) && bytes.length >= 24) {
    format = 'PNG';
    size = [view.getUint32(16), view.getUint32(20)];
  } else if (starts([0xff, 0xd8, 0xff])) {
    format = 'JPEG';
    size = jpegSize(bytes, view);
  } else if (starts([0x52, 0x49, 0x46, 0x46]) && String.fromCharCode(...bytes.subarray(8, 12)) === 'WEBP') {
    format = 'WebP';
    size = webpSize(bytes, view);
  } else if (starts(KTX2_MAGIC) && bytes.length >= 28) {
    format = 'KTX2';
    size = [view.getUint32(20, true), view.getUint32(24, true)];
  }
  return { format, width: size?.[0] ?? null, height: size?.[1] ?? null, bytes: bytes.length };
}

/** "PNG 512×512, 301 KB". */
export function describeImage(info: ImageInfo): string {
  const size = info.width !== null ? ` ${info.width}×${info.height}` : '';
  return `${info.format}${size}, ${Math.max(1, Math.round(info.bytes / 1024))} KB`;
}
