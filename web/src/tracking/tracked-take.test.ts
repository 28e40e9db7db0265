// A tracked take as the importer reads it, on the real tracked fixture (single_face.mp4 through the app's tracker:
// web/src/tracking/fixtures/single_face.mediapipe.json), and frames without a face through the CLI's solve.
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it, vi } from 'vitest';
import { solveCommand } from '../cli/solve-command';
import { parseCurves } from '../curves/curves-json';
import { importPerformance } from '../performance/import-performance';
import { PUBLIC_RIGS } from '../solver/facecap-ground-truth';
import { describeRanges, missingRanges, trackedTakeJson } from './tracked-take';
import { projectToImage } from './camera-projection';

const FIXTURE = join(__dirname, 'fixtures', 'single_face.mediapipe.json');
const text = readFileSync(FIXTURE, 'utf8');
interface Doc {
  imageWidth: number;
  imageHeight: number;
  fps: number;
  frames: { timestampMs: number; faceGeometry: { mesh: number[]; poseTransformMatrix: number[] }[] }[];
}
const doc = JSON.parse(text) as Doc;

describe('a tracked take (Face Mesh geometry) as a performance', () => {
  it('reads 468 metric points per frame: pose × mesh, centimetres to metres, the head in front of the camera', () => {
    const p = importPerformance(text, 'single_face.mediapipe.json');
    expect(p.frameCount).toBe(72);
    expect(p.pointNames).toHaveLength(468);
    expect(p.layout).toBe('mediapipe-468');
    expect(p.fps).toBe(30);
    expect(p.conversion).toMatchObject({ sourceUnits: 'cm', metresPerUnit: 0.01, sourceUp: '+y', sourceForward: '+z' });
    const { mesh, poseTransformMatrix: m } = doc.frames[40].faceGeometry[0];
    for (const k of [1, 33, 263, 152]) {
      const [x, y, z] = mesh.slice(k * 3, k * 3 + 3);
      const expected = [0, 1, 2].map((r) => (m[r] * x + m[4 + r] * y + m[8 + r] * z + m[12 + r]) / 100);
      const at = (40 * 468 + k) * 3;
      expected.forEach((e, a) => expect(p.positions[at + a]).toBeCloseTo(e, 6));
    }
    // A face about 30 cm in front of the camera, its left eye (263) on +X, the chin below the nose.
    expect(p.positions[40 * 468 * 3 + 1 * 3 + 2]).toBeLessThan(-0.2);
    expect(p.positions[(40 * 468 + 263) * 3]).toBeGreaterThan(p.positions[(40 * 468 + 33) * 3]);
    expect(p.positions[(40 * 468 + 152) * 3 + 1]).toBeLessThan(p.positions[(40 * 468 + 1) * 3 + 1]);
    // Through the tracker's camera the face lands in the picture, the nose near the middle of this clip.
    const nose = projectToImage(p.camera!, p.positions[40 * 468 * 3 + 3], p.positions[40 * 468 * 3 + 4], p.positions[40 * 468 * 3 + 5])!;
    expect(nose[0]).toBeGreaterThan(0.3);
    expect(nose[0]).toBeLessThan(0.7);
    expect(nose[1]).toBeGreaterThan(0.3);
    expect(nose[1]).toBeLessThan(0.8);
  });

  it('writes what it reads: the tracker output round-trips to the same points (to the 10 µm it rounds to)', () => {
    const meshes = doc.frames.map((f) => Float32Array.from(f.faceGeometry[0].mesh));
    const poses = doc.frames.map((f) => Float32Array.from(f.faceGeometry[0].poseTransformMatrix));
    const again = trackedTakeJson({ name: 'single_face.mp4', width: 640, height: 360, fps: 30, frameTimes: Float64Array.from(doc.frames, (f) => f.timestampMs / 1000), meshes, poses });
    const a = importPerformance(text, 'a.json');
    const b = importPerformance(again, 'b.json');
    let worst = 0;
    for (let i = 0; i < a.positions.length; i++) worst = Math.max(worst, Math.abs(a.positions[i] - b.positions[i]));
    expect(worst).toBeLessThan(2e-5);
  });

  it('names the frames without a face as ranges', () => {
    expect(missingRanges([1, null, null, 1, null, 1, 1, null])).toEqual([[1, 2], [4, 4], [7, 7]]);
    expect(describeRanges([[1, 2], [4, 4]])).toBe('1–2, 4');
    expect(missingRanges([1, 1])).toEqual([]);
  });

  it('refuses a geometry frame with a short mesh or a broken pose, naming the frame and field', () => {
    const broken = JSON.parse(text) as Doc;
    broken.frames[3].faceGeometry[0].mesh.length = 30;
    expect(() => importPerformance(JSON.stringify(broken), 'short.json')).toThrow('short.json: field frames[3].faceGeometry[0].mesh, frame 3: mesh must hold 468 × 3 numbers, found 30');
    const pose = JSON.parse(text) as Doc;
    pose.frames[5].faceGeometry[0].poseTransformMatrix[2] = Number.NaN; // becomes null in JSON
    expect(() => importPerformance(JSON.stringify(pose), 'pose.json')).toThrow('pose.json: field frames[5].faceGeometry[0].poseTransformMatrix, frame 5: poseTransformMatrix must be 16 finite numbers (column-major)');
  });

  it('frames without a face come in missing, and the solve holds across them with finite curves', async () => {
    const gap = JSON.parse(text) as Doc;
    for (let t = 20; t <= 35; t++) gap.frames[t].faceGeometry = [];
    const p = importPerformance(JSON.stringify(gap), 'gap.json');
    const faceless = [...Array(72).keys()].filter((t) => p.positions.subarray(t * 468 * 3, (t + 1) * 468 * 3).every(Number.isNaN));
    expect(faceless).toEqual([...Array(16).keys()].map((i) => 20 + i));
    const dir = mkdtempSync(join(tmpdir(), 'glissoir-gap-'));
    writeFileSync(join(dir, 'gap.mediapipe.json'), JSON.stringify(gap));
    const out = join(dir, 'gap.curves.json');
    const spy = vi.spyOn(process.stdout, 'write').mockImplementation(() => true);
    let code: number;
    try {
      code = await solveCommand(['--rig', join(PUBLIC_RIGS, 'facecap.glb'), '--performance', join(dir, 'gap.mediapipe.json'), '--map', join(PUBLIC_RIGS, 'mediapipe468-facecap.map.json'), '--out', out]);
    } finally {
      spy.mockRestore();
    }
    expect(code).toBe(0);
    const curves = parseCurves(readFileSync(out, 'utf8'), 'gap.curves.json');
    expect(curves.frameCount).toBe(72);
    for (const s of curves.sliders) {
      expect(Array.from(s.values).every(Number.isFinite)).toBe(true);
      // Across the gap the values stay within what the frames either side of it span (held or blended).
      const lo = Math.min(s.values[19], s.values[36]) - 0.05;
      const hi = Math.max(s.values[19], s.values[36]) + 0.05;
      for (let t = 20; t <= 35; t++) {
        expect(s.values[t]).toBeGreaterThanOrEqual(lo);
        expect(s.values[t]).toBeLessThanOrEqual(hi);
      }
    }
  });
});
