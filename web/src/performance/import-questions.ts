// What the app asks before a take lands when its file does not say it (docs/formats.md): which axis is up and which
// way the face looks, the length unit, the frame rate — each with a guess read off the points, so the user mostly
// confirms. The CLI takes the same answers as flags (--up, --forward, --units, --fps) and prints the same guesses.
// Framework-free.
import type { Performance } from '../domain/performance';
import { LENGTH_UNITS, METRES_PER_UNIT, SIGNED_AXES, type ImportOptions, type LengthUnit, type SignedAxis } from './import-options';
import { importPreview, type ImportPreview } from './import-preview';

export interface ImportQuestions {
  file: string;
  /** Asked when the file states no axes; the guess from the face's shape. */
  axes?: { up: SignedAxis; forward: SignedAxis; why: string };
  /** Asked when the file states no unit (a generic CSV) and the assumed metres make no face; the guess from its size. */
  units?: { guess: LengthUnit; why: string };
  /** Asked when there is no rate at all (a generic CSV without a time column). */
  fps?: { guess: number };
  /** The points to preview the answers on (axes or unit asked): their means in the file's axes and units. */
  preview?: ImportPreview;
  /** Metres per file unit as imported (the unit the preview's numbers are in). */
  importedUnits?: LengthUnit;
}

/** The answers, as import options (what the CLI's flags give). */
export type ImportAnswers = Pick<ImportOptions, 'up' | 'forward' | 'units' | 'fps'>;

const NO_RATE = /no frame rate/;
/** A face, chin to crown of the markers, is about this tall; the unit guess brings the points nearest to it. */
const TYPICAL_FACE_METRES = 0.2;

/**
 * What to ask after an import of `file` with `asked` (null: nothing to ask). `performance`: the take as imported
 * (null when the import failed with `error`). Only what the file leaves open and the user has not answered yet.
 */
export function importQuestions(file: string, performance: Performance | null, error: string | null, asked: ImportOptions): ImportQuestions | null {
  const q: ImportQuestions = { file };
  if (!performance) {
    if (error && NO_RATE.test(error) && asked.fps === undefined) q.fps = { guess: 30 };
    return q.fps ? q : null;
  }
  const c = performance.conversion;
  if (!c) return null;
  if (c.axesFrom === 'unknown' && !asked.up && !asked.forward) q.axes = guessAxes(performance);
  // A unit the file does not state is asked only when the assumed one makes an implausible face (20 m, 0.2 mm).
  if (c.unitsFrom === 'format' && c.format === 'generic-csv' && !asked.units) {
    const units = guessUnits(performance);
    if (units.guess !== c.sourceUnits) q.units = units;
  }
  if (!q.axes && !q.units) return null;
  q.preview = importPreview(performance);
  if (LENGTH_UNITS.includes(c.sourceUnits as LengthUnit)) q.importedUnits = c.sourceUnits as LengthUnit;
  return q;
}

/** Each point's mean over the take (file axes, metres as imported), NaN-free points only. */
function meanPoints(p: Performance): number[][] {
  const k = p.pointNames.length;
  const out: number[][] = [];
  for (let i = 0; i < k; i++) {
    const sum = [0, 0, 0];
    let n = 0;
    for (let t = 0; t < p.frameCount; t++) {
      const o = (t * k + i) * 3;
      const x = p.positions[o];
      if (!Number.isFinite(x)) continue;
      sum[0] += x;
      sum[1] += p.positions[o + 1];
      sum[2] += p.positions[o + 2];
      n++;
    }
    if (n > 0) out.push(sum.map((s) => s / n));
  }
  return out;
}

function extent(values: number[]): number {
  const s = [...values].sort((a, b) => a - b);
  const at = (q: number) => s[Math.min(s.length - 1, Math.max(0, Math.round(q * (s.length - 1))))];
  return at(0.95) - at(0.05); // robust to a stray marker
}

/**
 * The axes from the face's shape: forward along its thinnest extent (a face is wider and taller than deep), lateral
 * across its mirror symmetry, up the remaining one. Forward's sign: the face is convex, its middle (nose) ahead of
 * its sides. Up's sign: the upper face (brows, eyes, cheekbones) is wider than the lower (mouth, chin).
 */
export function guessAxes(p: Performance): { up: SignedAxis; forward: SignedAxis; why: string } {
  const pts = meanPoints(p);
  if (pts.length < 4) return { up: '+y', forward: '+z', why: 'too few points to read the face: the usual Y up, Z forward' };
  const ext = [0, 1, 2].map((a) => extent(pts.map((v) => v[a])));
  const mean = [0, 1, 2].map((a) => pts.reduce((s, v) => s + v[a], 0) / pts.length);
  // Forward: the thinnest extent. Of the other two, lateral is the one the face is mirror-symmetric across (markers
  // come in left/right pairs): mirrored along it, the points land on one another. The height of the face is no
  // guide: 68 landmarks (brows to chin) are wider than tall, a marker set with forehead markers taller than wide.
  const f = [0, 1, 2].sort((a, b) => ext[a] - ext[b])[0];
  const [a0, a1] = [0, 1, 2].filter((a) => a !== f);
  const asymmetry = (a: number) => {
    let sum = 0;
    for (const v of pts) {
      const m = [...v];
      m[a] = 2 * mean[a] - v[a];
      let best = Infinity;
      for (const w of pts) best = Math.min(best, (m[0] - w[0]) ** 2 + (m[1] - w[1]) ** 2 + (m[2] - w[2]) ** 2);
      sum += Math.sqrt(best);
    }
    return sum / pts.length;
  };
  const l = asymmetry(a0) <= asymmetry(a1) ? a0 : a1;
  const u = l === a0 ? a1 : a0;
  // depth = a + b * lateral^2: b < 0 when the sides are further back along +f, i.e. the face looks toward +f.
  const ls = pts.map((v) => (v[l] - mean[l]) ** 2);
  const ds = pts.map((v) => v[f] - mean[f]);
  const lm = ls.reduce((s, x) => s + x, 0) / ls.length;
  const cov = ls.reduce((s, x, i) => s + (x - lm) * ds[i], 0);
  const forwardSign = cov <= 0 ? '+' : '-';
  // The lateral spread above and below the middle height.
  const spread = (above: boolean) => {
    const side = pts.filter((v) => (v[u] > mean[u]) === above).map((v) => v[l]);
    return side.length > 1 ? extent(side) : 0;
  };
  const upSign = spread(true) >= spread(false) ? '+' : '-';
  const name = (a: number) => 'xyz'[a];
  return {
    up: `${upSign}${name(u)}` as SignedAxis,
    forward: `${forwardSign}${name(f)}` as SignedAxis,
    why: `the face is thinnest along ${name(f)} and mirror-symmetric across ${name(l)}`,
  };
}

/** The unit that makes the face about 20 cm tall. */
export function guessUnits(p: Performance): { guess: LengthUnit; why: string } {
  const pts = meanPoints(p);
  const metresPerFileUnit = p.conversion?.metresPerUnit ?? 1;
  const tallest = pts.length ? Math.max(...[0, 1, 2].map((a) => extent(pts.map((v) => v[a])))) / metresPerFileUnit : 0;
  let best: LengthUnit = 'm';
  for (const u of LENGTH_UNITS) {
    if (Math.abs(Math.log((tallest * METRES_PER_UNIT[u]) / TYPICAL_FACE_METRES)) < Math.abs(Math.log((tallest * METRES_PER_UNIT[best]) / TYPICAL_FACE_METRES))) best = u;
  }
  return { guess: best, why: `the points span ${Number(tallest.toPrecision(3))} file units` };
}

/** Whether the answers are usable: up and forward on different axes, a positive rate. Null, or the problem. */
export function answersProblem(a: ImportAnswers): string | null {
  if (a.up && a.forward && a.up[1] === a.forward[1]) return `up ${a.up} and forward ${a.forward} must be different axes`;
  if (a.fps !== undefined && !(a.fps > 0 && Number.isFinite(a.fps))) return 'the frame rate must be a positive number';
  if (a.up && !SIGNED_AXES.includes(a.up)) return `unknown axis ${a.up}`;
  return null;
}

/** The questions' guesses as the CLI's flags ("--up +z --forward -y"), what the app's dialog fills in. */
export function suggestedFlags(q: ImportQuestions): string {
  const flags: string[] = [];
  if (q.axes) flags.push(`--up ${q.axes.up}`, `--forward ${q.axes.forward}`);
  if (q.units) flags.push(`--units ${q.units.guess}`);
  if (q.fps) flags.push(`--fps ${q.fps.guess}`);
  return flags.join(' ');
}
