// `glissoir bench --batch`: takes per hour through `glissoir batch` on this machine's cores against the same takes
// one after another, in one run, for two takes: the 100-frame OpenFace take (public/rigs/openface-test.csv, facecap
// rig, openface68 map) and the 5,220-frame benchmark take (facecap's 97-point take tiled back and forth to the
// thesis' 87 s at 60 fps, written as a CSV like facecap-track-97.csv). "One after another" is measured twice: the
// batch's own path on one worker thread (--jobs 1), and one `glissoir solve` process per take, as a shell loop
// would (startup included). Figures, not a test: printed as JSON.
import { spawnSync } from 'node:child_process';
import { copyFileSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { join } from 'node:path';
import { PUBLIC_RIGS, REPO_ROOT } from '../solver/facecap-ground-truth';
import { runBatch } from './batch-command';
import { BENCH_FRAMES } from './bench-command';
import { outputFor } from './batch-takes';
import { parseSolveFlags, type SolveJob } from './solve-job';

/** facecap-track-97.csv tiled forward, backward, forward… to `frames` rows, renumbered, its time step kept. */
export function tileTakeCsv(text: string, frames: number): string {
  const [header, ...rows] = text.trim().split('\n');
  const times = rows.map((r) => Number(r.split(',', 2)[1]));
  const dt = (times[times.length - 1] - times[0]) / (rows.length - 1);
  const out = [header];
  for (let t = 0; t < frames; t++) {
    const lap = Math.floor(t / rows.length);
    const u = t % rows.length;
    const row = rows[lap % 2 === 0 ? u : rows.length - 1 - u];
    out.push(`${t},${(times[0] + t * dt).toFixed(6)},${row.split(',').slice(2).join(',')}`);
  }
  return `${out.join('\n')}\n`;
}

const round = (v: number) => Number(v.toPrecision(4));

interface Case {
  name: string;
  take: string;
  map: string;
  flags: string[];
  copies: number;
  processCopies: number;
}

export async function benchBatch(): Promise<Record<string, unknown>> {
  const cores = availableParallelism();
  const dir = join(REPO_ROOT, 'build', 'bench', 'batch');
  rmSync(dir, { recursive: true, force: true });
  mkdirSync(dir, { recursive: true });
  const longTake = join(dir, `facecap-${BENCH_FRAMES}.csv`);
  writeFileSync(longTake, tileTakeCsv(readFileSync(join(PUBLIC_RIGS, 'facecap-track-97.csv'), 'utf8'), BENCH_FRAMES));
  const rig = join(PUBLIC_RIGS, 'facecap.glb');
  // Enough copies that every core has several takes (the pool's tail, one core idle at the end, counts).
  const cases: Case[] = [
    { name: 'openface-100', take: join(PUBLIC_RIGS, 'openface-test.csv'), map: join(PUBLIC_RIGS, 'openface68-facecap.map.json'), flags: ['--fps', '30'], copies: 4 * cores, processCopies: 4 },
    { name: `facecap-${BENCH_FRAMES}`, take: longTake, map: join(PUBLIC_RIGS, 'facecap97-facecap.map.json'), flags: ['--fps', '60'], copies: 2 * cores, processCopies: 2 },
  ];
  const results: Record<string, unknown> = {};
  for (const c of cases) {
    const takes = join(dir, c.name);
    mkdirSync(takes);
    const files = Array.from({ length: c.copies }, (_, i) => join(takes, `take-${String(i).padStart(3, '0')}.csv`));
    for (const f of files) copyFileSync(c.take, f);
    const options = parseSolveFlags({ fps: c.flags[1] });
    const jobs: SolveJob[] = files.map((performance) => ({ rig, rigDef: null, map: c.map, performance, out: outputFor(join(dir, `${c.name}-out`), performance), options }));
    const timed = async (workers: number) => {
      const t0 = performance.now();
      const lines = await runBatch(jobs, { jobs: workers, force: true });
      const seconds = (performance.now() - t0) / 1000;
      const failed = lines.filter((l) => l.status !== 'ok');
      if (failed.length) throw new Error(`bench --batch: ${c.name}: ${JSON.stringify(failed[0])}`);
      return { workers, takes: files.length, seconds: round(seconds), takesPerHour: round((files.length / seconds) * 3600) };
    };
    const parallel = await timed(cores);
    const oneWorker = await timed(1);
    // One `glissoir solve` process per take, one after another (a shell loop): fewer copies, the rate is per take.
    const t0 = performance.now();
    for (const performance of files.slice(0, c.processCopies)) {
      const run = spawnSync(process.execPath, [join(REPO_ROOT, 'bin', 'glissoir.mjs'), 'solve', '--rig', rig, '--map', c.map, '--performance', performance, ...c.flags, '--out', join(dir, `${c.name}-solve.json`)], { encoding: 'utf8' });
      if (run.status !== 0) throw new Error(`bench --batch: glissoir solve ${performance}: ${run.stderr.trim()}`);
    }
    const processSeconds = (performance.now() - t0) / 1000;
    const processes = { takes: c.processCopies, seconds: round(processSeconds), takesPerHour: round((c.processCopies / processSeconds) * 3600) };
    results[c.name] = {
      take: c.name === 'openface-100' ? 'public/rigs/openface-test.csv (100 frames, 68 points)' : `facecap-track-97.csv tiled to ${BENCH_FRAMES} frames (97 points)`,
      batchOnCores: parallel,
      oneAfterAnotherOneWorker: oneWorker,
      oneAfterAnotherSolveProcesses: processes,
      speedupOverOneWorker: round(parallel.takesPerHour / oneWorker.takesPerHour),
      speedupOverSolveProcesses: round(parallel.takesPerHour / processes.takesPerHour),
    };
  }
  return { cores, rig: 'facecap.glb (52 sliders)', options: 'the defaults of glissoir solve (actor neutral, fast, smooth auto)', ...results };
}
