// Scores solved curves against the curves a rig was rendered with (docs/tracking.md, "Known truth through the
// chain"), the same figures e2e/video-truth.spec.ts prints, without a browser: the spec leaves the tracked take and
// the truth in test-results/video-truth/, `glissoir solve` solves the take again with whatever the solver is now,
// and this prints the error per slider group.
//
//   node bin/glissoir.mjs solve --rig public/rigs/facecap.glb --map public/rigs/mediapipe468-facecap.map.json \
//     --performance test-results/video-truth/facecap.rendered.mediapipe.json --out /tmp/facecap.curves.json
//   npx tsx scripts/video-truth-score.ts test-results/video-truth/facecap.truth.csv /tmp/facecap.curves.json
//
// The solved curves are a glissoir.curves JSON (`glissoir solve --out`) or a CSV like the truth's (frame, then one
// column per slider; the spec's NAME.solved.csv). Every slider's rest is taken as 0 (true of both demo rigs).
import { readFileSync } from 'node:fs';
import { formatTruthScore, scoreAgainstTruth, type Curves } from '../web/src/tracking/truth-score';

function readCurvesCsv(path: string): Curves {
  const [head, ...lines] = readFileSync(path, 'utf8').trim().split('\n');
  const sliderNames = head.split(',').slice(1);
  const values = lines.flatMap((line) => line.split(',').slice(1).map(Number));
  return { sliderNames, values, frames: lines.length };
}

function readCurvesJson(path: string): Curves {
  const file = JSON.parse(readFileSync(path, 'utf8')) as { frameCount: number; sliders: { name: string; values: number[] }[] };
  const sliderNames = file.sliders.map((s) => s.name);
  const values: number[] = [];
  for (let t = 0; t < file.frameCount; t++) for (const s of file.sliders) values.push(s.values[t]);
  return { sliderNames, values, frames: file.frameCount };
}

const [truthPath, solvedPath] = process.argv.slice(2);
if (!truthPath || !solvedPath) {
  console.error('usage: npx tsx scripts/video-truth-score.ts NAME.truth.csv SOLVED (glissoir.curves .json or .csv)');
  process.exit(2);
}
const truth = readCurvesCsv(truthPath);
const solved = solvedPath.endsWith('.json') ? readCurvesJson(solvedPath) : readCurvesCsv(solvedPath);
console.log(formatTruthScore(`${solvedPath} against ${truthPath} (MAE in weight units; rest: every slider left at rest)`, scoreAgainstTruth(truth, solved)));
