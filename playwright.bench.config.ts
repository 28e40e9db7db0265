// Benchmarks in Chromium (npm run bench:app): figures printed, nothing timed against a limit; the same server and
// browser as the e2e specs (playwright.config.ts), only the *.bench.ts files.
import { defineConfig } from '@playwright/test';
import base from './playwright.config';

export default defineConfig({ ...base, testMatch: '**/*.bench.ts', projects: [{ name: 'chromium' }], timeout: 900_000 });
