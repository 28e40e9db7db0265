// The real face video with known eye states (docs/tracking.md): WolfgangLanger_Pexels.mp4 tracked by the app's
// tracker (`glissoir track`, Face Mesh in Debian's Chromium) into 468 points a frame, bound to facecap by the shipped
// map. Tracking takes a few minutes on this machine, so the take is tracked once and kept under build/tracked/,
// named by the video's SHA-256 (a changed clip is tracked again). Tracked with `--tracker geometry`, the face
// geometry its tests were measured on (docs/tracking.md "Tracker modes"). Node only: the tests that need it.
import { execFile } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, renameSync } from 'node:fs';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { parseMap } from '../correspondence/map-io';
import type { RigSpace } from '../domain/rig-space';
import { importPerformance } from '../performance/import-performance';
import { loadRig } from '../rig/load-rig';
import { buildRigSpace } from '../rig/rig-space-builder';
import { readArrayBuffer } from '../node/read-array-buffer';
import { PUBLIC_RIGS, REPO_ROOT, SHARED_DATA } from './facecap-ground-truth';
import { retargetPoints, type RetargetPoints } from './retarget-input';

export const PEXELS_VIDEO = join(SHARED_DATA, 'video', 'WolfgangLanger_Pexels.mp4');

/** Her eyes, looked at frame by frame (docs/tracking.md): shut, and wide open (frames inclusive). */
export const PEXELS_SHUT: [number, number][] = [[0, 136], [444, 471]];
export const PEXELS_OPEN: [number, number][] = [[148, 284], [290, 420]];

export interface PexelsTake {
  space: RigSpace;
  points: RetargetPoints;
  /** The tracked take's file (MediaPipe JSON with face geometry). */
  file: string;
}

/** The tracked take's path, tracking the clip first if no take of this video is kept yet. */
export async function trackedPexelsFile(): Promise<string> {
  const hash = createHash('sha256').update(readFileSync(PEXELS_VIDEO)).digest('hex').slice(0, 16);
  const dir = join(REPO_ROOT, 'build', 'tracked');
  const file = join(dir, `WolfgangLanger_Pexels.${hash}.mediapipe.json`);
  if (existsSync(file)) return file;
  mkdirSync(dir, { recursive: true });
  const partial = `${file}.partial.json`;
  try {
    await promisify(execFile)(process.execPath, [join(REPO_ROOT, 'bin', 'glissoir.mjs'), 'track', PEXELS_VIDEO, '--tracker', 'geometry', '--out', partial], { cwd: REPO_ROOT, maxBuffer: 1 << 26 });
  } catch (error) {
    const e = error as { stderr?: string; message: string };
    throw new Error(`tracking ${PEXELS_VIDEO} with glissoir track failed: ${e.stderr || e.message}`);
  }
  renameSync(partial, file);  // only a whole take is kept
  return file;
}

/** The tracked take bound to facecap by public/rigs/mediapipe468-facecap.map.json (`file`: a take of the clip one has). */
export async function loadPexelsTake(file?: string): Promise<PexelsTake> {
  file ??= await trackedPexelsFile();
  const { rig } = await loadRig(readArrayBuffer(join(PUBLIC_RIGS, 'facecap.glb')), 'facecap.glb');
  const mapFile = 'mediapipe468-facecap.map.json';
  const map = parseMap(readFileSync(join(PUBLIC_RIGS, mapFile), 'utf8'), mapFile);
  const performance = importPerformance(readFileSync(file, 'utf8'), 'WolfgangLanger_Pexels.mediapipe.json');
  const points = retargetPoints(performance, map, mapFile);
  return { space: buildRigSpace(rig, points.vertices), points, file };
}
