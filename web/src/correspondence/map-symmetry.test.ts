// The shipped MediaPipe maps (public/rigs/mediapipe468-*.map.json, made by scripts/make-demo-content.ts) bind
// mirrored points to mirrored vertices, lip points to their lip and contour, and a symmetric expression read
// through them is symmetric (issue 27 item 3). Old maps (auto-suggest's nearest vertex, before this check):
// facecap mean 2.23 / max 15.27 mm, Rocketbox 2.44 / 21.18 mm; they fail every test below but the pairing's.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadRig } from '../rig/load-rig';
import { RigEvaluator } from '../rig/rig-evaluator';
import { findSlider, restSliderValues, sliderMax, type Rig } from '../rig/rig-model';
import { readArrayBuffer } from '../node/read-array-buffer';
import { findRigEyeLids, MP_LEFT_EYE, MP_RIGHT_EYE, type MediaPipeEye, type RigEyeLids } from './eyelid-contours';
import { findRigLips, fitsLip, mediaPipeLip, MP_INNER_LOWER, MP_INNER_UPPER, MP_OUTER_LOWER, MP_OUTER_UPPER } from './lip-contours';
import { parseMap } from './map-io';
import { fitMirrorPlane, isInvolution, mapAsymmetry, mirrorPairing, type MirrorPlane, X_MIRROR } from './map-symmetry';
import { readCanonicalFace } from './mediapipe-canonical';

const ROOT = join(__dirname, '..', '..', '..');
const RIGS = join(ROOT, 'public', 'rigs');
const MP = join(ROOT, 'node_modules', '@mediapipe', 'face_mesh');

interface RigCase {
  file: string;
  map: string;
  head: { mesh: string; primitive: number };
  mmPerUnit: number;
  corners: [number, number];
  /** Eye-corner anchors (outer, inner), subject's left (+X) and right. */
  eyes: { L: [number, number]; R: [number, number] };
  /** A symmetric expression: these sliders at 0.6. */
  expression: string[];
}

const CASES: RigCase[] = [
  { file: 'facecap.glb', map: 'mediapipe468-facecap.map.json', head: { mesh: '#2', primitive: 0 }, mmPerUnit: 100, corners: [1440, 1550], eyes: { L: [1744, 1758], R: [1206, 1253] }, expression: ['mouthSmile_L', 'mouthSmile_R'] },
  {
    file: 'rocketbox_Female_Adult_01.glb', map: 'mediapipe468-rocketbox.map.json', head: { mesh: 'f001_hipoly_81_bones_opacity', primitive: 1 }, mmPerUnit: 1000,
    corners: [760, 1345], eyes: { L: [1703, 1713], R: [1288, 1298] }, expression: ['mouthCornerUp_L', 'mouthCornerUp_R'],
  },
];

let mirror: Int32Array;
const loaded = new Map<string, { rig: Rig; rest: Float64Array; evaluator: RigEvaluator; plane: MirrorPlane; vertexOf: Int32Array; blink: { L: Float64Array; R: Float64Array }; lids: { L: RigEyeLids; R: RigEyeLids } }>();

beforeAll(async () => {
  const canonical = readCanonicalFace(readFileSync(join(MP, 'face_mesh_solution_packed_assets_loader.js'), 'utf8'), new Uint8Array(readFileSync(join(MP, 'face_mesh_solution_packed_assets.data'))));
  mirror = mirrorPairing(canonical, X_MIRROR, 1e-4);
  for (const c of CASES) {
    const sidecar = c.file.startsWith('rocketbox') ? { name: 'rocketbox_Female_Adult_01.rig.json', text: readFileSync(join(RIGS, 'rocketbox_Female_Adult_01.rig.json'), 'utf8') } : undefined;
    const { rig } = await loadRig(readArrayBuffer(join(RIGS, c.file)), c.file, sidecar);
    const head = rig.primitives.find((p) => rig.meshes[p.mesh].key === c.head.mesh && p.primitive === c.head.primitive)!;
    const evaluator = new RigEvaluator(rig, Array.from({ length: head.vertexCount }, (_, v) => ({ ...c.head, vertex: v })));
    const rest = evaluator.positions(restSliderValues(rig));
    const map = parseMap(readFileSync(join(RIGS, c.map), 'utf8'), c.map);
    const vertexOf = new Int32Array(468).fill(-1);
    for (const p of map.points) {
      expect(p.vertex, `${c.map}: ${p.name}`).not.toBeNull();
      expect({ mesh: p.vertex!.mesh, primitive: p.vertex!.primitive }).toEqual(c.head);
      vertexOf[Number(p.name.slice(1))] = p.vertex!.vertex;
    }
    const triangles = head.object.geometry.index!.array;
    const blinkOf = (side: 'L' | 'R') => {
      const values = restSliderValues(rig);
      const s = findSlider(rig, `eyeBlink_${side}`);
      values[s] = sliderMax(rig.sliders[s]);
      return evaluator.positions(values);
    };
    const blink = { L: blinkOf('L'), R: blinkOf('R') };
    const lids = { L: findRigEyeLids({ rest, blink: blink.L, triangles, corners: c.eyes.L, mmPerUnit: c.mmPerUnit }), R: findRigEyeLids({ rest, blink: blink.R, triangles, corners: c.eyes.R, mmPerUnit: c.mmPerUnit }) };
    loaded.set(c.file, { rig, rest, evaluator, plane: fitMirrorPlane(rest), vertexOf, blink, lids });
  }
}, 60_000);

function boundPositions(positions: ArrayLike<number>, vertexOf: Int32Array): Float64Array {
  const out = new Float64Array(468 * 3);
  vertexOf.forEach((v, l) => {
    for (let a = 0; a < 3; a++) out[3 * l + a] = positions[3 * v + a];
  });
  return out;
}

describe("MediaPipe 468's mirror pairing", () => {
  it('is an involution from the canonical face, 28 midline points, and pairs the named landmarks', () => {
    expect(isInvolution(mirror)).toBe(true);
    expect(mirror.filter((j, i) => j === i)).toHaveLength(28);
    for (const [a, b] of [[33, 263], [133, 362], [61, 291], [78, 308], [1, 1], [0, 0], [17, 17], [13, 13], [14, 14]]) expect(mirror[a]).toBe(b);
    // The lip rings map onto themselves: outer lower ↔ outer lower, inner upper ↔ inner upper…
    for (const ring of [MP_OUTER_LOWER, MP_OUTER_UPPER, MP_INNER_LOWER, MP_INNER_UPPER]) expect([...ring].map((i) => mirror[i]).sort((x, y) => x - y)).toEqual([...ring].sort((x, y) => x - y));
  });

  it('has the eye contours of the canonical face: upper lid above lower, corners at the ends, left the mirror of right', () => {
    const canonical = readCanonicalFace(readFileSync(join(MP, 'face_mesh_solution_packed_assets_loader.js'), 'utf8'), new Uint8Array(readFileSync(join(MP, 'face_mesh_solution_packed_assets.data'))));
    for (const [key, list] of Object.entries(MP_RIGHT_EYE) as [keyof MediaPipeEye, number[]][]) expect(list.map((i) => mirror[i]), key).toEqual(MP_LEFT_EYE[key]);
    for (const eye of [MP_RIGHT_EYE, MP_LEFT_EYE]) {
      const [outer, inner] = eye.corners;
      const x = (i: number) => canonical[3 * i];
      const y = (i: number) => canonical[3 * i + 1];
      // Outer corner farther from the midline; every lid and ring point between the corners, in order outer → inner.
      expect(Math.abs(x(outer))).toBeGreaterThan(Math.abs(x(inner)));
      for (const lid of [eye.upper, eye.lower]) {
        const xs = [outer, ...lid, inner].map((i) => Math.abs(x(i)));
        for (let k = 1; k < xs.length; k++) expect(xs[k]).toBeLessThan(xs[k - 1]);
      }
      const cornerY = (y(outer) + y(inner)) / 2;
      eye.upper.forEach((u, k) => {
        expect(y(u)).toBeGreaterThan(cornerY);
        expect(y(u)).toBeGreaterThan(y(eye.lower[k]));
      });
      for (const l of eye.lower) expect(y(l)).toBeLessThan(cornerY);
      // The ring just outside: above the upper lid, below the lower lid, at the nearest column.
      const nearest = (i: number, lid: number[]) => lid.reduce((b, k) => (Math.abs(x(k) - x(i)) < Math.abs(x(b) - x(i)) ? k : b), lid[0]);
      for (const a of eye.aboveRing) if (Math.abs(x(a)) < Math.abs(x(outer)) && Math.abs(x(a)) > Math.abs(x(inner))) expect(y(a)).toBeGreaterThan(y(nearest(a, eye.upper)));
      for (const b of eye.belowRing) if (Math.abs(x(b)) < Math.abs(x(outer)) && Math.abs(x(b)) > Math.abs(x(inner))) expect(y(b)).toBeLessThan(y(nearest(b, eye.lower)));
    }
  });

  it("puts the inner lip ring inside the outer one on the real tracked face (the fixture's canonical-space meshes)", () => {
    const fixture = JSON.parse(readFileSync(join(ROOT, 'web', 'src', 'tracking', 'fixtures', 'single_face.mediapipe.json'), 'utf8')) as { frames: { faceGeometry: { mesh: number[] }[] }[] };
    const frames = fixture.frames.filter((f) => f.faceGeometry.length > 0);
    const mean = new Float64Array(468 * 3);
    for (const f of frames) f.faceGeometry[0].mesh.forEach((x, k) => (mean[k] += x / frames.length));
    const lipLine = (mean[3 * 78 + 1] + mean[3 * 308 + 1]) / 2;
    // Upper ring above the lip line, outer above inner at the same column; lower ring likewise below.
    for (const [outer, inner, sign] of [[MP_OUTER_UPPER, MP_INNER_UPPER, 1], [MP_OUTER_LOWER, MP_INNER_LOWER, -1]] as const) {
      for (const i of inner) {
        const o = outer.reduce((best, k) => (Math.abs(mean[3 * k] - mean[3 * i]) < Math.abs(mean[3 * best] - mean[3 * i]) ? k : best), outer[0]);
        expect(sign * (mean[3 * i + 1] - lipLine)).toBeGreaterThan(-0.05);
        expect(sign * (mean[3 * o + 1] - mean[3 * i + 1])).toBeGreaterThan(0);
      }
    }
  });
});

describe.each(CASES)('$map', (c) => {
  it('binds every mirror pair to mirrored vertices (asymmetry in mm, printed)', () => {
    const { rest, plane, vertexOf } = loaded.get(c.file)!;
    const asymmetry = mapAsymmetry(boundPositions(rest, vertexOf), mirror, plane, c.mmPerUnit);
    const worst = asymmetry.worst.slice(0, 4).map((w) => `P${w.point}/P${w.mirror} ${w.distance.toFixed(2)}`).join(', ');
    console.log(`${c.map}: asymmetry over ${asymmetry.pairs} pairs mean ${asymmetry.mean.toFixed(3)} mm, max ${asymmetry.max.toFixed(3)} mm (worst ${worst}); plane normal ${plane.normal.map((x) => x.toFixed(4)).join(', ')}`);
    expect(asymmetry.pairs).toBe(248);
    expect(asymmetry.mean).toBeLessThan(0.2);
    expect(asymmetry.max).toBeLessThan(1.0);
  });

  it('binds each lip point on its lip (upper, lower) and contour (outer, inner)', () => {
    const { rig, rest, evaluator, vertexOf } = loaded.get(c.file)!;
    const open = restSliderValues(rig);
    const jaw = findSlider(rig, 'jawOpen');
    open[jaw] = sliderMax(rig.sliders[jaw]);
    const lips = findRigLips({ rest, jawOpen: evaluator.positions(open), corners: c.corners, mmPerUnit: c.mmPerUnit });
    const wrong: string[] = [];
    for (let l = 0; l < 468; l++) {
      const want = mediaPipeLip(l);
      if (!want || (want.lip === 'corner' && want.contour === 'outer')) continue; // 61, 291: the hand-bound anchors
      if (!fitsLip(lips, vertexOf[l], want)) wrong.push(`P${l} (${want.lip} ${want.contour}) on ${lips.lip[vertexOf[l]] || 'no lip'}, gap ${lips.gapMm[vertexOf[l]].toFixed(1)} mm`);
    }
    expect(wrong).toEqual([]);
  });

  it(`reads a symmetric expression back symmetric through the pairing (${c.expression.join(' + ')} at 0.6)`, () => {
    const { rig, rest, evaluator, plane, vertexOf } = loaded.get(c.file)!;
    const values = restSliderValues(rig);
    for (const name of c.expression) values[findSlider(rig, name)] = 0.6;
    const posed = boundPositions(evaluator.positions(values), vertexOf);
    const still = boundPositions(rest, vertexOf);
    // Each point's displacement against the mirror image of its mirror's displacement.
    const n = plane.normal;
    let worst = 0;
    let biggest = 0;
    for (let i = 0; i < 468; i++) {
      const j = mirror[i];
      const d = [0, 1, 2].map((a) => posed[3 * i + a] - still[3 * i + a]);
      const e = [0, 1, 2].map((a) => posed[3 * j + a] - still[3 * j + a]);
      const dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
      const r = [0, 1, 2].map((a) => d[a] - 2 * dn * n[a]);
      worst = Math.max(worst, Math.hypot(r[0] - e[0], r[1] - e[1], r[2] - e[2]) * c.mmPerUnit);
      biggest = Math.max(biggest, Math.hypot(d[0], d[1], d[2]) * c.mmPerUnit);
    }
    console.log(`${c.map}: ${c.expression.join(' + ')} at 0.6 moves the bound points up to ${biggest.toFixed(2)} mm; left against mirrored right differs by up to ${worst.toFixed(3)} mm`);
    expect(biggest).toBeGreaterThan(2);
    expect(worst).toBeLessThan(0.05 * biggest);
  });
});

// A blink seen through the map (issue 27 item 3, the lids): old maps (HEAD before the eyelid rule) bound Rocketbox's
// lid points to its eye shell (a dome no slider moves: a full eyeBlink_L moved no bound point by over 0.5 mm) and
// facecap's outer upper-lid points to the lower lid; both fail below.
describe.each(CASES)('$map: the eyelids', (c) => {
  it('binds the lid points to the lid margin, the ring around them off the margin and off the eye', () => {
    const { lids, vertexOf } = loaded.get(c.file)!;
    const wrong: string[] = [];
    for (const [eye, side] of [[MP_LEFT_EYE, 'L'], [MP_RIGHT_EYE, 'R']] as const) {
      const rig = lids[side];
      for (const p of eye.upper) if (!rig.upper.includes(vertexOf[p])) wrong.push(`P${p} (${side} upper lid) on ${vertexOf[p]}`);
      for (const p of eye.lower) if (!rig.lower.includes(vertexOf[p])) wrong.push(`P${p} (${side} lower lid) on ${vertexOf[p]}`);
      for (const p of [...eye.aboveRing, ...eye.belowRing]) {
        const v = vertexOf[p];
        if (lids.L.margin.has(v) || lids.R.margin.has(v) || lids.L.inside.has(v) || lids.R.inside.has(v)) wrong.push(`P${p} (${side} ring) on the margin or the eye: ${v}`);
      }
      // In order along the lid, outer corner to inner.
      for (const [points, margin] of [[eye.upper, rig.upper], [eye.lower, rig.lower]] as const) {
        const at = points.map((p) => margin.indexOf(vertexOf[p]));
        for (let k = 1; k < at.length; k++) if (at[k] < at[k - 1]) wrong.push(`P${points[k]} before P${points[k - 1]} along the ${side} lid`);
      }
    }
    expect(wrong).toEqual([]);
  });

  it.each(['L', 'R'] as const)('sees eyeBlink_%s: its upper lid down, its lower lid little, the other eye not at all (printed)', (side) => {
    const { rest, blink, lids, vertexOf } = loaded.get(c.file)!;
    const [eye, other] = side === 'L' ? [MP_LEFT_EYE, MP_RIGHT_EYE] : [MP_RIGHT_EYE, MP_LEFT_EYE];
    const height = lids[side].heightMm;
    const down = (p: number) => (rest[3 * vertexOf[p] + 1] - blink[side][3 * vertexOf[p] + 1]) * c.mmPerUnit;
    const moved = (p: number) => Math.hypot(...[0, 1, 2].map((a) => blink[side][3 * vertexOf[p] + a] - rest[3 * vertexOf[p] + a])) * c.mmPerUnit;
    const upper = eye.upper.map(down);
    const lower = eye.lower.map(down);
    const mean = upper.reduce((s, d) => s + d, 0) / upper.length;
    const otherEye = Math.max(...[...other.corners, ...other.upper, ...other.lower, ...other.aboveRing, ...other.belowRing].map(moved));
    console.log(
      `${c.map}: eyeBlink_${side} (opening ${height.toFixed(2)} mm high) moves the upper-lid points down ${upper.map((d) => d.toFixed(2)).join(' ')} mm ` +
        `(mean ${mean.toFixed(2)} = ${(mean / height).toFixed(2)} of the height, least ${(Math.min(...upper) / height).toFixed(2)}), the lower-lid points ${lower.map((d) => d.toFixed(2)).join(' ')} mm, the other eye's up to ${otherEye.toFixed(4)} mm`,
    );
    for (const d of upper) expect(d).toBeGreaterThan(0.15 * height);
    expect(mean).toBeGreaterThan(0.4 * height);
    for (const d of lower) expect(Math.abs(d)).toBeLessThan(0.2 * height);
    expect(otherEye).toBeLessThan(0.01);
  });
});
