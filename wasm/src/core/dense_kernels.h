// Small dense kernels for the fast solver's per-frame loops (box_qp.cpp, fast_solver.cpp), on raw column-major
// arrays. Why not Eigen here: Eigen 3.4 has no WebAssembly SIMD backend, so in WASM its products, its LLT and its
// lazy products all run one double at a time, while natively they use SSE2. These loops are written in the one
// form that compilers vectorise without reassociating floating-point sums: axpy over contiguous memory
// (y += a x, __restrict), two lanes of the same width as SSE2 and WASM SIMD (f64x2). Dot products, which are
// reductions, keep two explicit partial sums (even and odd elements) so that the vector path adds exactly the
// same numbers in the same order as the scalar one (dense_kernels_simd_check.cpp checks that bit for bit in the
// WASM build; dense_kernels_test.cpp checks the plain path against Eigen).
// Native builds keep Eigen-free plain C++ (g++ vectorises it with SSE2); WASM builds with -msimd128 use the
// <wasm_simd128.h> path for the reductions. Nothing here allocates.
#pragma once

#include <cmath>

#ifdef __wasm_simd128__
#include <wasm_simd128.h>
#endif

namespace glissoir {
namespace kernels {

// y[0..n) += a x[0..n).
inline void axpy(int n, double a, const double* __restrict x, double* __restrict y) {
  for (int i = 0; i < n; ++i) y[i] += a * x[i];
}

// y[0..n) += a x[0..n) + b z[0..n): two columns per pass halve the loads and stores of y.
inline void axpy2(int n, double a, const double* __restrict x, double b, const double* __restrict z,
                  double* __restrict y) {
  for (int i = 0; i < n; ++i) y[i] += a * x[i] + b * z[i];
}

// y[0..n) += a x + b z + c u + d v: four columns per pass.
inline void axpy4(int n, double a, const double* __restrict x, double b, const double* __restrict z, double c,
                  const double* __restrict u, double d, const double* __restrict v, double* __restrict y) {
  for (int i = 0; i < n; ++i) y[i] += (a * x[i] + b * z[i]) + (c * u[i] + d * v[i]);
}

// x . y, as two partial sums over the even and the odd elements, then their sum (the SIMD path's order).
inline double dot_scalar(int n, const double* __restrict x, const double* __restrict y) {
  double s0 = 0.0, s1 = 0.0;
  int i = 0;
  for (; i + 1 < n; i += 2) {
    s0 += x[i] * y[i];
    s1 += x[i + 1] * y[i + 1];
  }
  if (i < n) s0 += x[i] * y[i];
  return s0 + s1;
}

#ifdef __wasm_simd128__
inline double dot_simd(int n, const double* __restrict x, const double* __restrict y) {
  v128_t s = wasm_f64x2_splat(0.0);
  int i = 0;
  for (; i + 1 < n; i += 2) s = wasm_f64x2_add(s, wasm_f64x2_mul(wasm_v128_load(x + i), wasm_v128_load(y + i)));
  double s0 = wasm_f64x2_extract_lane(s, 0), s1 = wasm_f64x2_extract_lane(s, 1);
  if (i < n) s0 += x[i] * y[i];
  return s0 + s1;
}
#endif

inline double dot(int n, const double* __restrict x, const double* __restrict y) {
#ifdef __wasm_simd128__
  return dot_simd(n, x, y);
#else
  return dot_scalar(n, x, y);
#endif
}

// out[r] = x . v_r for four vectors at once (x is loaded once), in dot()'s order of additions.
inline void dot4_scalar(int n, const double* __restrict x, const double* __restrict v0, const double* __restrict v1,
                        const double* __restrict v2, const double* __restrict v3, double* __restrict out) {
  double e0 = 0.0, e1 = 0.0, e2 = 0.0, e3 = 0.0, o0 = 0.0, o1 = 0.0, o2 = 0.0, o3 = 0.0;
  int i = 0;
  for (; i + 1 < n; i += 2) {
    e0 += x[i] * v0[i];
    o0 += x[i + 1] * v0[i + 1];
    e1 += x[i] * v1[i];
    o1 += x[i + 1] * v1[i + 1];
    e2 += x[i] * v2[i];
    o2 += x[i + 1] * v2[i + 1];
    e3 += x[i] * v3[i];
    o3 += x[i + 1] * v3[i + 1];
  }
  if (i < n) {
    e0 += x[i] * v0[i];
    e1 += x[i] * v1[i];
    e2 += x[i] * v2[i];
    e3 += x[i] * v3[i];
  }
  out[0] = e0 + o0;
  out[1] = e1 + o1;
  out[2] = e2 + o2;
  out[3] = e3 + o3;
}

#ifdef __wasm_simd128__
inline void dot4_simd(int n, const double* __restrict x, const double* __restrict v0, const double* __restrict v1,
                      const double* __restrict v2, const double* __restrict v3, double* __restrict out) {
  v128_t s0 = wasm_f64x2_splat(0.0), s1 = s0, s2 = s0, s3 = s0;
  int i = 0;
  for (; i + 1 < n; i += 2) {
    const v128_t xi = wasm_v128_load(x + i);
    s0 = wasm_f64x2_add(s0, wasm_f64x2_mul(xi, wasm_v128_load(v0 + i)));
    s1 = wasm_f64x2_add(s1, wasm_f64x2_mul(xi, wasm_v128_load(v1 + i)));
    s2 = wasm_f64x2_add(s2, wasm_f64x2_mul(xi, wasm_v128_load(v2 + i)));
    s3 = wasm_f64x2_add(s3, wasm_f64x2_mul(xi, wasm_v128_load(v3 + i)));
  }
  double e[4] = {wasm_f64x2_extract_lane(s0, 0), wasm_f64x2_extract_lane(s1, 0), wasm_f64x2_extract_lane(s2, 0),
                 wasm_f64x2_extract_lane(s3, 0)};
  if (i < n) {
    e[0] += x[i] * v0[i];
    e[1] += x[i] * v1[i];
    e[2] += x[i] * v2[i];
    e[3] += x[i] * v3[i];
  }
  out[0] = e[0] + wasm_f64x2_extract_lane(s0, 1);
  out[1] = e[1] + wasm_f64x2_extract_lane(s1, 1);
  out[2] = e[2] + wasm_f64x2_extract_lane(s2, 1);
  out[3] = e[3] + wasm_f64x2_extract_lane(s3, 1);
}
#endif

inline void dot4(int n, const double* __restrict x, const double* __restrict v0, const double* __restrict v1,
                 const double* __restrict v2, const double* __restrict v3, double* __restrict out) {
#ifdef __wasm_simd128__
  dot4_simd(n, x, v0, v1, v2, v3, out);
#else
  dot4_scalar(n, x, v0, v1, v2, v3, out);
#endif
}

// y[j] = A(:, j) . x for each of the cols columns of A (A^T x without a transposed copy).
inline void gemv_t(int rows, int cols, const double* __restrict a, int lda, const double* __restrict x,
                   double* __restrict y) {
  for (int j = 0; j < cols; ++j) y[j] = dot(rows, a + j * lda, x);
}

// H = D - Z Z^T, all n by n and column-major (leading dimension n); Z is n by K (leading dimension ldz). Each
// column of H is one pass over the rows with the K products in registers.
template <int K>
inline void sub_outer(int n, const double* __restrict z, int ldz, const double* __restrict d, double* __restrict h) {
  for (int b = 0; b < n; ++b) {
    double zb[K];
    for (int m = 0; m < K; ++m) zb[m] = z[m * ldz + b];
    const double* __restrict db = d + b * n;
    double* __restrict hb = h + b * n;
    for (int i = 0; i < n; ++i) {
      double sum = 0.0;
      for (int m = 0; m < K; ++m) sum += z[m * ldz + i] * zb[m];
      hb[i] = db[i] - sum;
    }
  }
}

// y[0..rows) = A x, A column-major (rows by cols, leading dimension lda): a sum of scaled columns.
inline void gemv(int rows, int cols, const double* __restrict a, int lda, const double* __restrict x,
                 double* __restrict y) {
  for (int i = 0; i < rows; ++i) y[i] = 0.0;
  int j = 0;
  for (; j + 1 < cols; j += 2) axpy2(rows, x[j], a + j * lda, x[j + 1], a + (j + 1) * lda, y);
  if (j < cols) axpy(rows, x[j], a + j * lda, y);
}

// In-place Cholesky A = L L^T of the lower triangle of an n by n column-major block (leading dimension lda);
// the strict upper triangle is neither read nor written. Left-looking: column j is updated by the columns before
// it, four at a time (axpy4), so each element of column j is loaded and stored once per four columns. Returns
// false if A is not positive definite (a pivot <= 0), as Eigen's LLT reports.
inline bool cholesky(int n, double* a, int lda) {
  for (int j = 0; j < n; ++j) {
    double* cj = a + j * lda;
    const int len = n - j;
    int k = 0;
    for (; k + 3 < j; k += 4) {
      const double* c0 = a + k * lda;
      const double* c1 = c0 + lda;
      const double* c2 = c1 + lda;
      const double* c3 = c2 + lda;
      axpy4(len, -c0[j], c0 + j, -c1[j], c1 + j, -c2[j], c2 + j, -c3[j], c3 + j, cj + j);
    }
    for (; k < j; ++k) {
      const double* ck = a + k * lda;
      axpy(len, -ck[j], ck + j, cj + j);
    }
    const double pivot = cj[j];
    if (!(pivot > 0.0)) return false;
    const double d = std::sqrt(pivot);
    cj[j] = d;
    const double inv = 1.0 / d;
    for (int i = j + 1; i < n; ++i) cj[i] *= inv;
  }
  return true;
}

// b = L^-1 b in place (forward substitution by columns of L: axpy), L from cholesky().
inline void forward_substitute(int n, const double* l, int lda, double* b) {
  for (int k = 0; k < n; ++k) {
    const double* ck = l + k * lda;
    b[k] /= ck[k];
    axpy(n - k - 1, -b[k], ck + k + 1, b + k + 1);
  }
}

// b = L^-T b in place (backward substitution by rows of L^T: dot products of L's columns).
inline void backward_substitute_transposed(int n, const double* l, int lda, double* b) {
  for (int k = n - 1; k >= 0; --k) {
    const double* ck = l + k * lda;
    b[k] = (b[k] - dot(n - k - 1, ck + k + 1, b + k + 1)) / ck[k];
  }
}

// Solves (L L^T) x = b in place, L from cholesky().
inline void cholesky_solve(int n, const double* l, int lda, double* b) {
  forward_substitute(n, l, lda, b);
  backward_substitute_transposed(n, l, lda, b);
}

}  // namespace kernels
}  // namespace glissoir
