// `glissoir solve --rig R.glb --performance P --map M.json --out C.json [...]`: the whole retargeting pipeline under
// Node with the same WASM as the app (web/src/solver/solve-take.ts), writing a glissoir.curves file and printing
// one JSON line: frames, sliders, points, neutral, method, energies (fixed and realigned targets), seconds.
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { parseArgs } from 'node:util';
import Ajv from 'ajv';
import { parseMap } from '../correspondence/map-io';
import { curvesFromSliderMajor, type CorrectionKeyRecord } from '../curves/curves';
import { serializeCurves } from '../curves/curves-json';
import { CURVES_SCHEMA } from '../curves/curves-schema';
import { parseJsonText } from '../domain/json-text';
import { sliderRange } from '../domain/rig-space';
import { importOptionsFromFlags, joinAxisArguments, PERFORMANCE_FLAGS, PERFORMANCE_FLAGS_USAGE } from '../performance/import-args';
import { importPerformance } from '../performance/import-performance';
import { loadRig, sidecarNameFor } from '../rig/load-rig';
import { buildRigSpace } from '../rig/rig-space-builder';
import { CORRECTION_MODES, DEFAULT_CORRECTION_MODE, DEFAULT_NEUTRAL, DEFAULT_TEACH_MODE, IDENTITY_MODES, NEUTRAL_METHODS, REALIGN_MODES, SOLVE_DEFAULTS, SOLVE_METHODS, TEACH_MODES, type CorrectionMode, type IdentityMode, type NeutralMethod, type RealignMode, type SolveMethod, type TeachMode } from '../solver/glissoir-api';
import { retargetPoints } from '../solver/retarget-input';
import { solveTake } from '../solver/solve-take';
import { loadGlissoirNode } from '../solver/wasm-node';
import { readArrayBuffer } from '../node/read-array-buffer';
import { PROJECT_ENTRY } from '../bundle/bundle-manifest';
import { readBundle } from '../bundle/bundle-read';
import type { CorrespondenceMap } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import type { ProjectDocument } from '../project/project-document';
import type { Rig } from '../rig/rig-model';

export const SOLVE_USAGE = `usage: glissoir solve --rig R.glb --performance P --map M.json --out C.json [options]
       glissoir solve --bundle B.glissoir.zip --out C.json [options]
  --bundle FILE          a bundle (docs/bundle.md): its rig, take, map, keys and solve options; the options below
                         given as well override the bundle's
  --rig FILE             the glTF/GLB rig
  --rig-def FILE         its sidecar NAME.rig.json (default: next to the rig if it exists)
  --map FILE             correspondence map (glissoir.map JSON)
  --out FILE             curves to write (glissoir.curves JSON)
  --neutral M            actor | mean | mean-zones | rbf | rbf-zones (default actor: the rig's own neutral plus
                         the actor's estimated identity; the other four are the thesis' methods; docs/solver.md)
  --identity M           with --neutral actor: auto | envelope | residual | smooth | none (default auto)
  --neutral-frames A-B   with --neutral actor: frames A..B (or one frame A) hold the actor's neutral pose
  --min-visibility V     sliders the map barely sees (visibility < V x the face's radius) are held near rest;
                         0 turns it off (default 0.002)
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
  --teach M              points | sliders | off (default points): the keys teach the solve the actor's face at
                         their frames (its offset from the rig, per point; sliders: only along the sliders'
                         directions), then the take is re-solved with it (fast method)
${PERFORMANCE_FLAGS_USAGE}`;

const CORRECTIONS_SCHEMA = {
  type: 'object',
  required: ['corrections'],
  properties: { corrections: CURVES_SCHEMA.properties.corrections },
} as const;
const validateCorrections = new Ajv({ allErrors: true, strict: false }).compile(CORRECTIONS_SCHEMA);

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

export function readCorrections(path: string): CorrectionKeyRecord[] {
  const name = basename(path);
  const json = parseJsonText(readFileSync(path, 'utf8'), (place) => new Error(`${name}: not valid JSON (${place})`));
  if (!validateCorrections(json)) {
    const e = validateCorrections.errors![0];
    throw new Error(`${name}: ${e.instancePath || '/'}: ${e.message}`);
  }
  return (json as { corrections: CorrectionKeyRecord[] }).corrections;
}

/** What `solve` and `bundle create` read the same way: the rig and its sidecar, the take, the map, the output. */
export const INPUT_FLAGS = {
  ...PERFORMANCE_FLAGS,
  rig: { type: 'string' },
  'rig-def': { type: 'string' },
  map: { type: 'string' },
  out: { type: 'string' },
} as const;

/** --rig-def, or the NAME.rig.json next to the rig when there is one. */
export function sidecarPathFor(rigPath: string, rigDef: string | undefined): string | undefined {
  return rigDef ?? (existsSync(sidecarNameFor(rigPath)) ? sidecarNameFor(rigPath) : undefined);
}

export async function solveCommand(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args: joinAxisArguments(args),
    options: {
      ...INPUT_FLAGS,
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
      corrections: { type: 'string' },
      'correction-mode': { type: 'string' },
      teach: { type: 'string' },
      bundle: { type: 'string' },
      help: { type: 'boolean' },
    },
    strict: true,
  });
  if (values.help) {
    process.stdout.write(`${SOLVE_USAGE}\n`);
    return 0;
  }
  const bundled = values.bundle ? await readBundleForSolve(values.bundle) : null;
  if (bundled) {
    // One source for each input: the bundle's, or the files named.
    for (const flag of ['rig', 'rig-def', 'performance', 'map', 'corrections', ...Object.keys(PERFORMANCE_FLAGS)])
      if ((values as Record<string, unknown>)[flag] !== undefined) throw new Error(`--${flag} cannot be given with --bundle: the rig, take, map and keys come from the bundle`);
  } else {
    for (const flag of ['rig', 'performance', 'map'] as const) if (!values[flag]) throw new Error(`--${flag} is required (or --bundle)\n${SOLVE_USAGE}`);
  }
  if (!values.out) throw new Error(`--out is required\n${SOLVE_USAGE}`);
  // The bundle's solve options are the defaults; a flag given overrides one.
  const saved = bundled?.project.solveSettings;
  const savedKeys = bundled?.project.corrections.settings;
  const neutral = oneOf<NeutralMethod>('neutral', values.neutral, NEUTRAL_METHODS, saved?.neutral ?? DEFAULT_NEUTRAL);
  const identity = oneOf<IdentityMode>('identity', values.identity, IDENTITY_MODES, saved?.identity ?? SOLVE_DEFAULTS.identity);
  if ((values.identity !== undefined || values['neutral-frames'] !== undefined) && neutral !== 'actor')
    throw new Error(`--identity and --neutral-frames apply to --neutral actor (not "${neutral}")`);
  // The app keeps marked neutral frames with any neutral and solves with them only under 'actor': so does this.
  const neutralFrames = values['neutral-frames'] !== undefined ? parseFrameRange('neutral-frames', values['neutral-frames']) : neutral === 'actor' ? (saved?.neutralFrames ?? null) : null;
  const minVisibility = number('min-visibility', values['min-visibility'], SOLVE_DEFAULTS.minVisibility);
  const method = oneOf<SolveMethod>('method', values.method, SOLVE_METHODS, saved?.method ?? 'fast');
  const realignMode = oneOf<RealignMode>('realign-mode', values['realign-mode'], REALIGN_MODES, 'global');
  const correctionMode = oneOf<CorrectionMode>('correction-mode', values['correction-mode'], CORRECTION_MODES, savedKeys?.mode ?? DEFAULT_CORRECTION_MODE);
  const teach = oneOf<TeachMode>('teach', values.teach, TEACH_MODES, savedKeys?.teach ?? DEFAULT_TEACH_MODE);
  const realign = Math.round(number('realign', values.realign, saved?.realignEvery ?? 1));
  const smooth: number | 'auto' = values.smooth === undefined ? (saved?.smoothness ?? SOLVE_DEFAULTS.smooth) : values.smooth === 'auto' ? 'auto' : Number(values.smooth);
  if (smooth !== 'auto' && !(Number.isFinite(smooth) && smooth >= 0)) throw new Error(`--smooth "${values.smooth}": expected auto or a number >= 0`);
  const smoothSweeps = Math.round(number('smooth-sweeps', values['smooth-sweeps'], SOLVE_DEFAULTS.smoothSweeps));
  const sparsity = number('sparsity', values.sparsity, 0);
  const referenceFrames = values['reference-frames'] !== undefined ? Math.round(number('reference-frames', values['reference-frames'], 1, 1)) : undefined;
  const refineNeutral = Math.round(number('refine-neutral', values['refine-neutral'], saved?.refineNeutral ?? 0));
  const zoneWeights: Record<string, number> = { ...saved?.zoneWeights };
  for (const item of values['zone-weight'] ?? []) {
    const m = /^([^=]+)=(.+)$/.exec(item);
    if (!m) throw new Error(`--zone-weight "${item}": expected ZONE=WEIGHT`);
    zoneWeights[m[1]] = number('zone-weight', m[2], 1);
  }

  const { rig, rigName, map, mapName, performance, perfName, keys, keyFile } = bundled ?? (await filesForSolve(values));
  for (const z of Object.keys(zoneWeights))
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

  const api = await loadGlissoirNode();
  if (neutralFrames && neutralFrames[1] >= points.frameCount)
    throw new Error(`--neutral-frames ${neutralFrames.join('-')}: ${perfName} has frames 0-${points.frameCount - 1}`);
  const settings = { method, realign, realignMode, smooth, smoothSweeps, sparsity, referenceMonotone: !values['reference-exact'], identity, neutralFrames, minVisibility };
  const first = solveTake(api, space, points, { neutral, settings, zoneWeights, referenceFrames, refineNeutral });
  let result = first;
  if (keys.length > 0) {
    const p = points.frameCount;
    const corrections = keys.map((key) => {
      const v = new Float64Array(n);
      for (let j = 0; j < n; j++) v[j] = key.values[space.sliderNames[j]] ?? first.automatic[j * p + key.frame];
      return { frame: key.frame, values: v };
    });
    const correctionOptions = savedKeys && { threshold: savedKeys.threshold, widthFrames: savedKeys.widthFrames, radiusScale: savedKeys.radiusScale };
    result = solveTake(api, space, points, { neutral, settings, zoneWeights, referenceFrames, refineNeutral, corrections, correctionMode, teach, ...(correctionOptions ? { correctionOptions } : {}) });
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
    ...(result.smoothness > 0 ? { smoothSweeps } : {}),
    sparsity,
    ...(refineNeutral > 0 ? { refineNeutral } : {}),
    ...(result.identity
      ? { identity: { mode: result.identity.mode, asked: identity, offsetRms: round(result.identity.offsetRms), sampleFrames: result.identity.sampleFrames, ...(neutralFrames ? { neutralFrames } : {}) } }
      : {}),
    minVisibility,
    unseenSliders: result.unseenSliders,
    ...(Object.keys(zoneWeights).length ? { zoneWeights } : {}),
    ...(method === 'reference' ? { referenceFrames: result.summary.framesSolved, iterations: result.summary.iterations, referenceExact: !!values['reference-exact'] } : {}),
    corrections: keys.length,
    correctionMode,
    teach,
    ...(result.teach ? { taught: { keys: result.teach.keys, offsetChange: round(result.teach.offsetChange), seconds: round(result.teachSeconds) } } : {}),
    energy: { fixed: round(result.summary.energyFixed), realigned: round(result.summary.energyRealigned) },
    seconds: round(result.solveSeconds + result.neutralSeconds),
    solveSeconds: round(result.solveSeconds),
    neutralIterations: result.neutral.iterations,
    heldFrames: result.summary.heldFrames,
    notes: points.notes,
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
      rig: rigName,
      performance: perfName,
      ...(values.bundle ? { bundle: basename(values.bundle) } : {}),
      map: mapName,
      solver: `${api.version()} ${api.buildInfo()}`,
    },
  });
  writeFileSync(values.out!, serializeCurves(doc));
  process.stdout.write(`${JSON.stringify(summary)}\n`);
  return 0;
}

interface SolveInputs {
  rig: Rig;
  rigName: string;
  map: CorrespondenceMap;
  mapName: string;
  performance: Performance;
  perfName: string;
  keys: CorrectionKeyRecord[];
  keyFile: string;
}

/** The inputs named by --rig, --rig-def, --map, --performance (with the import flags) and --corrections. */
async function filesForSolve(values: Record<string, string | boolean | string[] | undefined>): Promise<SolveInputs> {
  const rigPath = values.rig as string;
  const sidecarPath = sidecarPathFor(rigPath, values['rig-def'] as string | undefined);
  const { rig } = await loadRig(readArrayBuffer(rigPath), basename(rigPath), sidecarPath ? { name: basename(sidecarPath), text: readFileSync(sidecarPath, 'utf8') } : undefined);
  const mapName = basename(values.map as string);
  const map = parseMap(readFileSync(values.map as string, 'utf8'), mapName);
  const perfName = basename(values.performance as string);
  const performance = importPerformance(readArrayBuffer(values.performance as string), perfName, importOptionsFromFlags(values as never));
  const corrections = values.corrections as string | undefined;
  return { rig, rigName: basename(rigPath), map, mapName, performance, perfName, keys: corrections ? readCorrections(corrections) : [], keyFile: corrections ? basename(corrections) : '' };
}

/** A bundle's rig (with its sidecar), decoded take, map and keys (by slider name), and its project's settings. */
async function readBundleForSolve(path: string): Promise<SolveInputs & { project: ProjectDocument }> {
  const name = basename(path);
  const { project, files } = await readBundle(new Uint8Array(readFileSync(path)), name);
  if (!files.rig || !project.rig) throw new Error(`${name}: the bundle holds no rig to solve`);
  if (!project.performance) throw new Error(`${name}: the bundle's project holds no take to solve`);
  if (!project.map) throw new Error(`${name}: the bundle's project holds no correspondence map`);
  const { rig } = await loadRig(bufferOf(files.rig.bytes), files.rig.name, project.rig.sidecar);
  const sliders = project.results?.solved.sliderNames ?? [];
  const keys = project.corrections.keys.map((k) => ({ frame: k.frame, values: Object.fromEntries(sliders.map((n, j) => [n, k.values[j]])) }));
  const performance = project.performance.performance;
  return { project, rig, rigName: files.rig.name, map: project.map, mapName: `${name} (map)`, performance, perfName: performance.source, keys, keyFile: `${name} (${PROJECT_ENTRY})` };
}

const bufferOf = (bytes: Uint8Array) => bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
