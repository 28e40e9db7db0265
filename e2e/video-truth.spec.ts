// Known truth through the whole chain (issue 27 item 1, docs/tracking.md "Known truth through the chain"): the rig
// rendered in the browser with known slider curves (facecap with its recorded weights, Rocketbox with a range of
// motion), the frames tracked by Face Mesh through the tracker's own path, the take opened, bound by the shipped
// map and solved with the app's defaults (the Solve button), and the solve compared with the curves rendered: per
// slider group, the mean absolute weight error and the correlation, and the share of frames with a face. The
// accuracy figure for video, beside the clean-points figure (docs/solver.md). Everything measured is saved to
// test-results/video-truth/ (the tracked take, the truth and solved curves, the figures, a few frames) so it can be
// solved and scored again without a browser: scripts/video-truth-score.ts.
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { expect, test, type Page, callHook, watchConsole } from './support';
import { formatTruthScore, scoreAgainstTruth, type Curves, type TruthScore } from '../web/src/tracking/truth-score';

const OUT = 'test-results/video-truth';
/**
 * Another render variant to measure by hand, e.g. GLISSOIR_TRUTH_RENDER='{"lighting":"flat","material":"rig"}'
 * (viewer/rendered-take.ts RenderedTakeOptions); the bounds below hold for the default (studio light, skin material).
 */
const RENDER_OVERRIDE = JSON.parse(process.env.GLISSOIR_TRUTH_RENDER ?? '{}') as Record<string, unknown>;
/** The tracker mode to measure (tracking/tracker-protocol.ts TrackerMode), e.g. GLISSOIR_TRUTH_TRACKER=geometry;
 * absent: the app's default. */
const TRACKER = process.env.GLISSOIR_TRUTH_TRACKER;
const DATA = '../shared/data';

interface RenderedTakeResult {
  frames: number;
  found: number;
  missing: [number, number][];
  variant: string;
  json: string;
  fileName: string;
  opened: boolean;
  unknownSliders: string[];
  renderMilliseconds: number;
  trackMilliseconds: number;
  snapshots: { frame: number; png: string }[];
}
interface RenderRequest {
  sliderNames: string[];
  values: number[];
  frames: number;
  fps: number;
  headRotations: number[][] | null;
  snapshotFrames: number[];
  tracker?: string;
  fileName: string;
  render?: Record<string, unknown>;
}
interface SliderInfo {
  name: string;
  min: number;
  max: number;
  rest: number;
}

function readCsv(path: string): { names: string[]; rows: number[][] } {
  const [head, ...lines] = readFileSync(path, 'utf8').trim().split('\n');
  return { names: head.split(','), rows: lines.map((l) => l.split(',').map(Number)) };
}

/** facecap's recorded frames 60, 62, …, 298: its smiles, jaw opening, funnel and pucker, the left-eye blink, brows. */
const FACECAP_FRAMES = Array.from({ length: 120 }, (_, i) => 60 + 2 * i);

/** Its head rotation over those frames (grp_transform's quaternion), so the tracker's pose stage has work to do. */
function headRotations(frames: number[]): number[][] {
  const pose = readCsv(`${DATA}/facecap_pose.csv`);
  const q = ['qx', 'qy', 'qz', 'qw'].map((c) => pose.names.indexOf(`grp_transform.rotation.${c}`));
  return frames.map((f) => q.map((c) => pose.rows[f][c]));
}

function facecapTruth(): Curves {
  const weights = readCsv(`${DATA}/facecap_weights.csv`);
  const sliderNames = weights.names.slice(1);
  const values = FACECAP_FRAMES.flatMap((f) => weights.rows[f].slice(1));
  return { sliderNames, values, frames: FACECAP_FRAMES.length };
}

/**
 * Rocketbox's range of motion: 15 segments of 8 frames, each slider set from rest to its end of range and back
 * (0, 0.3, 0.65, 1, 1, 0.65, 0.3, 0 of the way), a few sliders at once, every segment starting and ending at rest.
 */
const ROCKETBOX_ROM: string[][] = [
  ['jawOpen'],
  ['mouthCornerUp_L', 'mouthCornerUp_R'],
  ['eyeBlink_L', 'eyeBlink_R'],
  ['browInnerUp_L', 'browInnerUp_R', 'browOuterUp_L', 'browOuterUp_R'],
  ['jawOpen', 'mouthCornerOut_L', 'mouthCornerOut_R'],
  ['mouthCornerDown_L', 'mouthCornerDown_R', 'browInnerDown_L', 'browInnerDown_R'],
  ['eyeBlink_L'],
  ['mouthCornerIn_L', 'mouthCornerIn_R'],
  ['upperLipUp', 'lowerLipDown'],
  ['jawLeft', 'eyeBlink_R'],
  ['jawRight', 'browOuterDown_L', 'browOuterDown_R'],
  ['cheekRaise_L', 'cheekRaise_R', 'mouthCornerUp_L', 'mouthCornerUp_R'],
  ['cheekPuff_L', 'cheekPuff_R'],
  ['noseWrinkle', 'upperLipRaise_L', 'upperLipRaise_R'],
  ['upperLipDown', 'lowerLipUp', 'jawOpen'],
];
const RAMP = [0, 0.3, 0.65, 1, 1, 0.65, 0.3, 0];

function rangeOfMotion(sliders: SliderInfo[]): Curves {
  const sliderNames = sliders.map((s) => s.name);
  const frames = ROCKETBOX_ROM.length * RAMP.length;
  const values: number[] = [];
  for (const group of ROCKETBOX_ROM) {
    for (const a of RAMP) {
      for (const s of sliders) values.push(group.includes(s.name) ? s.rest + a * (s.max - s.rest) : s.rest);
    }
  }
  for (const group of ROCKETBOX_ROM) for (const name of group) expect(sliderNames, `ROM slider ${name}`).toContain(name);
  return { sliderNames, values, frames };
}

async function renderAndTrack(page: Page, request: RenderRequest): Promise<RenderedTakeResult> {
  return callHook(page, null, (g: { trackRenderedTake(r: RenderRequest): Promise<RenderedTakeResult> }, r: RenderRequest) => g.trackRenderedTake(r), request);
}

async function solvedCurves(page: Page): Promise<Curves> {
  const sliderNames = await callHook(page, 'timeline', (t: { sliderNames(): string[] }) => t.sliderNames());
  const values = await callHook(page, 'timeline', (t: { curvesSnapshot(): number[] }) => t.curvesSnapshot());
  return { sliderNames, values, frames: values.length / sliderNames.length };
}

function curvesCsv(c: Curves): string {
  const n = c.sliderNames.length;
  const rows = Array.from({ length: c.frames }, (_, t) => [t, ...Array.from({ length: n }, (_, j) => +Number(c.values[t * n + j]).toFixed(5))].join(','));
  return `frame,${c.sliderNames.join(',')}\n${rows.join('\n')}\n`;
}

/** Renders, tracks, solves and scores one rig; saves everything under test-results/video-truth/NAME.*. */
async function measure(page: Page, name: string, truth: Curves, rest: (slider: string) => number, heads: number[][] | null, render?: Record<string, unknown>): Promise<{ score: TruthScore; track: RenderedTakeResult; seconds: Record<string, number> }> {
  mkdirSync(OUT, { recursive: true });
  const started = Date.now();
  const track = await renderAndTrack(page, {
    sliderNames: truth.sliderNames,
    values: Array.from(truth.values),
    frames: truth.frames,
    fps: 15,
    headRotations: heads,
    snapshotFrames: [0, Math.floor(truth.frames / 3), Math.floor((2 * truth.frames) / 3)],
    fileName: `${name}.rendered.mediapipe.json`,
    render: { ...render, ...RENDER_OVERRIDE },
    ...(TRACKER ? { tracker: TRACKER } : {}),
  });
  const tracked = Date.now();
  writeFileSync(`${OUT}/${name}.rendered.mediapipe.json`, track.json);
  writeFileSync(`${OUT}/${name}.truth.csv`, curvesCsv(truth));
  for (const s of track.snapshots) writeFileSync(`${OUT}/${name}-frame${s.frame}.png`, Buffer.from(s.png.split(',')[1], 'base64'));
  const share = track.found / track.frames;
  console.log(`${name}: rendered ${track.frames} frames (${track.variant}) in ${(track.renderMilliseconds / 1000).toFixed(1)} s, tracked in ${(track.trackMilliseconds / 1000).toFixed(1)} s; a face in ${track.found} (${(100 * share).toFixed(1)}%)${track.missing.length ? `, none in ${JSON.stringify(track.missing)}` : ''}`);
  expect(track.unknownSliders).toEqual([]);
  // Face Mesh finds the rendered face: a chain whose renderer or tracker broke finds none.
  expect(share, `${name}: share of rendered frames with a face (${track.variant})`).toBeGreaterThanOrEqual(0.95);
  expect(track.opened).toBe(true);
  await expect(page.getByTestId('performance-status')).toContainText(`${track.fileName}: 468 points, ${truth.frames} frames`, { timeout: 30_000 });
  await expect(page.getByTestId('bound-count')).toHaveText('468 / 468 bound', { timeout: 30_000 });

  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 300_000 });
  const solvedAt = Date.now();
  const solved = await solvedCurves(page);
  expect(solved.frames).toBe(truth.frames);
  writeFileSync(`${OUT}/${name}.solved.csv`, curvesCsv(solved));
  const score = scoreAgainstTruth(truth, solved, rest);
  const seconds = { renderAndTrack: (tracked - started) / 1000, solve: (solvedAt - tracked) / 1000 };
  writeFileSync(`${OUT}/${name}.figures.json`, JSON.stringify({ variant: track.variant, frames: track.frames, found: track.found, seconds, ...score }, null, 2));
  console.log(`${name}: render and track ${seconds.renderAndTrack.toFixed(1)} s, solve ${seconds.solve.toFixed(1)} s`);
  console.log(formatTruthScore(`${name}: solved against the rendered curves (MAE in weight units; rest: every slider left at rest)`, score));
  const key = score.sliders.filter((s) => /^(jawOpen|eyeBlink_[LR]|mouthSmile_L|mouthCornerUp_L|browInnerUp(_L)?|mouthFunnel|mouthPucker)$/.test(s.name));
  console.log(`  key sliders: ${key.map((s) => `${s.name} MAE ${s.mae.toFixed(3)} r ${s.correlation.toFixed(2)}`).join('; ')}`);
  return { score, track, seconds };
}

const group = (score: TruthScore, name: string) => score.groups.find((g) => g.group === name)!;
const slider = (score: TruthScore, name: string) => score.sliders.find((s) => s.name === name)!;

test('facecap rendered with its recorded weights, tracked by Face Mesh and solved back: the error per slider group', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  const { score } = await measure(page, 'facecap', facecapTruth(), () => 0, headRotations(FACECAP_FRAMES));
  // Bounds the solve meets with margin (measured: docs/tracking.md) that a broken chain does not: the map, the
  // take's axes or the tracker's frames wrong leave the jaw, the smile and the blink uncorrelated with the truth.
  expect(slider(score, 'jawOpen').correlation).toBeGreaterThan(0.8);
  expect(slider(score, 'mouthSmile_L').correlation).toBeGreaterThan(0.8);
  expect(slider(score, 'eyeBlink_L').correlation).toBeGreaterThan(0.6);
  expect(score.overall.correlation).toBeGreaterThan(0.35);
  expect(score.overall.mae).toBeLessThan(0.21);
  // The solve beats curves left at rest, over the whole face and on the mouth.
  expect(score.overall.mae).toBeLessThan(score.overall.restMae);
  expect(group(score, 'mouth/smile').mae).toBeLessThan(group(score, 'mouth/smile').restMae);
  expect(errors).toEqual([]);
});

test('Rocketbox rendered through a range of motion, tracked by Face Mesh and solved back: the error per slider group', async ({ page }) => {
  const errors = watchConsole(page);
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await page.getByTestId('demo-rig-select').selectOption('rocketbox-bones');
  await expect(page.getByTestId('rig-status')).toContainText('rocketbox_Female_Adult_01.glb');
  await expect.poll(() => callHook(page, null, (g: { sliderNames(): string[] }) => g.sliderNames())).toContain('mouthCornerUp_L');
  const sliders = await callHook(page, null, (g: { sliderInfo(): SliderInfo[] }) => g.sliderInfo());
  const restOf = new Map(sliders.map((s) => [s.name, s.rest]));
  // Rocketbox's face box is her facial joints' (brows to chin), not the whole head as facecap's: framed smaller.
  const { score } = await measure(page, 'rocketbox', rangeOfMotion(sliders), (n) => restOf.get(n) ?? 0, headRotations(FACECAP_FRAMES), { faceHeightShare: 0.4 });
  // Measured (docs/tracking.md): the jaw, the smile and the inner brows follow (r 0.97 / 0.91 / 0.75); the other
  // sliders move where the truth rests, so the MAE is above curves left at rest (0.034: a range of motion rests most
  // of the time) and bounded here only against getting worse; the correlations are what catch a broken chain.
  expect(slider(score, 'jawOpen').correlation).toBeGreaterThan(0.8);
  expect(slider(score, 'mouthCornerUp_L').correlation).toBeGreaterThan(0.6);
  expect(slider(score, 'browInnerUp_L').correlation).toBeGreaterThan(0.6);
  expect(score.overall.correlation).toBeGreaterThan(0.25);
  expect(score.overall.mae).toBeLessThan(0.21);
  expect(errors).toEqual([]);
});
