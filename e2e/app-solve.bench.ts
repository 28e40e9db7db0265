// The app's solve against the CLI's on the same 100,000-frame take (issue 31 item 11: the app solved at 1,276
// frames/s where the CLI did 8,670): figures printed, nothing asserted on time. npm run bench:app.
//
// In Chromium: the demo take (OpenFace, 68 points) played back and forth to 100,000 frames onto facecap, solved
// from the solve panel; the worker's own breakdown (SolveResponse.phases: the identity estimate, the passes, reading
// the results out, the progress reports posted) and the main thread's CPU time over the solve (a CDP profile: what
// the page did meanwhile, which on a two-core machine is taken from the worker). Then in this Node process, the
// CLI's path (solveTake, what `glissoir solve` runs) on the same take: its solveSeconds (the passes alone, what the
// CLI prints as frames/s) and its whole time.
import { join } from 'node:path';
import { expect, test, callHook } from './support';
import { loadRig } from '../web/src/rig/load-rig';
import { parseMap } from '../web/src/correspondence/map-io';
import { importPerformance } from '../web/src/performance/import-performance';
import { retargetPoints } from '../web/src/solver/retarget-input';
import { buildRigSpace } from '../web/src/rig/rig-space-builder';
import { solveTake } from '../web/src/solver/solve-take';
import { loadGlissoirNode } from '../web/src/solver/wasm-node';
import { readArrayBuffer } from '../web/src/node/read-array-buffer';
import { DEFAULT_NEUTRAL } from '../web/src/solver/glissoir-api';
import { readdirSync, readFileSync } from 'node:fs';

/** CPU seconds of this process's Chromium children by kind (renderer: the page, its worker threads; gpu-process:
 * SwiftShader's WebGL and the compositor's raster), from /proc: what the solve shares the machine's cores with. */
function chromiumCpu(): Record<string, number> {
  const tick = 100; // USER_HZ on Linux
  const byParent = new Map<number, number[]>();
  for (const entry of readdirSync('/proc')) {
    if (!/^\d+$/.test(entry)) continue;
    try {
      const stat = readFileSync(`/proc/${entry}/stat`, 'utf8');
      const ppid = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
      byParent.set(ppid, [...(byParent.get(ppid) ?? []), Number(entry)]);
    } catch {
      // gone meanwhile
    }
  }
  const out: Record<string, number> = {};
  const visit = (pid: number) => {
    for (const child of byParent.get(pid) ?? []) {
      try {
        const cmd = readFileSync(`/proc/${child}/cmdline`, 'utf8');
        const stat = readFileSync(`/proc/${child}/stat`, 'utf8');
        const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
        const kind = /--type=([\w-]+)/.exec(cmd)?.[1] ?? (cmd.includes('chrom') ? 'browser' : 'other');
        out[kind] = (out[kind] ?? 0) + (Number(f[11]) + Number(f[12])) / tick;
      } catch {
        // gone meanwhile
      }
      visit(child);
    }
  };
  visit(process.pid);
  return out;
}

const FRAMES = Number(process.env.GLISSOIR_BENCH_FRAMES ?? 100_000);
const RIGS = join(import.meta.dirname, '..', 'public', 'rigs');

/** The take played back and forth as the app's test hook does (project-test-hook.ts loadStretchedTake). */
function stretch(positions: Float32Array, frameCount: number, stride: number, frames: number): Float32Array {
  const out = new Float32Array(frames * stride);
  const period = 2 * (frameCount - 1);
  for (let t = 0; t < frames; t++) {
    const k = t % period;
    const src = k < frameCount ? k : period - k;
    out.set(positions.subarray(src * stride, (src + 1) * stride), t * stride);
  }
  return out;
}

test(`the app's solve and the CLI's on a ${FRAMES.toLocaleString('en-US')}-frame take (figures)`, async ({ page }) => {
  await page.goto('/');
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound', { timeout: 60_000 });
  await callHook(page, 'project', (p: { loadStretchedTake(n: number): unknown }, n: number) => p.loadStretchedTake(n), FRAMES);
  await expect(page.getByTestId('performance-status')).toContainText(`${FRAMES} frames`);
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 1000 });
  await cdp.send('Profiler.start');
  const ended = callHook(page, 'timeline', (t: { whenSolveEnds(): Promise<string> }) => t.whenSolveEnds());
  const cpuBefore = chromiumCpu();
  const clicked = Date.now();
  await page.getByTestId('solve-start').click();
  // Waited on without polling the page (Playwright's text polling took seconds of the main thread from the solve).
  expect(await ended).toBe('done');
  const wall = (Date.now() - clicked) / 1000;
  const cpuAfter = chromiumCpu();
  const cpu = Object.keys(cpuAfter).map((k) => `${k} ${(cpuAfter[k] - (cpuBefore[k] ?? 0)).toFixed(1)} s`).join(', ');
  const { profile } = (await cdp.send('Profiler.stop')) as { profile: { nodes: { id: number; callFrame: { functionName: string; url: string; lineNumber: number; columnNumber: number } }[]; samples: number[]; timeDeltas: number[] } };
  const idle = new Set(profile.nodes.filter((n) => n.callFrame.functionName === '(idle)').map((n) => n.id));
  let busyUs = 0;
  const selfUs = new Map<number, number>();
  profile.samples.forEach((id, i) => {
    if (!idle.has(id)) busyUs += profile.timeDeltas[i] ?? 0;
    selfUs.set(id, (selfUs.get(id) ?? 0) + (profile.timeDeltas[i] ?? 0));
  });
  const byName = new Map<string, number>();
  for (const n of profile.nodes) {
    const key = `${n.callFrame.functionName || '(anonymous)'} ${n.callFrame.url.split('/').pop()}:${n.callFrame.lineNumber}:${n.callFrame.columnNumber}`;
    byName.set(key, (byName.get(key) ?? 0) + (selfUs.get(n.id) ?? 0));
  }
  console.log(`the main thread during the solve, heaviest (self time):\n${[...byName].sort((a, b) => b[1] - a[1]).slice(0, 12).map(([k, us]) => `  ${(us / 1e3).toFixed(0)} ms ${k}`).join('\n')}`);
  type Summary = { seconds: number; framesPerSecond: number; phases?: { identityMs: number; passesMs: number; readoutMs: number; progressReports: number } };
  const app = (await callHook(page, 'timeline', (t: { solve(): { summary?: Summary } }) => t.solve().summary))!;
  const ph = app.phases!;

  // The CLI's path, in this process, on the same take.
  const { rig } = await loadRig(readArrayBuffer(join(RIGS, 'facecap.glb')), 'facecap.glb');
  const map = parseMap(readFileSync(join(RIGS, 'openface68-facecap.map.json'), 'utf8'), 'openface68-facecap.map.json');
  const take = importPerformance(readArrayBuffer(join(RIGS, 'openface-test.csv')), 'openface-test.csv');
  const stride = take.pointNames.length * 3;
  const long = { ...take, frameCount: FRAMES, positions: stretch(take.positions, take.frameCount, stride, FRAMES), frameNumbers: Int32Array.from({ length: FRAMES }, (_, t) => t + 1), times: Float64Array.from({ length: FRAMES }, (_, t) => t / take.fps) };
  const points = retargetPoints(long, map, 'openface68-facecap.map.json');
  const space = buildRigSpace(rig, points.vertices);
  const api = await loadGlissoirNode();
  const t0 = performance.now();
  const cli = solveTake(api, space, points, { neutral: DEFAULT_NEUTRAL, settings: {} });
  const cliWhole = (performance.now() - t0) / 1000;

  const fps = (s: number) => (FRAMES / s).toFixed(0);
  console.log(
    `app (Chromium worker): ${app.seconds.toFixed(2)} s in the worker = ${fps(app.seconds)} frames/s (identity ${(ph.identityMs / 1000).toFixed(2)} s, ` +
      `passes ${(ph.passesMs / 1000).toFixed(2)} s = ${fps(ph.passesMs / 1000)} frames/s, read-out ${(ph.readoutMs / 1000).toFixed(2)} s, ${ph.progressReports} progress reports); ` +
      `click to curves on screen ${wall.toFixed(1)} s; the main thread busy ${(busyUs / 1e6).toFixed(1)} s of it; Chromium's CPU meanwhile: ${cpu}`,
  );
  console.log(
    `CLI path (Node, solveTake): passes ${cli.solveSeconds.toFixed(2)} s = ${fps(cli.solveSeconds)} frames/s (what glissoir solve prints), neutral + identity ${cli.neutralSeconds.toFixed(2)} s, whole ${cliWhole.toFixed(2)} s = ${fps(cliWhole)} frames/s`,
  );
});
