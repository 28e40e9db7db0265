// One take solved to a glissoir.curves file: the code path `glissoir solve` and every `glissoir batch` worker run,
// so a take solved either way gives the same file. The flags are parsed and checked here once (parseSolveFlags),
// into plain data a worker thread can receive; solveJob then loads the rig, map and take and runs solveTake.
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { basename, resolve } from 'node:path';
import Ajv from 'ajv';
import { parseMap } from '../correspondence/map-io';
import { curvesFromSliderMajor, type CorrectionKeyRecord } from '../curves/curves';
import { serializeCurves } from '../curves/curves-json';
import { CURVES_SCHEMA } from '../curves/curves-schema';
import { parseJsonText } from '../domain/json-text';
import { sliderRange } from '../domain/rig-space';
import { importOptionsFromFlags, PERFORMANCE_FLAGS, PERFORMANCE_FLAGS_USAGE } from '../performance/import-args';
import type { ImportOptions } from '../performance/import-options';
import { importPerformance } from '../performance/import-performance';
import { loadRig, sidecarNameFor } from '../rig/load-rig';
import { buildRigSpace } from '../rig/rig-space-builder';
import { CORRECTION_MODES, DEFAULT_CORRECTION_MODE, DEFAULT_NEUTRAL, DEFAULT_TEACH_MODE, IDENTITY_MODES, identitySummary, NEUTRAL_METHODS, REALIGN_MODES, SOLVE_DEFAULTS, SOLVE_METHODS, TEACH_MODES, TEMPORAL_MODELS, type CorrectionMode, type GlissoirApi, type IdentityMode, type NeutralMethod, type RealignMode, type SolveMethod, type TeachMode, type TemporalModelName } from '../solver/glissoir-api';
import { retargetPoints } from '../solver/retarget-input';
import { solveTake } from '../solver/solve-take';
import { readArrayBuffer } from '../node/read-array-buffer';
import type { CorrespondenceMap } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import type { Rig } from '../rig/rig-model';

/** The flags that say how to solve (and import) a take: the same set for `solve`, `batch` and a batch manifest. */
export const SOLVE_FLAGS = {
  ...(({ performance: _, ...rest }) => rest)(PERFORMANCE_FLAGS),
  neutral: { type: 'string' },
  method: { type: 'string' },
  realign: { type: 'string' },
  'realign-mode': { type: 'string' },
  smooth: { type: 'string' },
  'smooth-sweeps': { type: 'string' },
  sparsity: { type: 'string' },
  'zone-weight': { type: 'string', multiple: true },
  'reference-frames': { type: 'string' },
  'reference-exact': { type: 'boolean' },
  'refine-neutral': { type: 'string' },
  identity: { type: 'string' },
  'neutral-frames': { type: 'string' },
  'min-visibility': { type: 'string' },
  'depth-weight': { type: 'string' },
  robust: { type: 'string' },
  temporal: { type: 'string' },
  corrections: { type: 'string' },
  'correction-mode': { type: 'string' },
  teach: { type: 'string' },
} as const;

export type SolveFlagValues = { [K in keyof typeof SOLVE_FLAGS]?: (typeof SOLVE_FLAGS)[K] extends { type: 'boolean' } ? boolean : (typeof SOLVE_FLAGS)[K] extends { multiple: true } ? string[] : string };

export const SOLVE_OPTIONS_USAGE = `  --neutral M            actor | mean | mean-zones | rbf | rbf-zones (default actor: the rig's own neutral plus
                         the actor's estimated identity; the other four are the thesis' methods; docs/solver.md)
  --identity M           with --neutral actor: auto | rest | envelope | residual | smooth | none (default auto)
  --neutral-frames A-B   with --neutral actor: frames A..B (or one frame A) hold the actor's neutral pose
  --min-visibility V     sliders the map barely sees (visibility < V x the face's radius) are held near rest;
                         0 turns it off (default 0.002)
  --depth-weight W       a face video's take (points in its camera's frame): the weight in (0, 1] of each point's
                         depth against the picture's two directions (default 1: isotropic)
  --robust on|off        with --neutral actor: points far off their fit beyond the measured tracking noise (a
                         glitch) are down-weighted and counted per frame (default on; off: least squares on every
                         point, the thesis')
  --temporal M           with smoothing: directional (the default: each direction of the sliders smoothed as
                         much as the take shows it moves against the noise, a Kalman / RTS smoother then the
                         sweeps in its metric) | coupled (the same with one full process covariance of the
                         sliders fitted by EM: 5% lower error on noisy takes, a re-solve after a key 4.5x
                         slower) | global (one weight, --smooth, for every slider: the thesis')
  --method M             fast | reference (default fast)
  --realign N            realign every N iterations, 0 = never (default 1)
  --realign-mode M       global | zones | global+zones (default global)
  --smooth W|auto        fast: temporal smoothness weight; auto (the default) follows the tracking noise the
                         identity estimation measures (0 on a clean take, 0 with the thesis' neutrals)
  --smooth-sweeps N      fast, with --smooth: sweeps re-solving each frame against both neighbours after the
                         causal pass (default 4; 0 = causal only, which lags fast motion)
  --sparsity W           fast: L1 sparsity weight (default 0)
  --zone-weight Z=W      energy weight of a zone, repeatable (e.g. --zone-weight jaw=2)
  --reference-frames N   reference: solve only the first N frames
  --refine-neutral N     fast: N rounds of neutral refinement by the solve's mean residual, each followed by a
                         new solve (beyond the thesis; default 0)
  --reference-exact      reference: Algorithm 2 exactly as printed (no monotone guard; it may not converge)
  --corrections K.json   correction keys: {"corrections": [{"frame": F, "values": {"slider": v}}]} (or a curves file)
  --correction-mode M    offset | blend (default offset: each frame a key reaches keeps its own solve plus the key's
                         correction; blend, the thesis': it takes the key's values)
  --teach M              points | reach | split | sliders | off (default points): the keys teach the solve the actor's
                         face at their frames, then the take is re-solved with it (fast method); reach: the face at
                         every frame, the edited expression only at the frames that look like the key; split:
                         reach, with the edit of the sliders the key frame holds at the take's rest taught as the
                         face (at every frame) and the rest as the expression; points:
                         all of it at every frame (per point); sliders: only along the sliders' directions
${PERFORMANCE_FLAGS_USAGE.split('\n').filter((line) => !line.trimStart().startsWith('--performance ')).join('\n')}`;

/** The solve options, checked and with their defaults: plain data (a batch posts it to its worker threads). */
export interface SolveOptions {
  neutral: NeutralMethod;
  identity: IdentityMode;
  neutralFrames: [number, number] | null;
  minVisibility: number;
  depthWeight: number;
  robust: boolean;
  temporal: TemporalModelName;
  method: SolveMethod;
  realign: number;
  realignMode: RealignMode;
  smooth: number | 'auto';
  smoothSweeps: number;
  sparsity: number;
  referenceFrames: number | undefined;
  referenceExact: boolean;
  refineNeutral: number;
  zoneWeights: Record<string, number>;
  /** Resolved path of the correction keys file, or null. */
  corrections: string | null;
  correctionMode: CorrectionMode;
  teach: TeachMode;
  /** The keys' reach (a bundle's correction settings); absent: the solver's defaults. */
  correctionOptions?: { threshold: number; widthFrames: number; radiusScale: number };
  importOptions: ImportOptions;
}

function oneOf<T extends string>(flag: string, value: string | undefined, allowed: readonly T[], fallback: T): T {
  if (value === undefined) return fallback;
  if (!(allowed as readonly string[]).includes(value)) throw new Error(`--${flag} "${value}": expected ${allowed.join(' | ')}`);
  return value as T;
}

function number(flag: string, value: string | undefined, fallback: number, min = 0): number {
  if (value === undefined) return fallback;
  const v = Number(value);
  if (!Number.isFinite(v) || v < min) throw new Error(`--${flag} "${value}": expected a number >= ${min}`);
  return v;
}

/** "12" or "0-12": an inclusive frame range. */
export function parseFrameRange(flag: string, text: string): [number, number] {
  const m = /^(\d+)(?:-(\d+))?$/.exec(text.trim());
  if (!m) throw new Error(`--${flag} "${text}": expected FIRST-LAST or FRAME (whole frame numbers, e.g. 0-12)`);
  const first = Number(m[1]), last = Number(m[2] ?? m[1]);
  if (last < first) throw new Error(`--${flag} "${text}": the last frame comes before the first`);
  return [first, last];
}

/**
 * Checks the solve flags and fills in the defaults; throws naming the flag (`--neutral "x": expected ...`).
 * `saved`: defaults of their own (a bundle's solve settings), which a flag given overrides.
 */
export function parseSolveFlags(values: SolveFlagValues, saved: Partial<SolveOptions> = {}): SolveOptions {
  const neutral = oneOf<NeutralMethod>('neutral', values.neutral, NEUTRAL_METHODS, saved.neutral ?? DEFAULT_NEUTRAL);
  const identity = oneOf<IdentityMode>('identity', values.identity, IDENTITY_MODES, saved.identity ?? SOLVE_DEFAULTS.identity);
  if ((values.identity !== undefined || values['neutral-frames'] !== undefined) && neutral !== 'actor')
    throw new Error(`--identity and --neutral-frames apply to --neutral actor (not "${neutral}")`);
  // The app keeps marked neutral frames with any neutral and solves with them only under 'actor': so does this.
  const neutralFrames = values['neutral-frames'] !== undefined ? parseFrameRange('neutral-frames', values['neutral-frames']) : neutral === 'actor' ? (saved.neutralFrames ?? null) : null;
  const smooth: number | 'auto' = values.smooth === undefined ? (saved.smooth ?? SOLVE_DEFAULTS.smooth) : values.smooth === 'auto' ? 'auto' : Number(values.smooth);
  if (smooth !== 'auto' && !(Number.isFinite(smooth) && smooth >= 0)) throw new Error(`--smooth "${values.smooth}": expected auto or a number >= 0`);
  const zoneWeights: Record<string, number> = { ...saved.zoneWeights };
  for (const item of values['zone-weight'] ?? []) {
    const m = /^([^=]+)=(.+)$/.exec(item);
    if (!m) throw new Error(`--zone-weight "${item}": expected ZONE=WEIGHT`);
    zoneWeights[m[1]] = number('zone-weight', m[2], 1);
  }
  return {
    neutral,
    identity,
    neutralFrames,
    minVisibility: number('min-visibility', values['min-visibility'], SOLVE_DEFAULTS.minVisibility),
    depthWeight: number('depth-weight', values['depth-weight'], SOLVE_DEFAULTS.depthWeight),
    robust: oneOf<'on' | 'off'>('robust', values.robust, ['on', 'off'], SOLVE_DEFAULTS.robust ? 'on' : 'off') === 'on',
    temporal: oneOf<TemporalModelName>('temporal', values.temporal, TEMPORAL_MODELS, SOLVE_DEFAULTS.temporal),
    method: oneOf<SolveMethod>('method', values.method, SOLVE_METHODS, saved.method ?? 'fast'),
    realign: Math.round(number('realign', values.realign, saved.realign ?? 1)),
    realignMode: oneOf<RealignMode>('realign-mode', values['realign-mode'], REALIGN_MODES, 'global'),
    smooth,
    smoothSweeps: Math.round(number('smooth-sweeps', values['smooth-sweeps'], SOLVE_DEFAULTS.smoothSweeps)),
    sparsity: number('sparsity', values.sparsity, 0),
    referenceFrames: values['reference-frames'] !== undefined ? Math.round(number('reference-frames', values['reference-frames'], 1, 1)) : undefined,
    referenceExact: !!values['reference-exact'],
    refineNeutral: Math.round(number('refine-neutral', values['refine-neutral'], saved.refineNeutral ?? 0)),
    zoneWeights,
    corrections: values.corrections !== undefined ? resolve(values.corrections) : null,
    correctionMode: oneOf<CorrectionMode>('correction-mode', values['correction-mode'], CORRECTION_MODES, saved.correctionMode ?? DEFAULT_CORRECTION_MODE),
    teach: oneOf<TeachMode>('teach', values.teach, TEACH_MODES, saved.teach ?? DEFAULT_TEACH_MODE),
    ...(saved.correctionOptions ? { correctionOptions: saved.correctionOptions } : {}),
    importOptions: importOptionsFromFlags(values),
  };
}

const CORRECTIONS_SCHEMA = {
  type: 'object',
  required: ['corrections'],
  properties: { corrections: CURVES_SCHEMA.properties.corrections },
} as const;
const validateCorrections = new Ajv({ allErrors: true, strict: false }).compile(CORRECTIONS_SCHEMA);

export function readCorrections(path: string): CorrectionKeyRecord[] {
  const name = basename(path);
  const json = parseJsonText(readFileSync(path, 'utf8'), (place) => new Error(`${name}: not valid JSON (${place})`));
  if (!validateCorrections(json)) {
    const e = validateCorrections.errors![0];
    throw new Error(`${name}: ${e.instancePath || '/'}: ${e.message}`);
  }
  return (json as { corrections: CorrectionKeyRecord[] }).corrections;
}

/** One take to solve: its files (paths as given) and options. */
export interface SolveJob {
  rig: string;
  /** The rig's sidecar; null: NAME.rig.json next to the rig when it exists. */
  rigDef: string | null;
  map: string;
  performance: string;
  out: string;
  options: SolveOptions;
}

/** The sidecar a job reads, if any: the one named, else NAME.rig.json beside the rig when it exists. */
export function jobSidecar(job: Pick<SolveJob, 'rig' | 'rigDef'>): string | undefined {
  return job.rigDef ?? (existsSync(sidecarNameFor(job.rig)) ? sidecarNameFor(job.rig) : undefined);
}

/**
 * What decides a job's output besides the files' contents: its options and which files it reads (resolved paths).
 * Recorded in the curves file (`solve.optionsHash`) so a batch re-run knows the file came from these options.
 */
export function solveJobHash(job: SolveJob): string {
  const sidecar = jobSidecar(job);
  const key = { rig: resolve(job.rig), rigDef: sidecar ? resolve(sidecar) : null, map: resolve(job.map), performance: resolve(job.performance), options: job.options };
  return createHash('sha256').update(JSON.stringify(key)).digest('hex').slice(0, 16);
}

export type SolveSummary = Record<string, unknown> & { frames: number; seconds: number; energy: { fixed: number; realigned: number } };

/** What a solve reads: the rig, the map, the take and the correction keys, loaded (from files or a bundle). */
export interface SolveInputs {
  rig: Rig;
  rigName: string;
  /** What loading the rig skipped or changed (e.g. its textures, not decoded under Node: gltf-prepare.ts). */
  rigNotes: string[];
  map: CorrespondenceMap;
  mapName: string;
  performance: Performance;
  perfName: string;
  keys: CorrectionKeyRecord[];
  keyFile: string;
  /** Recorded in the curves file's solve record beside rig, performance and map (e.g. the bundle's name). */
  source?: Record<string, string>;
}

/** A job's files, read and parsed; throws naming the file. */
export async function loadJobInputs(job: SolveJob): Promise<SolveInputs> {
  const sidecarPath = jobSidecar(job);
  const { rig, notes: rigNotes } = await loadRig(
    readArrayBuffer(job.rig),
    basename(job.rig),
    sidecarPath ? { name: basename(sidecarPath), text: readFileSync(sidecarPath, 'utf8') } : undefined,
  );
  const mapName = basename(job.map);
  const map = parseMap(readFileSync(job.map, 'utf8'), mapName);
  const perfName = basename(job.performance);
  const performance = importPerformance(readArrayBuffer(job.performance), perfName, job.options.importOptions);
  const corrections = job.options.corrections;
  return { rig, rigName: basename(job.rig), rigNotes, map, mapName, performance, perfName, keys: corrections ? readCorrections(corrections) : [], keyFile: corrections ? basename(corrections) : '' };
}

/** Solves one job and writes its curves file; returns the summary `glissoir solve` prints. Throws naming the file. */
export async function solveJob(api: GlissoirApi, job: SolveJob): Promise<SolveSummary> {
  return solveInputs(api, await loadJobInputs(job), job.options, job.out, solveJobHash(job));
}

/** Solves loaded inputs with `o` and writes the curves file `out` (its solve record carries `optionsHash`). */
export function solveInputs(api: GlissoirApi, inputs: SolveInputs, o: SolveOptions, out: string, optionsHash: string): SolveSummary {
  const { rig, map, mapName, performance, perfName, keys, keyFile } = inputs;
  for (const z of Object.keys(o.zoneWeights))
    if (!map.zones.some((m) => m.id === z)) throw new Error(`--zone-weight: ${mapName} has no zone "${z}" (zones: ${map.zones.map((m) => m.id).join(', ')})`);
  const points = retargetPoints(performance, map, mapName);
  const space = buildRigSpace(rig, points.vertices);
  const n = space.sliderNames.length;

  // Corrections: named sliders take the key's value, the others their automatic value at that frame (filled
  // after the solve, below, through a second pass over the automatic curves).
  for (const [i, key] of keys.entries()) {
    if (key.frame >= points.frameCount) throw new Error(`${keyFile}: /corrections/${i}/frame: frame ${key.frame} is outside the take (0..${points.frameCount - 1})`);
    for (const name of Object.keys(key.values))
      if (!space.sliderNames.includes(name)) throw new Error(`${keyFile}: /corrections/${i}/values: the rig has no slider "${name}"`);
  }

  if (o.neutralFrames && o.neutralFrames[1] >= points.frameCount)
    throw new Error(`--neutral-frames ${o.neutralFrames.join('-')}: ${perfName} has frames 0-${points.frameCount - 1}`);
  const { neutral, method, realign, realignMode, smooth, smoothSweeps, sparsity, identity, neutralFrames, minVisibility, depthWeight, robust, temporal, zoneWeights, referenceFrames, refineNeutral, correctionMode, teach } = o;
  const settings = { method, realign, realignMode, smooth, smoothSweeps, sparsity, referenceMonotone: !o.referenceExact, identity, neutralFrames, minVisibility, depthWeight, robust, temporal };
  const first = solveTake(api, space, points, { neutral, settings, zoneWeights, referenceFrames, refineNeutral });
  let result = first;
  if (keys.length > 0) {
    const p = points.frameCount;
    const corrections = keys.map((key) => {
      const v = new Float64Array(n);
      for (let j = 0; j < n; j++) v[j] = key.values[space.sliderNames[j]] ?? first.automatic[j * p + key.frame];
      return { frame: key.frame, values: v };
    });
    const correctionOptions = o.correctionOptions ? { correctionOptions: o.correctionOptions } : {};
    result = solveTake(api, space, points, { neutral, settings, zoneWeights, referenceFrames, refineNeutral, corrections, correctionMode, teach, ...correctionOptions });
  }
  const ranges = space.sliderNames.map((_, j) => sliderRange(space, j));
  const round = (v: number) => Number(v.toPrecision(9));
  const summary = {
    frames: result.frameCount,
    sliders: n,
    points: points.names.length,
    neutral,
    method,
    realign,
    realignMode,
    // The smoothness solved with; smoothAuto: chosen from the tracking noise (--smooth auto, the default).
    smooth: round(result.smoothness),
    ...(smooth === 'auto' ? { smoothAuto: true } : {}),
    ...(result.smoothness > 0 ? { smoothSweeps, temporal } : {}),
    // The directional model (core/temporal.h): its directions' smoothing reach in frames (least, median, most).
    ...(result.temporalModel.applied
      ? { temporalModel: { directions: result.temporalModel.directions, reachFrames: [result.temporalModel.reachMin, result.temporalModel.reachMedian, result.temporalModel.reachMax].map(round) } }
      : {}),
    sparsity,
    ...(refineNeutral > 0 ? { refineNeutral } : {}),
    ...(result.identity
      ? { identity: { ...identitySummary(result.identity), asked: identity, sampleFrames: result.identity.sampleFrames, ...(neutralFrames ? { neutralFrames } : {}) } }
      : {}),
    minVisibility,
    // A face video's take: its points' depth weighed by depthWeight (the take's camera).
    ...(result.camera ? { depthWeight } : {}),
    unseenSliders: result.unseenSliders,
    // Robust points (core/fast_solver.h): the residual norm per point beyond which a point was down-weighted (rig
    // units; 0: off, as on a clean take), the point-frames rejected (weight under 0.5) and the frames with any.
    robust: {
      on: robust,
      scale: round(result.robustScale),
      rejectedPoints: result.rejectedPoints.reduce((a, b) => a + b, 0),
      rejectedFrames: result.rejectedPoints.filter((v) => v > 0).length,
    },
    ...(Object.keys(zoneWeights).length ? { zoneWeights } : {}),
    ...(method === 'reference' ? { referenceFrames: result.summary.framesSolved, iterations: result.summary.iterations, referenceExact: o.referenceExact } : {}),
    corrections: keys.length,
    correctionMode,
    teach,
    ...(result.teach ? { taught: { keys: result.teach.keys, offsetChange: round(result.teach.offsetChange), seconds: round(result.teachSeconds) } } : {}),
    energy: { fixed: round(result.summary.energyFixed), realigned: round(result.summary.energyRealigned) },
    seconds: round(result.solveSeconds + result.neutralSeconds),
    solveSeconds: round(result.solveSeconds),
    neutralIterations: result.neutral.iterations,
    heldFrames: result.summary.heldFrames,
    notes: [...inputs.rigNotes, ...points.notes],
    warnings: [...(performance.conversion?.warnings ?? []), ...result.warnings],
  };
  const doc = curvesFromSliderMajor(space.sliderNames, ranges, result.curves, result.frameCount, performance.fps, {
    startTime: performance.times[0] ?? 0,
    corrections: keys,
    head: result.head,
    solve: {
      ...summary,
      energyFixed: summary.energy.fixed,
      energyRealigned: summary.energy.realigned,
      rig: inputs.rigName,
      performance: perfName,
      ...inputs.source,
      map: mapName,
      solver: `${api.version()} ${api.buildInfo()}`,
      optionsHash,
    },
  });
  writeFileSync(out, serializeCurves(doc));
  return summary;
}
