// Generates the demo performances' correspondence maps and the 97-point facecap track in public/rigs/,
// reproducibly (same inputs, same bytes). Run: npx tsx scripts/make-demo-content.ts   (docs/demo-content.md)
//
// 1. openface68-facecap.map.json, openface68-rocketbox.map.json: the OpenFace 68 layout bound to each rig by
//    auto-suggest (web/src/correspondence/auto-suggest.ts) from seven hand-identified anchors (ANCHORS below).
// 2. facecap-track-97.csv: 97 well-spread, front-visible facecap head vertices, posed frame by frame by the recorded
//    morph weights (facecap_weights.csv) and head motion (facecap_pose.csv, on grp_transform) with the rig
//    evaluator (web/src/rig/rig-evaluator.ts), written as a generic wide CSV in metres (facecap's world unit is the
//    decimetre).
// 3. facecap97-facecap.map.json (each point bound to the vertex it was sampled from) and facecap97-rocketbox.map.json
//    (auto-suggest from the same seven anchors).
// 4. mediapipe468-facecap.map.json, mediapipe468-rocketbox.map.json: MediaPipe Face Mesh's 468 points (what the
//    in-browser tracker gives) bound symmetrically from the same seven anchors, on a real tracked face (the
//    fixture web/src/tracking/fixtures/single_face.mediapipe.json, tracked from ../shared/data/video/single_face.mp4):
//    the face's median neutral mirror-symmetrised through MediaPipe's mirror pairing (its canonical face,
//    web/src/correspondence/mediapipe-canonical.ts), aligned on the anchors, and each mirror pair bound together to
//    a rig vertex and that vertex's mirror (web/src/correspondence/map-symmetry.ts), lip points to their lip and
//    contour (web/src/correspondence/lip-contours.ts), eyelid points to the lid margin in order along the lid and
//    every other point off the margin and the eye opening (web/src/correspondence/eyelid-contours.ts).
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { suggestBindings, type FitSimilarity } from '../web/src/correspondence/auto-suggest';
import { MEDIAPIPE_468, OPENFACE_68 } from '../web/src/correspondence/layouts';
import { bindMany, bindPoint, createMap, type EditableMap } from '../web/src/correspondence/map-editor';
import { serializeMap } from '../web/src/correspondence/map-io';
import { findRigLips, fitsLip, mediaPipeLip } from '../web/src/correspondence/lip-contours';
import { arcFractions, bindInOrder, findRigEyeLids, MP_LEFT_EYE, type RigEyeLids } from '../web/src/correspondence/eyelid-contours';
import { fitMirrorPlane, mapAsymmetry, mirrorPairing, nearestMirrors, nearestPoint, planeFromPairing, reflect, symmetrise, X_MIRROR } from '../web/src/correspondence/map-symmetry';
import { readCanonicalFace } from '../web/src/correspondence/mediapipe-canonical';
import { applySimilarity } from '../web/src/correspondence/auto-suggest';
import { loadRig as loadRigModel } from '../web/src/rig/load-rig';
import { findSlider, restSliderValues, sliderMax } from '../web/src/rig/rig-model';
import { medianNeutral } from '../web/src/correspondence/neutral';
import type { VertexRef } from '../web/src/domain/correspondence';
import type { Performance } from '../web/src/domain/performance';
import { importPerformance } from '../web/src/performance/import-performance';
import { buildRig } from '../web/src/rig/build-rig';
import { loadGltf } from '../web/src/rig/load-gltf';
import { RigEvaluator } from '../web/src/rig/rig-evaluator';
import { resolveOverrides } from '../web/src/rig/rig-pose';
import { loadGlissoirNode } from '../web/src/solver/wasm-node';
import { RigVertices } from '../web/src/viewer/rig-vertices';
import { readArrayBuffer } from '../web/src/node/read-array-buffer';

const ROOT = join(import.meta.dirname, '..');
const OUT = join(ROOT, 'public', 'rigs');
const SHARED = join(ROOT, '..', 'shared', 'data');

const FACECAP = 'facecap.glb';
const ROCKETBOX = 'rocketbox_Female_Adult_01.glb';
const FACECAP_HEAD = { mesh: '#2', primitive: 0 };
const ROCKETBOX_HEAD = { mesh: 'f001_hipoly_81_bones_opacity', primitive: 1 };

type AnchorName = 'eyeROuter' | 'eyeRInner' | 'eyeLInner' | 'eyeLOuter' | 'noseTip' | 'mouthR' | 'mouthL';

// Anchors, sides being the subject's (R on -X). Found by tools, checked by eye on screenshots:
// - eye corners: the extreme-x vertices of the head mesh's eye-opening boundary loops;
// - nose tip: the most forward head vertex near the midline;
// - mouth corners: facecap, the front-visible vertex nearest to each extreme-x vertex of the lip-opening boundary
//   loop (the loop's own corners, 1427 and 1538, lie inside the mouth); Rocketbox (lips closed, no loop), the
//   outermost lip-line vertices weighted most to Bip01_L/RMouthCorner.
const ANCHORS: Record<string, { head: { mesh: string; primitive: number }; vertices: Record<AnchorName, number> }> = {
  [FACECAP]: {
    head: FACECAP_HEAD,
    vertices: { eyeROuter: 1206, eyeRInner: 1253, eyeLInner: 1758, eyeLOuter: 1744, noseTip: 1331, mouthR: 1440, mouthL: 1550 },
  },
  [ROCKETBOX]: {
    head: ROCKETBOX_HEAD,
    vertices: { eyeROuter: 1288, eyeRInner: 1298, eyeLInner: 1713, eyeLOuter: 1703, noseTip: 816, mouthR: 760, mouthL: 1345 },
  },
};

const OPENFACE_ANCHORS: Record<AnchorName, number> = { eyeROuter: 36, eyeRInner: 39, eyeLInner: 42, eyeLOuter: 45, noseTip: 30, mouthR: 48, mouthL: 54 };
const MEDIAPIPE_ANCHORS: Record<AnchorName, string> = { eyeROuter: 'P33', eyeRInner: 'P133', eyeLInner: 'P362', eyeLOuter: 'P263', noseTip: 'P1', mouthR: 'P61', mouthL: 'P291' };
const MEDIAPIPE_FIXTURE = join(ROOT, 'web', 'src', 'tracking', 'fixtures', 'single_face.mediapipe.json');
const MEDIAPIPE_PACKAGE = join(ROOT, 'node_modules', '@mediapipe', 'face_mesh');
/** Millimetres per rig unit: facecap's world unit is the decimetre, Rocketbox's the metre. */
const MM_PER_UNIT: Record<string, number> = { [FACECAP]: 100, [ROCKETBOX]: 1000 };
/** A rig vertex whose nearest mirror is farther than this is never bound by the symmetric map (mm). */
const MIRROR_TOLERANCE_MM = 1;
/** The zones' weights in a MediaPipe map, per rig (1 where absent): the contours Face Mesh's attention model refines
 *  (the lids, the lips) against the 315 points of the rest of its mesh, which on facecap hold its blinks and smiles
 *  back. facecap's blink carries the skin its ring points bind to (P27–P30, P222–P224: 53–88% of the lid margin's
 *  drop) where Face Mesh's ring stays (6–14% of its lid's), so the ring pulls every blink open; its smile is split
 *  with mouthStretch, mouthUpperUp and mouthPress, which the cheeks' points prefer, though the lips alone read it
 *  0.87 / 0.92. Weighing the lids and the lips 3× holds the Pexels take's shut right eye and her smile, the known truth
 *  0.168 → 0.165 (docs/tracking.md "The eyes"). Rocketbox: 1 (its blink carries none of its ring's skin; weighted,
 *  its open left blink reaches 0.163 and its mouth corners rise only with their antagonists). */
const MEDIAPIPE_ZONE_WEIGHTS: Record<string, Record<string, number>> = { [FACECAP]: { eyeL: 3, eyeR: 3, outerLips: 3, innerLips: 3 } };

async function loadRig(file: string): Promise<GLTF> {
  const path = existsSync(join(OUT, file)) ? join(OUT, file) : join(SHARED, file);
  const { gltf } = await loadGltf(readArrayBuffer(path), file);
  gltf.scene.updateMatrixWorld(true);
  return gltf;
}

function write(name: string, text: string): void {
  writeFileSync(join(OUT, name), text);
  console.log(`wrote public/rigs/${name} (${text.length} bytes)`);
}

/** Binds the anchors, auto-suggests the rest, reports the fit. */
async function autoMap(
  performance: Performance,
  rigFile: string,
  gltf: GLTF,
  anchorPoints: Record<AnchorName, string>,
  fit: FitSimilarity,
): Promise<EditableMap> {
  const { head, vertices } = ANCHORS[rigFile];
  const rig = new RigVertices(gltf);
  let map = createMap(performance, rigFile, medianNeutral(performance));
  for (const anchor of Object.keys(vertices) as AnchorName[]) {
    map = bindPoint(map, anchorPoints[anchor], { ...head, vertex: vertices[anchor] });
  }
  const positionOf = (ref: VertexRef) => rig.worldPosition(ref)?.toArray() ?? null;
  const suggestion = await suggestBindings(map, medianNeutral(performance), rig.candidates([head]), positionOf, fit);
  const distances = suggestion.bindings.map((b) => b.distance).sort((a, b) => a - b);
  console.log(
    `${performance.source} -> ${rigFile}: anchors RMS ${suggestion.anchorRms.toFixed(4)}, scale ${suggestion.fit.scale.toFixed(3)}, ` +
      `${suggestion.bindings.length} suggested, distance median ${distances[distances.length >> 1].toFixed(4)} max ${distances[distances.length - 1].toFixed(4)} (rig units)`,
  );
  return bindMany(map, suggestion.bindings);
}

/** MediaPipe 468's mirror pairing, from its canonical face (exactly symmetric about x = 0). */
function mediaPipeMirror(): Int32Array {
  const canonical = readCanonicalFace(
    readFileSync(join(MEDIAPIPE_PACKAGE, 'face_mesh_solution_packed_assets_loader.js'), 'utf8'),
    new Uint8Array(readFileSync(join(MEDIAPIPE_PACKAGE, 'face_mesh_solution_packed_assets.data'))),
  );
  return mirrorPairing(canonical, X_MIRROR, 1e-4);
}

/**
 * The MediaPipe map, symmetric by construction: the anchors bound by hand (mirror pairs on both rigs: 0.00 mm), the
 * tracked neutral symmetrised and aligned on them (similarity, the WASM fit), then each mirror pair (i, m(i)) bound
 * to the vertex v and its mirror v' minimising |a_i − x_v|² + |a_m(i) − x_v'|² (a: aligned points, x: the rig's rest
 * positions as the solver poses them), over the head vertices whose mirror is within MIRROR_TOLERANCE_MM (midline
 * points: the vertices that are their own mirror), lip points only on their lip and contour.
 */
async function symmetricMediaPipeMap(performance: Performance, rigFile: string, fit: FitSimilarity): Promise<EditableMap> {
  const { head, vertices } = ANCHORS[rigFile];
  const mm = MM_PER_UNIT[rigFile];
  const sidecarPath = join(OUT, rigFile.replace(/\.glb$/, '.rig.json'));
  const sidecar = existsSync(sidecarPath) ? { name: rigFile.replace(/\.glb$/, '.rig.json'), text: readFileSync(sidecarPath, 'utf8') } : undefined;
  const { rig } = await loadRigModel(readArrayBuffer(existsSync(join(OUT, rigFile)) ? join(OUT, rigFile) : join(SHARED, rigFile)), rigFile, sidecar);
  const headPrimitive = rig.primitives.find((p) => rig.meshes[p.mesh].key === head.mesh && p.primitive === head.primitive)!;
  const refs = Array.from({ length: headPrimitive.vertexCount }, (_, v) => ({ ...head, vertex: v }));
  const evaluator = new RigEvaluator(rig, refs);
  const rest = evaluator.positions(restSliderValues(rig));
  const open = restSliderValues(rig);
  const jaw = findSlider(rig, 'jawOpen');
  open[jaw] = sliderMax(rig.sliders[jaw]);
  const lips = findRigLips({ rest, jawOpen: evaluator.positions(open), corners: [vertices.mouthR, vertices.mouthL], mmPerUnit: mm });
  const plane = fitMirrorPlane(rest);
  const rigMirror = nearestMirrors(rest, plane);
  const triangles = headPrimitive.object.geometry.index?.array ?? Uint32Array.from({ length: headPrimitive.vertexCount }, (_, v) => v);
  const eyeLids = (side: 'L' | 'R', corners: [number, number]): RigEyeLids => {
    const blink = restSliderValues(rig);
    const s = findSlider(rig, `eyeBlink_${side}`);
    blink[s] = sliderMax(rig.sliders[s]);
    return findRigEyeLids({ rest, blink: evaluator.positions(blink), triangles, corners, mmPerUnit: mm });
  };
  const leftLids = eyeLids('L', [vertices.eyeLOuter, vertices.eyeLInner]);
  const rightLids = eyeLids('R', [vertices.eyeROuter, vertices.eyeRInner]);
  const offEyes = (v: number) => !leftLids.margin.has(v) && !leftLids.inside.has(v) && !rightLids.margin.has(v) && !rightLids.inside.has(v);
  const usable = (v: number) => rigMirror.index[rigMirror.index[v]] === v && rigMirror.residual[v] * mm <= MIRROR_TOLERANCE_MM;

  const mirror = mediaPipeMirror();
  const neutral = medianNeutral(performance);
  const index = performance.pointNames.map((n) => Number(/^P(\d+)$/.exec(n)![1]));
  const byLayout = new Float64Array(468 * 3);
  index.forEach((l, k) => byLayout.set(neutral.subarray(3 * k, 3 * k + 3), 3 * l));
  const actorPlane = planeFromPairing(byLayout, mirror);
  const face = symmetrise(byLayout, mirror, actorPlane);

  let map = createMap(performance, rigFile, neutral);
  const weights = MEDIAPIPE_ZONE_WEIGHTS[rigFile] ?? {};
  map = { ...map, zones: map.zones.map((z) => (weights[z.id] !== undefined ? { ...z, weight: weights[z.id] } : z)) };
  const anchorLayout = Object.fromEntries((Object.keys(vertices) as AnchorName[]).map((a) => [Number(MEDIAPIPE_ANCHORS[a].slice(1)), vertices[a]]));
  for (const anchor of Object.keys(vertices) as AnchorName[]) map = bindPoint(map, MEDIAPIPE_ANCHORS[anchor], { ...head, vertex: vertices[anchor] });
  const anchorIds = Object.keys(anchorLayout).map(Number);
  const src = new Float64Array(anchorIds.flatMap((l) => [face[3 * l], face[3 * l + 1], face[3 * l + 2]]));
  const dst = new Float64Array(anchorIds.flatMap((l) => [0, 1, 2].map((a) => rest[3 * anchorLayout[l] + a])));
  const similarity = await fit(src, dst);
  if (!similarity) throw new Error(`${rigFile}: the anchors define no alignment`);
  const aligned = new Float64Array(468 * 3);
  for (let l = 0; l < 468; l++) aligned.set(applySimilarity(similarity, face[3 * l], face[3 * l + 1], face[3 * l + 2]), 3 * l);

  const vertexOf = new Int32Array(468).fill(-1);
  for (const l of anchorIds) vertexOf[l] = anchorLayout[l];
  const squared = (l: number, v: number) => (aligned[3 * l] - rest[3 * v]) ** 2 + (aligned[3 * l + 1] - rest[3 * v + 1]) ** 2 + (aligned[3 * l + 2] - rest[3 * v + 2]) ** 2;
  const distances: number[] = [];
  // The lids: each left-eye lid point (and its right-eye mirror) on the left (right) lid margin, in order from the
  // outer corner to the inner one, matched by their places along the lid (arcFractions: landmarks between the two
  // MediaPipe corners on the aligned face, margin vertices between the rig's two corners); the right-eye vertex is
  // the right margin's vertex nearest to the left one's mirror image (the margins are not mutual nearest mirrors
  // everywhere: Rocketbox's lower lid, 0.74 mm at most).
  const q = [0, 0, 0];
  const lidBindings: string[] = [];
  const [outerCorner, innerCorner] = MP_LEFT_EYE.corners;
  for (const [points, left, right] of [[MP_LEFT_EYE.upper, leftLids.upper, rightLids.upper], [MP_LEFT_EYE.lower, leftLids.lower, rightLids.lower]] as const) {
    const partner = left.map((v) => {
      reflect(plane, rest, v, q);
      return nearestPoint(rest, q, right).index;
    });
    const along = arcFractions(aligned, [outerCorner, ...points, innerCorner]).slice(1, -1);
    const margin = arcFractions(rest, [leftLids.corners[0], ...left, leftLids.corners[1]]).slice(1, -1);
    bindInOrder(points.length, left.length, (k, j) => (along[k] - margin[j]) ** 2).forEach((j, k) => {
      vertexOf[points[k]] = left[j];
      vertexOf[mirror[points[k]]] = partner[j];
      distances.push(Math.sqrt(squared(points[k], left[j])), Math.sqrt(squared(mirror[points[k]], partner[j])));
      lidBindings.push(`P${points[k]}→${left[j]}`);
    });
  }
  console.log(`${rigFile}: lid margin ${leftLids.upper.length} upper + ${leftLids.lower.length} lower vertices (opening ${leftLids.heightMm.toFixed(1)} mm high); ${lidBindings.join(' ')}`);
  for (let i = 0; i < 468; i++) {
    const j = mirror[i];
    if (j < i || vertexOf[i] >= 0) continue;
    const lip = mediaPipeLip(i);
    // A midline point goes to a vertex within half the tolerance of the plane (its own mirror then); where the rig
    // has none on that contour (facecap's upper lip rim: a pair straddles the midline), within twice the tolerance.
    const offPlane = (v: number) => 2 * Math.abs(plane.normal[0] * rest[3 * v] + plane.normal[1] * rest[3 * v + 1] + plane.normal[2] * rest[3 * v + 2] - plane.offset) * mm;
    let best = -1;
    for (const reach of i === j ? [MIRROR_TOLERANCE_MM, 4 * MIRROR_TOLERANCE_MM] : [MIRROR_TOLERANCE_MM]) {
      let bestCost = Infinity;
      for (let v = 0; v < headPrimitive.vertexCount; v++) {
        const w = i === j ? v : rigMirror.index[v];
        if (i === j ? offPlane(v) > reach : !usable(v) || w === v) continue;
        if (lip && (!fitsLip(lips, v, lip) || !fitsLip(lips, w, mediaPipeLip(j)!))) continue;
        if (!offEyes(v) || !offEyes(w)) continue;
        const cost = squared(i, v) + squared(j, w);
        if (cost < bestCost) {
          bestCost = cost;
          best = v;
        }
      }
      if (best >= 0) break;
    }
    if (best < 0) throw new Error(`${rigFile}: no symmetric vertex for P${i}`);
    vertexOf[i] = best;
    vertexOf[j] = i === j ? best : rigMirror.index[best];
    distances.push(Math.sqrt(squared(i, best)), Math.sqrt(squared(j, vertexOf[j])));
  }
  const bound = new Float64Array(468 * 3);
  for (let l = 0; l < 468; l++) bound.set(rest.subarray(3 * vertexOf[l], 3 * vertexOf[l] + 3), 3 * l);
  const asymmetry = mapAsymmetry(bound, mirror, plane, mm);
  distances.sort((a, b) => a - b);
  console.log(
    `${performance.source} -> ${rigFile} (symmetric): ${distances.length} bound, distance median ${(distances[distances.length >> 1] * mm).toFixed(1)} mm ` +
      `max ${(distances[distances.length - 1] * mm).toFixed(1)} mm; asymmetry mean ${asymmetry.mean.toFixed(3)} max ${asymmetry.max.toFixed(3)} mm`,
  );
  return bindMany(map, index.map((l, k) => ({ name: performance.pointNames[k], vertex: { ...head, vertex: vertexOf[l] } })).filter((b) => !anchorIds.includes(Number(b.name.slice(1)))));
}

// ---- the 97-point track ----

interface Sample {
  name: string;
  vertex: number;
}

/** Head vertices seen from the front (+Z): a ray from in front of the face hits them first (eyes occlude). */
function frontVisible(gltf: GLTF, head: THREE.Mesh): boolean[] {
  const raycaster = new THREE.Raycaster();
  const meshes: THREE.Mesh[] = [];
  gltf.scene.traverse((o) => {
    if ((o as THREE.Mesh).isMesh) meshes.push(o as THREE.Mesh);
  });
  const count = head.geometry.getAttribute('position').count;
  const p = new THREE.Vector3();
  return Array.from({ length: count }, (_, v) => {
    head.getVertexPosition(v, p).applyMatrix4(head.matrixWorld);
    raycaster.set(new THREE.Vector3(p.x, p.y, 10), new THREE.Vector3(0, 0, -1));
    const hit = raycaster.intersectObjects(meshes, false)[0];
    return !!hit && hit.object === head && hit.point.distanceTo(p) < 0.03;
  });
}

/** The zone of a facecap head point (world units, Y up, subject's left on +X), from the anchors' geometry. */
function facecapZone(x: number, y: number): string {
  const eyeY = 0.25;
  const side = x < 0 ? 'R' : 'L';
  if (Math.hypot(Math.abs(x) - 0.33, y - eyeY) < 0.16) return `eye${side}`;
  if (y > eyeY + 0.1 && y < eyeY + 0.42 && Math.abs(x) > 0.08 && Math.abs(x) < 0.62) return `brow${side}`;
  if (y >= eyeY + 0.42) return 'forehead';
  if (Math.abs(x) < 0.3 && y > -0.62 && y < -0.28) return 'outerLips';
  if (Math.abs(x) < 0.2 && y >= -0.28 && y < eyeY) return 'nose';
  if (y <= -0.62 || (Math.abs(x) > 0.6 && y < -0.2)) return 'jaw';
  return 'cheeks';
}

function sampleTrackVertices(gltf: GLTF, head: THREE.Mesh): Sample[] {
  const positions = head.geometry.getAttribute('position');
  const world = Array.from({ length: positions.count }, (_, v) => head.getVertexPosition(v, new THREE.Vector3()).applyMatrix4(head.matrixWorld));
  const visible = frontVisible(gltf, head);
  const a = ANCHORS[FACECAP].vertices;
  // Seeds: the seven anchors; then farthest-point sampling, in the front view, over the visible face.
  const seeds: number[] = [a.eyeROuter, a.eyeRInner, a.eyeLInner, a.eyeLOuter, a.noseTip, a.mouthR, a.mouthL];
  const face = world.map((p, v) => visible[v] && Math.abs(p.x) < 0.78 && p.y > -1.0 && p.y < 1.1);
  const chosen = [...seeds];
  const distance = new Float64Array(world.length).fill(Infinity);
  const update = (s: number) => {
    for (let v = 0; v < world.length; v++) {
      const d = Math.hypot(world[v].x - world[s].x, world[v].y - world[s].y);
      if (d < distance[v]) distance[v] = d;
    }
  };
  chosen.forEach(update);
  while (chosen.length < 97) {
    let best = -1;
    for (let v = 0; v < world.length; v++) if (face[v] && (best < 0 || distance[v] > distance[best])) best = v;
    chosen.push(best);
    update(best);
  }
  const counters = new Map<string, number>();
  const anchorNames: Record<number, string> = {
    [a.eyeROuter]: 'eyeR_outer', [a.eyeRInner]: 'eyeR_inner', [a.eyeLInner]: 'eyeL_inner', [a.eyeLOuter]: 'eyeL_outer',
    [a.noseTip]: 'nose_tip', [a.mouthR]: 'mouth_cornerR', [a.mouthL]: 'mouth_cornerL',
  };
  return chosen.map((v) => {
    if (anchorNames[v]) return { name: anchorNames[v], vertex: v };
    const zone = facecapZone(world[v].x, world[v].y);
    const n = (counters.get(zone) ?? 0) + 1;
    counters.set(zone, n);
    return { name: `${zone}_${String(n).padStart(2, '0')}`, vertex: v };
  });
}

function readCsv(path: string): { header: string[]; rows: number[][] } {
  const lines = readFileSync(path, 'utf8').trim().split('\n');
  return { header: lines[0].split(','), rows: lines.slice(1).map((l) => l.split(',').map(Number)) };
}

function makeTrack(gltf: GLTF, samples: Sample[]): string {
  const rig = buildRig(gltf, FACECAP);
  const refs = samples.map((s) => ({ ...FACECAP_HEAD, vertex: s.vertex }));
  const evaluator = new RigEvaluator(rig, refs);
  const weights = readCsv(join(SHARED, 'facecap_weights.csv'));
  const pose = readCsv(join(SHARED, 'facecap_pose.csv'));
  const column = (name: string) => {
    const c = pose.header.indexOf(name);
    if (c < 0) throw new Error(`facecap_pose.csv: no column ${name}`);
    return c;
  };
  const sliderColumn = rig.sliders.map((s) => weights.header.indexOf(s.name));
  const tx = column('grp_transform.translation.x');
  const qx = column('grp_transform.rotation.qx');
  const lines = [['frame', 'time', ...samples.flatMap((s) => [`${s.name}_x`, `${s.name}_y`, `${s.name}_z`])].join(',')];
  const METRES_PER_WORLD_UNIT = 0.1; // facecap: cm scaled by 0.1 in its node chain = decimetres
  weights.rows.forEach((row, t) => {
    const values = sliderColumn.map((c) => (c < 0 ? 0 : row[c]));
    const p = pose.rows[t];
    if (Math.abs(p[0] - row[0]) > 1e-6) throw new Error(`facecap_pose.csv row ${t + 2}: time ${p[0]} differs from the weights' ${row[0]}`);
    const q = new THREE.Quaternion(p[qx], p[qx + 1], p[qx + 2], p[qx + 3]).normalize();
    const overrides = resolveOverrides(rig, { grp_transform: { translation: [p[tx], p[tx + 1], p[tx + 2]], rotation: [q.x, q.y, q.z, q.w] } });
    const positions = evaluator.positions(values, overrides);
    lines.push([String(t), row[0].toFixed(6), ...Array.from(positions, (v) => (v * METRES_PER_WORLD_UNIT).toFixed(6))].join(','));
  });
  return `${lines.join('\n')}\n`;
}

async function main(): Promise<void> {
  const api = await loadGlissoirNode();
  const fit: FitSimilarity = async (src, dst) => api.fitSimilarity(src, dst, true);
  const facecap = await loadRig(FACECAP);
  const rocketbox = await loadRig(ROCKETBOX);

  const openFaceCsv = readFileSync(join(OUT, 'openface-test.csv'), 'utf8');
  const openFace = importPerformance(openFaceCsv, 'openface-test.csv');
  if (openFace.layout !== OPENFACE_68.id) throw new Error(`openface-test.csv: layout ${openFace.layout}, expected ${OPENFACE_68.id}`);
  const ofAnchors = Object.fromEntries(
    Object.entries(OPENFACE_ANCHORS).map(([k, i]) => [k, openFace.pointNames.find((n) => /(\d+)$/.exec(n)?.[1] === String(i))!]),
  ) as Record<AnchorName, string>;
  write('openface68-facecap.map.json', serializeMap(await autoMap(openFace, FACECAP, facecap, ofAnchors, fit)));
  write('openface68-rocketbox.map.json', serializeMap(await autoMap(openFace, ROCKETBOX, rocketbox, ofAnchors, fit)));

  const head = new RigVertices(facecap).meshOf(FACECAP_HEAD)!;
  const samples = sampleTrackVertices(facecap, head);
  const trackCsv = makeTrack(facecap, samples);
  write('facecap-track-97.csv', trackCsv);
  const track = importPerformance(trackCsv, 'facecap-track-97.csv');
  let own = createMap(track, FACECAP, null);
  own = { ...own, points: own.points.map((p, i) => ({ ...p, zone: samples[i].name.replace(/_.*$/, '').replace(/^mouth$/, 'outerLips') })) };
  own = bindMany(own, samples.map((s) => ({ name: s.name, vertex: { ...FACECAP_HEAD, vertex: s.vertex } })));
  write('facecap97-facecap.map.json', serializeMap(own));
  const trackAnchors: Record<AnchorName, string> = {
    eyeROuter: 'eyeR_outer', eyeRInner: 'eyeR_inner', eyeLInner: 'eyeL_inner', eyeLOuter: 'eyeL_outer', noseTip: 'nose_tip', mouthR: 'mouth_cornerR', mouthL: 'mouth_cornerL',
  };
  const toRocketbox = await autoMap(track, ROCKETBOX, rocketbox, trackAnchors, fit);
  write('facecap97-rocketbox.map.json', serializeMap({ ...toRocketbox, zones: own.zones, points: toRocketbox.points.map((p, i) => ({ ...p, zone: own.points[i].zone })) }));

  const mediaPipe = importPerformance(readFileSync(MEDIAPIPE_FIXTURE, 'utf8'), 'single_face.mediapipe.json');
  if (mediaPipe.layout !== MEDIAPIPE_468.id) throw new Error(`single_face.mediapipe.json: layout ${mediaPipe.layout}, expected ${MEDIAPIPE_468.id}`);
  write('mediapipe468-facecap.map.json', serializeMap(await symmetricMediaPipeMap(mediaPipe, FACECAP, fit)));
  write('mediapipe468-rocketbox.map.json', serializeMap(await symmetricMediaPipeMap(mediaPipe, ROCKETBOX, fit)));
}

await main();
