// A take solved with the defaults (or the settings given as JSON), for the diagnostic scripts (lip-diagnosis.ts,
// zone-pull.ts): the rig, map and take loaded as `glissoir solve` loads them, the actor's identity estimated, every
// frame solved, and what the scripts read back — the model's neutral (the rig's rest plus the identity offset, eq.
// 3.17), the curves, the rig's displacement under one slider, and each frame's targets posed onto the model by a
// similarity fit.
import { existsSync, readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { parseMap } from '../web/src/correspondence/map-io';
import { importPerformance } from '../web/src/performance/import-performance';
import { loadRig, sidecarNameFor } from '../web/src/rig/load-rig';
import { buildRigSpace } from '../web/src/rig/rig-space-builder';
import { readArrayBuffer } from '../web/src/node/read-array-buffer';
import { retargetPoints } from '../web/src/solver/retarget-input';
import { loadGlissoirNode } from '../web/src/solver/wasm-node';
import { SOLVE_DEFAULTS, type SimilarityFit } from '../web/src/solver/glissoir-api';
import { setUpSession, prepareIdentity } from '../web/src/solver/solve-take';
import { fastSolveSteps, runFastSolveStep } from '../web/src/solver/fast-solve-steps';

export async function solvedSession(rigPath: string, mapPath: string, takePath: string, settingsJson?: string) {
  const sidecar = existsSync(sidecarNameFor(rigPath)) ? sidecarNameFor(rigPath) : undefined;
  const { rig } = await loadRig(readArrayBuffer(rigPath), basename(rigPath), sidecar ? { name: basename(sidecar), text: readFileSync(sidecar, 'utf8') } : undefined);
  const map = parseMap(readFileSync(mapPath, 'utf8'), basename(mapPath));
  const perf = importPerformance(readArrayBuffer(takePath), basename(takePath));
  const points = retargetPoints(perf, map, basename(mapPath));
  const space = buildRigSpace(rig, points.vertices);
  const api = await loadGlissoirNode();
  const session = api.createSession();
  setUpSession(session, space, points);
  session.estimateNeutral('actor');
  const settings = session.setSolveSettings({ ...SOLVE_DEFAULTS, ...(settingsJson ? JSON.parse(settingsJson) : {}) });
  const identity = prepareIdentity(session, 'actor', settings);
  const offset = session.identityOffset();
  const N = space.sliderNames.length;
  const K = points.names.length;
  const rest0 = session.evaluate(new Float64Array(N));
  // The model's neutral: the rig's rest plus the actor's identity offset (what the solve's expression is measured from).
  const rest = rest0.map((v, i) => v + offset[i]);
  for (const step of fastSolveSteps(points.frameCount, 500, session.smoothness(), settings.smoothSweeps)) runFastSolveStep(session, step);
  const curves = session.curves('frame-major');
  /** The point of MediaPipe landmark `lm` (named P<lm> by the take), or -1. */
  const idx = (lm: number) => points.names.indexOf(`P${lm}`);
  /** The rig's displacement under slider `name` at 1 (the others at 0), or null without that slider. */
  const column = (name: string) => {
    const j = space.sliderNames.indexOf(name);
    if (j < 0) return null;
    const s = new Float64Array(N);
    s[j] = 1;
    return session.evaluate(s).map((v, i) => v - rest0[i]);
  };
  /** The model's points at frame t: the solved sliders plus the identity offset. */
  const model = (t: number) => session.evaluate(curves.slice(t * N, (t + 1) * N)).map((v, i) => v + offset[i]);
  /** Frame t's targets posed onto `onto` by a similarity fit on the points `on` (all tracked ones when absent; scale
   *  fitted unless allowScale is false: a rigid pose, as the fast solve's), or null. */
  const posed = (t: number, onto: ArrayLike<number>, on?: number[], allowScale = true): Float64Array | null => {
    const a = session.targets(t);
    const ks = (on ?? [...Array(K).keys()]).filter((k) => k >= 0 && Number.isFinite(a[3 * k]));
    const pick = (p: ArrayLike<number>) => ks.flatMap((k) => [p[3 * k], p[3 * k + 1], p[3 * k + 2]]);
    const fit = api.fitSimilarity(pick(a), pick(onto), allowScale);
    return fit ? applyFit(fit, a) : null;
  };
  return { api, session, space, points, settings, identity, offset, rest0, rest, curves, N, K, idx, column, model, posed };
}

/** Every point of a (xyz triples) through the fit: s R x + t, R column-major (SimilarityFit). */
function applyFit(fit: SimilarityFit, a: ArrayLike<number>): Float64Array {
  const R = fit.rotation;
  const out = new Float64Array(a.length);
  for (let k = 0; k < a.length / 3; k++) {
    const x = a[3 * k], y = a[3 * k + 1], z = a[3 * k + 2];
    for (let r = 0; r < 3; r++) out[3 * k + r] = fit.scale * (R[r] * x + R[r + 3] * y + R[r + 6] * z) + fit.translation[r];
  }
  return out;
}
