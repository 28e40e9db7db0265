// The fake camera the live spec's browser plays (playwright.config.ts project 'live-camera'): a stretch of the Pexels
// clip (her eyes shut, then open, then the laugh: docs/tracking.md), made into a .y4m by Debian's ffmpeg in the
// set-up project (e2e/live-camera.setup.ts), which Chromium loops as its camera
// (--use-file-for-fake-video-capture). 12 frames/s: Face Mesh tracks about 5 a second here, so more would only grow
// the file (640 × 360 × 1.5 bytes a frame).
import { join } from 'node:path';

export const LIVE_CLIP = { source: join(import.meta.dirname, '..', '..', 'shared', 'data', 'video', 'WolfgangLanger_Pexels.mp4'), start: 4.5, seconds: 11.5, fps: 12, width: 640, height: 360 };
export const LIVE_CAMERA_FILE = join(import.meta.dirname, '..', 'test-results', 'live-camera', `pexels-${LIVE_CLIP.start}-${LIVE_CLIP.seconds}s-${LIVE_CLIP.fps}fps.y4m`);
