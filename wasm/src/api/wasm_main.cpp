// The WASM module is linked as an executable with --no-entry; its exports are the C ABI in glissoir_api.cpp
// (kept alive by exports.txt). This translation unit is empty on purpose: the core knows nothing of emscripten.
