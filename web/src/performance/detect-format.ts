// Which reader a file needs: by its extension first, then by its content (a C3D's header key byte 0x50, TRC's
// PathFileType line, JSON, OpenFace's CSV header).
import type { PerformanceFormat } from './raw-performance';
import { looksLikeOpenFace } from './read-openface-csv';

export function detectFormat(data: ArrayBuffer | string, fileName: string): PerformanceFormat | null {
  const ext = /\.([^./\\]+)$/.exec(fileName)?.[1]?.toLowerCase();
  if (ext === 'c3d') return 'c3d';
  if (ext === 'trc') return 'trc';
  if (ext === 'json') return 'mediapipe-json';
  if (typeof data !== 'string' && data.byteLength >= 1024) {
    // Key byte 0x50, and the parameter section it points to names a processor (84–86).
    const b = new Uint8Array(data);
    const processor = b[(b[0] - 1) * 512 + 3];
    if (b[1] === 0x50 && b[0] >= 2 && processor >= 84 && processor <= 86) return 'c3d';
  }
  const head = typeof data === 'string' ? data.slice(0, 65536) : new TextDecoder().decode(data.slice(0, 65536));
  const firstLine = head.replace(/^\uFEFF/, '').split(/\r\n|\n|\r/, 1)[0] ?? '';
  if (/^PathFileType\b/.test(firstLine)) return 'trc';
  if (/^\s*[[{]/.test(head)) return 'mediapipe-json';
  if (ext === 'csv' || firstLine.includes(',')) return looksLikeOpenFace(firstLine) ? 'openface-csv' : 'generic-csv';
  return null;
}
