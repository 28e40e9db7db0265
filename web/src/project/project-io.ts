// Reading and writing a project as one .glissoir.json file. Reading: JSON syntax (line and column), the version
// (older ones are validated against their own schema and migrated step by step, project-migrate.ts), the schema of
// the current version (ajv standalone, CSP-safe), then what a schema cannot say (base64 payload sizes, unique names,
// keys inside the take). Every error names the file and the JSON pointer of the field. Free of React and three.js.
import type { EditableMap } from '../correspondence/map-editor';
import { jsonSyntaxPlace } from '../domain/json-text';
import type { Performance } from '../domain/performance';
import type { SliderCurves } from '../export/slider-curves';
import type { ProjectDocument } from './project-document';
import { RECORDED_CORRECTION_MODE_BEFORE_MODES, RECORDED_TEACH_BEFORE_TEACHING } from '../store/corrections-store';
import { SOLVE_DEFAULTS } from '../store/timeline-store';
import { MIGRATIONS } from './project-migrate';
import { PROJECT_FORMAT, PROJECT_VERSION } from './project-schema';
import { validateV0, validateV1 } from './project-validate.generated.js';
import { base64ToFloat32, base64ToFloat64, base64ToInt32, typedToBase64 } from './typed-base64';

export const PROJECT_EXTENSION = '.glissoir.json';

export class ProjectFileError extends Error {
  constructor(
    message: string,
    /** JSON pointer of the offending field ("" for the whole file). */
    readonly pointer: string,
  ) {
    super(message);
  }
}

const VALIDATORS: Record<number, typeof validateV1> = { 0: validateV0, 1: validateV1 };

interface StoredCurves {
  fps: number;
  startTime: number;
  frameCount: number;
  sliderNames: string[];
  ranges: [number, number][];
  values: string;
  head?: string;
}

interface StoredProject {
  rig: ProjectDocument['rig'];
  performance: {
    demo?: string;
    source: string;
    fps: number;
    frameCount: number;
    pointNames: string[];
    layout?: string;
    conversion?: Performance['conversion'];
    frameNumbers: string;
    times: string;
    positions: string;
  } | null;
  map: { rig?: string; layout?: string; zones: EditableMap['zones']; points: { name: string; zone: string; mesh?: string; primitive?: number; vertex?: number }[] } | null;
  solveSettings: ProjectDocument['solveSettings'];
  /** mode, teach: absent in files written before the correction modes and before keys taught. */
  corrections: {
    settings: Omit<ProjectDocument['corrections']['settings'], 'mode' | 'teach'> & Partial<Pick<ProjectDocument['corrections']['settings'], 'mode' | 'teach'>>;
    keys: { frame: number; values: number[] }[];
  };
  results: { solved: StoredCurves; residuals?: string; rejected?: string; corrected?: string; mask?: string } | null;
  video?: ProjectDocument['video'];
}

// ---------------------------------------------------------------- writing

function storeCurves(c: SliderCurves): StoredCurves {
  return {
    fps: c.fps,
    startTime: c.startTime,
    frameCount: c.frameCount,
    sliderNames: c.sliderNames,
    ranges: c.ranges,
    values: typedToBase64(c.values),
    ...(c.head ? { head: typedToBase64(c.head) } : {}),
  };
}

export function serializeProject(doc: ProjectDocument, savedAt = new Date().toISOString()): string {
  const p = doc.performance?.performance;
  const stored: StoredProject & { format: string; version: number; savedAt: string } = {
    format: PROJECT_FORMAT,
    version: PROJECT_VERSION,
    savedAt,
    rig: doc.rig,
    performance: p
      ? {
          ...(doc.performance!.demo ? { demo: doc.performance!.demo } : {}),
          source: p.source,
          fps: p.fps,
          frameCount: p.frameCount,
          pointNames: p.pointNames,
          ...(p.layout !== undefined ? { layout: p.layout } : {}),
          ...(p.conversion !== undefined ? { conversion: p.conversion } : {}),
          frameNumbers: typedToBase64(p.frameNumbers),
          times: typedToBase64(p.times),
          positions: typedToBase64(p.positions),
        }
      : null,
    map: doc.map
      ? {
          ...(doc.map.rig !== undefined ? { rig: doc.map.rig } : {}),
          ...(doc.map.layout !== undefined ? { layout: doc.map.layout } : {}),
          zones: doc.map.zones,
          points: doc.map.points.map((b) => (b.vertex ? { name: b.name, zone: b.zone, ...b.vertex } : { name: b.name, zone: b.zone })),
        }
      : null,
    solveSettings: doc.solveSettings,
    corrections: { settings: doc.corrections.settings, keys: doc.corrections.keys.map((k) => ({ frame: k.frame, values: Array.from(k.values) })) },
    results: doc.results
      ? {
          solved: storeCurves(doc.results.solved),
          ...(doc.results.residuals ? { residuals: typedToBase64(doc.results.residuals) } : {}),
          ...(doc.results.rejected ? { rejected: typedToBase64(doc.results.rejected) } : {}),
          ...(doc.results.corrected ? { corrected: typedToBase64(doc.results.corrected.values) } : {}),
          ...(doc.results.corrected?.mask ? { mask: typedToBase64(doc.results.corrected.mask) } : {}),
        }
      : null,
    ...(doc.video ? { video: doc.video } : {}),
  };
  return `${JSON.stringify(stored, null, 1)}\n`;
}

// ---------------------------------------------------------------- reading

export function parseProject(text: string, fileName: string): ProjectDocument {
  const fail = (pointer: string, what: string): never => {
    throw new ProjectFileError(`${fileName}: ${pointer || '/'} ${what}`, pointer);
  };
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (error) {
    throw new ProjectFileError(`${fileName}: not valid JSON (${jsonSyntaxPlace(text, error as Error)})`, '');
  }
  if (typeof json !== 'object' || json === null || Array.isArray(json)) fail('', 'must be a JSON object (a glissoir.project file)');
  let doc = json as Record<string, unknown>;
  if (doc.format !== undefined && doc.format !== PROJECT_FORMAT) fail('/format', `is ${JSON.stringify(doc.format)}, not "${PROJECT_FORMAT}": this is not a Glissoir project`);
  const version = doc.version;
  if (typeof version !== 'number' || !Number.isInteger(version) || version < 0) fail('/version', `must be a whole number (0 … ${PROJECT_VERSION}), got ${JSON.stringify(version)}`);
  if ((version as number) > PROJECT_VERSION) {
    fail('/version', `is ${version}: saved by a newer Glissoir; this one reads project versions 0 … ${PROJECT_VERSION}`);
  }
  for (let v = version as number; ; v++) {
    const validate = VALIDATORS[v];
    if (!validate(doc)) fail(...schemaError(validate.errors ?? [], v));
    if (v === PROJECT_VERSION) break;
    doc = MIGRATIONS[v](doc);
  }
  return decode(doc as unknown as StoredProject, fail);
}

function schemaError(errors: NonNullable<typeof validateV1.errors>, version: number): [string, string] {
  // The most specific error first: the deepest pointer (a bad field inside an entry beats "the entry is invalid").
  // Among the first errors only: a file with a million bad entries has a million errors, and four are shown.
  const sorted = errors.slice(0, 100).sort((a, b) => b.instancePath.split('/').length - a.instancePath.split('/').length);
  const first = sorted[0];
  const describe = (e: (typeof errors)[number]) => {
    const allowed = e.params && 'allowedValues' in e.params ? ` (${(e.params.allowedValues as unknown[]).map((x) => JSON.stringify(x)).join(', ')})` : '';
    const extra = e.params && 'additionalProperty' in e.params ? ` ("${e.params.additionalProperty}")` : '';
    return `${e.message ?? 'is invalid'}${allowed}${extra}`;
  };
  const others = [...new Set(sorted.slice(1).map((e) => `${e.instancePath || '/'} ${describe(e)}`))].slice(0, 3);
  return [first?.instancePath ?? '', `${describe(first)} (project version ${version})${others.length ? `; also ${others.join('; ')}` : ''}`];
}

function decode(s: StoredProject, fail: (pointer: string, what: string) => never): ProjectDocument {
  const bulk = <T>(pointer: string, read: () => T): T => {
    try {
      return read();
    } catch (error) {
      return fail(pointer, (error as Error).message);
    }
  };
  const uniqueNames = (names: string[], pointer: string, what: string) => {
    const seen = new Set<string>();
    names.forEach((name, i) => {
      if (name === '') fail(`${pointer}/${i}`, `${what} name is empty`);
      if (seen.has(name)) fail(`${pointer}/${i}`, `${what} "${name}" appears twice`);
      seen.add(name);
    });
  };

  if (s.rig && s.rig.kind === 'demo' && !s.rig.id) fail('/rig/id', 'is required for a demo rig');
  if (s.rig && !/^[0-9a-f]{64}$/.test(s.rig.sha256)) fail('/rig/sha256', 'must be 64 lower-case hex digits (SHA-256)');

  let performance: ProjectDocument['performance'] = null;
  if (s.performance) {
    const sp = s.performance;
    uniqueNames(sp.pointNames, '/performance/pointNames', 'point');
    if (sp.pointNames.length === 0) fail('/performance/pointNames', 'is empty: a performance needs tracked points');
    const p: Performance = {
      source: sp.source,
      pointNames: sp.pointNames,
      fps: sp.fps,
      frameCount: sp.frameCount,
      frameNumbers: bulk('/performance/frameNumbers', () => base64ToInt32(sp.frameNumbers, sp.frameCount)),
      times: bulk('/performance/times', () => base64ToFloat64(sp.times, sp.frameCount)),
      positions: bulk('/performance/positions', () => base64ToFloat32(sp.positions, sp.frameCount * sp.pointNames.length * 3)),
      ...(sp.layout !== undefined ? { layout: sp.layout } : {}),
      ...(sp.conversion !== undefined ? { conversion: sp.conversion } : {}),
    };
    performance = { demo: sp.demo ?? null, performance: p };
  }

  let map: EditableMap | null = null;
  if (s.map) {
    if (!performance) fail('/map', 'is given but there is no performance to map');
    const zoneIds = new Set<string>();
    s.map.zones.forEach((z, i) => {
      if (z.id === '') fail(`/map/zones/${i}/id`, 'is empty');
      if (zoneIds.has(z.id)) fail(`/map/zones/${i}/id`, `"${z.id}" is used twice`);
      zoneIds.add(z.id);
    });
    uniqueNames(s.map.points.map((p) => p.name), '/map/points', 'point');
    const names = performance!.performance.pointNames;
    // The map binds exactly the performance's points, in its order (the correspondence store's invariant).
    if (s.map.points.length !== names.length) fail('/map/points', `lists ${s.map.points.length} points, the performance has ${names.length}`);
    s.map.points.forEach((p, i) => {
      if (p.name !== names[i]) fail(`/map/points/${i}/name`, `is "${p.name}", but point ${i} of the performance is "${names[i]}"`);
      if (!zoneIds.has(p.zone)) fail(`/map/points/${i}/zone`, `"${p.zone}" is not one of the map's zones`);
      if (p.mesh === '') fail(`/map/points/${i}/mesh`, 'is empty');
    });
    map = {
      ...(s.map.rig !== undefined ? { rig: s.map.rig } : {}),
      ...(s.map.layout !== undefined ? { layout: s.map.layout } : {}),
      zones: s.map.zones,
      points: s.map.points.map((p) => ({ name: p.name, zone: p.zone, vertex: p.mesh === undefined ? null : { mesh: p.mesh, primitive: p.primitive!, vertex: p.vertex! } })),
    };
  }

  let results: ProjectDocument['results'] = null;
  if (s.results) {
    const c = s.results.solved;
    uniqueNames(c.sliderNames, '/results/solved/sliderNames', 'slider');
    if (c.ranges.length !== c.sliderNames.length) fail('/results/solved/ranges', `has ${c.ranges.length} ranges for ${c.sliderNames.length} sliders`);
    if (performance && c.frameCount !== performance.performance.frameCount) {
      fail('/results/solved/frameCount', `is ${c.frameCount}, but the performance has ${performance.performance.frameCount} frames`);
    }
    const curveValues = (pointer: string, text: string) => {
      const values = bulk(pointer, () => base64ToFloat64(text, c.frameCount * c.sliderNames.length));
      for (let i = 0; i < values.length; i++) {
        if (!Number.isFinite(values[i])) {
          const n = c.sliderNames.length;
          fail(pointer, `frame ${Math.floor(i / n)}, slider "${c.sliderNames[i % n]}": value is not a finite number`);
        }
      }
      return values;
    };
    const values = curveValues('/results/solved/values', c.values);
    const r = s.results;
    const residuals = r.residuals === undefined ? null : bulk('/results/residuals', () => base64ToFloat32(r.residuals!, c.frameCount));
    const rejected = r.rejected === undefined ? null : bulk('/results/rejected', () => base64ToInt32(r.rejected!, c.frameCount));
    if (r.mask !== undefined && r.corrected === undefined) fail('/results/mask', 'is given without /results/corrected');
    const corrected =
      r.corrected === undefined
        ? null
        : { values: curveValues('/results/corrected', r.corrected), mask: r.mask === undefined ? null : bulk('/results/mask', () => base64ToFloat32(r.mask!, c.frameCount)) };
    const head = c.head === undefined ? undefined : bulk('/results/solved/head', () => base64ToFloat64(c.head!, 4 * c.frameCount));
    for (let t = 0; head && t < c.frameCount; t++) {
      if (!(Math.abs(Math.hypot(head[4 * t], head[4 * t + 1], head[4 * t + 2], head[4 * t + 3]) - 1) < 1e-3)) {
        fail('/results/solved/head', `frame ${t}: not a unit quaternion`);
      }
    }
    results = {
      solved: { fps: c.fps, startTime: c.startTime, frameCount: c.frameCount, sliderNames: c.sliderNames, ranges: c.ranges, values, ...(head ? { head } : {}) },
      residuals,
      rejected,
      corrected,
    };
  }

  const frames = new Set<number>();
  const keys = s.corrections.keys.map((k, i) => {
    if (frames.has(k.frame)) fail(`/corrections/keys/${i}/frame`, `${k.frame} has a key already`);
    frames.add(k.frame);
    if (performance && k.frame >= performance.performance.frameCount) {
      fail(`/corrections/keys/${i}/frame`, `${k.frame} is past the take's last frame (${performance.performance.frameCount - 1})`);
    }
    if (!results) fail(`/corrections/keys/${i}`, 'a correction key needs solved curves (/results)');
    if (k.values.length !== results!.solved.sliderNames.length) {
      fail(`/corrections/keys/${i}/values`, `has ${k.values.length} values, the curves have ${results!.solved.sliderNames.length} sliders`);
    }
    return { frame: k.frame, values: Float64Array.from(k.values) };
  });
  keys.sort((a, b) => a.frame - b.frame);

  // The marked neutral frames: a range inside the take (the solver refuses any other).
  const marked = s.solveSettings.neutralFrames;
  if (marked) {
    if (marked[0] > marked[1]) fail('/solveSettings/neutralFrames', `[${marked[0]}, ${marked[1]}] is not a range: the first frame is after the last`);
    if (performance && marked[1] >= performance.performance.frameCount) {
      fail('/solveSettings/neutralFrames/1', `${marked[1]} is past the take's last frame (${performance.performance.frameCount - 1})`);
    }
  }

  // Settings added to version 1 later (refineNeutral, identity, neutralFrames, temporal) take their defaults when a file has none.
  const solveSettings = { ...SOLVE_DEFAULTS, ...s.solveSettings, ...(marked ? { neutralFrames: [marked[0], marked[1]] as [number, number] } : {}) };
  // A file without a correction mode was made when the thesis' blend was the only one: its keys blend that way.
  // One without teach was made before keys taught the solve: its curves were made without it.
  const correctionSettings = {
    ...s.corrections.settings,
    mode: s.corrections.settings.mode ?? RECORDED_CORRECTION_MODE_BEFORE_MODES,
    teach: s.corrections.settings.teach ?? RECORDED_TEACH_BEFORE_TEACHING,
  };
  return { rig: s.rig, performance, map, solveSettings, corrections: { settings: correctionSettings, keys }, results, video: s.video ?? null };
}
