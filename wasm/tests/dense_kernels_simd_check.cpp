// Built only by the WASM build (CMakeLists.txt, ctest --test-dir build/wasm, run in Node): the <wasm_simd128.h>
// kernels of core/dense_kernels.h give exactly the numbers of their plain C++ path, which native builds use
// (dense_kernels_test.cpp checks that path against Eigen). No GoogleTest in the WASM build: a plain main that
// prints "N passed, N failed".
#include <cstdio>
#include <random>
#include <vector>

#include "core/dense_kernels.h"

#ifndef __wasm_simd128__
#error "dense_kernels_simd_check is built with -msimd128"
#endif

int main() {
  using namespace glissoir::kernels;
  std::mt19937 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  int passed = 0, failed = 0;
  auto check = [&](bool ok, const char* what, int n) {
    if (ok) {
      ++passed;
    } else {
      ++failed;
      std::printf("FAIL %s, n = %d\n", what, n);
    }
  };
  for (int n = 0; n <= 300; ++n) {
    std::vector<double> v(5 * static_cast<size_t>(n) + 1);  // +1: offset the vectors by one (unaligned loads)
    for (double& x : v) x = normal(rng);
    const double* x = v.data() + 1;
    const double* c[4] = {x + n, x + 2 * n, x + 3 * n, x + 4 * n};
    check(dot_simd(n, x, c[0]) == dot_scalar(n, x, c[0]), "dot", n);
    double simd[4], scalar[4];
    dot4_simd(n, x, c[0], c[1], c[2], c[3], simd);
    dot4_scalar(n, x, c[0], c[1], c[2], c[3], scalar);
    bool same = true;
    for (int r = 0; r < 4; ++r) same = same && simd[r] == scalar[r];
    check(same, "dot4", n);
  }
  std::printf("dense kernels, WASM SIMD against plain C++: %d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
