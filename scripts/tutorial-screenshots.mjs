// Refreshes the tutorial's screenshots (docs/tutorial/*.png): runs the workflow spec and the tracking spec's Pexels
// clip (the video panel and its overlay), which write them under
// test-results/tutorial/, then copies them into docs/. Tests never write committed files themselves.
import { copyFileSync, mkdirSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, log, runOrExit } from './lib.mjs';

runOrExit(join(ROOT, 'node_modules', '.bin', 'playwright'), ['test', 'e2e/workflow.spec.ts', 'e2e/tracking.spec.ts', 'e2e/layout.spec.ts', '-g', 'new user|Pexels|primary action', '--project', 'chromium']);
const from = join(ROOT, 'test-results', 'tutorial');
const to = join(ROOT, 'docs', 'tutorial');
mkdirSync(to, { recursive: true });
const shots = readdirSync(from).filter((name) => name.endsWith('.png'));
for (const name of shots) copyFileSync(join(from, name), join(to, name));
log(`copied ${shots.length} screenshots to docs/tutorial/`);
