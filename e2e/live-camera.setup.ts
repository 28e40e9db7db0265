// Makes the live spec's fake camera (e2e/live-camera-file.ts) from the shared clip with Debian's ffmpeg (installed by
// scripts/setup.mjs), once: a file already made from the same clip and settings is kept.
import { test as setup, expect } from '@playwright/test';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, statSync } from 'node:fs';
import { dirname } from 'node:path';
import { LIVE_CAMERA_FILE, LIVE_CLIP } from './live-camera-file';

setup('the fake camera file from the shared clip', () => {
  const c = LIVE_CLIP;
  if (existsSync(LIVE_CAMERA_FILE) && statSync(LIVE_CAMERA_FILE).mtimeMs > statSync(c.source).mtimeMs) return;
  mkdirSync(dirname(LIVE_CAMERA_FILE), { recursive: true });
  const ffmpeg = spawnSync(
    'ffmpeg',
    ['-y', '-loglevel', 'error', '-ss', String(c.start), '-t', String(c.seconds), '-i', c.source, '-vf', `scale=${c.width}:${c.height},fps=${c.fps}`, '-pix_fmt', 'yuv420p', '-f', 'yuv4mpegpipe', LIVE_CAMERA_FILE],
    { encoding: 'utf8' },
  );
  if (ffmpeg.error) throw new Error(`ffmpeg did not run (${ffmpeg.error.message}): node scripts/setup.mjs installs Debian's ffmpeg`);
  expect(ffmpeg.status, ffmpeg.stderr).toBe(0);
  expect(statSync(LIVE_CAMERA_FILE).size).toBeGreaterThan(c.width * c.height * 1.5 * c.fps * (c.seconds - 1));
});
