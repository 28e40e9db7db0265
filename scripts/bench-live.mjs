// `npm run bench:live`: live mode's figures on this machine (issue 29 item 6): tracking frames/s, the latency from a
// camera frame to the rig drawn (median), the streaming solve's time a frame, over one loop of the fake camera's clip.
// It runs e2e/live.spec.ts's first test in its 'live-camera' project (Chromium's fake camera playing a .y4m made from
// ../shared/data/video by ffmpeg, software WebGL), which writes its figures to test-results/live/figures.json, and
// prints that file. A figure, not a test: the spec's own checks are about following the clip, never about speed.
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT } from './lib.mjs';

const run = spawnSync(process.execPath, [join(ROOT, 'node_modules', '@playwright', 'test', 'cli.js'), 'test', '--project=live-camera', '-g', 'follows the clip'], {
  cwd: ROOT,
  stdio: ['ignore', 'inherit', 'inherit'],
  env: { ...process.env, GLISSOIR_E2E_PORT: process.env.GLISSOIR_E2E_PORT ?? '4791' },
});
if (run.status !== 0) process.exit(run.status ?? 1);
process.stdout.write(`${JSON.stringify({ live: JSON.parse(readFileSync(join(ROOT, 'test-results', 'live', 'figures.json'), 'utf8')) })}\n`);
