// One blink key on the Pexels take (issue 28 items 3 and 6; docs/corrections.md), every way of teaching in one run,
// without a browser: the take solved on facecap with the defaults, one key at FRAME (default 40) with every slider at
// the automatic solve and both blinks at 1, and the blinks' means over her shut and open frames per teach mode.
//
//   npx tsx scripts/pexels-blink-key.ts [TAKE.json] [FRAME] [CORRECTION_MODE]
//   (TAKE: a MediaPipe JSON of WolfgangLanger_Pexels.mp4 — `glissoir track`, or the e2e's
//    test-results/tracking/WolfgangLanger_Pexels.mediapipe.json, the refined tracker's; default: the face geometry's
//    take web/src/solver/pexels-take.ts keeps under build/tracked/)
import { teachAndResolve } from '../web/src/solver/correction-figures';
import { fastSolveSteps, runFastSolveStep } from '../web/src/solver/fast-solve-steps';
import { CORRECTION_MODES, DEFAULT_CORRECTION_MODE, TEACH_MODES, type CorrectionMode } from '../web/src/solver/glissoir-api';
import { loadPexelsTake, PEXELS_OPEN, PEXELS_SHUT } from '../web/src/solver/pexels-take';
import { prepareIdentity, setUpSession } from '../web/src/solver/solve-take';
import { loadGlissoirNode } from '../web/src/solver/wasm-node';

const [file, frameArg, modeArg] = process.argv.slice(2);
const frame = frameArg === undefined ? 40 : Number(frameArg);
const mode = (modeArg ?? DEFAULT_CORRECTION_MODE) as CorrectionMode;
if (!Number.isInteger(frame) || frame < 0 || !CORRECTION_MODES.includes(mode)) {
  console.error(`usage: npx tsx scripts/pexels-blink-key.ts [TAKE.json] [FRAME >= 0] [${CORRECTION_MODES.join('|')}]`);
  process.exit(2);
}
const api = await loadGlissoirNode();
const { space, points } = await loadPexelsTake(file);
const p = points.frameCount, n = space.sliderNames.length;
if (frame >= p) throw new Error(`${file ?? 'the Pexels take'}: frame ${frame} is past its ${p} frames`);
const session = api.createSession();
setUpSession(session, space, points);
session.estimateNeutral('actor');
const settings = session.setSolveSettings({});
prepareIdentity(session, 'actor', settings);
for (const step of fastSolveSteps(p, 500, session.smoothness(), settings.smoothSweeps)) runFastSolveStep(session, step);
const blinks = ['eyeBlink_L', 'eyeBlink_R'].map((name) => space.sliderNames.indexOf(name));
const mean = (v: Float64Array, j: number, [a, b]: [number, number]) => {
  let s = 0;
  for (let t = a; t <= b; t++) s += v[j * p + t];
  return s / (b - a + 1);
};
const row = (label: string, v: Float64Array) =>
  `| ${label.padEnd(12)} | ${[...PEXELS_SHUT, ...PEXELS_OPEN].map((r) => blinks.map((j) => mean(v, j, r).toFixed(3)).join(' / ')).join(' | ')} |`;
const auto = session.curves();
const key = Float64Array.from({ length: n }, (_, j) => auto[j * p + frame]);
for (const j of blinks) key[j] = 1;
session.setCorrectionMode(mode);
session.setCorrection(frame, key);
console.log(`${file ?? 'the face geometry take'}: ${p} frames, key at ${frame} (${mode}); eyeBlink_L / eyeBlink_R means`);
console.log(`| teach        | ${[...PEXELS_SHUT, ...PEXELS_OPEN].map((r) => r.join('–')).join(' | ')} |`);
console.log(row('no key', auto));
for (const teach of TEACH_MODES) {
  teachAndResolve(session, settings, teach);
  console.log(row(teach, session.blendedCurves().values));
}
session.dispose();
