// `glissoir bench --bundle`: the bundle's figures for the demo project with the 19.7 s reference video — the demo rig
// (facecap.glb), the demo take (openface-test.csv) and its shipped map, solved, with the Pexels clip
// (../shared/data/video): the bundle's size (packed, unpacked, per entry) and the time to write it and to open it
// (read, inflate under the caps, hash, parse the project: what the app and the CLI do before anything lands).
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { unzipSync } from 'fflate';
import { readBundle } from '../bundle/bundle-read';
import { writeBundle } from '../bundle/bundle-write';
import { REPO_ROOT, SHARED_DATA } from '../solver/facecap-ground-truth';
import { bundleCommand } from './bundle-command';
import { solveCommand } from './solve-command';

const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
const ms = (v: number) => Number(v.toFixed(1));

/** Runs a command with its one JSON line on stdout kept out of the benchmark's own output. */
async function quietly(run: () => Promise<number>): Promise<void> {
  const write = process.stdout.write;
  process.stdout.write = (() => true) as typeof process.stdout.write;
  try {
    if ((await run()) !== 0) throw new Error('the command failed');
  } finally {
    process.stdout.write = write;
  }
}

export async function benchBundle(runs = 5) {
  const rigs = (name: string) => join(REPO_ROOT, 'public', 'rigs', name);
  const video = join(SHARED_DATA, 'video', 'WolfgangLanger_Pexels.mp4');
  const dir = mkdtempSync(join(tmpdir(), 'glissoir-bench-bundle-'));
  try {
    const files = ['--rig', rigs('facecap.glb'), '--performance', rigs('openface-test.csv'), '--map', rigs('openface68-facecap.map.json')];
    const curves = join(dir, 'demo.curves.json');
    const bundle = join(dir, 'openface-test.glissoir.zip');
    await quietly(() => solveCommand([...files, '--out', curves]));
    await quietly(() => bundleCommand(['create', ...files, '--curves', curves, '--video', video, '--out', bundle]));
    const bytes = new Uint8Array(readFileSync(bundle));
    const openMs: number[] = [];
    let opened = await readBundle(bytes, 'openface-test.glissoir.zip');
    for (let i = 0; i < runs; i++) {
      const t0 = performance.now();
      opened = await readBundle(bytes, 'openface-test.glissoir.zip');
      openMs.push(performance.now() - t0);
    }
    const f = opened.files;
    const contents = {
      project: opened.project,
      rig: f.rig,
      take: f.take,
      map: f.map,
      curves: f.curves,
      video: f.video,
      createdBy: opened.manifest.createdBy,
      createdAt: opened.manifest.createdAt,
    };
    const writeMs: number[] = [];
    for (let i = 0; i < runs; i++) {
      const t0 = performance.now();
      await writeBundle(contents);
      writeMs.push(performance.now() - t0);
    }
    // Packed size per entry: what each costs in the download.
    const packed = new Map<string, number>();
    unzipSync(bytes, { filter: (e) => (packed.set(e.name, e.size), false) });
    return {
      project: 'demo: facecap.glb, openface-test.csv (100 frames), openface68-facecap.map.json, solved, WolfgangLanger_Pexels.mp4 (19.69 s)',
      bytes: bytes.length,
      unpackedBytes: opened.unpackedBytes,
      entries: opened.manifest.entries.map((e) => ({ path: e.path, bytes: e.bytes, packed: packed.get(e.path) })),
      openMs: { median: ms(median(openMs)), runs: openMs.map(ms) },
      writeMs: { median: ms(median(writeMs)), runs: writeMs.map(ms) },
    };
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
