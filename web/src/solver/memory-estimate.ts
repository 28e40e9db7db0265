// Whether a take fits the solver's WASM memory (issue 31 item 15), estimated before anything is sent: the app and
// the CLI run the same module, built with -sMAXIMUM_MEMORY=2GB (CMakeLists.txt), and a session past it aborts
// (emscripten's "Cannot enlarge memory"). What a session holds per frame (core/session.h): the track and the targets
// (3K doubles each), the positions as they come in (3K floats, copied into the heap), the curves, the directional
// model's measurements, the base the keys teach from and a read-out's copy (N doubles each), the poses and energies
// of the solve and its base (about 30 doubles); plus the module itself, the rig space and the fixed buffers.
// Measured (facecap's 97-point take, 52 sliders, 12,000 frames, solved then keyed and taught): 5.5 kB a frame in
// heap growth; the estimate's 7.8 kB a frame stays above it, so a take it lets through does not run out.

/** The module's largest memory (CMakeLists.txt: -sMAXIMUM_MEMORY=2GB). */
export const WASM_MEMORY_LIMIT = 2 * 1024 ** 3;
/** What a session needs besides its frames: the module, the heap it starts with, the rig space (measured: 33.6 MB). */
export const WASM_BASE_BYTES = 48e6;

/** Bytes a session solving `frames` frames of `points` points for `sliders` sliders needs, about. */
export function estimateSolveBytes(frames: number, points: number, sliders: number): number {
  const doublesPerFrame = 2 * 3 * points + 4 * sliders + 40;
  const floatsPerFrame = 3 * points;
  return WASM_BASE_BYTES + frames * (8 * doublesPerFrame + 4 * floatsPerFrame);
}

const GB = (bytes: number) => `${(bytes / 1024 ** 3).toFixed(2)} GB`;

/** The most frames of this shape that fit. */
export function maxFramesFor(points: number, sliders: number): number {
  const perFrame = estimateSolveBytes(1, points, sliders) - WASM_BASE_BYTES;
  return Math.floor((WASM_MEMORY_LIMIT - WASM_BASE_BYTES) / perFrame);
}

/**
 * Null when the take fits; otherwise what to tell the user, with the figures it is estimated from and the way out
 * (a shorter part of the take: --trim on the command line, the import's trim in the app).
 */
export function memoryRefusal(frames: number, points: number, sliders: number): string | null {
  const need = estimateSolveBytes(frames, points, sliders);
  if (need <= WASM_MEMORY_LIMIT) return null;
  return (
    `this take is too large for the solver's memory: ${frames.toLocaleString('en-US')} frames × ${points} points × ${sliders} sliders ` +
    `need about ${GB(need)}, more than the ${GB(WASM_MEMORY_LIMIT)} the solver (WebAssembly) can use. ` +
    `Solve it in parts of at most ${maxFramesFor(points, sliders).toLocaleString('en-US')} frames (trim the take: --trim A:B on the command line)`
  );
}
