// `glissoir bundle create|info` (docs/bundle.md). create: the rig (and its sidecar), the take (imported with the
// same flags as `glissoir solve`, kept in its original bytes too), the map, optionally the curves (their values
// become the project's solved curves, their keys its correction keys, their solve record its settings) and a
// reference video, into one NAME.glissoir.zip that the app opens (Open bundle…) and `glissoir solve --bundle` solves.
// info: the bundle read and checked as the app reads it, printed as JSON (entries, sizes, hashes, versions).
import { readFileSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { parseArgs } from 'node:util';
import { BUNDLE_EXTENSION } from '../bundle/bundle-manifest';
import { readBundle } from '../bundle/bundle-read';
import { writeBundle, type BundleFile } from '../bundle/bundle-write';
import { applyLoadedMap, boundCount, createMap } from '../correspondence/map-editor';
import { parseMap } from '../correspondence/map-io';
import { medianNeutral } from '../correspondence/neutral';
import type { CurvesDocument } from '../curves/curves';
import { parseCurves } from '../curves/curves-json';
import { documentToSliderCurves } from '../curves/slider-curves-bridge';
import { importOptionsFromFlags, joinAxisArguments, PERFORMANCE_FLAGS_USAGE } from '../performance/import-args';
import { importPerformance } from '../performance/import-performance';
import { sha256Hex } from '../project/content-hash';
import type { ProjectDocument } from '../project/project-document';
import { loadRig } from '../rig/load-rig';
import { CORRECTION_MODES, IDENTITY_MODES, NEUTRAL_METHODS, SOLVE_METHODS, TEACH_MODES, TEMPORAL_MODELS } from '../solver/glissoir-api';
import { loadGlissoirNode } from '../solver/wasm-node';
import { INPUT_FLAGS, sidecarPathFor } from './solve-command';
import { CORRECTION_DEFAULTS, type CorrectionSettings } from '../store/corrections-store';
import { SOLVE_DEFAULTS, type SolveSettings } from '../store/timeline-store';

export const BUNDLE_USAGE = `usage: glissoir bundle create --rig R.glb --performance P --map M.json [--curves C.json] [--video V.mp4] --out B${BUNDLE_EXTENSION}
       glissoir bundle info B${BUNDLE_EXTENSION}
create:
  --rig FILE             the glTF/GLB rig
  --rig-def FILE         its sidecar NAME.rig.json (default: next to the rig if it exists)
  --map FILE             correspondence map (glissoir.map JSON)
  --curves FILE          solved curves (glissoir.curves JSON): the project's curves, keys and solve settings
  --video FILE           the take's reference video
  --video-fps N          the video's frame rate (default the take's)
  --video-offset N       take frames the video is shifted by (default 0)
  --notes TEXT           a note for whoever opens the bundle
  --out FILE             the bundle to write
${PERFORMANCE_FLAGS_USAGE}
info: the bundle checked as the app opens it, and its contents as JSON (entries, sizes, SHA-256, versions).`;

const file = (path: string): BundleFile => ({ name: basename(path), bytes: new Uint8Array(readFileSync(path)) });
const within = <T extends string>(list: readonly T[], value: unknown): value is T => typeof value === 'string' && (list as readonly string[]).includes(value);

/** The solve settings a curves file's solve record names (the CLI's solve writes them), the defaults for the rest. */
function settingsFromCurves(solve: CurvesDocument['solve']): { solveSettings: SolveSettings; corrections: CorrectionSettings } {
  const s: SolveSettings = { ...SOLVE_DEFAULTS, zoneWeights: {} };
  if (within(NEUTRAL_METHODS, solve.neutral)) s.neutral = solve.neutral;
  if (within(SOLVE_METHODS, solve.method)) s.method = solve.method;
  if (Number.isInteger(solve.realign) && solve.realign! >= 0) s.realignEvery = solve.realign!;
  if (solve.smoothAuto !== true && typeof solve.smooth === 'number' && solve.smooth >= 0) s.smoothness = solve.smooth;
  if (within(TEMPORAL_MODELS, solve.temporal)) s.temporal = solve.temporal;
  if (Number.isInteger(solve.refineNeutral)) s.refineNeutral = solve.refineNeutral as number;
  for (const [z, w] of Object.entries(solve.zoneWeights ?? {})) if (typeof w === 'number' && w >= 0) s.zoneWeights[z] = w;
  const identity = (solve.identity as { asked?: unknown; neutralFrames?: unknown } | undefined) ?? {};
  if (within(IDENTITY_MODES, identity.asked)) s.identity = identity.asked;
  const frames = identity.neutralFrames;
  if (Array.isArray(frames) && frames.length === 2 && frames.every((f) => Number.isInteger(f) && f >= 0)) s.neutralFrames = [frames[0], frames[1]];
  const c: CorrectionSettings = { ...CORRECTION_DEFAULTS };
  if (within(CORRECTION_MODES, solve.correctionMode)) c.mode = solve.correctionMode;
  if (within(TEACH_MODES, solve.teach)) c.teach = solve.teach;
  return { solveSettings: s, corrections: c };
}

/** parseArgs takes "-2" after --video-offset for a flag: glue a negative offset on ("--video-offset=-2") first. */
function joinNegativeOffset(args: string[]): string[] {
  return args.flatMap((a, i) => (a === '--video-offset' && /^-\d+$/.test(args[i + 1] ?? '') ? [`${a}=${args[i + 1]}`] : i > 0 && args[i - 1] === '--video-offset' && /^-\d+$/.test(a) ? [] : [a]));
}

async function create(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args: joinNegativeOffset(joinAxisArguments(args)),
    options: {
      ...INPUT_FLAGS,
      curves: { type: 'string' },
      video: { type: 'string' },
      'video-fps': { type: 'string' },
      'video-offset': { type: 'string' },
      notes: { type: 'string' },
    },
    strict: true,
  });
  for (const flag of ['rig', 'performance', 'map', 'out'] as const) if (!values[flag]) throw new Error(`--${flag} is required\n${BUNDLE_USAGE}`);
  const rigPath = values.rig!;
  const sidecarPath = sidecarPathFor(rigPath, values['rig-def']);
  const rig = file(rigPath);
  const sidecar = sidecarPath ? file(sidecarPath) : null;
  // Loaded as the app loads it: a rig the app would refuse never goes into a bundle.
  const loaded = await loadRig(rig.bytes.buffer as ArrayBuffer, rig.name, sidecar ? { name: sidecar.name, text: new TextDecoder().decode(sidecar.bytes) } : undefined);
  const take = file(values.performance!);
  const performance = importPerformance(take.bytes.buffer.slice(0) as ArrayBuffer, take.name, importOptionsFromFlags(values));
  const mapFile = file(values.map!);
  const applied = applyLoadedMap(createMap(performance, rig.name, medianNeutral(performance)), parseMap(new TextDecoder().decode(mapFile.bytes), mapFile.name));

  let project: ProjectDocument = {
    rig: null, // the writer names the bundled rig
    performance: { demo: null, performance },
    map: applied.map,
    solveSettings: { ...SOLVE_DEFAULTS, zoneWeights: {} },
    corrections: { settings: { ...CORRECTION_DEFAULTS }, keys: [] },
    results: null,
  };
  const curvesFile = values.curves ? file(values.curves) : null;
  if (curvesFile) {
    const doc = parseCurves(new TextDecoder().decode(curvesFile.bytes), curvesFile.name);
    if (doc.frameCount !== performance.frameCount) throw new Error(`${curvesFile.name}: ${doc.frameCount} frames, the take ${take.name} has ${performance.frameCount}`);
    const solved = documentToSliderCurves(doc);
    const rigSliders = new Set(loaded.rig.sliders.map((s) => s.name));
    const foreign = solved.sliderNames.filter((n) => !rigSliders.has(n));
    if (foreign.length) throw new Error(`${curvesFile.name}: the rig ${rig.name} has no slider ${foreign.slice(0, 5).map((n) => `"${n}"`).join(', ')}`);
    const n = solved.sliderNames.length;
    // A key names the sliders it sets; the others keep the curves' value at its frame (as glissoir solve does).
    const keys = doc.corrections.map((k, i) => {
      if (k.frame >= doc.frameCount) throw new Error(`${curvesFile.name}: /corrections/${i}/frame: frame ${k.frame} is outside the take (0..${doc.frameCount - 1})`);
      return { frame: k.frame, values: Float64Array.from(solved.sliderNames, (name, j) => k.values[name] ?? solved.values[k.frame * n + j]) };
    });
    const { solveSettings, corrections } = settingsFromCurves(doc.solve);
    project = { ...project, solveSettings, corrections: { settings: corrections, keys: keys.sort((a, b) => a.frame - b.frame) }, results: { solved, residuals: null, corrected: null } };
  }
  const video = values.video ? file(values.video) : null;
  if (video) {
    const fps = values['video-fps'] === undefined ? performance.fps : Number(values['video-fps']);
    if (!(fps > 0 && Number.isFinite(fps))) throw new Error(`--video-fps "${values['video-fps']}": expected a rate > 0`);
    const offsetFrames = values['video-offset'] === undefined ? 0 : Number(values['video-offset']);
    if (!Number.isInteger(offsetFrames)) throw new Error(`--video-offset "${values['video-offset']}": expected a whole number of take frames`);
    project = { ...project, video: { name: video.name, sha256: await sha256Hex(video.bytes), fps, offsetFrames } };
  }
  const api = await loadGlissoirNode();
  const bytes = await writeBundle({
    project,
    rig,
    rigSidecar: sidecar,
    take,
    map: mapFile,
    curves: curvesFile,
    video,
    ...(values.notes ? { notes: values.notes } : {}),
    createdBy: `glissoir cli, solver ${api.version()}`,
  });
  writeFileSync(values.out!, bytes);
  // The bundle as written, read back and checked as the app will: what info prints.
  process.stdout.write(`${JSON.stringify({ ...(await info(bytes, basename(values.out!))), unbound: applied.unbound.length })}\n`);
  return 0;
}

async function info(bytes: Uint8Array, name: string) {
  const b = await readBundle(bytes, name);
  const p = b.project;
  return {
    file: name,
    bytes: b.packedBytes,
    unpackedBytes: b.unpackedBytes,
    format: b.manifest.format,
    version: b.manifest.version,
    // The project entry's own version as written (an older one was migrated on reading).
    projectVersion: (JSON.parse(new TextDecoder().decode(b.files.project!.bytes)) as { version: number }).version,
    createdBy: b.manifest.createdBy,
    createdAt: b.manifest.createdAt,
    ...(b.manifest.notes ? { notes: b.manifest.notes } : {}),
    entries: b.manifest.entries,
    project: {
      rig: p.rig?.name ?? null,
      take: p.performance ? { source: p.performance.performance.source, frames: p.performance.performance.frameCount, points: p.performance.performance.pointNames.length, fps: p.performance.performance.fps } : null,
      map: p.map ? { points: p.map.points.length, bound: boundCount(p.map), zones: p.map.zones.length } : null,
      sliders: p.results?.solved.sliderNames.length ?? null,
      keys: p.corrections.keys.map((k) => k.frame),
      video: p.video ?? null,
    },
  };
}

export async function bundleCommand(args: string[]): Promise<number> {
  const [sub, ...rest] = args;
  if (sub === 'create') return create(rest);
  if (sub === 'info') {
    const path = rest.find((a) => !a.startsWith('-'));
    if (!path || rest.length !== 1) throw new Error(`bundle info takes one bundle file\n${BUNDLE_USAGE}`);
    process.stdout.write(`${JSON.stringify(await info(new Uint8Array(readFileSync(path)), basename(path)))}\n`);
    return 0;
  }
  if (sub === undefined || sub === 'help' || sub === '--help') {
    process.stdout.write(`${BUNDLE_USAGE}\n`);
    return sub === undefined ? 2 : 0;
  }
  throw new Error(`unknown bundle command "${sub}" (create | info)\n${BUNDLE_USAGE}`);
}
