// Number decoding for C3D's three processor types (parameter section byte 4): Intel (84) little-endian IEEE,
// DEC (85) little-endian integers with VAX F-floats, MIPS/SGI (86) big-endian IEEE.
export type C3dProcessor = 'intel' | 'dec' | 'mips';

export const PROCESSOR_CODES: Record<number, C3dProcessor> = { 84: 'intel', 85: 'dec', 86: 'mips' };

export class C3dNumbers {
  private readonly view: DataView;
  private readonly little: boolean;

  constructor(
    readonly bytes: Uint8Array,
    readonly processor: C3dProcessor,
  ) {
    this.view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    this.little = processor !== 'mips';
  }

  get length(): number {
    return this.bytes.length;
  }

  int8(at: number): number {
    return this.view.getInt8(at);
  }

  uint8(at: number): number {
    return this.view.getUint8(at);
  }

  int16(at: number): number {
    return this.view.getInt16(at, this.little);
  }

  uint16(at: number): number {
    return this.view.getUint16(at, this.little);
  }

  float32(at: number): number {
    if (this.processor !== 'dec') return this.view.getFloat32(at, this.little);
    // A VAX F-float is an IEEE single with its two 16-bit words swapped and an exponent bias larger by 2:
    // swap the words, read as IEEE, divide by 4.
    const swapped = (this.view.getUint16(at, true) << 16) | this.view.getUint16(at + 2, true);
    scratch.setUint32(0, swapped >>> 0, true);
    return scratch.getFloat32(0, true) / 4;
  }
}

const scratch = new DataView(new ArrayBuffer(4));
