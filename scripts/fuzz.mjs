// `npm run fuzz`: the readers' property-based tests (web/src/testing/readers.fuzz.test.ts) with many more cases than
// `npm test` and a random seed. Prints per reader the case count and, for a failure, the seed, the path and the
// command that replays it. A watchdog names the case a reader hangs on (no progress for --hang seconds).
//   node scripts/fuzz.mjs [--runs 30] [--seed N] [--reader 'TRC'] [--hang 60]
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT, log } from './lib.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 && args[i + 1] !== undefined ? args[i + 1] : fallback;
};
const runs = Number(option('runs', 30));
const seed = Number(option('seed', Math.floor(Math.random() * 2 ** 31)));
const reader = option('reader', null);
const hangSeconds = Number(option('hang', 60));
if (!(runs > 0) || !Number.isInteger(seed) || !(hangSeconds > 0)) {
  log('usage: node scripts/fuzz.mjs [--runs MULTIPLIER] [--seed INTEGER] [--reader NAME] [--hang SECONDS]');
  process.exit(2);
}

const dir = mkdtempSync(join(tmpdir(), 'glissoir-fuzz-'));
const report = join(dir, 'report.jsonl');
const progress = join(dir, 'progress.json');
log(`fuzzing the readers: ${runs}× the npm test cases, seed ${seed}${reader ? `, reader ${reader}` : ''}`);

const vitestArgs = ['run', 'web/src/testing/readers.fuzz.test.ts', ...(reader ? ['-t', reader] : [])];
const child = spawn(join(ROOT, 'node_modules', '.bin', 'vitest'), vitestArgs, {
  cwd: ROOT,
  stdio: 'inherit',
  detached: true, // its own process group, so the watchdog can stop vitest and its workers together
  env: {
    ...process.env,
    FORCE_COLOR: '0',
    GLISSOIR_FUZZ_RUNS: String(runs),
    GLISSOIR_FUZZ_SEED: String(seed),
    GLISSOIR_FUZZ_REPORT: report,
    GLISSOIR_FUZZ_PROGRESS: progress,
  },
});

let hung = null;
const watchdog = setInterval(() => {
  if (!existsSync(progress)) return;
  const idle = (Date.now() - statSync(progress).mtimeMs) / 1000;
  if (idle < hangSeconds) return;
  hung = JSON.parse(readFileSync(progress, 'utf8'));
  log(`no progress for ${idle.toFixed(0)} s: stopping vitest`);
  process.kill(-child.pid, 'SIGKILL');
}, 1000);

const code = await new Promise((resolve) => child.on('exit', (c) => resolve(c ?? 1)));
clearInterval(watchdog);

const outcomes = existsSync(report) ? readFileSync(report, 'utf8').trim().split('\n').filter(Boolean).map((l) => JSON.parse(l)) : [];
log('cases per reader:');
for (const o of outcomes) {
  process.stdout.write(`  ${o.failure ? 'FAIL' : 'ok  '}  ${o.reader.padEnd(20)} ${String(o.runs).padStart(7)} cases  seed ${o.seed}\n`);
  if (o.failure) {
    process.stdout.write(`        input:   ${o.failure.input}\n        problem: ${o.failure.problem.split('\n')[0]}\n`);
    process.stdout.write(`        path:    ${o.failure.path}\n        replay:  ${o.failure.replay}\n`);
  }
}
if (hung) {
  process.stdout.write(`  HANG  ${hung.reader}: seed ${hung.seed}, case ${hung.path}, ${hung.file} after ${JSON.stringify(hung.mutations)}\n`);
}
const cases = outcomes.reduce((n, o) => n + o.runs, 0);
const failed = outcomes.filter((o) => o.failure).length + (hung ? 1 : 0);
process.stdout.write(`${cases} cases over ${outcomes.length} readers, ${failed} failed (seed ${seed})\n`);
rmSync(dir, { recursive: true, force: true });
process.exit(failed > 0 || code !== 0 ? 1 : 0);
