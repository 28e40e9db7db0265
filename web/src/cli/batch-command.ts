// `glissoir batch --rig R --map M --performances DIR|GLOB --out DIR [--jobs N] [--force] [solve options]` or
// `glissoir batch --manifest takes.json [--out DIR] [--jobs N] [--force]` (docs/batch.md): many takes solved on N
// worker threads (batch-worker.ts, each running solveJob, the path of `glissoir solve`), one JSON line per take on
// stdout as it finishes, a summary line last, a progress line on stderr. A failing take is reported and the others
// go on. Exit code: 0 all solved (or up to date), 1 a take failed, 2 the batch itself was wrong (usage).
import { mkdirSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { resolve } from 'node:path';
import { parseArgs } from 'node:util';
import { Worker } from 'node:worker_threads';
import { joinAxisArguments } from '../performance/import-args';
import { BatchUsageError, findTakes, isUpToDate, outputFor, readManifest, type BatchPlan } from './batch-takes';
import { trackVideoJobs, type VideoTracking } from './batch-videos';
import type { WorkerReply } from './batch-protocol';
import { parseSolveFlags, SOLVE_FLAGS, SOLVE_OPTIONS_USAGE, type SolveJob } from './solve-job';

export const BATCH_USAGE = `usage: glissoir batch --rig R.glb --map M.json --performances DIR|GLOB --out DIR [--jobs N] [--force] [options]
       glissoir batch --manifest takes.json [--out DIR] [--jobs N] [--force]
  --performances P       a folder (its .csv, .trc, .c3d, .json takes), a quoted glob ("takes/**/*.c3d") or one take;
                         videos (.mp4, .mov, .webm, …) are tracked first into DIR/<name>.mediapipe.json (as
                         glissoir track does; kept for a re-run unless the video is newer)
  --manifest FILE        a glissoir.batch manifest: takes, each with its own rig, map or options (docs/batch.md)
  --rig FILE, --rig-def FILE, --map FILE   as for glissoir solve, for every take
  --out DIR              where each take's curves go: DIR/<take name>.curves.json
  --jobs N               worker threads (default: the machine's cores)
  --force                solve every take, even those whose output is up to date
  the solve options of glissoir solve, for every take:
${SOLVE_OPTIONS_USAGE}
exit code: 0 every take solved or up to date, 1 a take failed, 2 a usage error (nothing solved)`;

/** What the batch says about one take, as its JSON line. */
export type TakeLine =
  | { take: string; status: 'ok'; frames: number; seconds: number; solveSeconds: number; energy: { fixed: number; realigned: number }; out: string; warnings?: string[]; notes?: string[] }
  | { take: string; status: 'skipped'; out: string; reason: 'up to date' }
  | { take: string; status: 'error'; error: string; out?: string };

export interface BatchOptions {
  /** Worker threads (at most one per take to solve). */
  jobs: number;
  force?: boolean;
  /** Each take's line, as it finishes (skipped takes first). */
  onLine?: (line: TakeLine) => void;
  onProgress?: (done: number, total: number, failed: number) => void;
}

const round = (v: number) => Number(v.toPrecision(6));
const WORKER_URL = new URL('./batch-worker.mjs', import.meta.url);

/**
 * Solves `jobs` on a pool of worker threads; returns every take's line in the jobs' order. Takes whose output is
 * up to date (isUpToDate) are skipped unless `force`; two takes writing the same output are an error for the second.
 */
export async function runBatch(jobs: SolveJob[], options: BatchOptions): Promise<TakeLine[]> {
  const lines: TakeLine[] = new Array(jobs.length);
  let done = 0;
  let failed = 0;
  const finish = (i: number, line: TakeLine) => {
    lines[i] = line;
    done++;
    if (line.status === 'error') failed++;
    options.onLine?.(line);
    options.onProgress?.(done, jobs.length, failed);
  };
  const queue: number[] = [];
  const writer = new Map<string, string>();
  jobs.forEach((job, i) => {
    const out = resolve(job.out);
    const first = writer.get(out);
    if (first !== undefined) {
      finish(i, { take: job.performance, status: 'error', error: `${job.performance}: its output ${job.out} is also the output of ${first}: rename one of the takes`, out: job.out });
      return;
    }
    writer.set(out, job.performance);
    if (!options.force && isUpToDate(job)) finish(i, { take: job.performance, status: 'skipped', out: job.out, reason: 'up to date' });
    else queue.push(i);
  });
  for (const i of queue) mkdirSync(resolve(jobs[i].out, '..'), { recursive: true });

  await new Promise<void>((allDone) => {
    let running = 0;
    const startWorker = () => {
      const worker = new Worker(WORKER_URL);
      running++;
      let current: { index: number; started: number } | null = null;
      let ready = false;
      const next = () => {
        const index = queue.shift();
        if (index === undefined) {
          current = null;
          void worker.terminate();
          return;
        }
        current = { index, started: performance.now() };
        worker.postMessage({ id: index, job: jobs[index] });
      };
      worker.on('message', (message: WorkerReply | { ready: true }) => {
        if ('ready' in message) {
          ready = true;
          return next();
        }
        const job = jobs[message.id];
        const seconds = round((performance.now() - current!.started) / 1000);
        if (message.ok) {
          const s = message.summary;
          const warnings = (s.warnings as string[] | undefined) ?? [];
          const notes = (s.notes as string[] | undefined) ?? [];
          finish(message.id, { take: job.performance, status: 'ok', frames: s.frames, seconds, solveSeconds: s.seconds, energy: s.energy, out: job.out, ...(warnings.length ? { warnings } : {}), ...(notes.length ? { notes } : {}) });
        } else {
          finish(message.id, { take: job.performance, status: 'error', error: message.error });
        }
        next();
      });
      // A worker that dies (out of memory, a crash in the module) fails the take it held; a new worker takes the
      // rest of the queue, so one bad take cannot stop the batch.
      // One that dies before it is ready (it could not load at all) would die again: every take left fails with it.
      worker.on('error', (error) => {
        const failed = current ? [current.index] : ready ? [] : queue.splice(0);
        for (const i of failed) finish(i, { take: jobs[i].performance, status: 'error', error: `${jobs[i].performance}: the solver's worker thread died: ${error.message}` });
        current = null;
      });
      worker.on('exit', () => {
        running--;
        if (queue.length > 0) startWorker();
        else if (running === 0) allDone();
      });
    };
    if (queue.length === 0) return allDone();
    for (let w = 0; w < Math.min(options.jobs, queue.length); w++) startWorker();
  });
  return lines;
}

/**
 * The progress line on stderr: rewritten in place (\r) on a terminal; in a log (not a TTY) a plain line every
 * tenth of the batch, so a scheduler's log shows progress without a line per take.
 */
export function progressReporter(stream: NodeJS.WriteStream, startedAt: number): BatchOptions['onProgress'] {
  return (done, total, failed) => {
    const text = `glissoir batch: ${done}/${total} takes, ${failed} failed, ${((performance.now() - startedAt) / 1000).toFixed(1)} s`;
    if (stream.isTTY) stream.write(`\r${text}${done === total ? '\n' : ''}`);
    else if (done === total || done % Math.max(1, Math.ceil(total / 10)) === 0) stream.write(`${text}\n`);
  };
}

async function planFromFlags(args: string[]): Promise<{ plan: BatchPlan; jobs: number; force: boolean }> {
  let values;
  try {
    ({ values } = parseArgs({
      args: joinAxisArguments(args),
      options: {
        ...SOLVE_FLAGS,
        rig: { type: 'string' },
        'rig-def': { type: 'string' },
        map: { type: 'string' },
        performances: { type: 'string' },
        manifest: { type: 'string' },
        out: { type: 'string' },
        jobs: { type: 'string' },
        force: { type: 'boolean' },
        help: { type: 'boolean' },
      },
      strict: true,
      allowPositionals: false,
    }));
  } catch (error) {
    throw new BatchUsageError((error as Error).message);
  }
  const jobs = values.jobs === undefined ? availableParallelism() : Number(values.jobs);
  if (!(Number.isInteger(jobs) && jobs >= 1)) throw new BatchUsageError(`--jobs "${values.jobs}": expected a whole number >= 1`);
  const force = !!values.force;
  const out = values.out !== undefined ? resolve(values.out) : undefined;
  if (values.manifest !== undefined) {
    const mixed = Object.keys(values).filter((k) => !['manifest', 'out', 'jobs', 'force'].includes(k));
    if (mixed.length) throw new BatchUsageError(`--manifest: give ${mixed.map((k) => `--${k}`).join(', ')} in the manifest (its options apply to its takes)`);
    return { plan: readManifest(values.manifest, out), jobs, force };
  }
  for (const flag of ['rig', 'map', 'performances', 'out'] as const) if (!values[flag]) throw new BatchUsageError(`--${flag} is required (or give --manifest)`);
  let options;
  try {
    options = parseSolveFlags(values);
  } catch (error) {
    throw new BatchUsageError((error as Error).message);
  }
  const takes = await findTakes(values.performances!);
  const rigDef = values['rig-def'] ?? null;
  return { plan: { manifest: null, jobs: takes.map((performance) => ({ rig: values.rig!, rigDef, map: values.map!, performance, out: outputFor(out!, performance), options })) }, jobs, force };
}

export async function batchCommand(args: string[]): Promise<number> {
  if (args.includes('--help')) {
    process.stdout.write(`${BATCH_USAGE}\n`);
    return 0;
  }
  const startedAt = performance.now();
  let planned;
  try {
    planned = await planFromFlags(args);
  } catch (error) {
    if (!(error instanceof BatchUsageError)) throw error;
    process.stderr.write(`glissoir batch: ${error.message}\n${BATCH_USAGE}\n`);
    return 2;
  }
  const { plan, jobs, force } = planned;
  // Videos first: each tracked into a take beside its curves; a line names the video and how it was tracked.
  const videos = await trackVideoJobs(plan.jobs, force);
  const print = (line: TakeLine & { tracking?: VideoTracking }) => process.stdout.write(`${JSON.stringify(line)}\n`);
  videos.failed.forEach(print);
  const solved = await runBatch(videos.jobs, {
    jobs,
    force,
    onLine: (line) => {
      const tracking = videos.tracked.get(line.take);
      print(tracking ? { ...line, tracking } : line);
    },
    onProgress: progressReporter(process.stderr, startedAt),
  });
  const lines = [...videos.failed, ...solved];
  const count = (status: TakeLine['status']) => lines.filter((l) => l.status === status).length;
  const summary = { takes: lines.length, ok: count('ok'), skipped: count('skipped'), failed: count('error'), jobs: Math.min(jobs, lines.length), seconds: round((performance.now() - startedAt) / 1000), ...(plan.manifest ? { manifest: plan.manifest } : {}) };
  process.stdout.write(`${JSON.stringify({ summary })}\n`);
  return summary.failed > 0 ? 1 : 0;
}
