// Real data for the exporter tests: facecap's recorded take (facecap_weights.csv, 335 frames × 52 ARKit weights at
// 30 fps, decoded from the GLB's own animation) as slider curves, its recorded head and eye rotations
// (facecap_pose.csv), and the shared rigs.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import * as THREE from 'three';
import type { EyeAngles, EyeTrack } from './eye-angles';
import { headAngles } from './head-angles';
import type { SliderCurves } from './slider-curves';
import { readArrayBuffer } from '../node/read-array-buffer';
import { readGlb } from '../rig/glb-container';

export const SHARED_DATA = join(__dirname, '..', '..', '..', '..', 'shared', 'data');

export function readShared(name: string): ArrayBuffer {
  return readArrayBuffer(join(SHARED_DATA, name));
}

export function facecapTakeCurves(): SliderCurves {
  const lines = readFileSync(join(SHARED_DATA, 'facecap_weights.csv'), 'utf8').trim().split(/\r?\n/);
  const names = lines[0].split(',').slice(1);
  const frameCount = lines.length - 1;
  const values = new Float64Array(frameCount * names.length);
  let startTime = 0;
  lines.slice(1).forEach((line, t) => {
    const cells = line.split(',').map(Number);
    if (t === 0) startTime = cells[0];
    values.set(cells.slice(1), t * names.length);
  });
  return { fps: 30, startTime, sliderNames: names, ranges: names.map(() => [0, 1]), frameCount, values };
}

/** One node's recorded rotation from facecap_pose.csv, normalised quaternions x, y, z, w per frame. */
function facecapRecordedRotation(node: string): Float64Array {
  const lines = readFileSync(join(SHARED_DATA, 'facecap_pose.csv'), 'utf8').trim().split(/\r?\n/);
  const first = lines[0].split(',').indexOf(`${node}.rotation.qx`);
  if (first < 0) throw new Error(`facecap_pose.csv: no column ${node}.rotation.qx`);
  const rotation = new Float64Array(4 * (lines.length - 1));
  lines.slice(1).forEach((line, t) => {
    const q = line.split(',').slice(first, first + 4).map(Number);
    const norm = Math.hypot(...q);
    q.forEach((v, c) => (rotation[4 * t + c] = v / norm));
  });
  return rotation;
}

/** grp_scale's rotation in facecap.glb: it turns the recorded nodes' space by +90° about X from the rig's axes. */
function facecapScaleTurn(): THREE.Quaternion {
  const { json } = readGlb(readShared('facecap.glb'), 'facecap.glb');
  const nodes = json.nodes as { name?: string; rotation?: [number, number, number, number] }[];
  const turn = nodes.find((node) => node.name === 'grp_scale')?.rotation;
  if (!turn) throw new Error('facecap.glb: no rotation on node grp_scale');
  return new THREE.Quaternion(...turn);
}

/** A recorded rotation re-expressed about the rig's axes (conjugated by grp_scale's turn). */
function aboutRigAxes(q: THREE.Quaternion, turn: THREE.Quaternion): THREE.Quaternion {
  return q.clone().premultiply(turn).multiply(turn.clone().invert());
}

/**
 * facecap's recorded head rotation (facecap_pose.csv, grp_transform) about the rig's axes (Y up, the face looking
 * along +Z), normalised quaternions x, y, z, w per frame: the rotation the take's head points were moved by.
 */
export function facecapRecordedHead(): Float64Array {
  const recorded = facecapRecordedRotation('grp_transform');
  const turn = facecapScaleTurn();
  for (let t = 0; t < recorded.length / 4; t++) {
    const q = aboutRigAxes(new THREE.Quaternion().fromArray(recorded, 4 * t), turn);
    q.toArray(recorded, 4 * t);
  }
  return recorded;
}

/**
 * facecap's recorded eye rotations as yaw and pitch per frame (radians, head-angles.ts conventions), the subject's
 * left and right eye. The recorded quaternions are relative to the head, in grp_transform's space, which grp_scale
 * turns by +90° about X from the rig's axes, so each is first re-expressed about the rig's axes (conjugated by
 * grp_scale's rotation, read from the GLB). The rest is the identity: a fit with an offset finds none
 * (eye-angles.test.ts), whereas the GLB's own node rotations are only the take's first key. grp_eyeLeft is taken as
 * the subject's left eye although the node sits on the subject's right (x = -0.33): its rotation follows the `_L`
 * weights (eyeLookOut_L turns it toward +X), as ARKit's left eye transform does.
 */
export function facecapRecordedEyes(): EyeAngles {
  const turn = facecapScaleTurn();
  const eye = (node: string): EyeTrack => {
    const rotation = facecapRecordedRotation(node);
    const frames = rotation.length / 4;
    const track = { yaw: new Float64Array(frames), pitch: new Float64Array(frames) };
    for (let t = 0; t < frames; t++) {
      const q = aboutRigAxes(new THREE.Quaternion().fromArray(rotation, 4 * t), turn);
      const angles = headAngles(q.x, q.y, q.z, q.w);
      track.yaw[t] = angles.yaw;
      track.pitch[t] = angles.pitch;
    }
    return track;
  };
  return { left: eye('grp_eyeLeft'), right: eye('grp_eyeRight') };
}
