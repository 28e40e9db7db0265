// The fake camera the live spec's browser plays (playwright.config.ts project 'live-camera'): single_face.mp4 (2.4 s:
// she speaks, the jaw opens and closes, she blinks; its first frames near her rest face, which the live solve's
// first-second identity is taken from), made into a .y4m by Debian's ffmpeg in the set-up project
// (e2e/live-camera.setup.ts), which Chromium loops as its camera (--use-file-for-fake-video-capture). The Pexels
// clip was tried first: it has no rest face (eyes shut, then a laugh), and an identity taken from her laugh is a jaw
// that never opens (live jawOpen r -0.3 against the offline solve). 15 frames/s: Face Mesh tracks about 5 a second
// here, so more would only grow the file (640 × 360 × 1.5 bytes a frame).
import { join } from 'node:path';

export const LIVE_CLIP = { source: join(import.meta.dirname, '..', '..', 'shared', 'data', 'video', 'single_face.mp4'), start: 0, seconds: 2.4, fps: 15, width: 640, height: 360 };
export const LIVE_CAMERA_FILE = join(import.meta.dirname, '..', 'test-results', 'live-camera', `single-face-${LIVE_CLIP.start}-${LIVE_CLIP.seconds}s-${LIVE_CLIP.fps}fps.y4m`);
