// Installs what is missing, and nothing else: the Debian packages (when root), the npm packages (when the lockfile
// changed), the WASM module (when its sources changed) and, with --native, the native build for ctest and the
// benchmark and the sanitizer build for ctest (build/asan), and Blender as a Python module (build/blender-venv, below;
// --blender alone adds only that, as `glissoir convert` and the FBX export ask for it). Run by `npm start`,
// `npm test` and `npm run bench`; a second run with nothing changed rebuilds nothing.
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, contentHash, log, readStamp, runOrExit, writeStamp } from './lib.mjs';

const wantNative = process.argv.includes('--native');
const wantBlender = wantNative || process.argv.includes('--blender');
// Blender's `bpy` wheel is built for CPython 3.11 only: Debian bookworm's python3.11 and its venv module; its
// module links the X11 and GL client libraries even headless (ldd of bpy/__init__.so; chromium pulls them too).
const APT_PACKAGES = ['cmake', 'ninja-build', 'g++', 'libgtest-dev', 'libeigen3-dev', 'emscripten', 'chromium', 'ffmpeg',
  ...(wantBlender ? ['python3.11', 'python3.11-venv', 'libx11-6', 'libxrender1', 'libxfixes3', 'libxi6', 'libxext6',
    'libxkbcommon0', 'libsm6', 'libgl1'] : [])];

function missingAptPackages() {
  return APT_PACKAGES.filter((name) => {
    const r = spawnSync('dpkg-query', ['-W', '-f=${Status}', name], { encoding: 'utf8' });
    return r.status !== 0 || !r.stdout.includes('install ok installed');
  });
}

function ensureAptPackages() {
  const missing = missingAptPackages();
  if (missing.length === 0) return;
  const line = `apt-get update && apt-get install -y ${missing.join(' ')}`;
  if (typeof process.getuid === 'function' && process.getuid() === 0) {
    log(`installing Debian packages: ${missing.join(' ')}`);
    runOrExit('apt-get', ['update', '-qq']);
    runOrExit('apt-get', ['install', '-y', '-qq', ...missing], {
      env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' },
    });
  } else {
    log('missing Debian packages; run as root:');
    process.stdout.write(`  sudo ${line}\n`);
    process.exit(1);
  }
}

function ensureNodeModules() {
  const stampFile = join(ROOT, 'node_modules', '.glissoir-lock.sha256');
  const lockHash = contentHash(['package-lock.json']);
  if (readStamp(stampFile) === lockHash && existsSync(join(ROOT, 'node_modules', 'vite'))) return;
  log('installing npm packages (npm ci)');
  runOrExit('npm', ['ci', '--no-audit', '--no-fund']);
  writeStamp(stampFile, lockHash);
}

// The emscripten toolchain of Debian needs its own node modules (acorn) on NODE_PATH, and under emcmake Eigen's
// CMake package must be pointed at explicitly (../shared/docs/TOOLCHAIN.md).
const EMSCRIPTEN_ENV = { ...process.env, NODE_PATH: '/usr/share/nodejs' };

function ensureWasm() {
  const buildDir = join(ROOT, 'build', 'wasm');
  if (!existsSync(join(buildDir, 'build.ninja'))) {
    log('configuring the WASM build');
    runOrExit('emcmake', ['cmake', '-S', '.', '-B', 'build/wasm', '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Release',
      '-DEigen3_DIR=/usr/share/eigen3/cmake', '-DCMAKE_CROSSCOMPILING_EMULATOR=/usr/bin/node'], { env: EMSCRIPTEN_ENV });
  }
  // ninja decides what is stale: with nothing changed this is a no-op.
  runOrExit('cmake', ['--build', 'build/wasm'], { env: EMSCRIPTEN_ENV });
  if (!existsSync(join(ROOT, 'web', 'src', 'wasm-build', 'glissoir.wasm'))) {
    log('the WASM build finished but web/src/wasm-build/glissoir.wasm is missing');
    process.exit(1);
  }
}

function ensureNative() {
  const buildDir = join(ROOT, 'build', 'native');
  if (!existsSync(join(buildDir, 'build.ninja'))) {
    log('configuring the native build');
    runOrExit('cmake', ['-S', '.', '-B', 'build/native', '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Release']);
  }
  runOrExit('cmake', ['--build', 'build/native']);
}

// The same core and GoogleTests under AddressSanitizer + UndefinedBehaviorSanitizer (CMake option GLISSOIR_SANITIZE,
// -O1 -g, asserts live), run by test-all.mjs as its own suite. Like the native build, ninja rebuilds only what changed.
function ensureSanitized() {
  const buildDir = join(ROOT, 'build', 'asan');
  if (!existsSync(join(buildDir, 'build.ninja'))) {
    log('configuring the sanitizer build (ASan + UBSan)');
    runOrExit('cmake', ['-S', '.', '-B', 'build/asan', '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Debug', '-DGLISSOIR_SANITIZE=ON']);
  }
  runOrExit('cmake', ['--build', 'build/asan']);
}

// Blender 5.0.1 as a Python module (`bpy`, a 374 MB wheel, about 0.97 GB installed) in a virtual environment of
// its own, the exact versions of blender/requirements.txt, for `glissoir convert` and `glissoir export --format fbx`
// (blender/*.py). Reinstalled only when that file changed; about 20 s from PyPI. Debian's own blender 3.4 cannot
// export these rigs to glTF (../shared/docs/TOOLCHAIN.md).
function ensureBlender() {
  const venv = join(ROOT, 'build', 'blender-venv');
  const python = join(venv, 'bin', 'python');
  const stampFile = join(venv, '.glissoir-requirements.sha256');
  const requirementsHash = contentHash(['blender/requirements.txt']);
  if (readStamp(stampFile) === requirementsHash && existsSync(python)) return;
  log('installing Blender as a Python module (bpy 5.0.1) into build/blender-venv');
  if (!existsSync(python)) runOrExit('/usr/bin/python3.11', ['-m', 'venv', venv]);
  runOrExit(python, ['-m', 'pip', 'install', '--disable-pip-version-check', '--no-deps', '-r', 'blender/requirements.txt']);
  writeStamp(stampFile, requirementsHash);
}

ensureAptPackages();
if (process.argv.includes('--blender') && !wantNative) {
  ensureBlender();
} else {
  ensureNodeModules();
  ensureWasm();
  if (wantNative) {
    ensureNative();
    ensureSanitized();
    ensureBlender();
  }
}
log('set-up complete');
