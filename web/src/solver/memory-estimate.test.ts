import { describe, expect, it } from 'vitest';
import { estimateSolveBytes, maxFramesFor, memoryRefusal, WASM_MEMORY_LIMIT } from './memory-estimate';

describe("the solver's memory estimate", () => {
  it('lets the 100,000-frame take through and refuses 400,000 frames, with the figures', () => {
    expect(memoryRefusal(100_000, 68, 52)).toBeNull();
    const text = memoryRefusal(400_000, 68, 52)!;
    expect(text).toMatch(/^this take is too large for the solver's memory: 400,000 frames × 68 points × 52 sliders need about 2\.\d\d GB, more than the 2\.00 GB/);
    expect(text).toContain(`parts of at most ${maxFramesFor(68, 52).toLocaleString('en-US')} frames`);
  });
  it('grows with frames, points and sliders, and the largest take it allows fits', () => {
    expect(estimateSolveBytes(1000, 68, 52)).toBeLessThan(estimateSolveBytes(2000, 68, 52));
    expect(estimateSolveBytes(1000, 68, 52)).toBeLessThan(estimateSolveBytes(1000, 468, 52));
    expect(estimateSolveBytes(1000, 68, 52)).toBeLessThan(estimateSolveBytes(1000, 68, 120));
    const most = maxFramesFor(468, 52);
    expect(estimateSolveBytes(most, 468, 52)).toBeLessThanOrEqual(WASM_MEMORY_LIMIT);
    expect(memoryRefusal(most + 1, 468, 52)).not.toBeNull();
  });
});
