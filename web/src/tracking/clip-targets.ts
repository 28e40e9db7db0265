// Issue 27's targets on WolfgangLanger_Pexels.mp4 solved with the defaults, no keys (docs/tracking.md, "The Pexels
// clip solved"): what the video shows, read frame by frame — her eyes shut over frames 0–136 (a hand at her face
// from about 96) and 444–471, wide open over 148–284, a broad, symmetric, open-mouthed laugh over 290–420 — as
// bounds on the solved curves. One definition for e2e/tracking.spec.ts and scripts/clip-targets.ts. Framework-free.

export type TargetRig = 'facecap' | 'rocketbox';

export interface ClipTarget {
  /** What is measured, e.g. "eyeBlink_L mean over 8–90 (shut)". */
  name: string;
  value: number;
  /** "≥ 0.5", "≤ 0.15". */
  bound: string;
  holds: boolean;
}

/** The frames (inclusive) each state is measured over: inside the video's ranges, clear of their edges. */
export const PEXELS_RANGES = {
  shut: [8, 90],
  shutTilted: [452, 471],
  open: [160, 280],
  laugh: [290, 420],
  jaw: [290, 380],
} as const satisfies Record<string, readonly [number, number]>;

export function meanOver(values: ArrayLike<number>, [a, b]: readonly [number, number]): number {
  let sum = 0;
  for (let f = a; f <= b; f++) sum += values[f];
  return sum / (b - a + 1);
}

function maxOver(values: ArrayLike<number>, [a, b]: readonly [number, number]): number {
  let m = -Infinity;
  for (let f = a; f <= b; f++) m = Math.max(m, values[f]);
  return m;
}

const atLeast = (name: string, value: number, bound: number): ClipTarget => ({ name, value, bound: `≥ ${bound}`, holds: value >= bound });
const atMost = (name: string, value: number, bound: number): ClipTarget => ({ name, value, bound: `≤ ${bound}`, holds: value <= bound });

/**
 * The targets of one rig. `curve(name)` gives a slider's solved values per frame (472 frames); `held` the number of
 * sliders the solve held as unseen.
 */
export function pexelsTargets(rig: TargetRig, curve: (name: string) => ArrayLike<number>, held: number): ClipTarget[] {
  const r = PEXELS_RANGES;
  const out: ClipTarget[] = [];
  for (const side of ['L', 'R']) {
    const blink = curve(`eyeBlink_${side}`);
    out.push(atLeast(`eyeBlink_${side} mean over ${r.shut.join('–')} (shut)`, meanOver(blink, r.shut), 0.5));
    out.push(atLeast(`eyeBlink_${side} mean over ${r.shutTilted.join('–')} (shut, head tilted)`, meanOver(blink, r.shutTilted), 0.5));
    out.push(atMost(`eyeBlink_${side} mean over ${r.open.join('–')} (open)`, meanOver(blink, r.open), 0.15));
  }
  const jaw = curve('jawOpen');
  if (rig === 'facecap') {
    const [sl, sr] = ['L', 'R'].map((side) => meanOver(curve(`mouthSmile_${side}`), r.laugh));
    out.push(atLeast(`mouthSmile_L mean over ${r.laugh.join('–')}`, sl, 0.4));
    out.push(atLeast(`mouthSmile_R mean over ${r.laugh.join('–')}`, sr, 0.4));
    out.push(atMost('|mouthSmile_L − mouthSmile_R| over the laugh', Math.abs(sl - sr), 0.15));
    out.push(atLeast(`jawOpen mean over ${r.jaw.join('–')}`, meanOver(jaw, r.jaw), 0.12));
    out.push(atMost('mouthFunnel max over the laugh', maxOver(curve('mouthFunnel'), r.laugh), 0.2));
    out.push(atMost('mouthPucker max over the laugh', maxOver(curve('mouthPucker'), r.laugh), 0.2));
    const all: [number, number] = [0, jaw.length - 1];
    out.push(atMost('jawLeft mean over the take', meanOver(curve('jawLeft'), all), 0.1));
    out.push(atMost('jawRight mean over the take', meanOver(curve('jawRight'), all), 0.1));
  } else {
    for (const side of ['L', 'R']) out.push(atLeast(`mouthCornerUp_${side} mean over ${r.laugh.join('–')}`, meanOver(curve(`mouthCornerUp_${side}`), r.laugh), 0.3));
    out.push(atLeast(`jawOpen mean over ${r.jaw.join('–')}`, meanOver(jaw, r.jaw), 0.12));
    out.push(atMost('sliders held unseen', held, 6));
  }
  return out;
}

/** single_face.mp4 (72 frames), read frame by frame: a man facing the camera, his face at rest over frames 0–19, a
 * broad, symmetric, toothy smile from about 22 to the end, his eyes open but for a blink at 26–28. */
export const SINGLE_FACE_RANGES = {
  rest: [0, 17],
  open: [0, 20],
  smile: [30, 71],
} as const satisfies Record<string, readonly [number, number]>;

/** The same kind of targets on single_face.mp4 (its curves: 72 frames). */
export function singleFaceTargets(rig: TargetRig, curve: (name: string) => ArrayLike<number>, held: number): ClipTarget[] {
  const r = SINGLE_FACE_RANGES;
  const out: ClipTarget[] = [];
  for (const side of ['L', 'R']) out.push(atMost(`eyeBlink_${side} mean over ${r.open.join('–')} (open)`, meanOver(curve(`eyeBlink_${side}`), r.open), 0.15));
  const smile = rig === 'facecap' ? 'mouthSmile' : 'mouthCornerUp';
  const least = rig === 'facecap' ? 0.4 : 0.3;
  const [sl, sr] = ['L', 'R'].map((side) => meanOver(curve(`${smile}_${side}`), r.smile));
  for (const side of ['L', 'R']) out.push(atMost(`${smile}_${side} mean over ${r.rest.join('–')} (at rest)`, meanOver(curve(`${smile}_${side}`), r.rest), 0.15));
  out.push(atLeast(`${smile}_L mean over ${r.smile.join('–')}`, sl, least));
  out.push(atLeast(`${smile}_R mean over ${r.smile.join('–')}`, sr, least));
  out.push(atMost(`|${smile}_L − ${smile}_R| over the smile`, Math.abs(sl - sr), 0.15));
  if (rig === 'facecap') {
    out.push(atMost('mouthFunnel max over the smile', maxOver(curve('mouthFunnel'), r.smile), 0.2));
    out.push(atMost('mouthPucker max over the smile', maxOver(curve('mouthPucker'), r.smile), 0.2));
  } else out.push(atMost('sliders held unseen', held, 6));
  return out;
}

/** One line per target: "✓ eyeBlink_L mean over 8–90 (shut) 0.62 (≥ 0.5)". */
export function describeTargets(targets: ClipTarget[]): string {
  return targets.map((t) => `${t.holds ? '✓' : '✗'} ${t.name} ${Number.isInteger(t.value) ? t.value : t.value.toFixed(3)} (${t.bound})`).join('\n');
}
