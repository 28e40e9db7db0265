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
  /** A symmetric expression: these sliders at 0.6. */
  expression: string[];
}

const CASES: RigCase[] = [
  { file: 'facecap.glb', map: 'mediapipe468-facecap.map.json', head: { mesh: '#2', primitive: 0 }, mmPerUnit: 100, corners: [1440, 1550], expression: ['mouthSmile_L', 'mouthSmile_R'] },
  {
    file: 'rocketbox_Female_Adult_01.glb', map: 'mediapipe468-rocketbox.map.json', head: { mesh: 'f001_hipoly_81_bones_opacity', primitive: 1 }, mmPerUnit: 1000,
    corners: [760, 1345], expression: ['mouthCornerUp_L', 'mouthCornerUp_R'],
  },
];

let mirror: Int32Array;
const loaded = new Map<string, { rig: Rig; rest: Float64Array; evaluator: RigEvaluator; plane: MirrorPlane; vertexOf: Int32Array }>();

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
    loaded.set(c.file, { rig, rest, evaluator, plane: fitMirrorPlane(rest), vertexOf });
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
