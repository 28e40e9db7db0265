import { describe, expect, it } from 'vitest';
import { loadGlissoirNode } from './wasm-node';
import { SolverService } from './solver-service';

describe('the WASM solver under Node', () => {
  it('reports its version and build', async () => {
    const api = await loadGlissoirNode();
    expect(api.version()).toMatch(/^\d+\.\d+\.\d+$/);
    expect(api.buildInfo()).toContain('wasm32-emscripten');
  });

  it('recovers a known similarity through the C ABI', async () => {
    const api = await loadGlissoirNode();
    // Rotation of 90° about Z, scale 2, translation (1, 2, 3), applied to four non-coplanar points.
    const src = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1];
    const dst: number[] = [];
    for (let i = 0; i < 4; i++) {
      const [x, y, z] = src.slice(3 * i, 3 * i + 3);
      dst.push(2 * -y + 1, 2 * x + 2, 2 * z + 3);
    }
    const fit = api.fitSimilarity(Float64Array.from(src), Float64Array.from(dst));
    expect(fit).not.toBeNull();
    expect(fit!.scale).toBeCloseTo(2, 10);
    expect(fit!.translation[0]).toBeCloseTo(1, 10);
    expect(fit!.translation[1]).toBeCloseTo(2, 10);
    expect(fit!.translation[2]).toBeCloseTo(3, 10);
    // Column-major R: first column is R·x̂ = ŷ.
    expect(fit!.rotation[0]).toBeCloseTo(0, 9);
    expect(fit!.rotation[1]).toBeCloseTo(1, 9);
    expect(fit!.rotation[2]).toBeCloseTo(0, 9);
  });

  it('refuses collinear points instead of returning garbage', async () => {
    const service = new SolverService(await loadGlissoirNode());
    const line = Float64Array.from([0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3]);
    expect(await service.handle('fitSimilarity', { src: line, dst: line, allowScale: true })).toBeNull();
  });
});
