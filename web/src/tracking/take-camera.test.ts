// The take's camera found from the take itself: a rigid face seen through a known camera, turning and moving across
// the picture, projected as Face Mesh gives its landmarks (where the camera saw each point, and a depth on x's scale
// relative to the face), is unprojected back and its camera is the one the estimate picks.
import { describe, expect, it } from 'vitest';
import { unprojectLandmarks } from '../performance/unproject-landmarks';
import { cameraMisfits, estimateTakeCamera, RIGID_LANDMARKS } from './take-camera';

const W = 640;
const H = 360;

/** A face-shaped cloud of 468 points (cm, face-local: x to its left, y up, z toward the camera); outer eye corners
 * 33 and 263 exactly 9 cm apart. Deterministic. */
function face(): number[][] {
  let seed = 7;
  const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647) * 2 - 1;
  const points = Array.from({ length: 468 }, () => {
    const x = 7 * rand();
    const y = 9 * rand();
    return [x, y, 4 * Math.sqrt(Math.max(0, 1 - (x / 8) ** 2 - (y / 10) ** 2))];
  });
  points[33] = [-4.5, 1, 1.5];
  points[263] = [4.5, 1, 1.5];
  return points;
}

/** Frames of the face through a camera of `fov` degrees: turning ±35° and moving across the picture at 60 cm. */
function landmarksThrough(fov: number, frames = 40): Float32Array[] {
  const f = H / 2 / Math.tan((fov * Math.PI) / 360);
  const points = face();
  return Array.from({ length: frames }, (_, t) => {
    const yaw = ((t / (frames - 1)) * 2 - 1) * 0.6;
    const pitch = 0.2 * Math.sin(t / 5);
    const centre = [10 * Math.sin(t / 7), 5 * Math.cos(t / 9), -60];
    const camera = points.map(([x, y, z]) => {
      const x1 = x * Math.cos(yaw) + z * Math.sin(yaw);
      const z1 = -x * Math.sin(yaw) + z * Math.cos(yaw);
      const y2 = y * Math.cos(pitch) - z1 * Math.sin(pitch);
      const z2 = y * Math.sin(pitch) + z1 * Math.cos(pitch);
      return [x1 + centre[0], y2 + centre[1], z2 + centre[2]];
    });
    const out = new Float32Array(468 * 3);
    camera.forEach(([x, y, z], k) => {
      out[k * 3] = 0.5 + (f * x) / -z / W;
      out[k * 3 + 1] = 0.5 - (f * y) / -z / H;
      // Face Mesh's z: the depth from the face's centre, scaled as x is at the face's distance.
      out[k * 3 + 2] = ((-z - -centre[2]) * f) / -centre[2] / W;
    });
    return out;
  });
}

describe('take camera', () => {
  it('unprojects a face through the camera it was seen with: the eye corners 9 cm apart (to 3% with the head turned 34°: the scale is read off the landmarks\' own depth)', () => {
    const frames = landmarksThrough(30, 3);
    const normalised = new Float64Array(frames.length * 468 * 3);
    frames.forEach((f, t) => normalised.set(f, t * 468 * 3));
    const metric = unprojectLandmarks(normalised, 468, W, H, 30);
    for (let t = 0; t < 3; t++) {
      const at = (k: number) => Array.from(metric.subarray((t * 468 + k) * 3, (t * 468 + k) * 3 + 3));
      const [a, b] = [at(33), at(263)];
      expect(Math.abs(Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) - 9)).toBeLessThan(0.27);
      expect(a[2]).toBeLessThan(0); // in front of the camera, which looks down −Z
    }
  });

  for (const fov of [63, 45, 30]) {
    it(`picks the ${fov}° camera a turning face was seen through`, () => {
      const misfits = cameraMisfits(landmarksThrough(fov), W, H);
      const best = misfits.reduce((a, b) => (b.rms < a.rms ? b : a));
      expect(best.verticalFovDegrees, JSON.stringify(misfits)).toBe(fov);
      expect(estimateTakeCamera(landmarksThrough(fov), W, H).verticalFovDegrees).toBe(fov);
    });
  }

  it('measures only frames with a face', () => {
    const frames: (Float32Array | null)[] = landmarksThrough(30);
    frames[3] = null;
    frames[10] = null;
    expect(estimateTakeCamera(frames, W, H).verticalFovDegrees).toBe(30);
    expect(RIGID_LANDMARKS).toContain(33);
  });
});
