import { describe, expect, it } from 'vitest';
import { importPerformance } from './import-performance';
import { FIXTURE_IMAGE, mediapipeResultsFromOpenFace } from './mediapipe-fixture';
import { readSharedText } from './test-data';

const CSV = readSharedText('OpenFace_Test.csv');
const ROWS = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10];
const json = (noFace: number[] = []) => JSON.stringify(mediapipeResultsFromOpenFace(CSV, ROWS, noFace));

describe('MediaPipe Face Landmarker JSON (fixture made from OpenFace_Test.csv geometry)', () => {
  it('imports 478 landmarks a frame, scaled by the outer eye corners and turned Y up', () => {
    const p = importPerformance(json([4]), 'take.json');
    expect(p.frameCount).toBe(10);
    expect(p.pointNames).toHaveLength(478);
    expect(p.layout).toBe('mediapipe-478');
    expect(p.fps).toBe(30);
    expect(p.times[9]).toBeCloseTo(0.3, 9);
    expect(p.conversion).toMatchObject({ format: 'mediapipe-json', sourceUnits: 'image-width', sourceUp: '-y', sourceForward: '-z' });
    // Frame index 3 (row 4) had no face: every landmark missing, the others complete.
    const K = 478;
    const missing = [...Array(10).keys()].filter((t) => Number.isNaN(p.positions[t * K * 3]));
    expect(missing).toEqual([3]);
    // Outer eye corners 90 mm apart (the scale assumption), landmark 33 on the subject's right (-X).
    const d = (t: number, a: number, b: number) =>
      Math.hypot(...[0, 1, 2].map((i) => p.positions[(t * K + a) * 3 + i] - p.positions[(t * K + b) * 3 + i]));
    const eyes = [0, 1, 2, 4, 5, 6, 7, 8, 9].map((t) => d(t, 33, 263)).sort();
    expect(eyes[4]).toBeCloseTo(0.09, 6);
    expect(p.positions[33 * 3]).toBeLessThan(p.positions[263 * 3]);
    // The geometry is OpenFace's up to one uniform scale: chin–nose over eye–eye matches.
    const of = importPerformance(CSV, 'OpenFace_Test.csv');
    const e = (a: number, b: number) =>
      Math.hypot(...[0, 1, 2].map((i) => of.positions[a * 3 + i] - of.positions[b * 3 + i]));
    expect(d(0, 152, 1) / d(0, 33, 263)).toBeCloseTo(e(8, 30) / e(36, 45), 4);
    // Chin below nose tip after the Y flip.
    expect(p.positions[152 * 3 + 1]).toBeLessThan(p.positions[1 * 3 + 1]);
    // One image width is 400 mm of the OpenFace scene, rescaled by 90 mm over this subject's eye width (median frame).
    const ratio = p.conversion!.metresPerUnit / ((0.09 / e(36, 45)) * (FIXTURE_IMAGE.widthMm / 1000));
    expect(Math.abs(ratio - 1)).toBeLessThan(0.02);
  });

  it('unprojects through the take\'s camera when its header names one: metric, Y up, the eye corners 90 mm apart, the camera kept', () => {
    const withCamera = (camera: unknown) => JSON.stringify({ ...JSON.parse(json([4])), camera });
    const p = importPerformance(withCamera({ verticalFovDegrees: 30, estimatedFrom: 'test' }), 'take.json');
    expect(p.camera).toEqual({ imageWidth: FIXTURE_IMAGE.width, imageHeight: FIXTURE_IMAGE.height, verticalFovDegrees: 30 });
    expect(p.conversion).toMatchObject({ format: 'mediapipe-json', sourceUnits: 'cm', sourceUp: '+y', sourceForward: '+z' });
    const K = 478;
    const at = (t: number, k: number) => [0, 1, 2].map((i) => p.positions[(t * K + k) * 3 + i]);
    const eye = Math.hypot(...at(0, 33).map((v, i) => v - at(0, 263)[i]));
    expect(Math.abs(eye - 0.09)).toBeLessThan(0.003);
    expect(at(0, 152)[1]).toBeLessThan(at(0, 1)[1]); // chin below the nose tip
    expect(Number.isNaN(p.positions[3 * K * 3])).toBe(true); // the frame without a face stays missing
    // 0 is the weak-perspective reading, as without a camera.
    expect(importPerformance(withCamera({ verticalFovDegrees: 0 }), 'take.json').positions).toEqual(importPerformance(json([4]), 'take.json').positions);
    expect(() => importPerformance(withCamera({ verticalFovDegrees: 'wide' }), 'take.json')).toThrow(/camera\.verticalFovDegrees/);
  });

  it('takes a bare array of results with timestamps, and names what is wrong', () => {
    const whole = mediapipeResultsFromOpenFace(CSV, ROWS) as { frames: { faceLandmarks: { x: unknown }[][] }[] };
    expect(() => importPerformance(JSON.stringify(whole.frames), 'bare.json')).toThrow(
      'bare.json: field imageWidth: imageWidth and imageHeight (pixels) are needed to undo the normalisation',
    );
    whole.frames[2].faceLandmarks[0][17].x = 'left';
    expect(() => importPerformance(JSON.stringify(whole), 'bad.json')).toThrow(
      'bad.json: field frames[2].faceLandmarks[0][17], frame 2: a landmark needs numeric x, y and z',
    );
    expect(() => importPerformance('{"frames": [', 'cut.json')).toThrow(/^cut\.json: not JSON: /);
    expect(() => importPerformance('{"imageWidth": 640, "imageHeight": 480, "frames": []}', 'none.json')).toThrow(
      'none.json: field faceLandmarks: no frame with a face: cannot scale the landmarks',
    );
  });

  it('names a frame with the wrong landmark count', () => {
    const whole = mediapipeResultsFromOpenFace(CSV, ROWS) as { frames: { faceLandmarks: unknown[][] }[] };
    whole.frames[5].faceLandmarks[0].length = 468;
    expect(() => importPerformance(JSON.stringify(whole), 'short.json')).toThrow(
      'short.json: field frames[5].faceLandmarks[0], frame 5: expected 478 landmarks, found 468',
    );
  });
});

// Found by the readers' fuzz test (testing/readers.fuzz.test.ts).
describe('fuzz findings: MediaPipe JSON', () => {
  it('refuses a million entries that are not frames at the first, without allocating 478 points for each (took 47 s)', () => {
    const text = `{"imageWidth": 640, "imageHeight": 480, "frames": [${'0,'.repeat(1_000_000)}{"faceLandmarks": []}]}`;
    const start = performance.now();
    expect(() => importPerformance(text, 'million.json')).toThrow('million.json: field frames[0], frame 0: expected an object');
    expect(performance.now() - start).toBeLessThan(1000);
  });

  it('ignores an fps of 1e999 (Infinity once parsed) and takes the rate from the timestamps', () => {
    const whole = JSON.parse(json()) as { fps?: number };
    delete whole.fps;
    const text = JSON.stringify(whole).replace(/^\{/, '{"fps": 1e999, ');
    expect(importPerformance(text, 'inf.json').fps).toBe(30);
  });
});
