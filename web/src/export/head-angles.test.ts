import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { headAngles } from './head-angles';
import { seededRandom } from '../rig/seeded-random';

describe('head angles', () => {
  it('are three.js’s YXZ Euler angles of the quaternion: yaw about Y, pitch about X, roll about Z', () => {
    const random = seededRandom(5);
    for (let i = 0; i < 200; i++) {
      const q = new THREE.Quaternion(random() - 0.5, random() - 0.5, random() - 0.5, random() - 0.5).normalize();
      const euler = new THREE.Euler().setFromQuaternion(q, 'YXZ');
      const a = headAngles(q.x, q.y, q.z, q.w);
      expect(a.yaw).toBeCloseTo(euler.y, 9);
      expect(a.pitch).toBeCloseTo(euler.x, 9);
      expect(a.roll).toBeCloseTo(euler.z, 9);
    }
  });

  it('name one turn each: a turn about the up axis is yaw only', () => {
    const q = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 1, 0), 0.2);
    const a = headAngles(q.x, q.y, q.z, q.w);
    expect(a.yaw).toBeCloseTo(0.2, 12);
    expect(a.pitch).toBeCloseTo(0, 12);
    expect(a.roll).toBeCloseTo(0, 12);
    const nod = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 0, 0), 0.15);
    expect(headAngles(nod.x, nod.y, nod.z, nod.w).pitch).toBeCloseTo(0.15, 12);
  });
});
