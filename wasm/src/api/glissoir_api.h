// The C ABI of the Glissoir solver: the only surface the WASM module exports (list in exports.txt), also linked
// natively by the tests and the benchmark. Bulk data crosses as caller-allocated flat arrays; nothing throws.
//
// Layout conventions: a 3 x K point matrix is K consecutive (x, y, z) triples (column-major, Eigen's default).
#pragma once

#ifdef __cplusplus
extern "C" {
#endif

// Semantic version of the solver core, e.g. "0.1.0". Static storage.
const char* gl_version(void);
// Build description, e.g. "wasm32-emscripten-Release". Static storage.
const char* gl_build_info(void);

// Similarity Procrustes of src onto dst (K points each, 3K doubles; weights: K doubles or null for all ones).
// Writes out[0..8] = R (column-major), out[9] = s, out[10..12] = t. Returns 0 on success, 1 if fewer than 3
// points, 2 if degenerate (collinear).
int gl_fit_similarity(const double* src, const double* dst, const double* weights, int k, int allow_scale,
                      double* out);

#ifdef __cplusplus
}
#endif
