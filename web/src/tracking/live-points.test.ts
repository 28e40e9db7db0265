// Live mode's points are the take's (docs/tracking.md "Live"): a frame's refined landmarks through the live camera
// (live-points.ts) are the points the importer reads from a live recording's take (recording-take.ts, written as the
// offline tracker writes a video's, through the camera live mode solved through), on real Face Landmarker output (the performance
// fixture's 478-landmark frames, the first 468 kept as the tracker keeps them).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { importPerformance } from '../performance/import-performance';
import { landmarkPerformance } from './live-points';
import { recordingTake } from './recording-take';
import { CANDIDATE_FOVS, estimateTakeCamera } from './take-camera';
import { FACE_MESH_POINTS } from './tracker-protocol';

const doc = JSON.parse(readFileSync(join(__dirname, '..', 'performance', 'fixtures', 'openface-derived.mediapipe.json'), 'utf8')) as {
  imageWidth: number;
  imageHeight: number;
  fps: number;
  frames: { faceLandmarks: { x: number; y: number; z: number }[][] }[];
};

describe('live points (refined landmarks)', () => {
  const { imageWidth: width, imageHeight: height, fps } = doc;
  // The frames with a face (the tracker's with one: a frame without is missing in the take, and never solved live).
  const landmarks = doc.frames.filter((f) => f.faceLandmarks.length > 0).map((f) => Float32Array.from(f.faceLandmarks[0].slice(0, FACE_MESH_POINTS).flatMap((p) => [p.x, p.y, p.z])));

  const table = { times: Float64Array.from(landmarks, (_, t) => t / fps), fps };
  const header = (json: string) => JSON.parse(json.slice(0, json.indexOf(',"frames"')) + '}') as { source: string; camera: { verticalFovDegrees: number; estimatedFrom: string } };

  it('are the points of the recording’s take: the same landmarks through the same live camera', () => {
    // Live mode's camera, fixed on its first capture; here another candidate than the one all the frames would give,
    // so the take is seen to keep the live one.
    const offline = estimateTakeCamera(landmarks, width, height).verticalFovDegrees;
    const fov = CANDIDATE_FOVS.find((f) => f !== offline)!;
    const camera = { verticalFovDegrees: fov, from: 'estimated on its first 3 frames' };
    const recorded = landmarks.map((l, index) => ({ index, time: index / fps, mesh: null, pose: null, landmarks: l, camera }));
    const take = recordingTake('live.webm', width, height, table, recorded);
    const h = header(take.json);
    expect(h.source).toMatch(/refined landmarks/);
    expect(h.camera.verticalFovDegrees).toBe(fov);
    expect(h.camera.estimatedFrom).toBe("live mode's camera: estimated on its first 3 frames");
    expect(take.points).toBe(`refined landmarks through live mode's ${fov}° camera`);
    const read = importPerformance(take.json, 'live.mediapipe.json');
    const live = landmarkPerformance(landmarks, fps, width, height, fov, 'live');
    expect(read.frameCount).toBe(landmarks.length);
    expect(read.pointNames).toHaveLength(FACE_MESH_POINTS);
    let worst = 0;
    for (let i = 0; i < live.positions.length; i++) worst = Math.max(worst, Math.abs(live.positions[i] - read.positions[i]));
    console.log(`live points against the recording's take's (${landmarks.length} frames, live camera ${fov}°, all frames' estimate ${offline}°): worst ${(worst * 1e6).toFixed(2)} µm`);
    expect(worst).toBeLessThan(1e-6); // float32 rounding: the same points
  });

  it('a recording without a live camera (made before it was fixed) takes the estimate on its frames, as a video’s', () => {
    const recorded = landmarks.map((l, index) => ({ index, time: index / fps, mesh: null, pose: null, landmarks: l }));
    const take = recordingTake('live.webm', width, height, table, recorded);
    const fov = estimateTakeCamera(landmarks, width, height).verticalFovDegrees;
    expect(header(take.json).camera.verticalFovDegrees).toBe(fov);
    expect(take.points).toBe(`refined landmarks through a ${fov}° camera estimated on its frames`);
  });
});
