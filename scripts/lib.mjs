// Shared helpers of the set-up and test scripts: running commands, and content stamps that let a second run with
// nothing changed skip the work. Node built-ins only: these run before `npm ci`.
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, readdirSync, statSync, writeFileSync, mkdirSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');

export function log(message) {
  process.stdout.write(`[glissoir] ${message}\n`);
}

/** Runs a command in the repository root, inheriting stdio; returns its exit code (never throws). */
export function run(command, args, options = {}) {
  const result = spawnSync(command, args, { cwd: ROOT, stdio: 'inherit', ...options });
  if (result.error) {
    log(`could not run ${command}: ${result.error.message}`);
    return 127;
  }
  return result.status ?? 1;
}

/** Runs a command and exits the process with its code if it fails. */
export function runOrExit(command, args, options = {}) {
  const code = run(command, args, options);
  if (code !== 0) {
    log(`failed (exit ${code}): ${command} ${args.join(' ')}`);
    process.exit(code);
  }
}

function listFiles(path, out) {
  if (!existsSync(path)) return;
  const info = statSync(path);
  if (info.isDirectory()) {
    for (const name of readdirSync(path).sort()) {
      if (name === 'node_modules' || name === 'wasm-build' || name.startsWith('.')) continue;
      listFiles(join(path, name), out);
    }
  } else {
    out.push(path);
  }
}

/** SHA-256 over the paths and contents of every file under the given roots (relative to the repository). */
export function contentHash(paths) {
  const hash = createHash('sha256');
  const files = [];
  for (const p of paths) listFiles(join(ROOT, p), files);
  for (const file of files) {
    hash.update(relative(ROOT, file));
    hash.update('\0');
    hash.update(readFileSync(file));
  }
  return hash.digest('hex');
}

export function readStamp(file) {
  return existsSync(file) ? readFileSync(file, 'utf8').trim() : '';
}

export function writeStamp(file, value) {
  mkdirSync(dirname(file), { recursive: true });
  writeFileSync(file, `${value}\n`);
}
