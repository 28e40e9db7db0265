// Which zones hold a slider back (issue 27): for a take solved with the defaults, each slider's pull from each zone
// over a frame range — the zone's residual projected on the slider's motion, g_z = Σ_{i in z} r_i · ∂x_i/∂s (r: the
// target posed onto the model by a rigid fit on every point, as the fast solve poses it (no scale), minus the model;
// the energy's gradient per zone), positive where the zone wants more of the slider, negative where less. At the
// solve's optimum the zones' pulls cancel up to the priors (the hold on what the map barely sees, the temporal
// model), so a slider left short of what its own zone asks is held by the other zones or by a prior.
// Then the points the slider moves most: the rig's motion at full weight beside the tracked motion between two
// frame ranges (posed on the upper face's rigid points), to see whether the tracker moves those points at all.
//
//   npx tsx scripts/zone-pull.ts RIG MAP TAKE FIRST-LAST SLIDER[,SLIDER…] [A-B C-D: tracked motion A-B minus C-D]
//
// docs/tracking.md "The eyes" gives what it showed (the ring around the eye against facecap's right blink).
import { solvedSession } from './diagnosis-session';

const [rigPath, mapPath, takePath, range, sliderList, moved, from] = process.argv.slice(2);
if (!rigPath || !mapPath || !takePath || !range || !sliderList) {
  console.error('usage: npx tsx scripts/zone-pull.ts RIG MAP TAKE FIRST-LAST SLIDER[,SLIDER…] [A-B C-D]');
  process.exit(2);
}
const parseRange = (s: string) => s.split('-').map(Number) as [number, number];
const [f0, f1] = parseRange(range);
const RIGID = [6, 168, 197, 195, 5, 4, 10, 151, 9, 8, 1, 2];
const { session, space, points, curves, N, K, idx, column, model, posed, rest0 } = await solvedSession(rigPath, mapPath, takePath);
const zoneOf = (k: number) => points.zoneNames[points.pointZone[k]];
const sliders = sliderList.split(',').filter((s) => {
  if (space.sliderNames.includes(s)) return true;
  console.error(`${rigPath}: no slider ${s} (skipped)`);
  return false;
});

const columns = new Map(sliders.map((s) => [s, column(s)!]));
const pull = new Map(sliders.map((s) => [s, new Map<string, number>()]));
const mean = new Map(sliders.map((s) => [s, 0]));
for (let t = f0; t <= f1; t++) {
  const m = model(t);
  const target = posed(t, m, undefined, false);
  if (!target) continue;
  for (const s of sliders) {
    const c = columns.get(s)!;
    const zones = pull.get(s)!;
    for (let k = 0; k < K; k++) {
      if (!Number.isFinite(target[3 * k])) continue;
      let g = 0;
      for (let q = 0; q < 3; q++) g += (target[3 * k + q] - m[3 * k + q]) * c[3 * k + q];
      zones.set(zoneOf(k), (zones.get(zoneOf(k)) ?? 0) + g / (f1 - f0 + 1));
    }
    mean.set(s, mean.get(s)! + curves[t * N + space.sliderNames.indexOf(s)] / (f1 - f0 + 1));
  }
}
console.log(`${takePath} frames ${f0}-${f1}: each zone's pull on each slider (+ more, − less; rig units²), the slider's mean`);
for (const s of sliders) {
  const zones = [...pull.get(s)!].filter(([, g]) => Math.abs(g) >= 5e-5).sort((a, b) => Math.abs(b[1]) - Math.abs(a[1]));
  console.log(`  ${s.padEnd(16)} mean ${mean.get(s)!.toFixed(3)} | ${zones.map(([z, g]) => `${z} ${g >= 0 ? '+' : ''}${g.toFixed(4)}`).join('  ')}`);
}

if (moved && from) {
  const rigid = RIGID.map(idx).filter((k) => k >= 0);
  const meanPosed = ([a, b]: [number, number]) => {
    const sum = new Float64Array(3 * K);
    let n = 0;
    for (let t = a; t <= b; t++) {
      const p = posed(t, rest0, rigid);
      if (!p) continue;
      n++;
      p.forEach((v, i) => (sum[i] += v));
    }
    return sum.map((v) => v / Math.max(1, n));
  };
  const [late, early] = [meanPosed(parseRange(moved)), meanPosed(parseRange(from))];
  const delta = late.map((v, i) => v - early[i]);
  const xyz = (a: ArrayLike<number>, k: number) => [0, 1, 2].map((q) => (a[3 * k + q] >= 0 ? ' ' : '') + a[3 * k + q].toFixed(3)).join(' ');
  for (const s of sliders) {
    const c = columns.get(s)!;
    const norm = (k: number) => Math.hypot(c[3 * k], c[3 * k + 1], c[3 * k + 2]);
    const top = [...Array(K).keys()].sort((a, b) => norm(b) - norm(a)).slice(0, 20);
    console.log(`${s}: the 20 points it moves most — the rig at full weight | tracked ${moved} minus ${from}`);
    for (const k of top) console.log(`  ${points.names[k].padEnd(6)} ${zoneOf(k).padEnd(10)} ${xyz(c, k)} | ${xyz(delta, k)}`);
  }
}
session.dispose();
