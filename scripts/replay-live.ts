// Replays a live run in Node (e2e/live.spec.ts writes test-results/live/run.json: the capture's and the recording's
// points and both curves): the recording's offline solve with the defaults (checked against the run's), then live
// mode's stream begun on the same capture, with the rolling identity and with the capture's throughout, after W of
// the recording's frames streamed first (the clip as the stream saw it before R), for each W in --warm (default
// 0,10,20,30,45). Prints each curve's correlation with the offline solve and its mean (docs/tracking.md "Live").
// npx tsx scripts/replay-live.ts [run.json] [--warm 0,30]
import { readFileSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import type { Performance } from '../web/src/domain/performance';
import { parseMap } from '../web/src/correspondence/map-io';
import { loadRig, sidecarNameFor } from '../web/src/rig/load-rig';
import { buildRigSpace } from '../web/src/rig/rig-space-builder';
import { readArrayBuffer } from '../web/src/node/read-array-buffer';
import { PUBLIC_RIGS } from '../web/src/solver/facecap-ground-truth';
import { retargetPoints } from '../web/src/solver/retarget-input';
import { solveTake } from '../web/src/solver/solve-take';
import { SOLVE_DEFAULTS } from '../web/src/solver/glissoir-api';
import { beginLiveSolve, LiveStream, sameThreadEstimator } from '../web/src/solver/live-solve';
import { loadGlissoirNode } from '../web/src/solver/wasm-node';
import { correlation } from '../web/src/tracking/truth-score';

const args = process.argv.slice(2);
const warmAt = args.indexOf('--warm');
const warms = warmAt >= 0 ? args.splice(warmAt, 2)[1].split(',').map(Number) : [0, 10, 20, 30, 45];
const file = args[0] ?? 'test-results/live/run.json';
const d = JSON.parse(readFileSync(file, 'utf8'));
const api = await loadGlissoirNode();
const path = join(PUBLIC_RIGS, 'facecap.glb');
const sidecar = sidecarNameFor(path);
const { rig } = await loadRig(readArrayBuffer(path), 'facecap.glb', existsSync(sidecar) ? { name: 'facecap.rig.json', text: readFileSync(sidecar, 'utf8') } : undefined);
const MAP = 'mediapipe468-facecap.map.json';
const map = parseMap(readFileSync(join(PUBLIC_RIGS, MAP), 'utf8'), MAP);
const perf = (p: { pointNames: string[]; frameCount: number; positions: string }) => {
  const b = Buffer.from(p.positions, 'base64');
  const positions = new Float32Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength));
  // A camera's points (the solve weighs their depth as a tracker's); its picture's size does not enter the solve.
  const performance: Performance = { source: file, pointNames: p.pointNames, fps: 5, frameCount: p.frameCount, positions, frameNumbers: Int32Array.from({ length: p.frameCount }, (_, i) => i), times: Float64Array.from({ length: p.frameCount }, (_, i) => i / 5), camera: { imageWidth: 640, imageHeight: 360, verticalFovDegrees: 45 } };
  return performance;
};
const take = retargetPoints(perf(d.points.take), map, MAP);
const cap = retargetPoints(perf(d.points.capture), map, MAP);
const space = buildRigSpace(rig, take.vertices);
const names = space.sliderNames, n = names.length;
const SL = ['jawOpen', 'eyeBlink_L', 'eyeBlink_R'];
const off = solveTake(api, space, take, { neutral: 'actor', settings: SOLVE_DEFAULTS });
// solveTake's curves are slider-major; the run's and the stream's are frame-major.
const offline = new Float64Array(off.frameCount * n);
for (let j = 0; j < n; j++) for (let t = 0; t < off.frameCount; t++) offline[t * n + j] = off.curves[j * off.frameCount + t];
const col = (v: ArrayLike<number>, j: number, N = n) => Array.from({ length: take.frameCount }, (_, t) => v[t * N + j]);
/** Each of SL in `curves` (frame-major, N sliders named nm): its correlation with the offline solve and its mean. */
function report(label: string, curves: ArrayLike<number>, N = n, nm = names): void {
  const figures = SL.map((s) => {
    const c = col(curves, nm.indexOf(s), N);
    return `${s} r ${correlation(c, col(offline, names.indexOf(s))).toFixed(3)} mean ${(c.reduce((a, b) => a + b, 0) / c.length).toFixed(3)}`;
  });
  console.log(label, figures.join(' | '));
}
report('offline replay vs itself', offline);
report('offline in the run', d.offline, d.names.length, d.names);
// The live curves the run recorded (frame-major, SL only).
const liveArr = new Float64Array(take.frameCount * 3).fill(NaN);
for (const f of d.live) SL.forEach((s, i) => (liveArr[f.recorded * 3 + i] = f.sliders[s]));
report('live in the run', liveArr, 3, SL);
for (const mode of ['rolling', 'capture'] as const) {
  for (const warm of warms) {
    const session = api.createSession();
    const est = api.createSession();
    const lp = { pointCount: cap.names.length, positions: cap.positions, frameCount: cap.frameCount, pointZone: cap.pointZone, zoneNames: cap.zoneNames };
    beginLiveSolve(session, space, lp, false, mode, 'offPath');
    if (mode === 'rolling') beginLiveSolve(est, space, lp, false, mode, 'offPath');
    const stream = new LiveStream(session, mode === 'rolling' ? sameThreadEstimator(est) : null);
    const k = take.names.length;
    const out = new Float64Array(take.frameCount * n);
    const frame = (t: number) => take.positions.subarray(t * 3 * k, (t + 1) * 3 * k);
    // Between frames the estimator's answer (a resolved promise) is taken, as the live helper's would be.
    const turn = () => new Promise((resolve) => setTimeout(resolve, 0));
    // warm: frames before the recording (the take's frames cycled, as the live stream saw the clip before R).
    for (let w = 0; w < warm; w++) {
      stream.frame(frame(w % take.frameCount));
      await turn();
    }
    for (let t = 0; t < take.frameCount; t++) {
      out.set(stream.frame(frame(t)).sliders, t * n);
      await turn();
    }
    report(`live replay ${mode} warm ${warm} (${stream.reestimates.map((r) => r.appliedAt).join(',')})`, out);
    session.dispose();
    est.dispose();
  }
}
