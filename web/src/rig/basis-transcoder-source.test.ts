// The KTX2 transcoder the app serves (basis-transcoder-source.ts) runs without eval: in a V8 context whose code
// generation from strings is off — what a CSP without 'unsafe-eval' does to a worker — three's glue as shipped fails
// and the patched glue transcodes facecap's real KTX2 texture.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { readGlb } from './glb-container';
import { evalFreeTranscoderGlue, ktx2WorkerScript, shippedTranscoderGlue, startTranscoderWithoutEval, transcodeToRgba } from './basis-transcoder-source';
import { PUBLIC_RIGS } from './testing/shared-rigs';

function facecapKtx2(): Uint8Array {
  const file = readFileSync(join(PUBLIC_RIGS, 'facecap.glb'));
  const { json, bin } = readGlb(file.buffer.slice(file.byteOffset, file.byteOffset + file.byteLength), 'facecap.glb');
  const image = (json.images as { bufferView: number }[])[0];
  const view = (json.bufferViews as { byteOffset?: number; byteLength: number }[])[image.bufferView];
  return bin!.slice(view.byteOffset ?? 0, (view.byteOffset ?? 0) + view.byteLength);
}

describe('the eval-free Basis transcoder', () => {
  it('three’s glue needs eval; the patched one transcodes facecap’s texture without it', async () => {
    await expect(startTranscoderWithoutEval(shippedTranscoderGlue()).then((basis) => transcodeToRgba(basis, facecapKtx2(), 'facecap.glb'))).rejects.toThrow(
      /Code generation from strings disallowed/,
    );
    const { width, height, rgba } = transcodeToRgba(await startTranscoderWithoutEval(), facecapKtx2(), 'facecap.glb');
    expect([width, height]).toEqual([1024, 1024]);
    expect(rgba.length).toBe(1024 * 1024 * 4);
    // A face texture, not a flat colour: grey skin, dark brows and eye sockets, pink cheeks.
    let min = 255;
    let max = 0;
    let reddest = 0;
    for (let i = 0; i < rgba.length; i += 4) {
      min = Math.min(min, rgba[i + 1]);
      max = Math.max(max, rgba[i + 1]);
      reddest = Math.max(reddest, rgba[i] - rgba[i + 2]);
    }
    expect(max - min).toBeGreaterThan(150);
    expect(reddest).toBeGreaterThan(10); // 16: the cheeks
  });

  it('the worker script holds the patched glue and three’s worker, and no Function constructor', () => {
    const script = ktx2WorkerScript();
    expect(script).toContain(evalFreeTranscoderGlue());
    expect(script).toContain("self.addEventListener( 'message'");
    expect(script).not.toMatch(/newFunc\(Function|new Function\b/);
    expect(() => evalFreeTranscoderGlue('var BASIS = () => {};')).toThrow(/craftInvokerFunction not found as expected in three's basis_transcoder\.js/);
  });
});
