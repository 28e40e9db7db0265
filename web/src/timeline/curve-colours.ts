// One stable colour per slider, as far apart from the colours before it as a dark background allows. Golden-angle
// hues alone repeat: 34 sliders apart they differ by 4.7° and two lightness levels do not separate every such pair,
// so jawOpen and a mouth slider 34 places on could be drawn alike. Instead, slider i takes, from a fixed set of
// readable colours, the one farthest (in OKLab, a perceptual space where distance is what the eye sees) from the
// colours of sliders 0…i−1: the first dozen are as distinct as colours get, and every later one is as far from all
// the others as the set allows. It depends on the index alone, never on which curves are shown.

export interface Rgb {
  r: number;
  g: number;
  b: number;
}

interface Candidate {
  lab: [number, number, number];
  css: string;
}

/** OKLab (Björn Ottosson, 2020) → linear sRGB. */
function oklabToLinearSrgb(L: number, a: number, b: number): [number, number, number] {
  const l = (L + 0.3963377774 * a + 0.2158037573 * b) ** 3;
  const m = (L - 0.1055613458 * a - 0.0638541728 * b) ** 3;
  const s = (L - 0.0894841775 * a - 1.291485548 * b) ** 3;
  return [
    4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s,
    -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s,
    -0.0041960863 * l - 0.7034186147 * m + 1.707614701 * s,
  ];
}

function encodeSrgb(c: number): number {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055;
}

/** Light enough to read on the timeline's dark grey, saturated enough to tell apart; only colours sRGB can show. */
function candidates(): Candidate[] {
  const out: Candidate[] = [];
  for (const L of [0.62, 0.7, 0.78, 0.86]) {
    for (const C of [0.07, 0.12, 0.17]) {
      for (let hue = 0; hue < 360; hue += 7.5) {
        const a = C * Math.cos((hue * Math.PI) / 180);
        const b = C * Math.sin((hue * Math.PI) / 180);
        const rgb = oklabToLinearSrgb(L, a, b);
        if (rgb.some((v) => v < 0 || v > 1)) continue;
        const [r, g, bl] = rgb.map((v) => Math.round(encodeSrgb(v) * 255));
        out.push({ lab: [L, a, b], css: `rgb(${r} ${g} ${bl})` });
      }
    }
  }
  return out;
}

let pool: Candidate[] | null = null;
/** The colours given so far, in slider order, and each candidate's distance to the nearest of them. */
const given: Candidate[] = [];
let nearest: Float64Array | null = null;

function distance(p: Candidate['lab'], q: Candidate['lab']): number {
  return Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
}

function giveNext(): void {
  pool ??= candidates();
  nearest ??= new Float64Array(pool.length).fill(Infinity);
  let best = 0;
  if (given.length === 0) {
    // Slider 0 (usually the first of the rig's list) gets a warm orange, then each next the farthest.
    const orange: Candidate['lab'] = [0.75, 0.07, 0.12];
    for (let i = 1; i < pool.length; i++) if (distance(pool[i].lab, orange) < distance(pool[best].lab, orange)) best = i;
  } else {
    for (let i = 1; i < pool.length; i++) if (nearest[i] > nearest[best]) best = i;
  }
  const chosen = pool[best];
  given.push(chosen);
  for (let i = 0; i < pool.length; i++) nearest[i] = Math.min(nearest[i], distance(pool[i].lab, chosen.lab));
}

/** The CSS colour of the slider at this index in the rig's slider list. */
export function sliderColour(slider: number): string {
  const index = Math.max(0, Math.floor(slider));
  pool ??= candidates();
  // More sliders than colours (a rig of hundreds): the sequence repeats, the hover label and solo tell them apart.
  const wrapped = index % pool.length;
  while (given.length <= wrapped) giveNext();
  return given[wrapped].css;
}

/** The OKLab coordinates of a slider's colour (for the tests' perceptual distances). */
export function sliderColourLab(slider: number): [number, number, number] {
  sliderColour(slider);
  return given[Math.max(0, Math.floor(slider)) % pool!.length].lab;
}
