// Every reader fuzzed from the real files (../shared/data, public/rigs): each case mutates a real file
// (fuzz-mutations.ts) and the reader must return a value that holds no silent NaN or infinity, or throw its own
// error naming the file; never another exception, and never take longer than the time box.
//
// `npm test` runs a few hundred cases per reader with a fixed seed. `npm run fuzz` (scripts/fuzz.mjs) runs many more
// with a random seed, by these variables:
//   GLISSOIR_FUZZ_RUNS    a multiplier of the case counts (default 1)
//   GLISSOIR_FUZZ_SEED    the seed (default the fixed one)
//   GLISSOIR_FUZZ_PATH    replay one case: the path a failure report gives (with its seed)
//   GLISSOIR_FUZZ_REPORT  a file to append one JSON line per reader to (case count, seed, failure)
//   GLISSOIR_FUZZ_PROGRESS a file rewritten before each case, for the runner's watchdog to name a case that hangs
import { appendFileSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import fc from 'fast-check';
import { beforeAll, describe, expect, it } from 'vitest';
import { applyLoadedMap, createMap } from '../correspondence/map-editor';
import { MapFileError, parseMap } from '../correspondence/map-io';
import { medianNeutral } from '../correspondence/neutral';
import type { Performance } from '../domain/performance';
import { facecapRecordedHead, facecapTakeCurves } from '../export/test-fixtures';
import { CurvesFileError, parseCurves, writeCurvesJson } from '../curves/curves-json';
import { C3dNumbers, PROCESSOR_CODES } from '../performance/c3d-numbers';
import { importPerformance, readRawPerformance } from '../performance/import-performance';
import { PerformanceFileError } from '../performance/performance-file-error';
import type { PerformanceFormat, RawPerformance } from '../performance/raw-performance';
import { ProjectFileError, parseProject, serializeProject } from '../project/project-io';
import { createHash } from 'node:crypto';
import { unzipSync, zipSync, type Zippable } from 'fflate';
import { assembleBundle, BundleFileError, unpackBundle } from '../bundle/bundle-read';
import { writeBundle } from '../bundle/bundle-write';
import { buildRig } from '../rig/build-rig';
import { loadGltf } from '../rig/load-gltf';
import { applyRigDef, parseRigDef, RigDefError } from '../rig/rig-def';
import type { Rig } from '../rig/rig-model';
import { DEMO_RIGS, PUBLIC_RIGS, SHARED_DATA } from '../rig/testing/shared-rigs';
import { CORRECTION_DEFAULTS } from '../store/corrections-store';
import { SOLVE_DEFAULTS } from '../store/timeline-store';
import { readVideoFrameTable } from '../video/mp4-frames';
import { applyMutations, type BinaryField, describeMutations, type Mutation, type MutationContext, mutationsArbitrary } from './fuzz-mutations';

const FIXED_SEED = 20261217;
const RUNS = Number(process.env.GLISSOIR_FUZZ_RUNS ?? 1);
const SEED = process.env.GLISSOIR_FUZZ_SEED ? Number(process.env.GLISSOIR_FUZZ_SEED) : FIXED_SEED;
const REPLAY_PATH = process.env.GLISSOIR_FUZZ_PATH;
/**
 * The time box of one case: 750 ms, plus 0.5 s per MB of input (a million cells make a file of 2-4 MB, which a
 * reader must still get through at 2 MB/s or refuse). Slower is as good as hung.
 */
const CASE_BUDGET_MS = Number(process.env.GLISSOIR_FUZZ_BUDGET_MS ?? 750);
const budgetFor = (bytes: number) => CASE_BUDGET_MS + (bytes / 1e6) * 500;

const bytesOf = (path: string) => new Uint8Array(readFileSync(path));
const sharedFile = (name: string) => ({ name: name.split('/').pop()!, bytes: bytesOf(join(SHARED_DATA, name)) });
const rigsFile = (name: string) => ({ name, bytes: bytesOf(join(PUBLIC_RIGS, name)) });
const bufferOf = (bytes: Uint8Array) => bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;

/** The first `count` lines of a real text file, terminators kept: the real header and a short real take. */
function head({ name, bytes }: { name: string; bytes: Uint8Array }, count: number) {
  let end = 0;
  for (let n = 0; n < count && end < bytes.length; end++) if (bytes[end] === 0x0a) n++;
  return { name, bytes: bytes.slice(0, end) };
}

// ---------------------------------------------------------------- what a returned value may hold

/** The first number that is not finite in a decoded value, as a path, or null. `skip` names keys left to others. */
function nonFinite(value: unknown, path: string, skip: ReadonlySet<string> = new Set()): string | null {
  if (typeof value === 'number') return Number.isFinite(value) ? null : `${path} is ${value}`;
  if (ArrayBuffer.isView(value) && !(value instanceof DataView)) {
    const array = value as unknown as ArrayLike<number>;
    for (let i = 0; i < array.length; i++) if (!Number.isFinite(array[i])) return `${path}[${i}] is ${array[i]}`;
    return null;
  }
  if (Array.isArray(value)) {
    for (let i = 0; i < value.length; i++) {
      const problem = nonFinite(value[i], `${path}[${i}]`, skip);
      if (problem) return problem;
    }
    return null;
  }
  if (value && typeof value === 'object') {
    for (const [key, v] of Object.entries(value)) {
      if (skip.has(key)) continue;
      const problem = nonFinite(v, `${path}.${key}`, skip);
      if (problem) return problem;
    }
  }
  return null;
}

/** Positions: each sample all three finite, or all three NaN (the one way to say "missing"). */
function samplesProblem(positions: ArrayLike<number>, frames: number, points: number): string | null {
  if (positions.length !== frames * points * 3) return `positions has ${positions.length} values for ${frames} × ${points} points`;
  for (let s = 0; s < frames * points; s++) {
    const nan = [0, 1, 2].filter((a) => Number.isNaN(positions[3 * s + a])).length;
    if (nan === 1 || nan === 2) return `frame ${Math.floor(s / points)}, point ${s % points}: only ${3 - nan} of x, y, z is a number`;
    for (let a = 0; a < 3; a++) {
      const v = positions[3 * s + a];
      if (v === Infinity || v === -Infinity) return `frame ${Math.floor(s / points)}, point ${s % points}: coordinate ${v}`;
    }
  }
  return null;
}

function namesProblem(names: string[], unique: boolean): string | null {
  const empty = names.findIndex((n) => typeof n !== 'string' || n === '');
  if (empty >= 0) return `point name ${empty} is empty`;
  if (unique && new Set(names).size !== names.length) return 'two points share a name';
  return null;
}

function rawProblem(raw: RawPerformance): string | null {
  const P = raw.frameNumbers.length;
  const K = raw.pointNames.length;
  if (raw.times && raw.times.length !== P) return `${raw.times.length} times for ${P} frames`;
  if (raw.fps !== null && !(raw.fps > 0 && Number.isFinite(raw.fps))) return `fps is ${raw.fps}`;
  return (
    namesProblem(raw.pointNames, false) ??
    samplesProblem(raw.positions, P, K) ??
    nonFinite(raw.times, 'times') ??
    nonFinite(raw.nonMetricUnit, 'nonMetricUnit')
  );
}

function performanceProblem(p: Performance): string | null {
  const K = p.pointNames.length;
  if (p.frameNumbers.length !== p.frameCount || p.times.length !== p.frameCount) return 'frameNumbers or times do not match frameCount';
  if (!(p.fps > 0 && Number.isFinite(p.fps))) return `fps is ${p.fps}`;
  return namesProblem(p.pointNames, true) ?? samplesProblem(p.positions, p.frameCount, K) ?? nonFinite(p, 'performance', new Set(['positions']));
}

// ---------------------------------------------------------------- the property

interface SeedFile {
  name: string;
  bytes: Uint8Array;
}

interface ReaderSpec {
  reader: string;
  seeds: () => SeedFile[];
  /** Reads the mutated bytes; returns a problem with the value it read, or null when the value is sound. */
  read: (bytes: Uint8Array, fileName: string) => string | null;
  /** True for the reader's own error that names the file. */
  ownError: (error: unknown, fileName: string) => boolean;
  runs: number;
  binary?: boolean;
  context?: MutationContext;
}

const named = (type: abstract new (...args: never[]) => Error) => (error: unknown, fileName: string) =>
  error instanceof type && error.message.startsWith(`${fileName}:`);

interface Outcome {
  reader: string;
  runs: number;
  seed: number;
  failure?: { path: string; input: string; problem: string; replay: string };
}

/** What is wrong with the reader's answer to one mutated file, or null when it is sound and in time. */
function caseProblem(spec: ReaderSpec, seed: SeedFile, mutations: Mutation[], caseIndex: number | null): string | null {
  const progress = process.env.GLISSOIR_FUZZ_PROGRESS;
  if (progress) writeFileSync(progress, JSON.stringify({ reader: spec.reader, seed: SEED, path: caseIndex ?? '-', file: seed.name, mutations }));
  const input = applyMutations(seed.bytes, mutations, spec.context);
  const start = performance.now();
  let problem: string | null = null;
  try {
    problem = spec.read(input, seed.name);
  } catch (error) {
    if (!spec.ownError(error, seed.name)) {
      const e = error as Error;
      problem = `threw ${e?.constructor?.name ?? typeof error}: ${e?.message ?? String(error)}\n${e?.stack?.split('\n').slice(1, 4).join('\n') ?? ''}`;
    }
  }
  const elapsed = performance.now() - start;
  const budget = budgetFor(input.length);
  if (!problem && elapsed > budget) problem = `took ${elapsed.toFixed(0)} ms for ${input.length} bytes (the time box is ${budget.toFixed(0)} ms)`;
  return problem;
}

/** Tried on the first seed file in every run, whatever the draw: a million cells at the end of line 1, and in an array. */
const MILLION_COLUMNS: Mutation[][] = [
  [{ kind: 'columns', where: 'line-end', at: 0, count: 1_000_000, cell: 'p_x' }],
  [{ kind: 'columns', where: 'line-end', at: 0, count: 1_000_000, cell: '0' }],
  [{ kind: 'columns', where: 'after-bracket', at: 0, count: 1_000_000, cell: '0' }],
];

function runReader(spec: ReaderSpec): Outcome {
  const seeds = spec.seeds();
  const runs = Math.round(spec.runs * RUNS);
  const outcome: Outcome = { reader: spec.reader, runs: 0, seed: SEED };
  const report = (o: Outcome) => {
    if (process.env.GLISSOIR_FUZZ_REPORT) appendFileSync(process.env.GLISSOIR_FUZZ_REPORT, `${JSON.stringify(o)}\n`);
    return o;
  };

  for (const [i, seed] of (REPLAY_PATH ? [] : seeds).entries()) {
    // The real file itself must read cleanly, or every case below would only test the first error.
    const clean = spec.read(seed.bytes, seed.name);
    if (clean) throw new Error(`${seed.name}, unmutated: ${clean}`);
    for (const mutations of i === 0 ? MILLION_COLUMNS : []) {
      outcome.runs++;
      const problem = caseProblem(spec, seed, mutations, null);
      if (problem) {
        outcome.failure = { path: '-', input: `${seed.name} after ${describeMutations(mutations)}`, problem, replay: `npx vitest run web/src/testing/readers.fuzz.test.ts -t '${spec.reader}'` };
        return report(outcome);
      }
    }
  }

  let caseIndex = 0;
  const property = fc.property(fc.nat({ max: seeds.length - 1 }), mutationsArbitrary({ binary: spec.binary ?? false }), (which, mutations) => {
    const problem = caseProblem(spec, seeds[which], mutations, caseIndex++);
    if (problem) throw new Error(problem);
  });
  const details = fc.check(property, { seed: SEED, numRuns: runs, ...(REPLAY_PATH ? { path: REPLAY_PATH } : {}) });
  outcome.runs += details.numRuns;
  if (details.failed) {
    const [which, mutations] = details.counterexample!;
    const path = details.counterexamplePath!;
    outcome.failure = {
      path,
      input: `${seeds[which].name} after ${describeMutations(mutations)}`,
      problem: details.errorInstance instanceof Error ? details.errorInstance.message : String(details.errorInstance),
      replay: `GLISSOIR_FUZZ_SEED=${SEED} GLISSOIR_FUZZ_PATH=${path} npx vitest run web/src/testing/readers.fuzz.test.ts -t '${spec.reader}'`,
    };
  }
  return report(outcome);
}

function fuzz(spec: ReaderSpec) {
  it(`${spec.reader}: returns a sound value or names the file`, () => {
    const outcome = runReader(spec);
    const f = outcome.failure;
    expect(f, f && `${f.input}\n${f.problem}\nreplay: ${f.replay}`).toBeUndefined();
  }, 60_000 * Math.max(1, RUNS));
}

// ---------------------------------------------------------------- performances

function performanceReader(format: PerformanceFormat) {
  return (bytes: Uint8Array, fileName: string): string | null => {
    const data = bufferOf(bytes);
    const raw = readRawPerformance(data, fileName, { format });
    const problem = rawProblem(raw);
    if (problem) return `raw: ${problem}`;
    // The whole import as the CLI and the app run it (the file's rate, or 30 fps when the file has none).
    const p = importPerformance(data, fileName, { format, ...(raw.fps === null && !raw.times ? { fps: 30 } : {}) });
    return performanceProblem(p);
  };
}

/** The header fields of a C3D and of each parameter record, for 'field' mutations (offsets in the original file). */
function c3dFields(bytes: Uint8Array): BinaryField[] {
  const fields: BinaryField[] = [
    { offset: 0, type: 'uint8', littleEndian: true, what: 'parameter block' },
    { offset: 1, type: 'uint8', littleEndian: true, what: 'key 0x50' },
  ];
  const parameterStart = (bytes[0] - 1) * 512;
  const processor = PROCESSOR_CODES[bytes[parameterStart + 3]];
  if (bytes.length < 512 || !processor || parameterStart + 4 > bytes.length) return fields;
  const le = processor !== 'mips';
  for (const [offset, what] of [[2, 'points'], [4, 'analog per frame'], [6, 'first frame'], [8, 'last frame'], [10, 'max gap'], [16, 'data start']] as const) {
    fields.push({ offset, type: 'uint16', littleEndian: le, what });
  }
  fields.push({ offset: 12, type: 'float32', littleEndian: le, what: 'scale' }, { offset: 20, type: 'float32', littleEndian: le, what: 'rate' });
  fields.push({ offset: parameterStart + 2, type: 'uint8', littleEndian: le, what: 'parameter blocks' }, { offset: parameterStart + 3, type: 'uint8', littleEndian: le, what: 'processor' });
  // Walk the records as read-c3d's parameter reader does.
  const n = new C3dNumbers(bytes, processor);
  const end = Math.min(bytes.length, parameterStart + bytes[parameterStart + 2] * 512);
  let at = parameterStart + 4;
  while (at + 2 <= end) {
    const nameLength = Math.abs(n.int8(at));
    const groupId = n.int8(at + 1);
    if (nameLength === 0 || groupId === 0) break;
    const offsetField = at + 2 + nameLength;
    if (offsetField + 4 > end) break;
    fields.push({ offset: at, type: 'int8', littleEndian: le, what: 'name length' }, { offset: offsetField, type: 'uint16', littleEndian: le, what: 'offset to next' });
    if (groupId > 0) {
      const type = n.int8(offsetField + 2);
      const dimCount = n.uint8(offsetField + 3);
      fields.push({ offset: offsetField + 2, type: 'int8', littleEndian: le, what: 'type' }, { offset: offsetField + 3, type: 'uint8', littleEndian: le, what: 'dimensions' });
      for (let d = 0; d < dimCount; d++) fields.push({ offset: offsetField + 4 + d, type: 'uint8', littleEndian: le, what: 'dimension' });
      const data = offsetField + 4 + dimCount;
      if (type === 2) fields.push({ offset: data, type: 'int16', littleEndian: le, what: 'int16 value' });
      if (type === 4) fields.push({ offset: data, type: 'float32', littleEndian: le, what: 'float value' });
      if (type === 1) fields.push({ offset: data, type: 'uint8', littleEndian: le, what: 'byte value' });
    }
    const next = n.uint16(offsetField);
    if (next === 0) break;
    at = offsetField + next;
  }
  return fields;
}

/** Where a text performance's header ends: TRC's five header lines, a CSV's first line. */
const linesEnd = (count: number) => (bytes: Uint8Array) => {
  let end = 0;
  for (let n = 0; n < count && end < bytes.length; end++) if (bytes[end] === 0x0a) n++;
  return end;
};

describe('performance readers, fuzzed from the real files', () => {
  fuzz({
    reader: 'generic CSV',
    seeds: () => [head(rigsFile('facecap-track-97.csv'), 12)],
    read: performanceReader('generic-csv'),
    ownError: named(PerformanceFileError),
    runs: 300,
  });
  fuzz({
    reader: 'OpenFace CSV',
    seeds: () => [head(sharedFile('OpenFace_Test.csv'), 12)],
    read: performanceReader('openface-csv'),
    ownError: named(PerformanceFileError),
    runs: 300,
  });
  fuzz({
    reader: 'TRC',
    seeds: () =>
      ['dataWithBlanksForMissingMarkers.trc', 'subject01_static.trc', 'test_file_06_2tab_one_space.trc', 'walk_free_01.trc'].map((f) =>
        head(sharedFile(`mocap/${f}`), 18),
      ),
    read: performanceReader('trc'),
    ownError: named(PerformanceFileError),
    runs: 300,
    context: { headerEnd: linesEnd(5) },
  });
  fuzz({
    reader: 'C3D',
    seeds: () =>
      ['Eb015pi.c3d', 'Eb015si.c3d', 'Eb015vr.c3d', 'Facial-Sing.c3d', 'basketball.c3d', 'markers_analogs.c3d', 'walking5.c3d'].map((f) =>
        sharedFile(`mocap/${f}`),
      ),
    read: performanceReader('c3d'),
    ownError: named(PerformanceFileError),
    runs: 200,
    binary: true,
    context: { fields: c3dFields },
  });
  fuzz({
    reader: 'MediaPipe JSON',
    seeds: () => [
      { name: 'openface-derived.mediapipe.json', bytes: bytesOf(join(__dirname, '..', 'performance', 'fixtures', 'openface-derived.mediapipe.json')) },
      trackedGeometrySeed(),
    ],
    read: performanceReader('mediapipe-json'),
    ownError: named(PerformanceFileError),
    runs: 200,
  });
});

/** The real tracked take (single_face.mp4 through the app's tracker: face geometry), its first four frames. */
function trackedGeometrySeed(): SeedFile {
  const doc = JSON.parse(readFileSync(join(__dirname, '..', 'tracking', 'fixtures', 'single_face.mediapipe.json'), 'utf8')) as { frames: unknown[] };
  doc.frames = doc.frames.slice(0, 4);
  return { name: 'single_face.mediapipe.json', bytes: new TextEncoder().encode(JSON.stringify(doc)) };
}

// ---------------------------------------------------------------- video metadata

/** The boxes' size and type fields of an MP4/QuickTime file and the counts of its sample tables, for 'field' cases. */
function mp4Fields(bytes: Uint8Array): BinaryField[] {
  const fields: BinaryField[] = [];
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const walk = (start: number, end: number, depth: number) => {
    let at = start;
    while (at + 8 <= end && depth < 8) {
      const size = view.getUint32(at);
      const type = String.fromCharCode(...bytes.subarray(at + 4, at + 8));
      // The low halves of the big-endian 32-bit fields: where a real file's values live.
      fields.push({ offset: at + 2, type: 'uint16', littleEndian: false, what: `${type} size` });
      if (['stts', 'ctts', 'elst', 'stsd'].includes(type) && at + 16 <= end) fields.push({ offset: at + 14, type: 'uint16', littleEndian: false, what: `${type} entry count` });
      if (type === 'mdhd' && at + 24 <= end) fields.push({ offset: at + 22, type: 'uint16', littleEndian: false, what: 'timescale' });
      if (size < 8 || at + size > end) return;
      if (['moov', 'trak', 'mdia', 'minf', 'stbl', 'edts'].includes(type)) walk(at + 8, at + size, depth + 1);
      at += size;
    }
  };
  walk(0, bytes.length, 0);
  return fields;
}

describe('video metadata, fuzzed from the real clips', () => {
  // Only the metadata matters to the reader: each clip's moov box and what leads to it, the picture data cut out.
  const metadataOf = (name: string): SeedFile => {
    const bytes = bytesOf(join(SHARED_DATA, 'video', name));
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const parts: Uint8Array[] = [];
    for (let at = 0; at + 8 <= bytes.length; ) {
      const size = view.getUint32(at);
      const type = String.fromCharCode(...bytes.subarray(at + 4, at + 8));
      if (size < 8 || at + size > bytes.length) break;
      if (type !== 'mdat') parts.push(bytes.subarray(at, at + size));
      at += size;
    }
    const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
    let at = 0;
    for (const p of parts) (out.set(p, at), (at += p.length));
    return { name, bytes: out };
  };
  fuzz({
    reader: 'video frame table',
    seeds: () => ['WolfgangLanger_Pexels.mp4', 'single_face.mp4', 'face_noface.mov'].map(metadataOf),
    read: (bytes) => {
      const table = readVideoFrameTable(bufferOf(bytes));
      if (!table) return null; // not a video it can read: the app measures the rate instead
      if (!(table.fps > 0 && Number.isFinite(table.fps))) return `fps ${table.fps}`;
      for (let i = 0; i < table.times.length; i++) {
        if (!Number.isFinite(table.times[i])) return `times[${i}] is ${table.times[i]}`;
        if (i > 0 && !(table.times[i] > table.times[i - 1])) return `times[${i}] ${table.times[i]} does not follow ${table.times[i - 1]}`;
      }
      return null;
    },
    // It never throws: a file it cannot read is null.
    ownError: () => false,
    runs: 200,
    binary: true,
    context: { fields: mp4Fields },
  });
});

// ---------------------------------------------------------------- the map, the rig sidecar, curves, projects

const utf8 = (bytes: Uint8Array) => new TextDecoder('utf-8').decode(bytes);

describe('JSON readers, fuzzed from the real files', () => {
  fuzz({
    reader: 'correspondence map',
    seeds: () =>
      ['facecap97-facecap.map.json', 'facecap97-rocketbox.map.json', 'facialsing38-facecap.map.json', 'openface68-facecap.map.json', 'openface68-rocketbox.map.json'].map(
        rigsFile,
      ),
    read: (bytes, fileName) => {
      const map = parseMap(utf8(bytes), fileName);
      return namesProblem(map.points.map((p) => p.name), true) ?? nonFinite(map, 'map');
    },
    ownError: named(MapFileError),
    runs: 300,
  });

  // The rig is built once without its sidecar; each case applies the mutated sidecar to a copy of its sliders.
  let bare: Rig;
  beforeAll(async () => {
    const { gltf } = await loadGltf(bufferOf(bytesOf(DEMO_RIGS.rocketboxBones.file)), 'rocketbox_Female_Adult_01.glb');
    bare = buildRig(gltf, 'rocketbox_Female_Adult_01.glb');
  });
  fuzz({
    reader: 'rig sidecar',
    seeds: () => [rigsFile('rocketbox_Female_Adult_01.rig.json')],
    read: (bytes, fileName) => {
      const rig: Rig = { ...bare, sliders: bare.sliders.map((s) => ({ ...s })), notes: [] };
      applyRigDef(rig, parseRigDef(utf8(bytes), fileName), fileName);
      for (const s of rig.sliders) {
        if (!s.states.every((v, i) => i === 0 || v > s.states[i - 1])) return `slider "${s.name}": states do not increase`;
        const problem = nonFinite({ states: s.states, rest: s.rest, joints: s.joints, morphs: s.morphs }, `slider "${s.name}"`);
        if (problem) return problem;
      }
      return null;
    },
    ownError: named(RigDefError),
    runs: 200,
  });

  fuzz({
    reader: 'curves file',
    seeds: () => {
      const curves = { ...facecapTakeCurves(), head: facecapRecordedHead() };
      const corrections = [{ frame: 40, values: { jawOpen: 0.5, mouthClose: 0.1 } }];
      return [{ name: 'facecap.curves.json', bytes: new TextEncoder().encode(writeCurvesJson(curves, null, corrections, { rig: 'facecap.glb' } as never)) }];
    },
    read: (bytes, fileName) => nonFinite(parseCurves(utf8(bytes), fileName), 'curves'),
    ownError: named(CurvesFileError),
    runs: 200,
  });

  fuzz({
    reader: 'project file',
    seeds: () => [{ name: 'take.glissoir.json', bytes: new TextEncoder().encode(serializeProject(realProject(), '2026-12-17T12:00:00.000Z')) }],
    read: (bytes, fileName) => {
      const doc = parseProject(utf8(bytes), fileName);
      const p = doc.performance?.performance;
      return (p && performanceProblem(p)) ?? nonFinite(doc, 'project', new Set(['positions']));
    },
    ownError: named(ProjectFileError),
    runs: 200,
  });
});

// ---------------------------------------------------------------- bundles

/** The fields of each zip header a 'field' mutation writes extreme values into: methods, sizes (each half), name lengths, offsets. */
function zipFields(bytes: Uint8Array): BinaryField[] {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const fields: BinaryField[] = [];
  const at = (offset: number, what: string) => fields.push({ offset, type: 'uint16', littleEndian: true, what });
  for (let i = 0; i + 4 <= bytes.length; i++) {
    const sig = view.getUint32(i, true);
    if (sig === 0x04034b50) [[8, 'method'], [18, 'packed size'], [20, 'packed size, high'], [22, 'size'], [24, 'size, high'], [26, 'name length']].forEach(([o, w]) => at(i + (o as number), `local ${w}`));
    if (sig === 0x02014b50) [[10, 'method'], [20, 'packed size'], [22, 'size'], [24, 'size, high'], [28, 'name length'], [42, 'offset']].forEach(([o, w]) => at(i + (o as number), `directory ${w}`));
    if (sig === 0x06054b50) [[8, 'entries'], [10, 'entries'], [12, 'directory size'], [16, 'directory offset']].forEach(([o, w]) => at(i + (o as number), `end ${w}`));
  }
  return fields.filter((f) => f.offset + 2 <= bytes.length);
}

describe('bundle reader, fuzzed from a real bundle', () => {
  // A real bundle: the project below, the take's first lines and the shipped map as files (the rig and video left
  // out to keep each case small; the tests in bundle.test.ts cover them).
  let seed: SeedFile;
  beforeAll(async () => {
    const take = head(rigsFile('facecap-track-97.csv'), 41);
    const bytes = await writeBundle({
      project: realProject(),
      take: { name: take.name, bytes: take.bytes },
      map: rigsFile('facecap97-facecap.map.json'),
      createdBy: 'glissoir fuzz',
      createdAt: '2026-12-17T12:00:00.000Z',
    });
    seed = { name: 'take.glissoir.zip', bytes };
    // The same entries stored, not deflated: the mutations then reach the manifest's and the project's text.
    stored = { name: 'stored.glissoir.zip', bytes: zipSync(Object.fromEntries(Object.entries(unzipSync(bytes)).map(([path, b]) => [path, [b, { level: 0 }]])) as Zippable) };
  });
  let stored: SeedFile;
  fuzz({
    reader: 'bundle',
    seeds: () => [seed, stored],
    read: (bytes, fileName) => {
      // The reader's own steps, with the hashes from node:crypto (the same SHA-256 WebCrypto gives, without an await).
      const unpacked = unpackBundle(bytes, fileName);
      const hashes = new Map([...unpacked.unpacked].map(([path, b]) => [path, createHash('sha256').update(b).digest('hex')]));
      const opened = assembleBundle(unpacked, hashes);
      const p = opened.project.performance?.performance;
      return (p && performanceProblem(p)) ?? nonFinite(opened.project, 'project', new Set(['positions']));
    },
    ownError: named(BundleFileError),
    runs: 200,
    binary: true,
    context: { fields: zipFields },
  });
});

/** The demo take's first 40 frames, its shipped map, facecap's recorded curves and head over them, two keys. */
function realProject() {
  const frames = 40;
  const rigs = (name: string) => readFileSync(join(PUBLIC_RIGS, name), 'utf8');
  const performance = importPerformance(rigs('facecap-track-97.csv'), 'facecap-track-97.csv', { trim: { first: 0, last: frames - 1 } });
  const fresh = createMap(performance, 'facecap.glb', medianNeutral(performance));
  const map = applyLoadedMap(fresh, parseMap(rigs('facecap97-facecap.map.json'), 'facecap97-facecap.map.json')).map;
  const take = facecapTakeCurves();
  const N = take.sliderNames.length;
  const solved = { ...take, frameCount: frames, values: take.values.slice(0, frames * N), head: facecapRecordedHead().slice(0, 4 * frames) };
  const key = (frame: number) => ({ frame, values: solved.values.slice(frame * N, frame * N + N).map((v) => Math.min(1, v + 0.25)) });
  return {
    rig: { kind: 'demo' as const, id: 'facecap', name: 'facecap.glb', sha256: 'a'.repeat(64) },
    performance: { demo: 'facecap-track-97', performance },
    map,
    solveSettings: { ...SOLVE_DEFAULTS, smoothness: 0.5, zoneWeights: { jaw: 2 } },
    corrections: { settings: CORRECTION_DEFAULTS, keys: [key(10), key(30)] },
    results: {
      solved,
      residuals: Float32Array.from({ length: frames }, (_, t) => 0.001 + t * 1e-6),
      corrected: { values: solved.values.map((v) => Math.min(1, v + 0.1)), mask: Float32Array.from({ length: frames }, (_, t) => (t > 5 && t < 15 ? 1 : 0)) },
    },
  };
}
