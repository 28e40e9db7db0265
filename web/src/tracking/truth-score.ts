// Solved curves against the curves a rig was rendered with (the known truth through the chain, issue 27,
// docs/tracking.md): per slider group, the mean absolute weight error, the same for curves left at rest (what doing
// nothing scores), and the correlation with the truth over the sliders that move. Framework-free: the e2e spec
// (e2e/video-truth.spec.ts) and scripts/video-truth-score.ts share it.

/** Slider groups by name, first match wins (facecap's ARKit names and Rocketbox's sidecar names). */
export const TRUTH_GROUPS: readonly [string, RegExp][] = [
  ['jaw', /^jaw/],
  ['mouth/smile', /^mouth(Smile|Frown|Dimple|Stretch|Left|Right|Corner)/],
  ['lips/funnel-pucker', /^(mouth(Funnel|Pucker|Roll|Shrug|Close|UpperUp|LowerDown|Press)|upperLip|lowerLip)/],
  ['blinks/eyes', /^eye/],
  ['brows', /^brow/],
  ['cheeks/nose', /^(cheek|nose)/],
];

/** A slider's truth moves if its standard deviation over the frames is at least this (weight units). */
export const MOVING_STD = 0.05;

export interface Curves {
  sliderNames: string[];
  /** Frame-major, frames × sliders. */
  values: ArrayLike<number>;
  frames: number;
}

export interface GroupScore {
  group: string;
  sliders: number;
  /** Mean |solved − truth| over the group's sliders and every frame. */
  mae: number;
  /** The same with every slider left at its rest value: the solve should beat it. */
  restMae: number;
  /** Mean Pearson correlation over the group's sliders whose truth moves (NaN when none does). */
  correlation: number;
  moving: number;
}

export interface SliderScore {
  name: string;
  mae: number;
  correlation: number;
  truthStd: number;
}

export interface TruthScore {
  groups: GroupScore[];
  sliders: SliderScore[];
  /** Over every slider in a group. */
  overall: { mae: number; restMae: number; correlation: number };
}

function column(curves: Curves, name: string): Float64Array | null {
  const j = curves.sliderNames.indexOf(name);
  if (j < 0) return null;
  const n = curves.sliderNames.length;
  return Float64Array.from({ length: curves.frames }, (_, t) => curves.values[t * n + j]);
}

function mean(v: ArrayLike<number>): number {
  let s = 0;
  for (let i = 0; i < v.length; i++) s += v[i];
  return s / v.length;
}

function std(v: ArrayLike<number>): number {
  const m = mean(v);
  let s = 0;
  for (let i = 0; i < v.length; i++) s += (v[i] - m) ** 2;
  return Math.sqrt(s / v.length);
}

/** Pearson's r; 0 when the solved curve is flat (it says nothing about the truth's motion). */
export function correlation(a: ArrayLike<number>, b: ArrayLike<number>): number {
  const [ma, mb] = [mean(a), mean(b)];
  let [sab, saa, sbb] = [0, 0, 0];
  for (let i = 0; i < a.length; i++) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) ** 2;
    sbb += (b[i] - mb) ** 2;
  }
  return saa > 0 && sbb > 0 ? sab / Math.sqrt(saa * sbb) : 0;
}

/**
 * Scores `solved` against `truth` over the truth's sliders that belong to a group (sliders the solve lacks count as
 * left at rest). `rest` gives a slider's rest value (0 for facecap's weights).
 */
export function scoreAgainstTruth(truth: Curves, solved: Curves, rest: (name: string) => number = () => 0): TruthScore {
  if (truth.frames !== solved.frames) throw new Error(`truth-score: ${truth.frames} truth frames against ${solved.frames} solved`);
  const sliders: (SliderScore & { group: string; restMae: number })[] = [];
  for (const name of truth.sliderNames) {
    const group = TRUTH_GROUPS.find(([, pattern]) => pattern.test(name))?.[0];
    if (!group) continue;
    const t = column(truth, name)!;
    const r = rest(name);
    const s = column(solved, name) ?? new Float64Array(truth.frames).fill(r);
    let [e, e0] = [0, 0];
    for (let i = 0; i < t.length; i++) {
      e += Math.abs(s[i] - t[i]);
      e0 += Math.abs(r - t[i]);
    }
    sliders.push({ name, group, mae: e / t.length, restMae: e0 / t.length, correlation: correlation(s, t), truthStd: std(t) });
  }
  const summarise = (members: typeof sliders) => {
    const moving = members.filter((m) => m.truthStd >= MOVING_STD);
    return {
      mae: mean(members.map((m) => m.mae)),
      restMae: mean(members.map((m) => m.restMae)),
      correlation: moving.length ? mean(moving.map((m) => m.correlation)) : NaN,
      moving: moving.length,
    };
  };
  const groups = TRUTH_GROUPS.map(([group]) => {
    const members = sliders.filter((m) => m.group === group);
    return { group, sliders: members.length, ...summarise(members) };
  }).filter((g) => g.sliders > 0);
  const all = summarise(sliders);
  return {
    groups,
    sliders: sliders.map(({ name, mae, correlation, truthStd }) => ({ name, mae, correlation, truthStd })),
    overall: { mae: all.mae, restMae: all.restMae, correlation: all.correlation },
  };
}

/** The figures as a table, one line per group, then the overall line. */
export function formatTruthScore(label: string, score: TruthScore): string {
  const f = (v: number) => (Number.isFinite(v) ? v.toFixed(3) : '  —  ');
  const lines = [`${label}`, `  group                 sliders  MAE    (rest)  r (moving)`];
  for (const g of score.groups) lines.push(`  ${g.group.padEnd(22)}${String(g.sliders).padStart(4)}    ${f(g.mae)}  (${f(g.restMae)})  ${f(g.correlation)} (${g.moving})`);
  lines.push(`  ${'all'.padEnd(22)}${String(score.sliders.length).padStart(4)}    ${f(score.overall.mae)}  (${f(score.overall.restMae)})  ${f(score.overall.correlation)}`);
  return lines.join('\n');
}
