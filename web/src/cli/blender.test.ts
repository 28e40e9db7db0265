// The studio round trip through Blender 5.0.1 as a Python module (bpy in build/blender-venv, installed by the set-up
// of `npm test`): both Rocketbox FBX originals converted to GLB and read and solved by the CLI, bone sliders proposed
// from an FBX's pose takes, the solve written back onto the FBX rigs and read back by Blender key for key, the
// add-on applying curves in a scene, and the subject's left kept left all the way (issue 30 items 1, 3, 4, 5).
// Each Blender run costs 2-6 s, so each file is converted once and reused.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import * as THREE from 'three';
import { beforeAll, describe, expect, it } from 'vitest';
import { parseCurves } from '../curves/curves-json';
import type { CurvesDocument } from '../curves/curves';
import type { VertexRef } from '../domain/correspondence';
import { headAngles } from '../export/head-angles';
import { readArrayBuffer } from '../node/read-array-buffer';
import { loadRig, type LoadedRig } from '../rig/load-rig';
import { allVertexRefs, posedPositions } from '../rig/rig-evaluator';
import { findSlider, restSliderValues, type Rig } from '../rig/rig-model';
import { poseFromSliders, worldMatrices } from '../rig/rig-pose';
import { loadDemoRig, PUBLIC_RIGS, SHARED_DATA } from '../rig/testing/shared-rigs';
import { BLENDER_DIR, ensureBlender } from './blender-runner';
import { runCli } from './testing/run-cli';

const FACIAL_FBX = join(SHARED_DATA, 'Female_Adult_01_facial.fbx');
const BONES_FBX = join(SHARED_DATA, 'Female_Adult_01.fbx');
const BONES_SIDECAR = join(PUBLIC_RIGS, 'rocketbox_Female_Adult_01.rig.json');
const dir = mkdtempSync(join(tmpdir(), 'glissoir-blender-'));
const YAW_DEGREES = 8;

async function cli(args: string[]) {
  const started = performance.now();
  const { code, out, err } = await runCli(args);
  if (code !== 0) throw new Error(`glissoir ${args.join(' ')}: exit ${code}: ${err}`);
  return { ...JSON.parse(out.trim().split('\n').pop()!), wallSeconds: (performance.now() - started) / 1000 };
}

/** A test helper script of blender/testing, its `GLISSOIR {json}` report. */
function blenderTool<T>(script: string, args: string[]): T {
  const out = execFileSync(ensureBlender(), [join(BLENDER_DIR, 'testing', script), ...args], { encoding: 'utf8', maxBuffer: 1 << 28, stdio: ['ignore', 'pipe', 'pipe'] });
  return JSON.parse(/^GLISSOIR (\{.*\})$/m.exec(out)![1]) as T;
}

interface FbxReadBack {
  fps: number;
  shapeKeys: Record<string, [number, number][]>;
  bones: Record<string, { rest: number[][]; frames: Record<string, number[][]> }>;
}

async function loadGlb(file: string, sidecar?: string): Promise<LoadedRig> {
  return loadRig(readArrayBuffer(file), file.split('/').pop()!, sidecar ? { name: sidecar.split('/').pop()!, text: readFileSync(sidecar, 'utf8') } : undefined);
}

const valuesOf = (doc: CurvesDocument, name: string) => doc.sliders.find((s) => s.name === name)!.values;
const mean = (xs: ArrayLike<number>, from: number, to: number) => Array.from(xs).slice(from, to).reduce((a, b) => a + b, 0) / (to - from);

/** World delta W_pose W_rest^-1 of a node (three.js, column-major) as row-major rows, to compare with Blender's. */
function worldDelta(world: Float64Array, rest: Float64Array, node: number): number[][] {
  const d = new THREE.Matrix4().fromArray(world, 16 * node).multiply(new THREE.Matrix4().fromArray(rest, 16 * node).invert());
  return [0, 1, 2, 3].map((r) => [0, 1, 2, 3].map((c) => d.elements[4 * c + r]));
}
const blenderDelta = (m: number[][], rest: number[][]) => {
  const toThree = (rows: number[][]) => new THREE.Matrix4().set(...(rows.flat() as [number, number, number, number, number, number, number, number, number, number, number, number, number, number, number, number]));
  const d = toThree(m).multiply(toThree(rest).invert());
  return [0, 1, 2, 3].map((r) => [0, 1, 2, 3].map((c) => d.elements[4 * c + r]));
};
const maxDiff = (a: number[][], b: number[][]) => Math.max(...a.flatMap((row, r) => row.map((v, c) => Math.abs(v - b[r][c]))));

/**
 * A take with known truth, made on the reference rig (the FBX2glTF conversion in shared data, whose axes were
 * checked by hand: Y up, face toward +Z, the subject's left on +X): frames 0-9 at rest, 10-19 slider A, 20-29
 * slider B, 30-39 the head turned YAW_DEGREES toward the subject's left (about +Y, around the head joint). The
 * points are face vertices of the reference, bound to the nearest rest vertex of the converted rig: a mirrored or
 * turned conversion would bind them to the wrong side.
 */
function knownTake(reference: Rig, converted: Rig, a: { name: string; value: number }, b: { name: string; value: number }) {
  const refs = allVertexRefs(reference);
  const rest = posedPositions(reference, restSliderValues(reference), refs);
  const face = refs.map((_, i) => i).filter((i) => rest[3 * i + 1] > 1.5 && rest[3 * i + 1] < 1.7 && rest[3 * i + 2] > 0.03 && Math.abs(rest[3 * i]) < 0.08);
  const valuesWith = (s: { name: string; value: number } | null) => {
    const v = restSliderValues(reference);
    if (s) v[findSlider(reference, s.name)] = s.value;
    return v;
  };
  const posed = [a, b].map((s) => posedPositions(reference, valuesWith(s), refs));
  // Every 6th face vertex, and every vertex the two sliders move by more than 1 mm (the lids, the mouth corners).
  const moved = (i: number) => posed.some((p) => Math.hypot(p[3 * i] - rest[3 * i], p[3 * i + 1] - rest[3 * i + 1], p[3 * i + 2] - rest[3 * i + 2]) > 0.001);
  const chosen = face.filter((i, k) => k % 6 === 0 || moved(i));
  const cRefs = allVertexRefs(converted);
  const cRest = posedPositions(converted, restSliderValues(converted), cRefs);
  let worstBinding = 0;
  const binding = chosen.map((i) => {
    let best = 0;
    let bestD = Infinity;
    for (let v = 0; v < cRefs.length; v++) {
      const d = (cRest[3 * v] - rest[3 * i]) ** 2 + (cRest[3 * v + 1] - rest[3 * i + 1]) ** 2 + (cRest[3 * v + 2] - rest[3 * i + 2]) ** 2;
      if (d < bestD) [best, bestD] = [v, d];
    }
    worstBinding = Math.max(worstBinding, Math.sqrt(bestD));
    return cRefs[best];
  });
  const headNode = reference.nodes.findIndex((n) => n.name.replace(/_/g, ' ') === 'Bip01 Head');
  const headWorld = worldMatrices(reference, poseFromSliders(reference, restSliderValues(reference)));
  const centre = new THREE.Vector3().setFromMatrixPosition(new THREE.Matrix4().fromArray(headWorld, 16 * headNode));
  const yaw = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 1, 0), THREE.MathUtils.degToRad(YAW_DEGREES));
  const names = chosen.map((_, k) => `P${k}`);
  const lines = [`frame,time,${names.map((n) => `${n}_x,${n}_y,${n}_z`).join(',')}`];
  const p = new THREE.Vector3();
  for (let t = 0; t < 40; t++) {
    const at = t < 10 || t >= 30 ? rest : posed[t < 20 ? 0 : 1];
    const row = chosen.map((i) => {
      p.fromArray(at, 3 * i);
      if (t >= 30) p.sub(centre).applyQuaternion(yaw).add(centre);
      return `${p.x.toFixed(7)},${p.y.toFixed(7)},${p.z.toFixed(7)}`;
    });
    lines.push(`${t},${(t / 30).toFixed(6)},${row.join(',')}`);
  }
  const map = {
    format: 'glissoir.map', version: 1, rig: converted.name,
    zones: [{ id: 'face', label: 'Face', closed: false }],
    points: binding.map((ref: VertexRef, k) => ({ name: names[k], zone: 'face', ...ref })),
  };
  return { csv: `${lines.join('\n')}\n`, map, worstBinding, points: chosen.length };
}

describe.sequential('through Blender (bpy 5.0.1)', () => {
  const facialGlb = join(dir, 'Female_Adult_01_facial.glb');
  const bonesGlb = join(dir, 'Female_Adult_01.glb');
  const seconds: Record<string, number> = {};

  beforeAll(() => {
    const started = performance.now();
    ensureBlender();
    seconds.ensureBlender = (performance.now() - started) / 1000;
  });

  it('converts both Rocketbox FBX originals: morph names, bones, skin and an embedded texture; the CLI reads the GLBs', async () => {
    const facial = await cli(['convert', '--in', FACIAL_FBX, '--out', facialGlb]);
    // Both GLBs keep their embedded PNG; the CLI reads them (skipping the texture, which a solve does not need, and
    // saying so) and solves onto them below.
    const bones = await cli(['convert', '--in', BONES_FBX, '--out', bonesGlb]);
    Object.assign(seconds, { convertFacial: facial.wallSeconds, convertBones: bones.wallSeconds });
    expect(facial).toMatchObject({ meshes: 1, shapeKeys: 175, bones: 80, morphTargets: 175, joints: 80, images: ['image/png'], takes: [], sidecar: null });
    expect(bones).toMatchObject({ shapeKeys: 0, morphTargets: 0, joints: 80, images: ['image/png'] });
    expect(bones.notes.join('\n')).toMatch(/texture not found, not embedded: .*f001_head_color\.tga/);
    const bonesReport = await cli(['rig', '--rig', bonesGlb, '--rig-def', BONES_SIDECAR, '--trials', '2']);
    expect(bonesReport.joints).toHaveLength(80);

    const reference = (await loadDemoRig('rocketboxFacial')).rig;
    const report = await cli(['rig', '--rig', facialGlb, '--trials', '2']);
    expect(report.sliderCount).toBe(175);
    expect(report.joints).toHaveLength(80);
    expect(report.sliders.map((s: { name: string }) => s.name).sort()).toEqual(reference.sliders.map((s) => s.name).sort());
    // The shipped bone sliders, authored for the FBX2glTF conversion, drive Blender's conversion of the same FBX:
    // same joint names, same world axes, the same jaw at jawOpen = 1 to a tenth of a millimetre.
    const boneRig = (await loadGlb(bonesGlb, BONES_SIDECAR)).rig;
    const shipped = (await loadDemoRig('rocketboxBones')).rig;
    const jawAt = (rig: Rig) => {
      const v = restSliderValues(rig);
      v[findSlider(rig, 'jawOpen')] = 1;
      const node = rig.nodes.findIndex((n) => n.name.replace(/_/g, ' ') === 'Bip01 MJaw');
      return new THREE.Vector3().setFromMatrixPosition(new THREE.Matrix4().fromArray(worldMatrices(rig, poseFromSliders(rig, v)), 16 * node));
    };
    expect(jawAt(boneRig).distanceTo(jawAt(shipped))).toBeLessThan(1e-4);
    expect(boneRig.sliders.filter((s) => s.joints.length > 0)).toHaveLength(37);
  });

  it('converts the same rig from a .blend (shape keys and bones kept) and from an OBJ (its mesh, no shape keys, said)', async () => {
    const blend = join(dir, 'facial.blend');
    const obj = join(dir, 'facial.obj');
    const saved = blenderTool<{ shapeKeys: number; vertices: number }>('save_as.py', [FACIAL_FBX, blend, obj]);
    expect(saved.shapeKeys).toBe(175);
    const fromBlend = await cli(['convert', '--in', blend, '--out', join(dir, 'from-blend.glb')]);
    expect(fromBlend).toMatchObject({ shapeKeys: 175, bones: 80, morphTargets: 175, joints: 80 });
    const rig = (await loadGlb(join(dir, 'from-blend.glb'))).rig;
    const reference = (await loadGlb(facialGlb)).rig;
    expect(rig.sliders.map((s) => s.name).sort()).toEqual(reference.sliders.map((s) => s.name).sort());
    const fromObj = await cli(['convert', '--in', obj, '--out', join(dir, 'from-obj.glb')]);
    expect(fromObj).toMatchObject({ shapeKeys: 0, bones: 0, morphTargets: 0 });
    expect(fromObj.notes).toContain('OBJ carries no shape keys: the GLB has no morph targets');
    // The OBJ's GLB has nothing to solve for: the CLI says so, naming the file.
    const { code, err } = await runCli(['rig', '--rig', join(dir, 'from-obj.glb')]);
    console.log(`convert: .blend ${fromBlend.wallSeconds.toFixed(1)} s, .obj ${fromObj.wallSeconds.toFixed(1)} s; rig on the OBJ's GLB: exit ${code} ${err.trim()}`);
    expect(code).toBe(1);
    expect(err).toMatch(/from-obj\.glb: neither morph targets nor a skin: nothing to drive/);
  });

  it('errors name the file and what Blender said', async () => {
    const bad = join(dir, 'bad.fbx');
    writeFileSync(bad, 'not an fbx\n');
    const { code, err } = await runCli(['convert', '--in', bad, '--out', join(dir, 'bad.glb')]);
    expect(code).toBe(1);
    expect(err).toMatch(/bad\.fbx: Blender could not read it: Error: ASCII FBX files are not supported/);
  });

  it('proposes a bone slider for each named pose take of an FBX, and the proposal poses the rig as the takes do', async () => {
    const takes = join(dir, 'takes.fbx');
    const names = ['jawOpen', 'eyeBlink_L', 'mouthCornerUp_L'];
    blenderTool('make_pose_takes.py', [BONES_FBX, BONES_SIDECAR, takes, ...names]);
    const glb = join(dir, 'takes.glb');
    const report = await cli(['convert', '--in', takes, '--out', glb, '--textures', 'none']);
    expect([...report.takes].sort()).toEqual([...names].sort());
    expect(report.sidecar).toBe(join(dir, 'takes.rig.json'));
    const proposed = (await loadGlb(glb, report.sidecar)).rig;
    const shipped = (await loadDemoRig('rocketboxBones')).rig;
    let worst = 0;
    for (const name of names) {
      const world = (rig: Rig) => {
        const v = restSliderValues(rig);
        v[findSlider(rig, name)] = rig.sliders[findSlider(rig, name)].states.at(-1)!;
        return worldMatrices(rig, poseFromSliders(rig, v));
      };
      const [a, b] = [world(proposed), world(shipped)];
      const [ra, rb] = [proposed, shipped].map((rig) => worldMatrices(rig, poseFromSliders(rig, restSliderValues(rig))));
      for (const joint of shipped.sliders[findSlider(shipped, name)].joints) {
        const other = proposed.nodes.findIndex((n) => n.name === shipped.nodes[joint.node].name);
        worst = Math.max(worst, maxDiff(worldDelta(a, ra, other), worldDelta(b, rb, joint.node)));
      }
    }
    console.log(`convert: pose takes proposed as sliders, joint world deltas against the authored sliders: max ${worst.toExponential(2)}`);
    expect(worst).toBeLessThan(1e-4);
  });

  it('keeps the subject\'s left through convert, solve and FBX: mouthLeft, eyeBlink_L and the head\'s yaw', async () => {
    // Only the 52 ARKit shapes as sliders, four of them renamed: the FBX export maps names back to shape keys.
    const renames: Record<string, string> = { AK_33_MouthLeft: 'mouthLeft', AK_39_MouthRight: 'mouthRight', AK_09_EyeBlinkLeft: 'eyeBlink_L', AK_10_EyeBlinkRight: 'eyeBlink_R' };
    const converted = (await loadGlb(facialGlb)).rig;
    const sidecar = join(dir, 'Female_Adult_01_facial.rig.json');
    writeFileSync(sidecar, JSON.stringify({
      format: 'glissoir.rig', version: 1, rig: 'Female_Adult_01_facial.glb',
      adjust: Object.fromEntries(converted.sliders.filter((s) => renames[s.name] || !s.name.startsWith('AK_'))
        .map((s) => [s.name, renames[s.name] ? { rename: renames[s.name] } : { hidden: true }])),
    }));
    const reference = (await loadDemoRig('rocketboxFacial')).rig;
    const take = knownTake(reference, converted, { name: 'AK_33_MouthLeft', value: 0.8 }, { name: 'AK_09_EyeBlinkLeft', value: 0.9 });
    expect(take.worstBinding).toBeLessThan(1e-4); // Blender's GLB sits exactly where FBX2glTF's does
    writeFileSync(join(dir, 'take.csv'), take.csv);
    writeFileSync(join(dir, 'take.map.json'), JSON.stringify(take.map));
    const curvesPath = join(dir, 'facial.curves.json');
    const solved = await cli(['solve', '--rig', facialGlb, '--rig-def', sidecar, '--performance', join(dir, 'take.csv'), '--fps', '30', '--map', join(dir, 'take.map.json'), '--out', curvesPath]);
    const doc = parseCurves(readFileSync(curvesPath, 'utf8'), 'facial.curves.json');
    const [mouthLeft, mouthRight, blinkL, blinkR] = ['mouthLeft', 'mouthRight', 'eyeBlink_L', 'eyeBlink_R'].map((n) => valuesOf(doc, n));
    const yaw = (t: number) => THREE.MathUtils.radToDeg(headAngles(...(Array.from(doc.head!.subarray(4 * t, 4 * t + 4)) as [number, number, number, number])).yaw);
    const figures = {
      points: take.points, worstBindingMm: take.worstBinding * 1000, mouthLeft: mean(mouthLeft, 12, 18), mouthRight: mean(mouthRight, 12, 18),
      eyeBlink_L: mean(blinkL, 22, 28), eyeBlink_R: mean(blinkR, 22, 28), yawDegrees: yaw(35), solveSeconds: solved.wallSeconds,
    };
    console.log(`sides through convert -> solve: ${JSON.stringify(figures)}`);
    expect(figures.mouthLeft).toBeGreaterThan(0.5);
    expect(figures.mouthLeft).toBeGreaterThan(4 * figures.mouthRight);
    expect(figures.eyeBlink_L).toBeGreaterThan(0.5);
    expect(figures.eyeBlink_L).toBeGreaterThan(4 * figures.eyeBlink_R);
    expect(figures.yawDegrees).toBeGreaterThan(YAW_DEGREES - 1.5);
    expect(figures.yawDegrees).toBeLessThan(YAW_DEGREES + 1.5);

    // Onto the studio's own FBX, read back by Blender: every key equals the curves (float32 in the file), and the
    // head bone turns the face toward the subject's left (+X) as the curves' head rotation says.
    const fbx = join(dir, 'facial-solved.fbx');
    const exported = await cli(['export', '--format', 'fbx', '--rig', FACIAL_FBX, '--rig-def', sidecar, '--curves', curvesPath, '--out', fbx]);
    seconds.exportFacialFbx = exported.wallSeconds;
    expect(exported.notes).toContain('head rotation written on the bone "Bip01 Head" (about its origin)');
    const back = blenderTool<FbxReadBack>('read_fbx.py', [fbx, 'Bip01 Head']);
    expect(back.fps).toBe(30);
    const shapeOf = Object.fromEntries(Object.entries(renames).map(([k, v]) => [v, k]));
    let keyError = 0;
    let keys = 0;
    for (const s of doc.sliders) {
      const read = back.shapeKeys[shapeOf[s.name] ?? s.name];
      expect(read, s.name).toHaveLength(doc.frameCount);
      read.forEach(([frame, value], t) => {
        expect(frame).toBe(t + 1); // Blender's FBX importer starts a take at frame 1
        keyError = Math.max(keyError, Math.abs(value - s.values[t]));
        keys++;
      });
    }
    const head = back.bones['Bip01 Head'];
    let headError = 0;
    for (let t = 0; t < doc.frameCount; t++) {
      const q = new THREE.Quaternion().fromArray(doc.head!, 4 * t);
      const expected = new THREE.Matrix4().makeRotationFromQuaternion(q);
      const got = blenderDelta(head.frames[t + 1], head.rest);
      headError = Math.max(headError, maxDiff(got.slice(0, 3).map((r) => r.slice(0, 3)), [0, 1, 2].map((r) => [0, 1, 2].map((c) => expected.elements[4 * c + r]))));
    }
    // The face's forward axis (+Z) at a turned frame, in Blender's scene read back: toward +X, the subject's left.
    const forwardX = blenderDelta(head.frames[36], head.rest)[0][2];
    console.log(`FBX export (facial): ${keys} shape-key keys read back, max error ${keyError.toExponential(2)}; head rotation max error ${headError.toExponential(2)}; forward x at frame 35 ${forwardX.toFixed(4)}; export ${exported.wallSeconds.toFixed(1)} s`);
    expect(keyError).toBeLessThan(1e-4);
    expect(headError).toBeLessThan(1e-4);
    expect(forwardX).toBeGreaterThan(Math.sin(THREE.MathUtils.degToRad(YAW_DEGREES - 1.5)));
  });

  it('writes bone sliders as bone keys through the sidecar\'s states: read back, every bone is where the rig model puts it', async () => {
    const shipped = (await loadDemoRig('rocketboxBones')).rig;
    // The bone rig converted by Blender solves too, with the shipped sidecar: its jaw and left lid come back.
    const converted = (await loadGlb(bonesGlb, BONES_SIDECAR)).rig;
    const take = knownTake(shipped, converted, { name: 'jawOpen', value: 0.8 }, { name: 'eyeBlink_L', value: 0.9 });
    writeFileSync(join(dir, 'bones.csv'), take.csv);
    writeFileSync(join(dir, 'bones.map.json'), JSON.stringify(take.map));
    const curvesPath = join(dir, 'bones.curves.json');
    await cli(['solve', '--rig', bonesGlb, '--rig-def', BONES_SIDECAR, '--performance', join(dir, 'bones.csv'), '--fps', '30', '--map', join(dir, 'bones.map.json'), '--out', curvesPath]);
    const doc = parseCurves(readFileSync(curvesPath, 'utf8'), 'bones.curves.json');
    const solvedFigures = { jawOpen: mean(valuesOf(doc, 'jawOpen'), 12, 18), eyeBlink_L: mean(valuesOf(doc, 'eyeBlink_L'), 22, 28), eyeBlink_R: mean(valuesOf(doc, 'eyeBlink_R'), 22, 28) };
    console.log(`bone rig converted by Blender, solved: ${JSON.stringify(solvedFigures)}`);
    expect(solvedFigures.jawOpen).toBeGreaterThan(0.5);
    expect(solvedFigures.eyeBlink_L).toBeGreaterThan(Math.max(0.4, 4 * solvedFigures.eyeBlink_R));

    const fbx = join(dir, 'bones-solved.fbx');
    const exported = await cli(['export', '--format', 'fbx', '--rig', BONES_FBX, '--rig-def', BONES_SIDECAR, '--curves', curvesPath, '--out', fbx]);
    seconds.exportBonesFbx = exported.wallSeconds;
    const moved = [...new Set(shipped.sliders.flatMap((s) => s.joints.map((j) => shipped.nodes[j.node].name.replace(/_/g, ' '))))];
    const back = blenderTool<FbxReadBack>('read_fbx.py', [fbx, ...moved, 'Bip01 Head']);
    // The rig model's joints at each frame's solved values, with the head rotation, as glb-bake.ts writes them.
    const headNode = shipped.nodes.findIndex((n) => n.name.replace(/_/g, ' ') === 'Bip01 Head');
    const rest = worldMatrices(shipped, poseFromSliders(shipped, restSliderValues(shipped)));
    let worst = 0;
    for (let t = 0; t < doc.frameCount; t++) {
      const v = restSliderValues(shipped);
      for (const s of doc.sliders) v[findSlider(shipped, s.name)] = s.values[t];
      const world = worldMatrices(shipped, poseFromSliders(shipped, v));
      // Without the head rotation here: the bones under the head turn with it in Blender, so compare them in the
      // head's frame (delta_head^-1 delta_bone), and the head's own delta with the curves' rotation.
      const headDelta = blenderDelta(back.bones['Bip01 Head'].frames[t + 1], back.bones['Bip01 Head'].rest);
      const q = new THREE.Quaternion().fromArray(doc.head!, 4 * t);
      const headExpected = worldDelta(world, rest, headNode);
      const rot = new THREE.Matrix4().makeRotationFromQuaternion(q);
      const hc = new THREE.Vector3().setFromMatrixPosition(new THREE.Matrix4().fromArray(rest, 16 * headNode));
      const turned = new THREE.Matrix4().makeTranslation(hc.x, hc.y, hc.z).multiply(rot).multiply(new THREE.Matrix4().makeTranslation(-hc.x, -hc.y, -hc.z));
      const toRows = (m: THREE.Matrix4) => [0, 1, 2, 3].map((r) => [0, 1, 2, 3].map((c) => m.elements[4 * c + r]));
      const fromRows = (rows: number[][]) => new THREE.Matrix4().set(...(rows.flat() as Parameters<THREE.Matrix4['set']>));
      worst = Math.max(worst, maxDiff(headDelta, toRows(turned.clone().multiply(fromRows(headExpected)))));
      for (const name of moved) {
        const node = shipped.nodes.findIndex((n) => n.name.replace(/_/g, ' ') === name);
        const expected = toRows(turned.clone().multiply(fromRows(worldDelta(world, rest, node))));
        worst = Math.max(worst, maxDiff(blenderDelta(back.bones[name].frames[t + 1], back.bones[name].rest), expected));
      }
    }
    console.log(`FBX export (bones): ${moved.length} bones x ${doc.frameCount} frames read back against the rig model, max error ${worst.toExponential(2)}; export ${exported.wallSeconds.toFixed(1)} s`);
    expect(worst).toBeLessThan(1e-4);
  });

  it('the add-on keys a curves file onto an open scene by slider names, and refuses a slider the scene lacks', () => {
    const curves = join(dir, 'addon.curves.json');
    const values = [0, 0.25, 0.5, 1];
    writeFileSync(curves, JSON.stringify({
      format: 'glissoir.curves', version: 1, fps: 24, frameCount: 4,
      sliders: [{ name: 'AK_25_JawOpen', min: 0, max: 1, values }, { name: 'jawOpen', min: 0, max: 1, values }],
    }));
    // The facial FBX with the bone sidecar: a shape key and a bone slider by name in one file.
    const ok = blenderTool<{ status: string[]; shapeKeys: Record<string, number[][]>; bones: string[]; frameRange: number[] }>('addon_check.py', [FACIAL_FBX, curves, BONES_SIDECAR]);
    expect(ok.status).toEqual(['FINISHED']);
    expect(ok.shapeKeys.AK_25_JawOpen).toEqual(values.map((v, t) => [t, v]));
    expect(ok.bones.sort()).toEqual(['Bip01 LMasseter', 'Bip01 MJaw', 'Bip01 RMasseter']);
    expect(ok.frameRange).toEqual([0, 3]);
    const refused = blenderTool<{ status: string[]; message: string }>('addon_check.py', [FACIAL_FBX, curves]);
    expect(refused.status).toEqual(['CANCELLED']);
    expect(refused.message).toMatch(/sliders\[1\] \("jawOpen"\): neither a shape key of the scene nor a slider of the rig definition/);
    console.log(`Blender timings (s): ${JSON.stringify(seconds)}`);
  });
});
