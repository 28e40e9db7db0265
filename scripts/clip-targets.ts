// Issue 27's targets on the Pexels clip (web/src/tracking/clip-targets.ts) for solved curves, without a browser:
//
//   node bin/glissoir.mjs solve --rig public/rigs/facecap.glb --map public/rigs/mediapipe468-facecap.map.json \
//     --performance TAKE.json --out /tmp/facecap.curves.json
//   npx tsx scripts/clip-targets.ts facecap /tmp/facecap.curves.json   (single_face.mp4's take: single-face facecap …)
//   # Rocketbox: rocketbox_Female_Adult_01.glb, mediapipe468-rocketbox.map.json, then `rocketbox CURVES`
//
// Prints one line per target (✓ held, ✗ not) and a last line `met N / M`.
import { readFileSync } from 'node:fs';
import { describeTargets, pexelsTargets, singleFaceTargets, type TargetRig } from '../web/src/tracking/clip-targets';

const args = process.argv.slice(2);
const single = args[0] === 'single-face';
const [rig, path] = single ? args.slice(1) : args;
if ((rig !== 'facecap' && rig !== 'rocketbox') || !path) {
  console.error('usage: npx tsx scripts/clip-targets.ts [single-face] facecap|rocketbox CURVES.json (glissoir solve --out; the Pexels clip\'s targets, or single_face.mp4\'s)');
  process.exit(2);
}
const file = JSON.parse(readFileSync(path, 'utf8')) as { sliders: { name: string; values: number[] }[]; solve?: { unseenSliders?: unknown[] } };
const curve = (name: string) => {
  const s = file.sliders.find((x) => x.name === name);
  if (!s) throw new Error(`${path}: no slider ${name}`);
  return s.values;
};
const targets = (single ? singleFaceTargets : pexelsTargets)(rig as TargetRig, curve, file.solve?.unseenSliders?.length ?? 0);
console.log(describeTargets(targets));
console.log(`met ${targets.filter((t) => t.holds).length} / ${targets.length}`);
