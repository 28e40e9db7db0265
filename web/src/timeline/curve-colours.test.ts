import { describe, expect, it } from 'vitest';
import { sliderColour, sliderColourLab } from './curve-colours';

function labDistance(p: number[], q: number[]): number {
  return Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
}

/** The previous scheme (golden-angle hue, two lightness levels), in OKLab via the browser-free sRGB formulas. */
function goldenAngleLab(slider: number): number[] {
  const hue = (35 + slider * 137.508) % 360;
  const light = (slider % 2 === 0 ? 62 : 72) / 100;
  const s = 0.7;
  const c = (1 - Math.abs(2 * light - 1)) * s;
  const x = c * (1 - Math.abs(((hue / 60) % 2) - 1));
  const m = light - c / 2;
  const [r1, g1, b1] = hue < 60 ? [c, x, 0] : hue < 120 ? [x, c, 0] : hue < 180 ? [0, c, x] : hue < 240 ? [0, x, c] : hue < 300 ? [x, 0, c] : [c, 0, x];
  const lin = [r1 + m, g1 + m, b1 + m].map((v) => (v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4));
  const l = Math.cbrt(0.4122214708 * lin[0] + 0.5363137044 * lin[1] + 0.0514459929 * lin[2]);
  const mm = Math.cbrt(0.2119034982 * lin[0] + 0.6806995451 * lin[1] + 0.1073969566 * lin[2]);
  const sh = Math.cbrt(0.0883024619 * lin[0] + 0.2817188376 * lin[1] + 0.6299787005 * lin[2]);
  return [
    0.2104542553 * l + 0.793617785 * mm - 0.0040720468 * sh,
    1.9779984951 * l - 2.428592205 * mm + 0.4505937099 * sh,
    0.0259040371 * l + 0.7827717662 * mm - 0.808675766 * sh,
  ];
}

function closestPair(count: number, lab: (i: number) => number[]): { distance: number; pair: [number, number] } {
  let best = { distance: Infinity, pair: [0, 0] as [number, number] };
  for (let i = 0; i < count; i++) for (let j = i + 1; j < count; j++) {
    const d = labDistance(lab(i), lab(j));
    if (d < best.distance) best = { distance: d, pair: [i, j] };
  }
  return best;
}

describe('slider colours', () => {
  it('gives each slider one colour, whatever was asked before', () => {
    const late = sliderColour(40);
    for (let i = 0; i < 52; i++) sliderColour(i);
    expect(sliderColour(40)).toBe(late);
    expect(sliderColour(0)).toMatch(/^rgb\(\d+ \d+ \d+\)$/);
  });

  it("keeps every pair of a 52-slider rig's colours apart, unlike the golden-angle hues", () => {
    const ours = closestPair(52, sliderColourLab);
    const golden = closestPair(52, goldenAngleLab);
    console.log(`closest pair of 52 colours (OKLab distance): ours ${ours.distance.toFixed(3)} (sliders ${ours.pair.join(', ')}), golden angle ${golden.distance.toFixed(3)} (sliders ${golden.pair.join(', ')})`);
    // 0.02 is about the smallest difference an eye tells apart side by side; curves are thin lines, so ask for more.
    expect(golden.distance).toBeLessThan(0.03);
    expect(ours.distance).toBeGreaterThan(0.055);
    // The first twelve, the ones a short selection shows, are far apart.
    expect(closestPair(12, sliderColourLab).distance).toBeGreaterThan(0.12);
    expect(new Set(Array.from({ length: 52 }, (_, i) => sliderColour(i))).size).toBe(52);
  });
});
