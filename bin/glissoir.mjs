#!/usr/bin/env node
// The `glissoir` command: runs the TypeScript CLI (web/src/cli/main.ts) under Node through tsx, with the same
// WASM solver the app uses.
import { register } from 'tsx/esm/api';

register();
const { main } = await import('../web/src/cli/main.ts');
process.exitCode = await main(process.argv.slice(2));
