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
//    in-browser tracker gives) bound by auto-suggest from the same seven anchors, on a real tracked face (the
//    fixture web/src/tracking/fixtures/single_face.mediapipe.json, tracked from ../shared/data/video/single_face.mp4).
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { suggestBindings, type FitSimilarity } from '../web/src/correspondence/auto-suggest';
import { MEDIAPIPE_468, OPENFACE_68 } from '../web/src/correspondence/layouts';
import { bindMany, bindPoint, createMap, type EditableMap } from '../web/src/correspondence/map-editor';
import { serializeMap } from '../web/src/correspondence/map-io';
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
  write('mediapipe468-facecap.map.json', serializeMap(await autoMap(mediaPipe, FACECAP, facecap, MEDIAPIPE_ANCHORS, fit)));
  write('mediapipe468-rocketbox.map.json', serializeMap(await autoMap(mediaPipe, ROCKETBOX, rocketbox, MEDIAPIPE_ANCHORS, fit)));
}

await main();
