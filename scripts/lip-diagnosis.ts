// Why a smile reads as a pucker (issue 27): the tracked lips over a frame range, against the rig's lips under each
// mouth slider, in rig space after the identity/neutral step (the session's targets, eq. 3.17), each frame's head
// pose taken off by a similarity fit on the rigid points.
//
//   npx tsx scripts/lip-diagnosis.ts RIG MAP TAKE FIRST-LAST [REST-FIRST-LAST] [solve settings as JSON]
//   (FROM_REST=1: the displacement measured from the rest range's mean instead of the model's neutral)
//
// Prints, per lip point: the mean tracked displacement from the model's neutral (the rig's rest plus the identity
// offset; x, y, z, rig units), the solve's fit there, the rig's displacement under the mouth sliders at full weight,
// the rest range's displacement and the identity offset; then a least-squares fit of the mean displacement on the
// mouth sliders with all three coordinates, the picture's two only, and depth only. docs/tracking.md "Why a smile
// reads as a pucker" gives what it showed.
import { basename } from 'node:path';
import { solvedSession } from './diagnosis-session';

const [rigPath, mapPath, takePath, range, restRange, flagsJson] = process.argv.slice(2);
const parseRange = (s: string) => s.split('-').map(Number) as [number, number];
const [f0, f1] = parseRange(range);
const OUTER = [61, 185, 40, 39, 37, 0, 267, 269, 270, 409, 291, 375, 321, 405, 314, 17, 84, 181, 91, 146];
const INNER = [78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308, 324, 318, 402, 317, 14, 87, 178, 88, 95];
const RIGID = [6, 168, 197, 195, 5, 4, 10, 151, 9, 8, 33, 263, 133, 362, 1, 2];
const SLIDERS = ['mouthSmile_L', 'mouthSmile_R', 'mouthPucker', 'mouthFunnel', 'jawOpen', 'jawLeft', 'jawRight', 'mouthStretch_L', 'mouthStretch_R', 'mouthUpperUp_L', 'mouthUpperUp_R', 'mouthLowerDown_L', 'mouthLowerDown_R', 'mouthClose', 'mouthRollUpper', 'mouthRollLower', 'mouthShrugUpper', 'mouthShrugLower', 'mouthDimple_L', 'mouthDimple_R', 'mouthPress_L', 'mouthPress_R', 'cheekSquint_L', 'cheekSquint_R', 'mouthLeft', 'mouthRight', 'mouthFrown_L', 'mouthFrown_R',
  'mouthCornerUp_L', 'mouthCornerUp_R', 'mouthCornerOut_L', 'mouthCornerOut_R'];

const { session, space, identity: id, offset, rest, curves, N, K, idx, column, model, posed: posedOnto } = await solvedSession(rigPath, mapPath, takePath, flagsJson);
const rigid = RIGID.map(idx).filter((k) => k >= 0);
const pick = (a: ArrayLike<number>, ks: number[]) => ks.flatMap((k) => [a[3 * k], a[3 * k + 1], a[3 * k + 2]]);
function meanDelta(a0: number, a1: number, which: 'target' | 'fit'): Float64Array {
  const sum = new Float64Array(3 * K), n = new Float64Array(K);
  for (let t = a0; t <= a1; t++) {
    // Each frame's target (and fit: already the model, no pose) posed onto the rig's rest by its rigid points.
    const p = which === 'target' ? posedOnto(t, rest, rigid) : model(t);
    if (!p) continue;
    for (let k = 0; k < K; k++) if (Number.isFinite(p[3 * k])) {
      for (let r = 0; r < 3; r++) sum[3 * k + r] += p[3 * k + r] - rest[3 * k + r];
      n[k]++;
    }
  }
  return sum.map((v, i) => v / Math.max(1, n[Math.floor(i / 3)]));
}
const tgtAbs = meanDelta(f0, f1, 'target');
const fit = meanDelta(f0, f1, 'fit');
const restT = restRange ? meanDelta(...parseRange(restRange), 'target') : null;
// With a rest range: the expression as the take shows it (smile range minus rest range), free of any identity.
const tgt = process.env.FROM_REST && restT ? tgtAbs.map((v, i) => v - restT[i]) : tgtAbs;
console.log(process.env.FROM_REST && restT ? 'tracked Δ: range minus the rest range' : 'tracked Δ: range minus the model neutral (rest + identity offset)');
const names = SLIDERS.filter((s) => space.sliderNames.includes(s));
const cols = Object.fromEntries(names.map((s) => [s, column(s)!]));
const meanSolved = Object.fromEntries(names.map((s) => {
  const j = space.sliderNames.indexOf(s);
  let m = 0;
  for (let t = f0; t <= f1; t++) m += curves[t * N + j];
  return [s, m / (f1 - f0 + 1)];
}));
const scale = Math.hypot(...pick(rest, [idx(33)]).map((v, i) => v - pick(rest, [idx(263)])[i]));
console.log(`take ${basename(takePath)} frames ${f0}-${f1}, identity ${id?.mode}, eye-corner width ${scale.toFixed(3)} rig units`);
console.log('mean solved:', Object.entries(meanSolved).filter(([, v]) => v > 0.02).map(([k, v]) => `${k} ${v.toFixed(3)}`).join(', '));
const f = (v: number) => (v >= 0 ? ' ' : '') + v.toFixed(3);
const show = ['mouthSmile_L', 'mouthSmile_R', 'mouthPucker', 'mouthFunnel', 'jawOpen', 'jawLeft'].filter((s) => cols[s]);
console.log(`lm   | tracked Δ x y z      | fit Δ                | ${show.map((s) => s.padEnd(20)).join(' | ')}${restT ? ' | rest-range Δ' : ''}`);
for (const lm of [...OUTER, ...INNER]) {
  const k = idx(lm);
  if (k < 0) continue;
  const v = (a: ArrayLike<number>) => [0, 1, 2].map((r) => f(a[3 * k + r])).join(' ');
  console.log(`${String(lm).padStart(4)} | ${v(tgt)} | ${v(fit)} | ${show.map((s) => v(cols[s])).join(' | ')}${restT ? ' | ' + v(restT) : ''} | off ${v(offset)}`);
}
// Least squares of the mean tracked lips on the mouth sliders (unbounded), by coordinate set.
const lips = [...OUTER, ...INNER].map(idx).filter((k) => k >= 0);
function lsq(coords: number[], cand: string[]): Record<string, number> {
  const rows: number[][] = [], rhs: number[] = [];
  for (const k of lips) for (const r of coords) {
    rows.push(cand.map((s) => cols[s][3 * k + r]));
    rhs.push(tgt[3 * k + r]);
  }
  const m = cand.length;
  const A = Array.from({ length: m }, (_, i) => Array.from({ length: m }, (_, j) => rows.reduce((a, row) => a + row[i] * row[j], 0) + (i === j ? 1e-9 : 0)));
  const b = cand.map((_, i) => rows.reduce((a, row, q) => a + row[i] * rhs[q], 0));
  // Gaussian elimination.
  for (let i = 0; i < m; i++) {
    let p = i;
    for (let q = i + 1; q < m; q++) if (Math.abs(A[q][i]) > Math.abs(A[p][i])) p = q;
    [A[i], A[p]] = [A[p], A[i]];
    [b[i], b[p]] = [b[p], b[i]];
    for (let q = i + 1; q < m; q++) {
      const c = A[q][i] / A[i][i];
      for (let j = i; j < m; j++) A[q][j] -= c * A[i][j];
      b[q] -= c * b[i];
    }
  }
  const x = new Array(m).fill(0);
  for (let i = m - 1; i >= 0; i--) x[i] = (b[i] - A[i].slice(i + 1).reduce((a, v, j) => a + v * x[i + 1 + j], 0)) / A[i][i];
  return Object.fromEntries(cand.map((s, i) => [s, x[i]]));
}
const cand = show;
for (const [label, coords] of [['xyz', [0, 1, 2]], ['xy (picture)', [0, 1]], ['z (depth)', [2]]] as const) {
  const x = lsq([...coords], cand);
  console.log(`lsq lips ${label.padEnd(13)}: ${Object.entries(x).map(([k, v]) => `${k} ${v.toFixed(3)}`).join(', ')}`);
}
session.dispose();
