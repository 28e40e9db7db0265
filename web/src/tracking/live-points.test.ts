// Live mode's points are the take's (docs/tracking.md "Live"): a frame's refined landmarks through the live camera
// (live-points.ts) are the points the importer reads from a live recording's take (recording-take.ts, written as the
// offline tracker writes a video's) through the same camera, on real Face Landmarker output (the performance
// fixture's 478-landmark frames, the first 468 kept as the tracker keeps them).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { importPerformance } from '../performance/import-performance';
import { landmarkPerformance } from './live-points';
import { recordingTake } from './recording-take';
import { estimateTakeCamera } from './take-camera';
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

  it('are the points of the recording’s take through the same camera, which the take estimates on its frames as offline', () => {
    const table = { times: Float64Array.from(landmarks, (_, t) => t / fps), fps };
    const recorded = landmarks.map((l, index) => ({ index, time: index / fps, mesh: null, pose: null, landmarks: l }));
    const take = recordingTake('live.webm', width, height, table, recorded);
    const header = JSON.parse(take.json.slice(0, take.json.indexOf(',"frames"')) + '}') as { source: string; camera: { verticalFovDegrees: number } };
    expect(header.source).toMatch(/refined landmarks/);
    expect(take.points).toBe(`refined landmarks through a ${header.camera.verticalFovDegrees}° camera estimated on its frames`);
    // The take's camera is the offline tracker's estimate on the same frames (tracked-take.ts).
    expect(header.camera.verticalFovDegrees).toBe(estimateTakeCamera(landmarks, width, height).verticalFovDegrees);
    const read = importPerformance(take.json, 'live.mediapipe.json');
    const live = landmarkPerformance(landmarks, fps, width, height, header.camera.verticalFovDegrees, 'live');
    expect(read.frameCount).toBe(landmarks.length);
    expect(read.pointNames).toHaveLength(FACE_MESH_POINTS);
    let worst = 0;
    for (let i = 0; i < live.positions.length; i++) worst = Math.max(worst, Math.abs(live.positions[i] - read.positions[i]));
    console.log(`live points against the recording's take's (${landmarks.length} frames, camera ${header.camera.verticalFovDegrees}°): worst ${(worst * 1e6).toFixed(2)} µm`);
    expect(worst).toBeLessThan(1e-6); // float32 rounding: the same points
  });
});
