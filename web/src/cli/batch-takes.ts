// What `glissoir batch` solves: the takes found by --performances DIR|GLOB (one rig, map and set of options for
// all; videos among them are tracked first, batch-videos.ts), or the takes a manifest lists (docs/batch.md: each may name its own rig, map and options). Either way the
// result is one SolveJob per take, checked before any solve starts, and the skip rule that lets a re-run pass over
// takes already solved. Node-only; the manifest is checked with ajv directly (the CLI has no CSP to respect).
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { basename, dirname, extname, join, resolve } from 'node:path';
import Ajv from 'ajv';
import { glob } from 'tinyglobby';
import { parseJsonText } from '../domain/json-text';
import { jobSidecar, parseSolveFlags, SOLVE_FLAGS, solveJobHash, type SolveFlagValues, type SolveJob } from './solve-job';

/** A problem with the batch's input as a whole (exit code 2): nothing is solved. */
export class BatchUsageError extends Error {}

/** Files a performance folder holds that are not takes: maps, rig sidecars, curves, projects (their own formats). */
const NOT_TAKES = /\.(map|rig|curves|glissoir)\.json$/i;
/** Videos, tracked first (batch-videos.ts). */
export const VIDEO_EXTENSIONS = new Set(['.mp4', '.m4v', '.mov', '.webm', '.mkv']);
const TAKE_EXTENSIONS = new Set(['.csv', '.trc', '.c3d', '.json', ...VIDEO_EXTENSIONS]);

/** The take files of a folder (not its subfolders) or of a glob, sorted by path; or one take file (a scheduler's task). */
export async function findTakes(pattern: string): Promise<string[]> {
  if (existsSync(pattern) && statSync(pattern).isFile()) return [pattern];
  if (existsSync(pattern) && statSync(pattern).isDirectory()) {
    const files = readdirSync(pattern, { withFileTypes: true })
      .filter((e) => e.isFile() && TAKE_EXTENSIONS.has(extname(e.name).toLowerCase()) && !NOT_TAKES.test(e.name))
      .map((e) => join(pattern, e.name))
      .sort();
    if (files.length === 0) throw new BatchUsageError(`--performances ${pattern}: the folder holds no take (.csv, .trc, .c3d, .json, or a video: .mp4, .mov, .webm, …)`);
    return files;
  }
  if (!/[*?[\]{}]/.test(pattern)) throw new BatchUsageError(`--performances ${pattern}: no such folder or file (give a folder, a take or a glob such as "takes/*.c3d")`);
  const files = (await glob(pattern, { onlyFiles: true, absolute: false, expandDirectories: false })).sort();
  if (files.length === 0) throw new BatchUsageError(`--performances ${pattern}: the glob matches no file`);
  return files;
}

/** `<out>/<take name without its extension>.curves.json`. */
export function outputFor(outDir: string, take: string): string {
  return join(outDir, `${basename(take, extname(take))}.curves.json`);
}

const mtime = (path: string) => statSync(path).mtimeMs;

/**
 * Whether a job's output is up to date: newer than every file it was made from (take, rig, sidecar, map, correction
 * keys) and made with the same options and inputs (the `solve.optionsHash` solveJob records). Any doubt (no output,
 * an unreadable one, an input gone) says no, and the take is solved again, where its real error surfaces.
 */
export function isUpToDate(job: SolveJob): boolean {
  try {
    const made = mtime(job.out);
    const sidecar = jobSidecar(job);
    const inputs = [job.performance, job.rig, job.map, ...(sidecar ? [sidecar] : []), ...(job.options.corrections ? [job.options.corrections] : [])];
    if (inputs.some((path) => mtime(path) >= made)) return false;
    const doc = JSON.parse(readFileSync(job.out, 'utf8')) as { solve?: { optionsHash?: string } };
    return doc.solve?.optionsHash === solveJobHash(job);
  } catch {
    return false;
  }
}

// Manifest options are the solve flags by name without the dashes, so they mean what the flags mean: strings (or
// numbers) for valued flags, booleans for switches, an array for the repeatable --zone-weight.
const optionSchema = (spec: { type: string; multiple?: boolean }) =>
  spec.type === 'boolean' ? { type: 'boolean' } : spec.multiple ? { type: 'array', items: { type: 'string' } } : { type: ['string', 'number'] };
const OPTIONS_SCHEMA = {
  type: 'object',
  additionalProperties: false,
  properties: Object.fromEntries(Object.entries(SOLVE_FLAGS).map(([name, spec]) => [name, optionSchema(spec)])),
};
const FILES = { rig: { type: 'string', minLength: 1 }, rigDef: { type: 'string', minLength: 1 }, map: { type: 'string', minLength: 1 } };
export const MANIFEST_SCHEMA = {
  type: 'object',
  required: ['takes'],
  additionalProperties: false,
  properties: {
    format: { const: 'glissoir.batch' },
    version: { const: 1 },
    ...FILES,
    out: { type: 'string', minLength: 1 },
    options: OPTIONS_SCHEMA,
    takes: {
      type: 'array',
      minItems: 1,
      items: {
        anyOf: [
          { type: 'string', minLength: 1 },
          { type: 'object', required: ['performance'], additionalProperties: false, properties: { performance: { type: 'string', minLength: 1 }, ...FILES, options: OPTIONS_SCHEMA } },
        ],
      },
    },
  },
} as const;
const validateManifest = new Ajv({ allErrors: true, strict: false, allowUnionTypes: true }).compile(MANIFEST_SCHEMA);

type ManifestOptions = Record<string, string | number | boolean | string[]>;
interface ManifestTake {
  performance: string;
  rig?: string;
  rigDef?: string;
  map?: string;
  options?: ManifestOptions;
}
interface Manifest {
  rig?: string;
  rigDef?: string;
  map?: string;
  out?: string;
  options?: ManifestOptions;
  takes: (string | ManifestTake)[];
}

/** Manifest option values as parseArgs gives flags: numbers as their text, paths relative to the manifest. */
function flagValues(options: ManifestOptions, base: string): SolveFlagValues {
  const values: Record<string, unknown> = {};
  for (const [name, v] of Object.entries(options)) values[name] = typeof v === 'number' ? String(v) : name === 'corrections' ? resolve(base, String(v)) : v;
  return values as SolveFlagValues;
}

/** The flag a solve-option error is about (`--neutral "x": ...` → neutral), to name the manifest field instead. */
function flagOf(message: string): string | null {
  return /^--([a-z-]+)/.exec(message)?.[1] ?? null;
}

export interface BatchPlan {
  jobs: SolveJob[];
  /** The manifest, or null for --performances. */
  manifest: string | null;
}

/** The jobs of a manifest; every error names the manifest and its field (`takes.json: /takes/2/map: ...`). */
export function readManifest(path: string, outOverride: string | undefined): BatchPlan {
  const name = basename(path);
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (error) {
    throw new BatchUsageError(`--manifest ${path}: ${(error as Error).message}`);
  }
  const json = parseJsonText(text, (place) => new BatchUsageError(`${name}: not valid JSON (${place})`));
  if (!validateManifest(json)) {
    // The most specific error: anyOf's own message ("must match a schema in anyOf") says less than its branches'.
    const errors = validateManifest.errors!;
    const e = errors.find((x) => x.keyword !== 'anyOf' && x.keyword !== 'type') ?? errors[0];
    const extra = e.keyword === 'additionalProperties' ? ` "${(e.params as { additionalProperty: string }).additionalProperty}"` : '';
    throw new BatchUsageError(`${name}: ${e.instancePath || '/'}: ${e.message}${extra}`);
  }
  const manifest = json as Manifest;
  const base = dirname(resolve(path));
  const at = (p: string) => resolve(base, p);
  const outDir = outOverride ?? (manifest.out !== undefined ? at(manifest.out) : undefined);
  if (!outDir) throw new BatchUsageError(`${name}: /out: the manifest names no output folder (or give --out DIR)`);
  const jobs = manifest.takes.map((entry, i): SolveJob => {
    const take: ManifestTake = typeof entry === 'string' ? { performance: entry } : entry;
    const field = (f: string) => (typeof entry === 'string' ? `/takes/${i}` : `/takes/${i}/${f}`);
    for (const f of ['rig', 'map'] as const)
      if (take[f] === undefined && manifest[f] === undefined) throw new BatchUsageError(`${name}: ${field(f)}: no ${f} for this take (and none at /${f})`);
    const merged = { ...manifest.options, ...take.options };
    let options;
    try {
      options = parseSolveFlags(flagValues(merged, base));
    } catch (error) {
      const message = (error as Error).message;
      const flag = flagOf(message);
      const where = flag && take.options && flag in take.options ? `/takes/${i}/options/${flag}` : flag && manifest.options && flag in manifest.options ? `/options/${flag}` : `/takes/${i}/options`;
      throw new BatchUsageError(`${name}: ${where}: ${message}`);
    }
    const performance = at(take.performance);
    const rigDef = take.rigDef ?? (take.rig === undefined ? manifest.rigDef : undefined);
    return { rig: at(take.rig ?? manifest.rig!), rigDef: rigDef !== undefined ? at(rigDef) : null, map: at(take.map ?? manifest.map!), performance, out: outputFor(outDir, performance), options };
  });
  return { jobs, manifest: path };
}
