// Runs one of the repository's Blender scripts (blender/*.py) with Blender as a Python module: the `bpy` package in
// build/blender-venv, which `node scripts/setup.mjs --blender` installs (pinned, blender/requirements.txt) the first
// time a command needs it. The script prints one `GLISSOIR {json}` line; a failure is `GLISSOIR_ERROR message` on
// stderr (the file and what Blender said), or, if Blender itself died, the end of what it printed.
import { spawn, spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';

const REPO_ROOT = join(import.meta.dirname, '..', '..', '..');

export const BLENDER_DIR = join(REPO_ROOT, 'blender');
export const BLENDER_PYTHON = join(REPO_ROOT, 'build', 'blender-venv', 'bin', 'python');

export class BlenderError extends Error {}

/** Installs the venv if it is missing (scripts/setup.mjs --blender); throws with the set-up's output if that fails. */
export function ensureBlender(): string {
  if (existsSync(join(REPO_ROOT, 'build', 'blender-venv', '.glissoir-requirements.sha256')) && existsSync(BLENDER_PYTHON)) return BLENDER_PYTHON;
  process.stderr.write('glissoir: installing Blender as a Python module (node scripts/setup.mjs --blender)\n');
  const r = spawnSync(process.execPath, [join(REPO_ROOT, 'scripts', 'setup.mjs'), '--blender'], { cwd: REPO_ROOT, encoding: 'utf8' });
  if (r.status !== 0 || !existsSync(BLENDER_PYTHON)) {
    throw new BlenderError(`Blender (bpy) is not installed and node scripts/setup.mjs --blender failed:\n${`${r.stdout ?? ''}${r.stderr ?? ''}`.trim().slice(-2000)}`);
  }
  return BLENDER_PYTHON;
}

/** Runs blender/SCRIPT with ARGS; resolves to the script's report. */
export async function runBlenderScript<T>(script: string, args: string[]): Promise<T> {
  const python = ensureBlender();
  const { code, stdout, stderr } = await new Promise<{ code: number | null; stdout: string; stderr: string }>((resolve, reject) => {
    const child = spawn(python, [join(BLENDER_DIR, script), ...args], { cwd: REPO_ROOT, stdio: ['ignore', 'pipe', 'pipe'] });
    let stdout = '';
    let stderr = '';
    child.stdout.on('data', (d) => (stdout += d));
    child.stderr.on('data', (d) => (stderr += d));
    child.on('error', reject);
    child.on('close', (code) => resolve({ code, stdout, stderr }));
  });
  const failure = /^GLISSOIR_ERROR (.*)$/m.exec(stderr);
  if (failure) throw new BlenderError(failure[1]);
  const line = /^GLISSOIR (\{.*\})$/m.exec(stdout);
  if (code !== 0 || !line) {
    const said = `${stderr}${stdout}`.split('\n').filter((l) => l.trim() && !l.startsWith('WARNING: User property type')).slice(-8).join('\n');
    throw new BlenderError(`Blender (blender/${script}) stopped with exit code ${code}:\n${said}`);
  }
  return JSON.parse(line[1]) as T;
}
