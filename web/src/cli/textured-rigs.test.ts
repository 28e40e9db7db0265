// Textured rigs under Node (issue 30 item 2): what Blender and most tools write is a GLB with an embedded PNG or
// JPEG, which three's GLTFLoader cannot decode without a DOM ("self is not defined" before). `glissoir rig`, `solve`
// and `batch` read them, and say which texture they skipped. The rigs: facecap with its own KTX2 texture, and
// facecap re-textured from that same image as PNG, JPEG and WebP (web/src/rig/fixtures/make-textured-facecap.ts).
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { PUBLIC_RIGS } from '../rig/testing/shared-rigs';
import { runCli as run } from './testing/run-cli';

const FIXTURES = join(__dirname, '..', 'rig', 'fixtures');

describe('textured rigs in the CLI', () => {
  it.each([
    ['facecap-png.glb', FIXTURES, 'PNG 512×512, 92 KB'],
    ['facecap-jpeg.glb', FIXTURES, 'JPEG 512×512, 15 KB'],
    ['facecap-webp.glb', FIXTURES, 'WebP 512×512, 6 KB'],
    ['facecap.glb', PUBLIC_RIGS, 'KTX2 1024×1024, 72 KB'],
  ])('glissoir rig reads %s and says it skipped its texture', async (file, dir, image) => {
    const { code, out, err } = await run(['rig', '--rig', join(dir, file), '--trials', '1']);
    expect(err).toBe('');
    expect(code).toBe(0);
    const report = JSON.parse(out);
    expect(report.sliderCount).toBe(52);
    expect(report.vertices).toBe(4368);
    expect(report.notes).toContain(
      `${file}: skipped 1 texture image (${image}): not decoded outside a browser, and a texture is not needed to solve; the materials keep their base colour (a baked GLB keeps the images)`,
    );
  });

  it('glissoir solve and batch solve onto the PNG-textured rig, the note in their summaries', async () => {
    const args = ['--rig', join(FIXTURES, 'facecap-png.glb'), '--map', join(PUBLIC_RIGS, 'facecap97-facecap.map.json'), '--fps', '30'];
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-textured-'));
    const out = join(dir, 'curves.json');
    const solve = await run(['solve', ...args, '--performance', join(PUBLIC_RIGS, 'facecap-track-97.csv'), '--out', out]);
    expect(solve.code).toBe(0);
    const summary = JSON.parse(solve.out);
    expect(summary.frames).toBe(335);
    expect(summary.notes.join(' ')).toMatch(/facecap-png\.glb: skipped 1 texture image \(PNG 512×512/);
    expect(JSON.parse(readFileSync(out, 'utf8')).sliders).toHaveLength(52);

    mkdirSync(join(dir, 'takes'));
    copyFileSync(join(PUBLIC_RIGS, 'facecap-track-97.csv'), join(dir, 'takes', 'facecap-track-97.csv'));
    const batch = await run(['batch', ...args, '--performances', join(dir, 'takes'), '--out', join(dir, 'curves'), '--jobs', '1']);
    expect(batch.code).toBe(0);
    const take = batch.out.trim().split('\n').map((l) => JSON.parse(l)).find((l) => l.status === 'ok');
    expect(take.notes.join(' ')).toMatch(/facecap-png\.glb: skipped 1 texture image \(PNG 512×512/);
  });
});
