// The re-solve after keys taught, on a real take: the shipped OpenFace demo take (public/rigs/openface-test.csv, 68
// tracked points with a tracker's glitches) on facecap, played forwards and backwards to 600 frames as the app's long
// take is, the defaults' solve (actor neutral, robust points, the directional model and its sweeps), then keys that
// teach and the take re-solved as the worker does (fast-solve-steps.ts resolveSteps). The sweeps of a first solve
// start each frame's robust weights from its own residual (SolveOptions::warm_resolve); after teach they must not:
// the taught face moved the targets, the old residual rejected points that now fit, and the re-solve ran 1.4-2.8x
// the Gauss-Newton iterations of the path before (and as much longer in the app: 12 s for 5,220 frames).
import { readFileSync } from 'node:fs';
import { beforeAll, expect, it } from 'vitest';
import { parseMap } from '../correspondence/map-io';
import { importPerformance } from '../performance/import-performance';
import { readArrayBuffer } from '../node/read-array-buffer';
import { loadRig } from '../rig/load-rig';
import { buildRigSpace } from '../rig/rig-space-builder';
import type { RigSpace } from '../domain/rig-space';
import { fastSolveSteps, resolveParts, resolveSteps, runFastSolveStep } from './fast-solve-steps';
import { DEFAULT_TEACH_MODE, SOLVE_DEFAULTS, type GlissoirApi } from './glissoir-api';
import { retargetPoints, type RetargetPoints } from './retarget-input';
import { prepareIdentity, setUpSession } from './solve-take';
import { loadGlissoirNode } from './wasm-node';

const FRAMES = 600;
let api: GlissoirApi;
let space: RigSpace;
let points: RetargetPoints;

beforeAll(async () => {
  api = await loadGlissoirNode();
  const { rig } = await loadRig(readArrayBuffer('public/rigs/facecap.glb'), 'facecap.glb');
  const map = parseMap(readFileSync('public/rigs/openface68-facecap.map.json', 'utf8'), 'openface68-facecap.map.json');
  const take = importPerformance(readArrayBuffer('public/rigs/openface-test.csv'), 'openface-test.csv');
  const stride = take.pointNames.length * 3;
  const period = 2 * (take.frameCount - 1);
  const positions = new Float32Array(FRAMES * stride);
  for (let t = 0; t < FRAMES; t++) {
    const k = t % period;
    const src = k < take.frameCount ? k : period - k;
    positions.set(take.positions.subarray(src * stride, (src + 1) * stride), t * stride);
  }
  const long = { ...take, frameCount: FRAMES, positions, frameNumbers: Int32Array.from({ length: FRAMES }, (_, t) => t + 1), times: Float64Array.from({ length: FRAMES }, (_, t) => t / take.fps) };
  points = retargetPoints(long, map, 'openface68-facecap.map.json');
  space = buildRigSpace(rig, points.vertices);
});

/** Solve, then three keys each taught and the take re-solved: the re-solves' Gauss-Newton iterations and the curves. */
function solveAndTeach(warm: boolean) {
  const s = api.createSession();
  try {
    setUpSession(s, space, points);
    s.estimateNeutral('actor');
    const settings = s.setSolveSettings({ ...SOLVE_DEFAULTS, method: 'fast' });
    s.setWarmResolve(warm);
    prepareIdentity(s, 'actor', settings);
    for (const step of fastSolveSteps(FRAMES, 250, s.smoothness(), settings.smoothSweeps)) runFastSolveStep(s, step);
    const n = space.sliderNames.length;
    const solved = s.curves('frame-major');
    const edits: [number, string, number][] = [[40, 'jawOpen', 0.15], [250, 'browInnerUp', 0.2], [450, 'mouthSmile_L', 0.25]];
    const iterations: number[] = [];
    for (const [frame, slider, change] of edits) {
      const values = solved.slice(frame * n, (frame + 1) * n);
      const j = space.sliderNames.indexOf(slider);
      values[j] = Math.min(1, values[j] + change);
      s.setCorrection(frame, values);
      const before = s.summary().iterations;
      expect(s.teach(DEFAULT_TEACH_MODE).resolve).toBe(true);
      for (const part of resolveParts(FRAMES)) {
        s.setResolvePart(part.first, part.count);
        for (const step of resolveSteps(part, 250, s.smoothness(), settings.smoothSweeps)) runFastSolveStep(s, step);
      }
      s.setResolvePart(0, 0);
      iterations.push(s.summary().iterations - before);
    }
    return { iterations, curves: s.curves('frame-major'), rejected: s.rejectedPoints().reduce((a, b) => a + b, 0), smoothness: s.smoothness() };
  } finally {
    s.dispose();
  }
}

it('after keys taught, the re-solve of a real take starts its robust weights from 1: no more iterations than the path before', () => {
  const before = solveAndTeach(false);
  const warm = solveAndTeach(true);
  let change = 0;
  for (let i = 0; i < warm.curves.length; i++) change = Math.max(change, Math.abs(warm.curves[i] - before.curves[i]));
  console.log(`re-solves after 1, 2, 3 keys on the OpenFace take (${FRAMES} frames, smoothness ${warm.smoothness.toFixed(4)}): ` +
    `${warm.iterations.join(', ')} Gauss-Newton iterations warm against ${before.iterations.join(', ')} on the path before; ` +
    `points rejected ${warm.rejected} against ${before.rejected}; curves within ${change.toExponential(2)}`);
  expect(warm.smoothness).toBeGreaterThan(0);  // the sweeps run: the case the warm weights are for
  expect(before.rejected).toBeGreaterThan(0);  // the robust rounds run
  for (let k = 0; k < warm.iterations.length; k++) expect(warm.iterations[k]).toBeLessThanOrEqual(1.05 * before.iterations[k]);
  expect(change).toBeLessThan(0.02);
});
