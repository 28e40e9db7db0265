import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { importPerformance } from '../performance/import-performance';
import { pack, splitState, unpack } from './autosave-db';

describe('autosave records', () => {
  it('stores big typed arrays as Blobs and reads them back bit for bit; small ones stay as they are', async () => {
    const csv = readFileSync(join(__dirname, '..', '..', '..', 'public', 'rigs', 'facecap-track-97.csv'), 'utf8');
    const performance = importPerformance(csv, 'facecap-track-97.csv');
    // 335 frames × 97 points: stretch to 5,000 frames so positions pass the Blob threshold (1 MiB).
    const positions = new Float32Array(5000 * 97 * 3).map((_, i) => performance.positions[i % performance.positions.length]);
    const record = { demo: 'facecap-track-97', performance: { ...performance, positions } };
    const packed = pack(record) as { performance: { positions: unknown; times: unknown } };
    expect(packed.performance.positions).toMatchObject({ __typed: 'Float32Array' });
    expect((packed.performance.positions as { blob: Blob }).blob).toBeInstanceOf(Blob);
    expect(packed.performance.times).toBeInstanceOf(Float64Array);
    const back = (await unpack(packed)) as typeof record;
    expect(back.performance.positions).toBeInstanceOf(Float32Array);
    expect(Buffer.from(back.performance.positions.buffer).equals(Buffer.from(positions.buffer))).toBe(true);
    expect(back.performance.pointNames).toEqual(performance.pointNames);
    expect(back.demo).toBe('facecap-track-97');
  });

  it("keeps a rig's bytes (an ArrayBuffer, small or big) intact", async () => {
    const glb = readFileSync(join(__dirname, '..', '..', '..', 'public', 'rigs', 'rocketbox_Female_Adult_01.glb'));
    // Three copies: past the 1 MiB Blob threshold (the file itself, 0.39 MB, stays an ArrayBuffer).
    const big = Buffer.concat([glb, glb, glb]);
    const bytes = big.buffer.slice(big.byteOffset, big.byteOffset + big.byteLength) as ArrayBuffer;
    const small = glb.buffer.slice(glb.byteOffset, glb.byteOffset + 1000) as ArrayBuffer;
    expect((pack({ bytes }) as { bytes: { __typed?: string } }).bytes.__typed).toBe('ArrayBuffer');
    const back = (await unpack(pack({ reference: { kind: 'file', name: 'r.glb' }, bytes, small }))) as { bytes: ArrayBuffer; small: ArrayBuffer; reference: { name: string } };
    expect(back.bytes).toBeInstanceOf(ArrayBuffer);
    expect(Buffer.from(back.bytes).equals(big)).toBe(true);
    expect(back.small.byteLength).toBe(1000);
    expect(back.reference.name).toBe('r.glb');
  });

  it('keeps the corrected curves with the keys and the solve in its own record', () => {
    const solved = { fps: 30, startTime: 0, frameCount: 2, sliderNames: ['a'], ranges: [[0, 1]] as [number, number][], values: new Float64Array([0, 1]) };
    const corrected = { values: new Float64Array([0.5, 1]), mask: new Float32Array([1, 0]) };
    const { state, results } = splitState({
      map: null,
      solveSettings: { neutral: 'mean', method: 'fast', realignEvery: 0, smoothness: 0, refineNeutral: 0, zoneWeights: {}, identity: 'auto', neutralFrames: null, temporal: 'directional' },
      corrections: { settings: { mode: 'offset', threshold: 0.5, widthFrames: 10, radiusScale: 0.5, teach: 'points' }, keys: [] },
      results: { solved, residuals: null, corrected },
      savedAt: 'now',
    });
    expect(results).toEqual({ solved, residuals: null });
    expect(state.corrected).toBe(corrected);
    expect('results' in state).toBe(false);
  });
});
