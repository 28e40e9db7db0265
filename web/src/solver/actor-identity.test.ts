// The actor's identity (core/identity.h), measured where the truth is known (docs/solver.md "Figures"): facecap's
// recorded take posed on facecap's own 97 mapped vertices, as the rig's own face, with tracking noise and missing
// points, and as other actors (smooth identity fields, seeded), with 97 points and a 68-point subset, and without
// the take's most neutral frames; every case solved by the thesis' mean neutral and by the actor neutral in each
// identity mode, in the same run. Then facecap's take onto the Rocketbox bone rig (another rig, the thesis' case).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { parseMap } from '../correspondence/map-io';
import { loadRig } from '../rig/load-rig';
import { buildRigSpace } from '../rig/rig-space-builder';
import { readArrayBuffer } from '../node/read-array-buffer';
import type { RigSpace } from '../domain/rig-space';
import type { Rig } from '../rig/rig-model';
import { facecapTakeWith, framesByNeutrality, landmarkSubset68, makeActorCase, mergeSmallZones, mostMovedVertex, subsetSpace, type ActorCase } from './actor-cases';
import { loadFacecapCase, PUBLIC_RIGS, weightMae, type FacecapCase } from './facecap-ground-truth';
import { SOLVE_DEFAULTS, type GlissoirApi, type IdentityMode, type NeutralMethod, type TemporalModelName } from './glissoir-api';
import { retargetPoints } from './retarget-input';
import { solveTake } from './solve-take';
import { loadGlissoirNode } from './wasm-node';

let api: GlissoirApi;
let facecap: FacecapCase;

beforeAll(async () => {
  api = await loadGlissoirNode();
  facecap = await loadFacecapCase();
});

interface Scored {
  mae: number;
  /** Sliders whose recorded curve stays under 0.05 but whose solve exceeds 0.2 somewhere. */
  falseSliders: string[];
  mode: string;
}

/** facecap's face width in rig units (the neutral's x extent; the track's 0.147 m). */
function faceWidth(): number {
  const x = facecap.space.neutral.filter((_, i) => i % 3 === 0);
  return Math.max(...x) - Math.min(...x);
}

function score(c: ActorCase, neutral: NeutralMethod, identity: IdentityMode = 'auto'): Scored {
  const subset = c.points.names.length !== facecap.space.pointCount;
  const space = subset ? subsetSpace(facecap.space, landmarkSubset68()) : facecap.space;
  const points = subset ? mergeSmallZones(c.points) : c.points;
  const r = solveTake(api, space, points, { neutral, settings: { identity } });
  const n = space.sliderNames.length, p = points.frameCount;
  const falseSliders = space.sliderNames.filter((_, j) => {
    let recorded = 0, solved = 0;
    for (let t = 0; t < p; t++) {
      recorded = Math.max(recorded, c.weights[t * n + j]);
      solved = Math.max(solved, r.curves[j * p + t]);
    }
    return recorded < 0.05 && solved > 0.2;
  });
  return { mae: weightMae(r.curves, c.weights, n, p), falseSliders, mode: r.identity?.mode ?? neutral };
}

function report(name: string, c: ActorCase): Record<string, Scored> {
  const rows: Record<string, Scored> = {
    'thesis mean': score(c, 'mean'),
    'thesis rbf-zones': score(c, 'rbf-zones'),
    'actor none': score(c, 'actor', 'none'),
    'actor envelope': score(c, 'actor', 'envelope'),
    'actor smooth': score(c, 'actor', 'smooth'),
    'actor rest': score(c, 'actor', 'rest'),
    'actor auto': score(c, 'actor', 'auto'),
  };
  const identity = c.identityRms > 0 ? ` (identity ${(100 * c.identityRms).toFixed(1)}% RMS, peak ${(100 * c.identityPeak).toFixed(1)}% of the face width)` : '';
  console.log(
    `${name}${identity}: weight MAE ` +
      Object.entries(rows)
        .map(([k, v]) => `${k} ${v.mae.toFixed(4)}${k === 'actor auto' ? ` [${v.mode}]` : ''}${v.falseSliders.length ? ` (${v.falseSliders.length} false)` : ''}`)
        .join(', '),
  );
  return rows;
}

describe('the actor is the rig', () => {
  it('facecap self-solve: the rig own neutral is chosen, weights come back exactly', () => {
    const rows = report('facecap self', makeActorCase(api, facecap));
    expect(rows['actor auto'].mode).toBe('none');
    expect(rows['actor auto'].mae).toBeLessThan(0.01);
    expect(rows['actor auto'].mae).toBeLessThan(0.2 * rows['thesis mean'].mae);
    // The lower envelope forced on the rig's own face costs what METHOD.md says (the take never fully relaxes).
    expect(rows['actor envelope'].mae).toBeGreaterThan(0.02);
  });

  it('with 0.5 mm noise and 5% of the points missing: the noise is measured and smoothed away (MAE <= 0.05)', () => {
    const c = makeActorCase(api, facecap, { noise: 0.0035, missing: 0.05 });
    const rows = report('facecap self, noise 0.35% of the width, 5% missing', c);
    expect(rows['actor auto'].mode).toBe('none');
    expect(rows['actor auto'].mae).toBeLessThan(0.5 * rows['thesis mean'].mae);
    expect(rows['actor auto'].mae).toBeLessThanOrEqual(0.05);
    // The automatic smoothing is what brings it there: the same solve without it, and the noise it measured.
    const plain = solveTake(api, facecap.space, c.points, { neutral: 'actor', settings: { smooth: 0 } });
    const auto = solveTake(api, facecap.space, c.points, { neutral: 'actor', settings: {} });
    const noiseRigUnits = 0.0035 * faceWidth();
    console.log(
      `  smoothing: auto ${auto.smoothness.toFixed(3)} from the measured jitter ${auto.identity!.jitter.toExponential(2)} rig units ` +
        `(added noise ${noiseRigUnits.toExponential(2)}); without it MAE ${weightMae(plain.curves, c.weights, facecap.space.sliderNames.length, c.points.frameCount).toFixed(4)}`,
    );
    expect(auto.identity!.jitter).toBeGreaterThan(0.8 * noiseRigUnits);
    expect(auto.identity!.jitter).toBeLessThan(1.2 * noiseRigUnits);
    expect(auto.smoothness).toBeGreaterThan(0);
    expect(rows['actor auto'].mae).toBeLessThan(0.75 * weightMae(plain.curves, c.weights, facecap.space.sliderNames.length, c.points.frameCount));
  });

  it('a clean take is not smoothed: the measured jitter is far under a tracker\'s noise', () => {
    const r = solveTake(api, facecap.space, makeActorCase(api, facecap).points, { neutral: 'actor', settings: {} });
    expect(r.smoothness).toBe(0);
    expect(r.identity!.jitter).toBeLessThan(0.01 * 0.0035 * faceWidth());
  });
});

describe('another actor: the rig neutral deformed by a smooth identity field', () => {
  for (const seed of [1, 2, 3]) {
    it(`identity seed ${seed}, 97 points`, () => {
      const rows = report(`identity ${seed}, 97 points`, makeActorCase(api, facecap, { identitySeed: seed }));
      expect(rows['actor auto'].mode).toBe('envelope');
      expect(rows['actor auto'].mae).toBeLessThan(0.7 * rows['thesis mean'].mae);
      expect(rows['actor auto'].mae).toBeLessThan(0.08);
      // Without the identity estimate (none) the actor's face is read as expression: about twice the error.
      expect(rows['actor auto'].mae).toBeLessThan(0.6 * rows['actor none'].mae);
      expect(rows['actor auto'].falseSliders).toEqual([]);
    });
  }

  it('identity seed 1, the 68-point subset', () => {
    const rows = report('identity 1, 68 points', makeActorCase(api, facecap, { identitySeed: 1, subset: landmarkSubset68() }));
    expect(rows['actor auto'].mae).toBeLessThan(0.6 * rows['thesis mean'].mae);
    expect(rows['actor auto'].mae).toBeLessThan(0.09);
    expect(rows['actor auto'].falseSliders).toEqual([]);
  });

  it('identity seed 2 without the take\'s 10% most neutral frames', () => {
    const n = facecap.space.sliderNames.length;
    const order = framesByNeutrality(facecap.weights, n);
    const kept = order.slice(Math.round(0.1 * order.length)).sort((a, b) => a - b);
    const rows = report('identity 2, most neutral 10% removed', makeActorCase(api, facecap, { identitySeed: 2, frames: kept }));
    expect(rows['actor auto'].mae).toBeLessThan(0.6 * rows['thesis mean'].mae);
    expect(rows['actor auto'].mae).toBeLessThan(0.08);
    expect(rows['actor auto'].falseSliders).toEqual([]);
  });

  it('a neutral held while the head turns, marked: another actor solves as the rig\'s own face (clean / noisy / glitched, the thesis\' mean, auto, the residual rounds and the default, table printed)', () => {
    // Twenty frames of the actor's neutral face before the take, the head turning (yaw +-15 degrees, pitch +-7.5),
    // marked as the user would with "Neutral here" (--neutral-frames 0-19). 'residual' is the method before issue 28
    // item 4 (the neutral frames, then residual rounds and the scale refit on the take); the default takes the
    // neutral frames' shape as it is, the take's scale from it (core/identity.h, docs/solver.md "Neutral frames").
    const n = facecap.space.sliderNames.length;
    const lead = 20;
    const neutralFrames: [number, number] = [0, lead - 1];
    const variants = { clean: {}, noisy: { noise: 0.0035, missing: 0.05 }, glitched: { noise: 0.0035, missing: 0.05, glitch: 0.01 } };
    const methods = {
      'thesis mean': { neutral: 'mean' as NeutralMethod, settings: {} },
      'actor auto, not marked': { neutral: 'actor' as NeutralMethod, settings: {} },
      'marked, residual rounds': { neutral: 'actor' as NeutralMethod, settings: { neutralFrames, identity: 'residual' as IdentityMode } },
      'marked, temporal directional': { neutral: 'actor' as NeutralMethod, settings: { neutralFrames, temporal: 'directional' as const } },
      'marked (default)': { neutral: 'actor' as NeutralMethod, settings: { neutralFrames } },
    };
    const table: Record<string, Record<string, Record<string, number>>> = {};
    const lines: string[] = [];
    for (const [caseName, identitySeed] of [['facecap self', null], ['identity 1', 1], ['identity 2', 2], ['identity 3', 3]] as const) {
      table[caseName] = {};
      for (const [variant, extra] of Object.entries(variants)) {
        const c = makeActorCase(api, facecap, { identitySeed, leadingNeutral: lead, neutralHeadTurn: 15, ...extra });
        const p = c.points.frameCount;
        const truth = new Float64Array(n * p);
        for (let t = 0; t < p; t++) for (let j = 0; j < n; j++) truth[j * p + t] = c.weights[t * n + j];
        table[caseName][variant] = {};
        const cells: string[] = [];
        for (const [method, m] of Object.entries(methods)) {
          if (caseName === 'facecap self' && !method.startsWith('marked (default)') && method !== 'marked, temporal directional') continue;
          const r = solveTake(api, facecap.space, c.points, { neutral: m.neutral, settings: m.settings });
          const mae = weightMae(r.curves, c.weights, n, p);
          table[caseName][variant][method] = mae;
          cells.push(`${method} ${mae.toFixed(4)} (jitter ${curveJitter(r.curves, n, p).toFixed(4)})`);
        }
        lines.push(`  ${caseName}, ${variant} (truth's jitter ${curveJitter(truth, n, p).toFixed(4)}): ${cells.join(', ')}`);
      }
    }
    console.log(`a marked neutral held while the head turns, weight MAE (curve jitter):\n${lines.join('\n')}`);
    for (const caseName of ['identity 1', 'identity 2', 'identity 3']) {
      const d = table[caseName];
      // The issue's target on a clean take; the rig's own face with its neutral marked is the measure otherwise.
      expect(d.clean['marked (default)'], caseName).toBeLessThanOrEqual(0.015);
      for (const variant of Object.keys(variants)) {
        expect(d[variant]['marked (default)'], `${caseName} ${variant}`).toBeLessThan(d[variant]['marked, residual rounds']);
        expect(d[variant]['marked (default)'], `${caseName} ${variant}`).toBeLessThan(d[variant]['actor auto, not marked']);
        expect(d[variant]['marked (default)'], `${caseName} ${variant}`).toBeLessThanOrEqual(table['facecap self'][variant]['marked (default)'] + 0.008);
      }
    }
  }, 900_000);
});

// Counterparts of the Rocketbox bone sliders among facecap's ARKit shapes (the recorded take's weights).
const ROCKETBOX_COUNTERPARTS: Record<string, string> = {
  jawOpen: 'jawOpen',
  eyeBlink_L: 'eyeBlink_L',
  eyeBlink_R: 'eyeBlink_R',
  mouthCornerUp_L: 'mouthSmile_L',
  mouthCornerUp_R: 'mouthSmile_R',
  browInnerUp_L: 'browInnerUp',
  browInnerUp_R: 'browInnerUp',
  browOuterUp_L: 'browOuterUp_L',
  browOuterUp_R: 'browOuterUp_R',
  browInnerDown_L: 'browDown_L',
  browInnerDown_R: 'browDown_R',
};

function correlation(a: number[], b: number[]): number {
  const ma = a.reduce((s, v) => s + v, 0) / a.length, mb = b.reduce((s, v) => s + v, 0) / b.length;
  let ab = 0, aa = 0, bb = 0;
  a.forEach((v, i) => {
    ab += (v - ma) * (b[i] - mb);
    aa += (v - ma) ** 2;
    bb += (b[i] - mb) ** 2;
  });
  return aa > 0 && bb > 0 ? ab / Math.sqrt(aa * bb) : 0;
}

/** Slider names at a bound (at max, or at a min below rest) for more than 10% of the frames. */
function atBoundOverTenPercent(space: RigSpace, curves: Float64Array, p: number): string[] {
  return space.sliderNames.filter((_, j) => {
    let count = 0;
    for (let t = 0; t < p; t++) {
      const v = curves[j * p + t];
      const lo = space.stateValues[space.stateOffsets[j]], hi = space.stateValues[space.stateOffsets[j + 1] - 1];
      if (v >= hi - 1e-6 || (v <= lo + 1e-6 && lo < space.restValues[j])) count++;
    }
    return count > 0.1 * p;
  });
}

/** Each Rocketbox counterpart's correlation with the recorded facecap weight. */
function counterpartCorrelations(space: RigSpace, curves: Float64Array, p: number): Record<string, number> {
  const nf = facecap.space.sliderNames.length;
  return Object.fromEntries(
    Object.entries(ROCKETBOX_COUNTERPARTS).map(([rb, fc]) => {
      const j = space.sliderNames.indexOf(rb), jf = facecap.space.sliderNames.indexOf(fc);
      const solved = Array.from({ length: p }, (_, t) => curves[j * p + t]);
      const recorded = Array.from({ length: p }, (_, t) => facecap.weights[t * nf + jf]);
      return [rb, correlation(solved, recorded)];
    }),
  );
}

const ROCKETBOX_MESH = 'f001_hipoly_81_bones_opacity';

describe('another rig: facecap\'s take onto the Rocketbox bone rig', () => {
  let rocketbox: Rig;
  let mapText: string;
  const mapFile = 'facecap97-rocketbox.map.json';
  beforeAll(async () => {
    ({ rig: rocketbox } = await loadRig(readArrayBuffer(join(PUBLIC_RIGS, 'rocketbox_Female_Adult_01.glb')), 'rocketbox_Female_Adult_01.glb', {
      name: 'rocketbox_Female_Adult_01.rig.json',
      text: readFileSync(join(PUBLIC_RIGS, 'rocketbox_Female_Adult_01.rig.json'), 'utf8'),
    }));
    mapText = readFileSync(join(PUBLIC_RIGS, mapFile), 'utf8');
  });

  it('every counterpart but the blinks follows, and the antagonist bones stay off their bounds (figures printed for every counterpart)', () => {
    const points = retargetPoints(facecap.performance, parseMap(mapText, mapFile), mapFile);
    const space = buildRigSpace(rocketbox, points.vertices);
    const p = points.frameCount;
    const summary = (neutral: NeutralMethod, temporal: TemporalModelName = SOLVE_DEFAULTS.temporal) => {
      const r = solveTake(api, space, points, { neutral, settings: { temporal } });
      const r2 = counterpartCorrelations(space, r.curves, p);
      const atBound = atBoundOverTenPercent(space, r.curves, p);
      console.log(`rocketbox, neutral ${neutral}, temporal ${temporal}${r.identity ? ` [${r.identity.mode}; mismatch ${(r.identity.mismatch * 1000).toFixed(2)} mm (${(r.identity.mismatch / r.identity.jitter).toFixed(2)} x the jitter), visibility threshold ${(100 * r.identity.minVisibility).toFixed(2)}%]` : ''}: r = ${Object.entries(r2).map(([k, v]) => `${k} ${v.toFixed(2)}`).join(', ')}; at a bound > 10% of frames: ${atBound.length} (${atBound.join(' ')}); unseen ${r.unseenSliders.join(' ')}`);
      return { r: r2, atBound };
    };
    const thesis = summary('mean');
    const actor = summary('actor');
    // The directional model (core/temporal.h T8), the default before the coupled one, on the same take.
    summary('actor', 'directional');
    expect(thesis.r.jawOpen).toBeGreaterThan(0.95);
    expect(Math.min(thesis.r.browOuterUp_L, thesis.r.browOuterUp_R)).toBeGreaterThan(0.85);
    // The default: what the model misses of this actor on this rig raises the observability threshold for the
    // combinations the points cannot tell apart (core/observability.h), so the antagonist bones (a mouth corner's
    // up / down / in / out, a brow's up / down) no longer pull against each other to their bounds, while a slider
    // the points see alone stays free however weak. Every counterpart but the blinks follows (the 97 points have
    // no upper-lid point: docs/solver.md, "Another rig"); the antagonists stay off their bounds; what does sit at
    // a bound is a slider the actor drives past this rig's range (the jaw, the smile, the lip raise).
    for (const [name, r] of Object.entries(actor.r)) if (!name.startsWith('eyeBlink')) expect(r, name).toBeGreaterThan(0.65);
    const antagonists = ['jawLeft', 'jawRight', 'mouthCornerDown_L', 'mouthCornerDown_R', 'mouthCornerIn_L', 'mouthCornerIn_R', 'browInnerDown_L', 'browInnerDown_R', 'upperLipDown', 'lowerLipDown'];
    expect(actor.atBound.filter((name) => antagonists.includes(name))).toEqual([]);
    expect(thesis.atBound.filter((name) => antagonists.includes(name)).length).toBeGreaterThan(4);
    expect(thesis.atBound.length).toBeGreaterThan(1.5 * actor.atBound.length);
  });

  it('with an upper-lid point on each eye, the blinks are measured and follow the lids', async () => {
    // The take tracked with one more point per eye: the facecap vertex a full blink moves most (the upper lid's
    // middle), bound to Rocketbox's vertex its blink bone moves most, as an artist would click them.
    const { rig: facecapRig } = await loadRig(readArrayBuffer(join(PUBLIC_RIGS, 'facecap.glb')), 'facecap.glb');
    const { mesh, primitive } = facecap.points.vertices[0];
    const lids = (['L', 'R'] as const).map((side) => ({
      name: `upperLid${side}`,
      zone: `eye${side}`,
      facecap: mostMovedVertex(facecapRig, mesh, primitive, `eyeBlink_${side}`),
      rocketbox: mostMovedVertex(rocketbox, ROCKETBOX_MESH, 1, `eyeBlink_${side}`),
    }));
    const performance = facecapTakeWith(api, facecap, facecapRig, lids.map((l) => ({ name: l.name, vertex: l.facecap })));
    const map = parseMap(mapText, mapFile);
    map.points.push(...lids.map((l) => ({ name: l.name, zone: l.zone, vertex: l.rocketbox })));
    const points = retargetPoints(performance, map, mapFile);
    const space = buildRigSpace(rocketbox, points.vertices);
    const p = points.frameCount;
    const r = solveTake(api, space, points, { neutral: 'actor', settings: {} });
    const correlations = counterpartCorrelations(space, r.curves, p);
    // What each lid really did on facecap: its drop (rig units) at the recorded weights.
    const lidSpace = buildRigSpace(facecapRig, lids.map((l) => l.facecap));
    const session = api.createSession();
    const n = facecap.space.sliderNames.length;
    const drop: number[][] = [[], []];
    try {
      session.setRigSpace(lidSpace);
      for (let t = 0; t < p; t++) {
        const model = session.evaluate(Float64Array.from(facecap.weights.subarray(t * n, (t + 1) * n)));
        for (let e = 0; e < 2; e++) drop[e].push(lidSpace.neutral[3 * e + 1] - model[3 * e + 1]);
      }
    } finally {
      session.dispose();
    }
    const followsLid = lids.map((l, e) => {
      const j = space.sliderNames.indexOf(`eyeBlink_${l.name.slice(-1)}`);
      return correlation(Array.from({ length: p }, (_, t) => r.curves[j * p + t]), drop[e]);
    });
    const recordedMax = (['eyeBlink_L', 'eyeBlink_R'] as const).map((s) => {
      const jf = facecap.space.sliderNames.indexOf(s);
      return Math.max(...Array.from({ length: p }, (_, t) => facecap.weights[t * n + jf]));
    });
    console.log(
      `rocketbox with upper-lid points (facecap ${lids.map((l) => l.facecap.vertex).join(' / ')} -> rocketbox ${lids.map((l) => l.rocketbox.vertex).join(' / ')}): ` +
        `r = ${Object.entries(correlations).map(([k, v]) => `${k} ${v.toFixed(2)}`).join(', ')}; eyeBlink L / R against the lid's drop ${followsLid.map((v) => v.toFixed(2)).join(' / ')} ` +
        `(recorded blink peaks ${recordedMax.map((v) => v.toFixed(2)).join(' / ')}); at a bound > 10% of frames: ${atBoundOverTenPercent(space, r.curves, p).join(' ') || 'none'}; unseen ${r.unseenSliders.join(' ')}`,
    );
    // Seen now, and no longer inverted; the left eye, which blinks in this take, follows its lid.
    expect(r.unseenSliders).not.toContain('eyeBlink_L');
    expect(r.unseenSliders).not.toContain('eyeBlink_R');
    expect(correlations.eyeBlink_L).toBeGreaterThan(0.7);
    expect(followsLid[0]).toBeGreaterThan(0.8);
    expect(correlations.eyeBlink_R).toBeGreaterThan(0);
    expect(followsLid[1]).toBeGreaterThan(0);
  });
});

/** Mean |change per frame| of slider-major curves (slider j, frame t at [j p + t]) over sliders and frames. */
function curveJitter(curves: Float64Array, n: number, p: number): number {
  let sum = 0;
  for (let j = 0; j < n; j++) for (let t = 1; t < p; t++) sum += Math.abs(curves[j * p + t] - curves[j * p + t - 1]);
  return sum / (n * (p - 1));
}

describe('robust points: a glitch does not move the sliders (core/fast_solver.h, docs/solver.md "Robust points")', () => {
  it('clean / noisy / glitched, the thesis\' mean and the default (actor auto), robust on and off, the global and the directional temporal model (table printed)', () => {
    const n = facecap.space.sliderNames.length;
    const variants = {
      clean: {},
      noisy: { noise: 0.0035, missing: 0.05 },
      // noisy plus 1% of the point-frames thrown 5–10 mm off (0.5 mm noise: 10–20x it).
      glitched: { noise: 0.0035, missing: 0.05, glitch: 0.01 },
    };
    const methods = {
      'thesis mean': { neutral: 'mean' as NeutralMethod, settings: {} },
      'actor auto, robust off': { neutral: 'actor' as NeutralMethod, settings: { robust: false } },
      // The temporal model (core/temporal.h): one smoothing weight for every slider, against the default's
      // directional model measured from the take.
      'actor auto, temporal global': { neutral: 'actor' as NeutralMethod, settings: { temporal: 'global' as const } },
      // H_bar's directions smoothed apart (T8, the model before the coupled default, T12).
      'actor auto, temporal directional': { neutral: 'actor' as NeutralMethod, settings: { temporal: 'directional' as const } },
      'actor auto (default)': { neutral: 'actor' as NeutralMethod, settings: {} },
    };
    const table: Record<string, Record<string, Record<string, { mae: number; jitter: number; rejected: number; frames: number }>>> = {};
    const lines: string[] = [];
    for (const [caseName, identitySeed] of [['facecap self', null], ['identity 1', 1], ['identity 2', 2], ['identity 3', 3]] as const) {
      table[caseName] = {};
      for (const [variant, extra] of Object.entries(variants)) {
        const c = makeActorCase(api, facecap, { identitySeed, ...extra });
        const p = c.points.frameCount;
        const truth = new Float64Array(n * p);
        for (let t = 0; t < p; t++) for (let j = 0; j < n; j++) truth[j * p + t] = c.weights[t * n + j];
        const truthJitter = curveJitter(truth, n, p);
        table[caseName][variant] = {};
        const cells: string[] = [];
        for (const [method, m] of Object.entries(methods)) {
          const r = solveTake(api, facecap.space, c.points, { neutral: m.neutral, settings: m.settings });
          const rejected = r.rejectedPoints.reduce((a, b) => a + b, 0);
          const frames = r.rejectedPoints.filter((v) => v > 0).length;
          const cell = { mae: weightMae(r.curves, c.weights, n, p), jitter: curveJitter(r.curves, n, p), rejected, frames };
          table[caseName][variant][method] = cell;
          cells.push(`${method} ${cell.mae.toFixed(4)} (jitter ${cell.jitter.toFixed(4)}${rejected ? `; rejected ${rejected} in ${frames} frames` : ''})`);
        }
        lines.push(`  ${caseName}, ${variant} (truth's jitter ${truthJitter.toFixed(4)}): weight MAE ${cells.join(', ')}`);
      }
    }
    console.log(`robust points, weight MAE and curve jitter (mean |change per frame|):\n${lines.join('\n')}`);
    // The rig's own clean face: robust off there (no noise measured), the exact solve.
    expect(table['facecap self'].clean['actor auto (default)'].mae).toBeLessThanOrEqual(0.002);
    expect(table['facecap self'].clean['actor auto (default)'].rejected).toBe(0);
    for (const caseName of Object.keys(table)) {
      const d = table[caseName];
      expect(d.glitched['actor auto (default)'].mae, caseName).toBeLessThanOrEqual(d.noisy['actor auto (default)'].mae + 0.005);
      expect(d.glitched['actor auto (default)'].rejected, caseName).toBeGreaterThan(0);
      // The directional model is closer to the truth and calmer than the one weight on every noisy case.
      for (const variant of ['noisy', 'glitched'])
        expect(d[variant]['actor auto (default)'].mae, `${caseName} ${variant}`).toBeLessThan(d[variant]['actor auto, temporal global'].mae);
      expect(d.noisy['actor auto (default)'].jitter, caseName).toBeLessThan(0.9 * d.noisy['actor auto, temporal global'].jitter);
    }
  }, 600_000);
});
