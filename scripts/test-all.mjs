// `npm test` after set-up: the C++ unit tests (ctest, plain and under ASan + UBSan), the type check, Vitest and
// Playwright. Every suite runs even if an earlier one fails, so one run shows every failure; the exit code is
// non-zero if any failed.
import { ROOT, log, run } from './lib.mjs';
import { join } from 'node:path';

const bin = (name) => join(ROOT, 'node_modules', '.bin', name);
const suites = [
  ['ctest (C++ core)', 'ctest', ['--test-dir', 'build/native', '--output-on-failure']],
  // The same tests built with -fsanitize=address,undefined (build/asan): any report fails its test.
  ['ctest (C++ core under ASan+UBSan)', 'ctest', ['--test-dir', 'build/asan', '--output-on-failure']],
  ['ctest (WASM SIMD kernels in Node)', 'ctest', ['--test-dir', 'build/wasm', '--output-on-failure']],
  ['tsc (type check)', bin('tsc'), ['--noEmit', '-p', 'tsconfig.json']],
  ['vitest (TypeScript + WASM in Node)', bin('vitest'), ['run']],
  ['playwright (app in Chromium)', bin('playwright'), ['test']],
];

const results = [];
for (const [name, command, args] of suites) {
  log(`running ${name}`);
  const code = run(command, args, { env: { ...process.env, FORCE_COLOR: '0' } });
  results.push([name, code]);
}
log('summary:');
for (const [name, code] of results) process.stdout.write(`  ${code === 0 ? 'PASS' : 'FAIL'}  ${name}\n`);
const failed = results.filter(([, code]) => code !== 0).length;
process.stdout.write(`${results.length - failed} passed, ${failed} failed\n`);
process.exit(failed === 0 ? 0 : 1);
