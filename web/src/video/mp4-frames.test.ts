import { describe, expect, it } from 'vitest';
import { readShared } from '../performance/test-data';
import { frameSeekTime, readVideoFrameTable, videoSeekPlan } from './mp4-frames';
import { videoFrameAt, videoTimeAt } from './video-sync';

// The three real clips (../shared/data/video, SOURCES.md). Their frame counts were read off the sample tables and
// agree with the durations SOURCES.md gives (19.69 s at 24000/1001, 2.42 s at 30).
describe('video frame tables from MP4 and QuickTime sample tables', () => {
  it('reads every frame of the Pexels clip at 23.976 fps', () => {
    const table = readVideoFrameTable(readShared('video/WolfgangLanger_Pexels.mp4'))!;
    expect(table.times.length).toBe(472);
    expect(table.fps).toBeCloseTo(24000 / 1001, 9);
    expect(table.times[0]).toBe(0);
    expect(table.times[471]).toBeCloseTo(471 * (1001 / 24000), 9);
  });

  it('reads the single-face clip at 30 fps', () => {
    const table = readVideoFrameTable(readShared('video/single_face.mp4'))!;
    expect(table.times.length).toBe(72);
    expect(table.fps).toBeCloseTo(30, 9);
  });

  it('reads the QuickTime clip, whose rate changes midway, with its composition offsets signed', () => {
    const table = readVideoFrameTable(readShared('video/face_noface.mov'))!;
    expect(table.times.length).toBe(169);
    const steps = Array.from(table.times.slice(1), (t, i) => t - table.times[i]);
    expect(Math.min(...steps)).toBeGreaterThan(0.01); // strictly increasing, no frame twice
    expect(table.times[168]).toBeLessThan(6.5);
    expect(new Set(steps.map((d) => Math.round(1 / d))).size).toBeGreaterThan(1);
  });

  it('seeks to the middle of each frame', () => {
    const table = readVideoFrameTable(readShared('video/single_face.mp4'))!;
    expect(frameSeekTime(table, 0)).toBeCloseTo(0.5 / 30, 12);
    expect(frameSeekTime(table, 71)).toBeCloseTo(71.5 / 30, 12);
  });

  it('plans the app\'s and the CLI\'s tracking alike: every frame of the file, or its first N, seeked mid-interval', () => {
    const table = readVideoFrameTable(readShared('video/WolfgangLanger_Pexels.mp4'))!;
    const plan = videoSeekPlan(table, 19.69, 0, 120);
    expect(plan.frames).toBe(table);
    expect(plan.seekTimes).toHaveLength(120);
    // Frame 105 (her hand at her face): seeked half a frame step after its start.
    expect(plan.seekTimes[105]).toBeCloseTo(105.5 * (1001 / 24000), 9);
    for (let i = 0; i < 120; i++) expect(plan.seekTimes[i]).toBe(frameSeekTime(table, i));
    expect(videoSeekPlan(table, 19.69, 0).seekTimes).toHaveLength(472);
    // No tables (a WebM): frames spaced at the given rate over the duration.
    const guessed = videoSeekPlan(null, 2, 30);
    expect(guessed.seekTimes).toHaveLength(60);
    expect(guessed.seekTimes[0]).toBeCloseTo(0.5 / 30, 12);
  });

  it('refuses what is not an MP4, and a file cut before its sample tables', () => {
    expect(readVideoFrameTable(new TextEncoder().encode('not a video at all').buffer)).toBeNull();
    const whole = readShared('video/single_face.mp4');
    expect(readVideoFrameTable(whole.slice(0, 1000))).toBeNull();
    expect(readVideoFrameTable(new ArrayBuffer(0))).toBeNull();
  });

  it('locks a take at the video rate frame for frame, and maps another rate by time, through the frame table', () => {
    const table = readVideoFrameTable(readShared('video/face_noface.mov'))!;
    const locked = { takeFps: table.fps, videoFps: table.fps, offsetFrames: 0, duration: 6.4, frameTimes: table.times };
    for (const f of [0, 50, 100, 168]) {
      expect(videoFrameAt(f, locked)).toBe(f);
      expect(videoTimeAt(f, locked)).toBeCloseTo(frameSeekTime(table, f), 12);
    }
    expect(videoFrameAt(169, locked)).toBeNull();
    expect(videoFrameAt(12, { ...locked, offsetFrames: 10 })).toBe(2);
    // A 120 fps take over it: take frame 600 is 5 s in, inside the video frame that starts at or before 5 s.
    const fast = { ...locked, takeFps: 120 };
    const at = videoFrameAt(600, fast)!;
    expect(table.times[at]).toBeLessThanOrEqual(5 + 1e-9);
    expect(table.times[at + 1]).toBeGreaterThan(5);
  });

  // Found by the readers' fuzz test (testing/readers.fuzz.test.ts): tables that put two frames at one time gave a
  // table with a repeated time, which would track one picture twice and seek between nothing.
  it('refuses tables that put two frames at one time (a zero time step)', () => {
    const bytes = new Uint8Array(readShared('video/single_face.mp4').slice(0));
    const at = Buffer.from(bytes).indexOf('stts');
    const view = new DataView(bytes.buffer);
    expect(view.getUint32(at + 8)).toBeGreaterThan(0); // entry count
    view.setUint32(at + 16, 0); // the first run's time step
    expect(readVideoFrameTable(bytes.buffer)).toBeNull();
  });
});
