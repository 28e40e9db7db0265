// Test cases where the truth is known, made from real data (docs/solver.md): facecap's recorded weights and head
// motion, posed on facecap's own 97 mapped vertices, as the actor the rig was made from or as another actor — the
// rig's neutral deformed by a smooth identity field (a wider jaw, a longer nose, eyes set apart, fuller lips and a
// broad change of proportions, amplitudes seeded), with tracking noise, missing points and glitches on request. Shared by
// the Vitest suite and the CLI's bench. Positions are metres like facecap-track-97.csv.
import type { VertexRef } from '../domain/correspondence';
import type { Performance } from '../domain/performance';
import type { Rig } from '../rig/rig-model';
import { buildRigSpace } from '../rig/rig-space-builder';
import { seededRandom } from '../rig/seeded-random';
import type { FacecapCase } from './facecap-ground-truth';
import type { GlissoirApi, SimilarityFit } from './glissoir-api';
import type { RetargetPoints } from './retarget-input';

/** facecap's face width in the track (metres): the x extent of its 97 points is 0.147 m. */
export const FACE_WIDTH_M = 0.147;

export interface ActorCaseOptions {
  /** Seed of the identity field's amplitudes; null: the actor is the rig (no identity field). */
  identitySeed?: number | null;
  /** RMS of the identity field over the points, as a fraction of the face width (default 0.04). */
  identityRms?: number;
  /** Gaussian tracking noise per coordinate, fraction of the face width (0.0035 = 0.5 mm). */
  noise?: number;
  /** Fraction of (frame, point) pairs missing (NaN). */
  missing?: number;
  /** Fraction of the tracked (frame, point) pairs thrown off: a glitch of 5–10 mm in a random direction, drawn from
   * its own seeded stream, so a glitched case is the same case's noise and missing points plus the glitches. */
  glitch?: number;
  /** Points kept (indices into the 97, in order); default all. */
  subset?: number[];
  /** Frames kept (in order); default all. */
  frames?: number[];
  /** Frames of the actor's neutral face (every weight 0, the first kept frame's head pose) before the take, as the
   * neutral pose at the head of a capture. Default 0. */
  leadingNeutral?: number;
  /** The leading neutral frames held while the head turns, as a capture's neutral is often taken: the first kept
   * frame's head pose turned about the face's centre, yaw sweeping from -this to +this degrees over the neutral frames
   * and pitch by half of it (one period of a sine). Default 0: the head still. */
  neutralHeadTurn?: number;
  seed?: number;
}

export interface ActorCase {
  points: RetargetPoints;
  /** Recorded weights for the kept frames, frame-major P x N. */
  weights: Float64Array;
  /** The identity field used, 3K in rig units (kept points). */
  identity: Float64Array;
  /** RMS and peak of the field as fractions of the face width. */
  identityRms: number;
  identityPeak: number;
  /** The scale of the rig units in the track (metres per rig unit), averaged over the frames' recorded head poses. */
  trackScale: number;
  /** Each frame's head pose, rig units to the track (track = scale R model + translation; R column-major): where the
   * truth's own estimators (noise-floor.test.ts) read the points back in the rig's frame. */
  poses: SimilarityFit[];
}

function gaussian(random: () => number): number {
  const u = Math.max(1e-12, random());
  return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * random());
}

/** The head turn of neutral frame c of `count` (column-major 3 x 3): yaw (about y) from -degrees to +degrees, pitch
 * (about x) by half of it over one period of a sine. */
function headTurn(degrees: number, c: number, count: number): number[] {
  const f = count > 1 ? c / (count - 1) : 0.5;
  const yaw = ((-1 + 2 * f) * degrees * Math.PI) / 180;
  const pitch = (0.5 * degrees * Math.sin(2 * Math.PI * f) * Math.PI) / 180;
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  // R = Ry(yaw) Rx(pitch), column-major.
  const ry = [cy, 0, -sy, 0, 1, 0, sy, 0, cy];
  const rx = [1, 0, 0, 0, cp, sp, 0, -sp, cp];
  const out = new Array<number>(9).fill(0);
  for (let col = 0; col < 3; col++) for (let row = 0; row < 3; row++) for (let m = 0; m < 3; m++) out[3 * col + row] += ry[3 * m + row] * rx[3 * col + m];
  return out;
}

/** The 68 best-spread of facecap's 97 points: the seven anchors and the first 61 farthest-point samples. */
export function landmarkSubset68(): number[] {
  return Array.from({ length: 68 }, (_, i) => i);
}

/** Frames of the take ordered by how neutral the recorded weights are (sum of weights), most neutral first. */
export function framesByNeutrality(weights: Float64Array, n: number): number[] {
  const p = weights.length / n;
  const total = Array.from({ length: p }, (_, t) => weights.subarray(t * n, (t + 1) * n).reduce((a, b) => a + b, 0));
  return Array.from({ length: p }, (_, t) => t).sort((a, b) => total[a] - total[b] || a - b);
}

/**
 * A smooth identity field on the rig's neutral points (rig units), the shapes of a different face, each a smooth
 * displacement with a Gaussian fall-off around the feature it changes; amplitudes from the seed; scaled to `rms`
 * of the face width (face width in rig units: `width`).
 */
export function identityField(facecap: FacecapCase, seed: number, rms: number, width: number): Float64Array {
  const { space, points } = facecap;
  const k = space.pointCount;
  const at = (name: string) => {
    const i = points.names.indexOf(name);
    if (i < 0) throw new Error(`facecap map: no point "${name}"`);
    return [space.neutral[3 * i], space.neutral[3 * i + 1], space.neutral[3 * i + 2]];
  };
  const eyeR = at('eyeR_outer').map((v, a) => (v + at('eyeR_inner')[a]) / 2);
  const eyeL = at('eyeL_outer').map((v, a) => (v + at('eyeL_inner')[a]) / 2);
  const nose = at('nose_tip');
  const mouth = at('mouth_cornerR').map((v, a) => (v + at('mouth_cornerL')[a]) / 2);
  const random = seededRandom(seed);
  const amp = () => 0.5 + random();  // each shape present, with its own strength
  const sign = () => (random() < 0.5 ? -1 : 1);
  const jaw = amp() * sign(), noseLength = amp() * sign(), eyesApart = amp() * sign(), lips = amp() * sign(), broad = amp() * sign();
  const field = new Float64Array(3 * k);
  const fall = (p: number[], c: number[], s: number) => Math.exp(-((p[0] - c[0]) ** 2 + (p[1] - c[1]) ** 2 + (p[2] - c[2]) ** 2) / (2 * (s * width) ** 2));
  for (let i = 0; i < k; i++) {
    const p = [space.neutral[3 * i], space.neutral[3 * i + 1], space.neutral[3 * i + 2]];
    const d = [0, 0, 0];
    // Wider (or narrower) jaw: points below the mouth move outward in x, more the lower they are.
    const below = Math.max(0, mouth[1] - p[1]) / width;
    d[0] += jaw * 0.25 * (p[0] - mouth[0]) * Math.min(1, 3 * below);
    // Longer nose: around the tip, down and forward.
    const n = fall(p, nose, 0.12);
    d[1] -= noseLength * 0.08 * width * n;
    d[2] += noseLength * 0.05 * width * n;
    // Eyes set apart: each eye's surroundings move outward.
    d[0] += eyesApart * 0.05 * width * (fall(p, eyeL, 0.12) - fall(p, eyeR, 0.12));
    // Fuller lips: around the mouth, away from the lip line and forward.
    const m = fall(p, mouth, 0.12);
    d[1] += lips * 0.04 * width * Math.tanh((p[1] - mouth[1]) / (0.03 * width)) * m;
    d[2] += lips * 0.04 * width * m;
    // Broad proportions: a longer or shorter lower face, a flatter or rounder profile.
    d[1] += broad * 0.08 * (p[1] - nose[1]) * (p[1] < nose[1] ? 1 : 0.3);
    d[2] += broad * 0.04 * width * ((p[0] - nose[0]) / width) ** 2 * 4;
    field.set(d, 3 * i);
  }
  const now = Math.sqrt(field.reduce((s, v) => s + v * v, 0) / k);
  const scale = (rms * width) / Math.max(1e-12, now);
  return field.map((v) => v * scale);
}

/**
 * facecap's take posed on the rig's 97 points with an actor's identity (or none), the recorded head motion (each
 * frame's similarity from the rig model to facecap-track-97.csv), noise and missing points as asked.
 */
export function makeActorCase(api: GlissoirApi, facecap: FacecapCase, options: ActorCaseOptions = {}): ActorCase {
  const { space, points, weights } = facecap;
  const k = space.pointCount, n = space.sliderNames.length, p = points.frameCount;
  // Face width in rig units from the neutral's x extent (the track's 0.147 m).
  let minX = Infinity, maxX = -Infinity;
  for (let i = 0; i < k; i++) {
    minX = Math.min(minX, space.neutral[3 * i]);
    maxX = Math.max(maxX, space.neutral[3 * i]);
  }
  const width = maxX - minX;
  const identity = options.identitySeed == null ? new Float64Array(3 * k) : identityField(facecap, options.identitySeed, options.identityRms ?? 0.04, width);
  const session = api.createSession();
  const subset = options.subset ?? Array.from({ length: k }, (_, i) => i);
  const kept = options.frames ?? Array.from({ length: p }, (_, t) => t);
  const lead = options.leadingNeutral ?? 0;
  const turnDegrees = options.neutralHeadTurn ?? 0;
  const centre = [0, 1, 2].map((a) => {
    let sum = 0;
    for (let i = 0; i < k; i++) sum += space.neutral[3 * i + a];
    return sum / k;
  });
  // -1: a neutral frame, posed as the first kept frame.
  const frames = [...Array.from({ length: lead }, () => -1), ...kept];
  const random = seededRandom(options.seed ?? 7);
  const noise = (options.noise ?? 0) * FACE_WIDTH_M;
  const missing = options.missing ?? 0;
  const glitch = options.glitch ?? 0;
  const glitchRandom = seededRandom((options.seed ?? 7) + 1000);
  const kk = subset.length;
  const positions = new Float32Array(3 * kk * frames.length);
  const keptWeights = new Float64Array(n * frames.length);
  let scaleSum = 0;
  const poses: SimilarityFit[] = [];
  try {
    session.setRigSpace(space);
    frames.forEach((t, c) => {
      const w = t < 0 ? new Float64Array(n) : weights.subarray(t * n, (t + 1) * n);
      keptWeights.set(w, c * n);
      const model = session.evaluate(Float64Array.from(w));
      const posed = t < 0 ? kept[0] : t;
      const recorded = t < 0 ? session.evaluate(Float64Array.from(weights.subarray(posed * n, (posed + 1) * n))) : model;
      const track = Float64Array.from(points.positions.subarray(3 * k * posed, 3 * k * (posed + 1)));
      const pose = api.fitSimilarity(recorded, track, true);
      if (!pose) throw new Error(`facecap take, frame ${t}: no head pose`);
      scaleSum += pose.scale;
      const r = pose.rotation;
      const turn = t < 0 && turnDegrees !== 0 ? headTurn(turnDegrees, c, lead) : null;
      poses.push(pose);
      subset.forEach((i, c2) => {
        let x = [0, 1, 2].map((a) => model[3 * i + a] + identity[3 * i + a]);
        // The head turned in the rig's frame about the neutral's centre, before the recorded pose.
        if (turn) {
          const u = [0, 1, 2].map((a) => x[a] - centre[a]);
          x = [0, 1, 2].map((a) => centre[a] + turn[a] * u[0] + turn[3 + a] * u[1] + turn[6 + a] * u[2]);
        }
        const out = 3 * (c * kk + c2);
        if (random() < missing) {
          positions.fill(NaN, out, out + 3);
          return;
        }
        for (let a = 0; a < 3; a++) {
          const v = pose.scale * (r[a] * x[0] + r[3 + a] * x[1] + r[6 + a] * x[2]) + pose.translation[a];
          positions[out + a] = v + noise * gaussian(random);
        }
        if (glitch > 0 && glitchRandom() < glitch) {
          const d = [gaussian(glitchRandom), gaussian(glitchRandom), gaussian(glitchRandom)];
          const size = (0.005 + 0.005 * glitchRandom()) / Math.max(1e-12, Math.hypot(d[0], d[1], d[2]));
          for (let a = 0; a < 3; a++) positions[out + a] += size * d[a];
        }
      });
    });
  } finally {
    session.dispose();
  }
  const field = subset.flatMap((i) => [identity[3 * i], identity[3 * i + 1], identity[3 * i + 2]]);
  let sum = 0, peak = 0;
  for (let i = 0; i < kk; i++) {
    const d = Math.hypot(field[3 * i], field[3 * i + 1], field[3 * i + 2]);
    sum += d * d;
    peak = Math.max(peak, d);
  }
  return {
    points: {
      ...points,
      names: subset.map((i) => points.names[i]),
      vertices: subset.map((i) => points.vertices[i]),
      positions,
      frameCount: frames.length,
      pointZone: Int32Array.from(subset.map((i) => points.pointZone[i])),
    },
    weights: keptWeights,
    identity: Float64Array.from(field),
    identityRms: Math.sqrt(sum / kk) / width,
    identityPeak: peak / width,
    trackScale: scaleSum / frames.length,
    poses,
  };
}

/** The rig space restricted to some of its points (in order). */
export function subsetSpace(space: FacecapCase['space'], subset: number[]): FacecapCase['space'] {
  const k = space.pointCount, kk = subset.length;
  const states = space.statePositions.length / (3 * k);
  const statePositions = new Float64Array(3 * kk * states);
  for (let s = 0; s < states; s++)
    subset.forEach((i, c) => statePositions.set(space.statePositions.subarray(3 * (s * k + i), 3 * (s * k + i) + 3), 3 * (s * kk + c)));
  const neutral = Float64Array.from(subset.flatMap((i) => [space.neutral[3 * i], space.neutral[3 * i + 1], space.neutral[3 * i + 2]]));
  return { ...space, pointCount: kk, statePositions, neutral };
}

/** Zones of a point subset: zones left with fewer than 3 points join the largest zone. */
export function mergeSmallZones(points: RetargetPoints): RetargetPoints {
  const counts = new Map<number, number>();
  points.pointZone.forEach((z) => counts.set(z, (counts.get(z) ?? 0) + 1));
  const largest = [...counts.entries()].sort((a, b) => b[1] - a[1])[0][0];
  const kept = [...counts.keys()].filter((z) => counts.get(z)! >= 3).sort((a, b) => a - b);
  const index = new Map(kept.map((z, i) => [z, i]));
  return {
    ...points,
    zoneNames: kept.map((z) => points.zoneNames[z]),
    pointZone: Int32Array.from(points.pointZone, (z) => index.get(counts.get(z)! >= 3 ? z : largest)!),
  };
}

/**
 * The vertex of a rig's primitive that a slider's full move displaces most (rig units), as an artist would click
 * the upper lid's middle for a blink. Errors name the rig, primitive and slider.
 */
export function mostMovedVertex(rig: Rig, mesh: string, primitive: number, slider: string): VertexRef {
  const prim = rig.primitives.find((p) => rig.meshes[p.mesh].key === mesh && p.primitive === primitive);
  if (!prim) throw new Error(`${rig.name}: no primitive ${primitive} of mesh "${mesh}"`);
  const refs = Array.from({ length: prim.vertexCount }, (_, vertex) => ({ mesh, primitive, vertex }));
  const space = buildRigSpace(rig, refs);
  const j = space.sliderNames.indexOf(slider);
  if (j < 0) throw new Error(`${rig.name}: no slider "${slider}"`);
  const last = space.stateOffsets[j + 1] - 1, k = space.pointCount;
  let best = 0, moved = -1;
  for (let i = 0; i < k; i++) {
    const d = Math.hypot(...[0, 1, 2].map((a) => space.statePositions[3 * (last * k + i) + a] - space.neutral[3 * i + a]));
    if (d > moved) [best, moved] = [i, d];
  }
  return refs[best];
}

/**
 * facecap's take with more of facecap's vertices tracked (named `extra`): each posed by the recorded weights and
 * moved by the recorded head motion (each frame's similarity from the 97-point model to facecap-track-97.csv), as
 * a tracker with those points would have seen the actor.
 */
export function facecapTakeWith(api: GlissoirApi, facecap: FacecapCase, rig: Rig, extra: { name: string; vertex: VertexRef }[]): Performance {
  const { points, weights, performance } = facecap;
  const space = buildRigSpace(rig, [...points.vertices, ...extra.map((e) => e.vertex)]);
  const k0 = points.vertices.length, k = space.pointCount, n = space.sliderNames.length, p = points.frameCount;
  if (space.sliderNames.join() !== facecap.space.sliderNames.join()) throw new Error(`${rig.name}: not the rig of facecap's take`);
  const positions = new Float32Array(3 * k * p);
  const session = api.createSession();
  try {
    session.setRigSpace(space);
    for (let t = 0; t < p; t++) {
      const model = session.evaluate(Float64Array.from(weights.subarray(t * n, (t + 1) * n)));
      const track = Float64Array.from(points.positions.subarray(3 * k0 * t, 3 * k0 * (t + 1)));
      const pose = api.fitSimilarity(model.subarray(0, 3 * k0), track, true);
      if (!pose) throw new Error(`facecap take, frame ${t}: no head pose`);
      const r = pose.rotation;
      for (let i = 0; i < k; i++) {
        const x = [model[3 * i], model[3 * i + 1], model[3 * i + 2]];
        for (let a = 0; a < 3; a++) positions[3 * (t * k + i) + a] = pose.scale * (r[a] * x[0] + r[3 + a] * x[1] + r[6 + a] * x[2]) + pose.translation[a];
      }
    }
  } finally {
    session.dispose();
  }
  return { ...performance, source: `${performance.source} with ${extra.map((e) => e.name).join(', ')}`, pointNames: [...points.names, ...extra.map((e) => e.name)], positions };
}
