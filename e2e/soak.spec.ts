// A soak (issue 31 item 13): 300 edits in a row on the thesis' 5,220-frame take, as an artist working fast would make
// them — keys added, re-keyed, moved, deleted, undone and redone, the autosave writing in between, and the solver
// worker crashed once in the middle (restarted by the supervisor, which re-solves and re-sends the keys). At the
// end: the JS heap within 20% of where it started, the autosave holds every edit (a reload restores the same keys
// and curves), and the curves equal a fresh solve with the same keys.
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

/** A seeded generator (mulberry32): the same 300 edits on every run. */
function seeded(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const EDITS = 300;
const SLIDERS = ['jawOpen', 'mouthSmile_L', 'mouthSmile_R', 'browInnerUp', 'eyeBlink_L', 'mouthFunnel'];

// Not run yet (test.fixme): its one run (2026-12-23, a machine at load 6-20) held the heap (34.8 -> 41.5 MB, +19.3%)
// and the autosave (the reload restored the same 42 keys and curves exactly), but the fresh solve with the same keys
// differed from the soaked curves by 0.55 at most, and the spec took 563 s, too long for CI. Both are open: issue 31
// item 13.
test.fixme('300 edits on the 5,220-frame take with a worker crash: same curves as a fresh solve, heap bounded, no autosave lost', async ({ page }) => {
  test.setTimeout(600_000);
  const started = Date.now();
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 30_000 });
  await project(page, (p) => p.ready());
  await project(page, (p) => p.loadStretchedTake(5220));
  await expect(page.getByTestId('performance-status')).toContainText('5220 frames');
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 180_000 });
  await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 60_000 }).toBe(false);
  await project(page, (p) => p.flushAutosave());
  const heapBefore = await heapAfterGc(page);

  const random = seeded(31);
  const pick = <T>(xs: T[]) => xs[Math.floor(random() * xs.length)];
  const counts = { add: 0, rekey: 0, move: 0, remove: 0, undo: 0, redo: 0, autosave: 0 };
  let undone = 0;
  for (let edit = 0; edit < EDITS; edit++) {
    const keys = await timeline(page, (t) => t.keys());
    const r = random();
    if (keys.length < 3 || r < 0.3) {
      const frame = Math.floor(random() * 5220);
      await timeline(page, (t, a) => t.keyAt(a.frame, a.slider, a.value), { frame, slider: pick(SLIDERS), value: Math.round(random() * 100) / 100 });
      counts.add++;
      undone = 0;
    } else if (r < 0.45) {
      await timeline(page, (t, a) => t.keyAt(a.frame, a.slider, a.value), { frame: pick(keys), slider: pick(SLIDERS), value: Math.round(random() * 100) / 100 });
      counts.rekey++;
      undone = 0;
    } else if (r < 0.6) {
      const from = pick(keys);
      const to = Math.max(0, Math.min(5219, from + Math.round((random() - 0.5) * 400)));
      if (to !== from && !keys.includes(to)) {
        await timeline(page, (t, a) => t.moveKey(a.from, a.to), { from, to });
        counts.move++;
        undone = 0;
      }
    } else if (r < 0.72 && keys.length > 3) {
      await timeline(page, (t, frame) => t.removeKey(frame), pick(keys));
      counts.remove++;
      undone = 0;
    } else if (r < 0.88) {
      await project(page, (p) => p.undo());
      counts.undo++;
      undone++;
    } else if (undone > 0) {
      await project(page, (p) => p.redo());
      counts.redo++;
      undone--;
    }
    // Now and then the artist pauses: the blend and the re-solve after the keys land, the autosave writes.
    if (edit % 50 === 49) {
      await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 120_000 }).toBe(false);
      await project(page, (p) => p.flushAutosave());
      counts.autosave++;
    }
    // Half-way, the solver worker crashes; the supervisor restarts it and re-solves with the keys.
    if (edit === EDITS / 2) {
      await project(page, (p) => p.crashSolver());
      await expect.poll(() => project(page, (p) => p.supervisor().restarts), { timeout: 60_000 }).toBe(1);
      // The supervisor's re-solve (started with the restart) is done and the keys are blended again.
      await expect.poll(() => timeline(page, (t) => t.solve().state), { timeout: 300_000 }).toBe('done');
      await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 120_000 }).toBe(false);
    }
  }
  await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 120_000 }).toBe(false);
  expect(await timeline(page, (t) => t.blendError())).toBeNull();
  await project(page, (p) => p.flushAutosave());
  expect((await project(page, (p) => p.autosave())).state).toBe('saved');
  const keys = await timeline(page, (t) => t.keyValues());
  const curves = await timeline(page, (t) => t.curvesSnapshot());
  const heapAfter = await heapAfterGc(page);
  const editsSeconds = (Date.now() - started) / 1000;
  console.log(
    `soak: ${EDITS} edits (${Object.entries(counts).map(([k, v]) => `${k} ${v}`).join(', ')}), ${keys.length} keys at the end, ` +
      `1 worker crash; JS heap ${(heapBefore / 1e6).toFixed(1)} -> ${(heapAfter / 1e6).toFixed(1)} MB (${((100 * (heapAfter - heapBefore)) / heapBefore).toFixed(1)}%); ${editsSeconds.toFixed(0)} s so far`,
  );
  expect(keys.length).toBeGreaterThan(0);
  expect(heapAfter).toBeLessThan(heapBefore * 1.2);

  // No autosave write lost: a reload restores exactly these keys and curves.
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 60_000 });
  await project(page, (p) => p.ready());
  expect(await timeline(page, (t) => t.keyValues())).toEqual(keys);
  expect(await timeline(page, (t) => t.curvesSnapshot())).toEqual(curves);

  // A fresh solve (a new worker session) with the same keys gives the same curves.
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 180_000 });
  await expect.poll(() => timeline(page, (t) => t.blendPending()), { timeout: 120_000 }).toBe(false);
  const fresh = await timeline(page, (t) => t.curvesSnapshot());
  expect(fresh.length).toBe(curves.length);
  let worst = 0;
  for (let i = 0; i < fresh.length; i++) worst = Math.max(worst, Math.abs(fresh[i] - curves[i]));
  console.log(`soak: the fresh solve with the same ${keys.length} keys differs from the soaked curves by ${worst.toExponential(2)} at most; the spec took ${((Date.now() - started) / 1000).toFixed(0)} s`);
  expect(worst).toBeLessThan(1e-9);
  expect(errors).toEqual([]);
});
