// Debian's Chromium, never a downloaded browser, with WebGL through SwiftShader (../shared/docs/TOOLCHAIN.md): how
// the e2e specs (playwright.config.ts) and `glissoir track` (cli/track-command.ts) launch it.
export const CHROMIUM_PATH = '/usr/bin/chromium';

export const CHROMIUM_ARGS = [
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--no-sandbox',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
];
