// A soak (issue 31 item 13): 300 edits in a row on the thesis' 5,220-frame take, as an artist working fast would make
// them — keys added, re-keyed, moved, deleted, undone and redone, the autosave writing in between, and the solver
// worker crashed once in the middle (restarted by the supervisor, which re-solves and re-sends the keys). At the
// end: the JS heap within 20% of where it started, the autosave holds every edit (a reload restores the same keys
// and curves), and the curves equal a fresh solve with the same keys.
//
// The edits run in the page, in batches through the test hook (one evaluate per half), so the test waits only where
// the app does: often the next edit comes before the worker's blend of the last is back (edits coalesce into one
// sync), otherwise once that blend is shown, and every 50 edits once the take is re-solved with what the keys taught
// (a re-solve the next edit would cancel otherwise). The take repeats its 100 frames every 198, so many keys sit on
// frames that look the same: before corrections.cpp kept its keys in frame order the blend's singular system gave
// other curves for the same keys set in another order (the fresh solve differed by up to 0.55).
import { expect, test, callHook, type Page } from './support';

interface TimelineHook {
  keyAt(frame: number, slider: string, value: number): void;
  moveKey(from: number, to: number): void;
  removeKey(frame: number): void;
  keys(): number[];
  keyValues(): { frame: number; values: number[] }[];
  curvesSnapshot(): number[];
  blendPending(): boolean;
  blendError(): string | null;
  whenBlendShown(): Promise<void>;
  whenCurvesFinal(): Promise<void>;
  whenSolveEnds(): Promise<string>;
  solve(): { state: string };
}
interface ProjectHook {
  ready(): Promise<void>;
  flushAutosave(): Promise<void>;
  autosave(): { state: string; message?: string };
  undo(): void;
  redo(): void;
  crashSolver(): void;
  supervisor(): { crashes: number; restarts: number };
  loadStretchedTake(n: number): unknown;
  heapBytes(): number | null;
}

const timeline = <T, A = undefined>(page: Page, fn: (t: TimelineHook, arg: A) => T, arg?: A) => callHook(page, 'timeline', fn, arg);
const project = <T, A = undefined>(page: Page, fn: (p: ProjectHook, arg: A) => T, arg?: A) => callHook(page, 'project', fn, arg);

/** The page's JS heap after a full garbage collection (CDP), in bytes. */
async function heapAfterGc(page: Page): Promise<number> {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('HeapProfiler.collectGarbage');
  await cdp.send('HeapProfiler.collectGarbage');
  await cdp.detach();
  return (await project(page, (p) => p.heapBytes()))!;
}

// GLISSOIR_SOAK_EDITS: fewer edits for a quick look on a loaded machine (the heap's superseded generation of the
// curves, docs/corrections.md, shows after 60 edits as after 300); the soak itself is 300.
const EDITS = Number(process.env.GLISSOIR_SOAK_EDITS ?? 300);
const FRAMES = 5220;

interface Batch {
  seed: number;
  first: number;
  count: number;
  /** Key edits on the undo stack before this batch (what undo may take back: never the take or the solve). */
  depth: number;
  undone: number;
}
interface BatchResult {
  counts: Record<string, number>;
  depth: number;
  undone: number;
}

/** Edits [first, first + count) of the seeded run, in the page. Self-contained: it runs in the browser. */
async function editBatch(g: { timeline: TimelineHook; project: ProjectHook }, b: Batch): Promise<BatchResult> {
  const SLIDERS = ['jawOpen', 'mouthSmile_L', 'mouthSmile_R', 'browInnerUp', 'eyeBlink_L', 'mouthFunnel'];
  const frames = 5220;
  // mulberry32, advanced past the edits of the batches before (each edit draws 8 numbers).
  let a = b.seed >>> 0;
  const random = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  for (let i = 0; i < 8 * b.first; i++) random();
  const counts: Record<string, number> = { add: 0, rekey: 0, move: 0, remove: 0, undo: 0, redo: 0, coalesced: 0, blendShown: 0, reSolved: 0, autosave: 0 };
  let { depth, undone } = b;
  const t = g.timeline, p = g.project;
  for (let edit = b.first; edit < b.first + b.count; edit++) {
    const draws = Array.from({ length: 8 }, random);
    const pick = <T>(xs: T[], r: number) => xs[Math.floor(r * xs.length)];
    const keys = t.keys();
    const r = draws[0];
    let edited = true;
    if (keys.length < 3 || r < 0.3) {
      t.keyAt(Math.floor(draws[1] * frames), pick(SLIDERS, draws[2]), Math.round(draws[3] * 100) / 100);
      counts.add++;
    } else if (r < 0.45) {
      t.keyAt(pick(keys, draws[1]), pick(SLIDERS, draws[2]), Math.round(draws[3] * 100) / 100);
      counts.rekey++;
    } else if (r < 0.6) {
      const from = pick(keys, draws[1]);
      const to = Math.max(0, Math.min(frames - 1, from + Math.round((draws[2] - 0.5) * 400)));
      if (to !== from && !keys.includes(to)) {
        t.moveKey(from, to);
        counts.move++;
      } else edited = false;
    } else if (r < 0.72 && keys.length > 3) {
      t.removeKey(pick(keys, draws[1]));
      counts.remove++;
    } else if (r < 0.88 && depth > 0) {
      p.undo();
      counts.undo++;
      depth--;
      undone++;
      edited = false;
    } else if (undone > 0) {
      p.redo();
      counts.redo++;
      depth++;
      undone--;
      edited = false;
    } else edited = false;
    if (edited) {
      depth++;
      undone = 0;
    }
    // The artist goes on at once (the edits coalesce), or looks at the blend first; now and then waits for the take
    // re-solved with what the keys taught, and the autosave writes.
    if (edit % 50 === 49) {
      await t.whenCurvesFinal();
      counts.reSolved++;
    } else if (draws[7] < 0.5) {
      await t.whenBlendShown();
      counts.blendShown++;
    } else counts.coalesced++;
    if (edit % 25 === 24) console.log(`soak-progress: edit ${edit + 1}, ${t.keys().length} keys, ${Math.round(performance.now())} ms`);
    if (edit % 50 === 49) {
      await p.flushAutosave();
      counts.autosave++;
    }
  }
  return { counts, depth, undone };
}

test('300 edits on the 5,220-frame take with a worker crash: same curves as a fresh solve, heap bounded, no autosave lost', async ({ page }) => {
  // Only a hang is caught: on a loaded two-core machine the 300 edits took 13.6 min (10.1 alone).
  test.setTimeout(1_200_000);
  const started = Date.now();
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => m.text().startsWith('soak-progress') && console.log(m.text()));
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await project(page, (p) => p.ready());
  await project(page, (p, n) => p.loadStretchedTake(n), FRAMES);
  await expect(page.getByTestId('performance-status')).toContainText(`${FRAMES} frames`);
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 180_000 });
  await timeline(page, (t) => t.whenCurvesFinal());
  await project(page, (p) => p.flushAutosave());
  const heapBefore = await heapAfterGc(page);
  const solvedAt = Date.now();

  const counts: Record<string, number> = {};
  const add = (c: Record<string, number>) => Object.entries(c).forEach(([k, v]) => (counts[k] = (counts[k] ?? 0) + v));
  let state = { depth: 0, undone: 0 };
  const half = EDITS / 2;
  const first = await callHook(page, null, editBatch, { seed: 31, first: 0, count: half, ...state });
  add(first.counts);
  state = first;
  // Half-way, the solver worker crashes; the supervisor restarts it, re-solves and re-sends the keys.
  await project(page, (p) => p.crashSolver());
  await expect.poll(() => project(page, (p) => p.supervisor().restarts), { timeout: 60_000 }).toBe(1);
  await expect.poll(() => timeline(page, (t) => t.solve().state), { timeout: 300_000 }).toBe('done');
  await timeline(page, (t) => t.whenCurvesFinal());
  const second = await callHook(page, null, editBatch, { seed: 31, first: half, count: EDITS - half, ...state });
  add(second.counts);
  await timeline(page, (t) => t.whenCurvesFinal());
  expect(await timeline(page, (t) => t.blendError())).toBeNull();
  await project(page, (p) => p.flushAutosave());
  expect((await project(page, (p) => p.autosave())).state).toBe('saved');
  const keys = await timeline(page, (t) => t.keyValues());
  const curves = await timeline(page, (t) => t.curvesSnapshot());
  const heapAfter = await heapAfterGc(page);
  const editsSeconds = (Date.now() - solvedAt) / 1000;
  console.log(
    `soak: ${EDITS} edits (${Object.entries(counts).map(([k, v]) => `${k} ${v}`).join(', ')}), ${keys.length} keys at the end, ` +
      `1 worker crash; JS heap ${(heapBefore / 1e6).toFixed(1)} -> ${(heapAfter / 1e6).toFixed(1)} MB (${((100 * (heapAfter - heapBefore)) / heapBefore).toFixed(1)}%); ` +
      `the edits and the crash's re-solve ${editsSeconds.toFixed(0)} s, ${((Date.now() - started) / 1000).toFixed(0)} s so far`,
  );
  expect(keys.length).toBeGreaterThan(3);
  // (Fewer edits, GLISSOIR_SOAK_EDITS, make as many undos and redos in proportion.)
  expect(counts.undo).toBeGreaterThan(Math.floor((10 * EDITS) / 300));
  expect(counts.redo).toBeGreaterThan(Math.floor((3 * EDITS) / 300));
  expect(heapAfter).toBeLessThan(heapBefore * 1.2);

  // No autosave write lost: a reload restores exactly these keys and curves.
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 60_000 });
  await project(page, (p) => p.ready());
  expect(await timeline(page, (t) => t.keyValues())).toEqual(keys);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual(curves);

  // A fresh solve (a new worker session) with the same keys gives the same curves: the keys are the same, and the
  // curves depend on the keys alone (frame order in the blend and the teach; every teach from the untaught solve).
  // (The reload shows the last solve's summary already: wait for this solve's end, then its keys' re-solve.)
  const ended = timeline(page, (t) => t.whenSolveEnds());
  await page.getByTestId('solve-start').click();
  expect(await ended).toBe('done');
  await timeline(page, (t) => t.whenCurvesFinal());
  const fresh = await timeline(page, (t) => t.curvesSnapshot());
  expect(fresh.length).toBe(curves.length);
  let worst = 0;
  for (let i = 0; i < fresh.length; i++) worst = Math.max(worst, Math.abs(fresh[i] - curves[i]));
  console.log(`soak: the fresh solve with the same ${keys.length} keys differs from the soaked curves by ${worst.toExponential(2)} at most; the spec took ${((Date.now() - started) / 1000).toFixed(0)} s`);
  expect(worst).toBeLessThan(1e-9);
  expect(errors).toEqual([]);
});
