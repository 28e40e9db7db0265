// The smoothing model chosen in the app (the solve settings' "smoothing by" select; core/temporal.h: directional, the default,
// coupled, or global, the thesis' one weight) reaches the solver, marks the curves out of date until solved again,
// is kept in the project and the curves file's solve record, and gives the CLI's curves for the same take and
// model (`glissoir solve --temporal global`): one behaviour in the app, the worker and the CLI.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { callHook, expect, openFold, test, type Page } from './support';

interface Hook {
  project: { text(): Promise<{ name: string; text: string }>; ready(): Promise<void> };
}
const hook = <T, A = undefined>(page: Page, fn: (g: Hook, arg: A) => T, arg?: A) => callHook(page, null, fn, arg);

/** The app's solved curves, frame-major, from the project as Save writes it. */
async function solvedCurves(page: Page): Promise<{ names: string[]; values: Float64Array; solve: Record<string, unknown> }> {
  const doc = JSON.parse((await hook(page, (g) => g.project.text())).text);
  const buf = Buffer.from(doc.results.solved.values, 'base64');
  return { names: doc.results.solved.sliderNames, values: new Float64Array(buf.buffer, buf.byteOffset, buf.byteLength / 8), solve: doc.solveSettings };
}

async function solve(page: Page): Promise<void> {
  await page.getByTestId('solve-start').click();
  await expect(page.getByTestId('workflow-bar')).not.toContainText('solving', { timeout: 120_000 });
  await expect(page.getByTestId('solve-summary')).toBeVisible({ timeout: 120_000 });
  await expect(page.getByTestId('solve-smoothing-used')).toBeVisible();  // the demo take is smoothed: the model applies
}

test("the smoothing model chosen in the app is the CLI's: the thesis' one weight gives the CLI's curves with --temporal global", async ({ page }, info) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto('/');
  await expect(page.getByTestId('solver-status')).toContainText('solver ready', { timeout: 30_000 });
  await expect(page.getByTestId('bound-count')).toHaveText('68 / 68 bound');
  await hook(page, (g) => g.project.ready());
  await openFold(page, 'solve-settings');
  await expect(page.getByTestId('solve-temporal')).toHaveValue('directional');
  await solve(page);
  const byDefault = await solvedCurves(page);

  await page.getByTestId('solve-temporal').selectOption('global');
  await expect(page.getByTestId('workflow-bar')).toContainText('solve (out of date)');
  await solve(page);
  const global = await solvedCurves(page);
  expect(global.solve.temporal).toBe('global');

  const out = info.outputPath('global.curves.json');
  const rigs = (name: string) => `public/rigs/${name}`;
  execFileSync(process.execPath, ['bin/glissoir.mjs', 'solve', '--rig', rigs('facecap.glb'), '--performance', rigs('openface-test.csv'),
    '--map', rigs('openface68-facecap.map.json'), '--temporal', 'global', '--out', out], { encoding: 'utf8' });
  const cli = JSON.parse(readFileSync(out, 'utf8')) as { solve: { temporal?: string }; sliders: { name: string; values: number[] }[] };
  expect(cli.solve.temporal).toBe('global');
  expect(global.names).toEqual(cli.sliders.map((c) => c.name));
  const n = global.names.length;
  let fromCli = 0, fromDefault = 0;
  cli.sliders.forEach((c, j) => c.values.forEach((v, t) => {
    fromCli = Math.max(fromCli, Math.abs(global.values[t * n + j] - v));
    fromDefault = Math.max(fromDefault, Math.abs(global.values[t * n + j] - byDefault.values[t * n + j]));
  }));
  console.log(`smoothing model: the app's global curves within ${fromCli.toExponential(2)} of the CLI's; ${fromDefault.toExponential(2)} from the app's default (directional) ones`);
  expect(fromCli).toBeLessThanOrEqual(1e-6);
  expect(fromDefault).toBeGreaterThan(1e-4);  // the choice reached the solver

  // Kept over a reload.
  await page.reload();
  await expect(page.getByTestId('project-message')).toContainText('restored your last session', { timeout: 60_000 });
  await openFold(page, 'solve-settings');
  await expect(page.getByTestId('solve-temporal')).toHaveValue('global');
  expect(errors).toEqual([]);
});
