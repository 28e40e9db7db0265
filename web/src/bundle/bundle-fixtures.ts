// Test fixtures for the bundle: a real project (the demo take sampled at 97 points, its shipped Rocketbox map,
// facecap's recorded curves over it, two keys) with the real rig and sidecar, take, map and the 19.7 s Pexels video.
// Node only (tests and the benchmark).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { applyLoadedMap, createMap } from '../correspondence/map-editor';
import { parseMap } from '../correspondence/map-io';
import { medianNeutral } from '../correspondence/neutral';
import { facecapRecordedHead, facecapTakeCurves } from '../export/test-fixtures';
import { importPerformance } from '../performance/import-performance';
import { sha256Hex } from '../project/content-hash';
import type { ProjectDocument } from '../project/project-document';
import { PUBLIC_RIGS, SHARED_DATA } from '../rig/testing/shared-rigs';
import { CORRECTION_DEFAULTS } from '../store/corrections-store';
import { SOLVE_DEFAULTS } from '../store/timeline-store';
import type { BundleContents, BundleFile } from './bundle-write';

export const VIDEO_PATH = join(SHARED_DATA, 'video', 'WolfgangLanger_Pexels.mp4');
const file = (dir: string, name: string): BundleFile => ({ name, bytes: new Uint8Array(readFileSync(join(dir, name))) });

export async function realBundleContents(): Promise<BundleContents> {
  const take = file(PUBLIC_RIGS, 'facecap-track-97.csv');
  const map = file(PUBLIC_RIGS, 'facecap97-rocketbox.map.json');
  const video = { name: 'WolfgangLanger_Pexels.mp4', bytes: new Uint8Array(readFileSync(VIDEO_PATH)) };
  const performance = importPerformance(take.bytes.buffer as ArrayBuffer, take.name);
  const fresh = createMap(performance, 'rocketbox_Female_Adult_01.glb', medianNeutral(performance));
  const editable = applyLoadedMap(fresh, parseMap(new TextDecoder().decode(map.bytes), map.name)).map;
  const solved = { ...facecapTakeCurves(), head: facecapRecordedHead() };
  const n = solved.sliderNames.length;
  const key = (frame: number, by: number) => ({ frame, values: solved.values.slice(frame * n, frame * n + n).map((v) => Math.min(1, v + by)) });
  const project: ProjectDocument = {
    rig: { kind: 'demo', id: 'rocketbox-bones', name: 'rocketbox_Female_Adult_01.glb', sha256: 'f'.repeat(64) },
    performance: { demo: 'facecap-track-97', performance },
    map: editable,
    solveSettings: { ...SOLVE_DEFAULTS, neutral: 'mean-zones', zoneWeights: { jaw: 2 }, neutralFrames: [3, 9] },
    corrections: { settings: { ...CORRECTION_DEFAULTS, widthFrames: 14 }, keys: [key(40, 0.25), key(200, 0.125)] },
    results: {
      solved,
      residuals: Float32Array.from({ length: solved.frameCount }, (_, t) => 0.001 + t * 1e-6),
      corrected: { values: solved.values.map((v) => Math.min(1, v + 0.1 / 3)), mask: Float32Array.from({ length: solved.frameCount }, (_, t) => (t > 35 && t < 45 ? 1 : 0)) },
    },
    video: { name: video.name, sha256: await sha256Hex(video.bytes), fps: 25, offsetFrames: -3, layout: 'overlay', opacity: 0.5 },
  };
  return {
    project,
    rig: file(PUBLIC_RIGS, 'rocketbox_Female_Adult_01.glb'),
    rigSidecar: file(PUBLIC_RIGS, 'rocketbox_Female_Adult_01.rig.json'),
    take,
    map,
    video,
    notes: 'fix the blinks around frame 40',
    createdBy: 'glissoir test',
    createdAt: '2026-12-18T10:00:00.000Z',
  };
}
