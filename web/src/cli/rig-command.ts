// `glissoir rig --rig R.glb [--rig-def R.rig.json]`: load a rig as the app does and print one JSON object: its
// meshes with vertex counts, joints, sliders (name, states, zone) and the additive model's error (eq. 3.5) against
// the true rig on the rig's own vertices, for random slider vectors. Without --rig-def, R.rig.json next to R.glb is
// used if it exists (--no-rig-def to ignore it).
import { existsSync, readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { parseArgs } from 'node:util';
import { linearisationError, type LinearisationError } from '../rig/linearisation-error';
import { loadRig, sidecarNameFor } from '../rig/load-rig';
import { allVertexRefs } from '../rig/rig-evaluator';
import type { Rig } from '../rig/rig-model';
import { readArrayBuffer } from '../node/read-array-buffer';
import { parseMap } from '../correspondence/map-io';
import { buildRigSpace } from '../rig/rig-space-builder';
import { loadGlissoirNode } from '../solver/wasm-node';
import { SOLVE_DEFAULTS } from '../solver/glissoir-api';

export const RIG_USAGE = `usage: glissoir rig --rig FILE.glb [options]
  --rig FILE          the glTF/GLB rig
  --rig-def FILE      sidecar NAME.rig.json (default: FILE's NAME.rig.json if it exists)
  --no-rig-def        ignore a sidecar next to the rig
  --trials N          random slider vectors for the linearisation error (default 100)
  --seed N            seed of those vectors (default 1)
  --map FILE          a correspondence map: also report how well its points see each slider (observability;
                      sliders under the threshold are held near rest by the solve, docs/solver.md)
  --states LIST       extra states per segment to report the error for, comma-separated (default 0,1,3 when a
                      slider moves joints, else 0)`;

const round = (v: number, digits = 9) => Number(v.toPrecision(digits));

function errorReport(extra: number, e: LinearisationError) {
  return {
    statesPerSegment: extra,
    states: e.states,
    rms: round(e.rms),
    max: round(e.max),
    rmsRelativeToMotion: e.meanMotion > 0 ? round(e.rms / e.meanMotion, 6) : 0,
    meanMotion: round(e.meanMotion),
    faceSize: round(e.faceSize),
  };
}

/** The JSON report of a loaded rig (also used by tests). */
export function rigReport(rig: Rig, sidecar: string | null, options: { trials: number; seed: number; states?: number[] }) {
  const refs = allVertexRefs(rig);
  const hasJoints = rig.sliders.some((s) => s.joints.length > 0);
  const states = options.states ?? (hasJoints ? [0, 1, 3] : [0]);
  const visible = rig.sliders.filter((s) => !s.hidden);
  return {
    rig: rig.name,
    sidecar,
    meshes: rig.meshes.map((m) => ({
      name: m.key,
      primitives: m.primitives.map((p) => ({ index: rig.primitives[p].primitive, vertices: rig.primitives[p].vertexCount, skinned: rig.primitives[p].skin !== null })),
      vertices: m.primitives.reduce((n, p) => n + rig.primitives[p].vertexCount, 0),
      morphTargets: m.targetNames.length,
    })),
    vertices: refs.length,
    joints: rig.jointNodes.map((n) => rig.nodes[n].object.userData.name ?? rig.nodes[n].name),
    sliderCount: rig.sliders.length,
    hiddenSliders: rig.sliders.length - visible.length,
    sliders: rig.sliders.map((s) => ({ name: s.name, states: s.states, rest: s.rest, zone: s.zone, ...(s.hidden ? { hidden: true } : {}), source: s.source })),
    linearisation: {
      points: refs.length,
      trials: options.trials,
      seed: options.seed,
      units: 'world units of the rig (metres for Rocketbox, about decimetres for facecap)',
      /** Every slider random at once (eq. 3.5 against the true rig). */
      errors: states.map((extra) => errorReport(extra, linearisationError(rig, refs, { trials: options.trials, seed: options.seed, statesPerSegment: extra }))),
      /** One random slider per trial: the error of each slider's own path, which more states reduce. */
      oneSliderErrors: states.map((extra) =>
        errorReport(extra, linearisationError(rig, refs, { trials: options.trials, seed: options.seed, statesPerSegment: extra, oneSliderAtATime: true })),
      ),
    },
    notes: rig.notes,
  };
}

/** How well the map's bound points see each slider, through the solver's own measure (core/observability.h). */
export async function mapObservability(rig: Rig, mapPath: string) {
  if (!existsSync(mapPath)) throw new Error(`${mapPath}: no such file`);
  const name = basename(mapPath);
  const map = parseMap(readFileSync(mapPath, 'utf8'), name);
  const vertices = map.points.flatMap((p) => (p.vertex ? [p.vertex] : []));
  if (vertices.length < 3) throw new Error(`${name}: ${vertices.length} bound point(s); at least 3 are needed`);
  const space = buildRigSpace(rig, vertices);
  const api = await loadGlissoirNode();
  const session = api.createSession();
  try {
    session.setRigSpace(space);
    session.setSolveSettings({ minVisibility: SOLVE_DEFAULTS.minVisibility });
    const v = session.sliderVisibility();
    return {
      map: name,
      points: vertices.length,
      threshold: v.threshold,
      unseen: v.unseen.map((j) => space.sliderNames[j]),
      sliders: space.sliderNames.map((s, j) => ({ name: s, visibility: round(v.visibility[j], 4), peak: round(v.peak[j], 4) })),
    };
  } finally {
    session.dispose();
  }
}

export async function rigCommand(args: string[]): Promise<number> {
  const { values } = parseArgs({
    args,
    options: {
      rig: { type: 'string' },
      'rig-def': { type: 'string' },
      'no-rig-def': { type: 'boolean' },
      trials: { type: 'string' },
      seed: { type: 'string' },
      states: { type: 'string' },
      map: { type: 'string' },
      help: { type: 'boolean' },
    },
    strict: true,
  });
  if (values.help) {
    process.stdout.write(`${RIG_USAGE}\n`);
    return 0;
  }
  if (!values.rig) {
    process.stderr.write(`glissoir rig: --rig is required\n${RIG_USAGE}\n`);
    return 2;
  }
  const integer = (flag: string, text: string | undefined, fallback: number) => {
    if (text === undefined) return fallback;
    const n = Number(text);
    if (!Number.isInteger(n) || n < 0) throw new Error(`--${flag}: "${text}" is not a non-negative integer`);
    return n;
  };
  const trials = integer('trials', values.trials, 100);
  const seed = integer('seed', values.seed, 1);
  const states = values.states?.split(',').map((s) => integer('states', s.trim(), 0));
  if (!existsSync(values.rig)) throw new Error(`${values.rig}: no such file`);
  let sidecarPath = values['rig-def'] ?? null;
  if (!sidecarPath && !values['no-rig-def'] && existsSync(sidecarNameFor(values.rig))) sidecarPath = sidecarNameFor(values.rig);
  if (sidecarPath && !existsSync(sidecarPath)) throw new Error(`${sidecarPath}: no such file`);
  const sidecar = sidecarPath ? { name: basename(sidecarPath), text: readFileSync(sidecarPath, 'utf8') } : undefined;
  const { rig, notes } = await loadRig(readArrayBuffer(values.rig), basename(values.rig), sidecar);
  const report: Record<string, unknown> = { ...rigReport(rig, sidecarPath, { trials, seed, states }), notes };
  if (values.map) report.observability = await mapObservability(rig, values.map);
  process.stdout.write(`${JSON.stringify(report)}\n`);
  return 0;
}
