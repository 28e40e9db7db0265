// `glissoir track` for real: the command run as a user runs it (bin/glissoir.mjs), Debian's Chromium tracking the
// first frames of the shortest shared clip with the app's tracker. Its take reads back through the performance
// importer, and its points are the app's: the fixture tracked in the app (fixtures/single_face.mediapipe.json,
// tracked before the glue lost its eval) to the last digit. A file Chromium cannot decode is refused by name.
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';
import { importPerformance } from '../performance/import-performance';

const ROOT = join(__dirname, '..', '..', '..');
const VIDEO = join(ROOT, '..', 'shared', 'data', 'video');
const FRAMES = 12;

async function glissoir(...args: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  try {
    const { stdout, stderr } = await promisify(execFile)(process.execPath, [join(ROOT, 'bin', 'glissoir.mjs'), ...args], { cwd: ROOT });
    return { code: 0, stdout, stderr };
  } catch (error) {
    const e = error as { code: number; stdout: string; stderr: string };
    return { code: e.code, stdout: e.stdout, stderr: e.stderr };
  }
}

interface Take {
  video: string;
  fps: number;
  frames: { timestampMs: number; faceGeometry: { mesh: number[]; poseTransformMatrix: number[] }[] }[];
}

describe('glissoir track', () => {
  it(`--tracker geometry tracks single_face.mp4 (first ${FRAMES} frames) into a take the importer reads, the same points as the app's tracker`, async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'glissoir-track-')), 'single_face.mediapipe.json');
    const run = await glissoir('track', join(VIDEO, 'single_face.mp4'), '--out', out, '--max-frames', String(FRAMES), '--tracker', 'geometry');
    expect(run.code, run.stderr).toBe(0);
    const report = JSON.parse(run.stdout) as { frames: number; faces: number; noFace: unknown[]; framesPerSecond: number; width: number; height: number; fps: number };
    expect(report).toMatchObject({ frames: FRAMES, faces: FRAMES, noFace: [], width: 640, height: 360, fps: 30 });
    expect(report.framesPerSecond).toBeGreaterThan(0);
    expect(run.stderr).toMatch(new RegExp(`tracked ${FRAMES} frames of single_face.mp4 in [\\d.]+ s \\([\\d.]+ frames/s\\); a face in ${FRAMES} \\(100.0%\\)`));
    const text = readFileSync(out, 'utf8');
    const p = importPerformance(text, 'single_face.mediapipe.json');
    expect(p).toMatchObject({ frameCount: FRAMES, layout: 'mediapipe-468', fps: 30 });
    expect(p.pointNames).toHaveLength(468);
    expect(p.positions.every((v) => Number.isFinite(v))).toBe(true);
    const app = JSON.parse(readFileSync(join(__dirname, '..', 'tracking', 'fixtures', 'single_face.mediapipe.json'), 'utf8')) as Take;
    const take = JSON.parse(text) as Take;
    expect(take.video).toBe('single_face.mp4');
    expect(take.frames).toEqual(app.frames.slice(0, FRAMES));
  });

  it(`tracks single_face.mp4 by default as refined landmarks, unprojected through the camera estimated for the take`, async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'glissoir-track-')), 'single_face.mediapipe.json');
    const run = await glissoir('track', join(VIDEO, 'single_face.mp4'), '--out', out, '--max-frames', String(FRAMES));
    expect(run.code, run.stderr).toBe(0);
    expect(JSON.parse(run.stdout)).toMatchObject({ tracker: 'refined', frames: FRAMES, faces: FRAMES, noFace: [] });
    const text = readFileSync(out, 'utf8');
    const take = JSON.parse(text) as { camera: { verticalFovDegrees: number; estimatedFrom: string }; frames: { faceLandmarks: unknown[][] }[] };
    expect(take.frames.every((f) => f.faceLandmarks[0].length === 468)).toBe(true);
    expect(take.camera.verticalFovDegrees).toBeGreaterThan(0);
    expect(take.camera.estimatedFrom).toContain('RMS misfit');
    const p = importPerformance(text, 'single_face.mediapipe.json');
    expect(p).toMatchObject({ frameCount: FRAMES, layout: 'mediapipe-468', fps: 30, camera: { imageWidth: 640, imageHeight: 360, verticalFovDegrees: take.camera.verticalFovDegrees } });
    expect(p.positions.every((v) => Number.isFinite(v))).toBe(true);
    const bad = await glissoir('track', join(VIDEO, 'single_face.mp4'), '--out', out, '--tracker', 'mesh');
    expect(bad.code).toBe(2);
    expect(bad.stderr).toContain('--tracker "mesh": expected refined or geometry');
  });

  it('refuses a file that is not a video, and one whose codec Chromium cannot decode, by name', async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'glissoir-track-')), 'x.json');
    const notVideo = await glissoir('track', join(ROOT, 'public', 'rigs', 'index.json'), '--out', out);
    expect(notVideo.code).toBe(1);
    expect(notVideo.stderr).toContain('glissoir track: index.json: not a video this browser (Chromium) can decode');
    const hevc = await glissoir('track', join(VIDEO, 'face_noface.mov'), '--out', out);
    expect(hevc.code).toBe(1);
    expect(hevc.stderr).toContain('glissoir track: face_noface.mov: its video is HEVC (H.265) (hvc1), which this browser (Chromium) cannot decode; re-encode it as H.264 MP4');
    const missing = await glissoir('track', join(VIDEO, 'no-such-clip.mp4'), '--out', out);
    expect(missing.code).toBe(1);
    expect(missing.stderr).toContain('glissoir track: no-such-clip.mp4: cannot read it (ENOENT)');
  });
});
