// The fast solver's dense kernels (core/dense_kernels.h) against Eigen, natively (the plain C++ path). The WASM
// SIMD path is checked against this plain path, bit for bit, by dense_kernels_simd_check.cpp in the WASM build.
#include "core/dense_kernels.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <random>

namespace glissoir {
namespace {

Eigen::MatrixXd random_matrix(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = n(rng);
  return m;
}

// Lengths around the two-lane width and the solver's sizes (52 sliders, 97 points, 3 x 97 rows).
const int kLengths[] = {0, 1, 2, 3, 7, 52, 97, 291};

TEST(DenseKernels, DotAndDot4MatchEigen) {
  for (int n : kLengths) {
    const Eigen::MatrixXd v = random_matrix(n, 5, 11 + n);
    EXPECT_NEAR(kernels::dot(n, v.col(0).data(), v.col(1).data()), v.col(0).dot(v.col(1)), 1e-12 * (1 + n));
    double out[4];
    kernels::dot4(n, v.col(0).data(), v.col(1).data(), v.col(2).data(), v.col(3).data(), v.col(4).data(), out);
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(out[r], v.col(0).dot(v.col(1 + r)), 1e-12 * (1 + n));
    EXPECT_EQ(out[0], kernels::dot(n, v.col(0).data(), v.col(1).data()));  // the same order of additions
  }
}

TEST(DenseKernels, GemvAndTransposedGemvMatchEigen) {
  for (int rows : {1, 6, 52, 291})
    for (int cols : {1, 5, 52}) {
      const Eigen::MatrixXd a = random_matrix(rows, cols, rows * 100 + cols);
      const Eigen::VectorXd x = random_matrix(cols, 1, 3), xt = random_matrix(rows, 1, 4);
      Eigen::VectorXd y(rows), yt(cols);
      kernels::gemv(rows, cols, a.data(), rows, x.data(), y.data());
      kernels::gemv_t(rows, cols, a.data(), rows, xt.data(), yt.data());
      EXPECT_LT((y - a * x).cwiseAbs().maxCoeff(), 1e-12 * cols);
      EXPECT_LT((yt - a.transpose() * xt).cwiseAbs().maxCoeff(), 1e-12 * rows);
    }
}

TEST(DenseKernels, SubOuterIsDMinusZZt) {
  const Eigen::MatrixXd z = random_matrix(52, 6, 8), d = random_matrix(52, 52, 9);
  Eigen::MatrixXd h(52, 52);
  kernels::sub_outer<6>(52, z.data(), 52, d.data(), h.data());
  EXPECT_LT((h - (d - z * z.transpose())).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DenseKernels, CholeskySolvesLikeEigensLlt) {
  for (int n : {1, 2, 6, 31, 52}) {
    const Eigen::MatrixXd m = random_matrix(n, n, 20 + n);
    const Eigen::MatrixXd spd = m * m.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd b = random_matrix(n, 1, 30 + n);
    Eigen::MatrixXd l = spd;
    l.triangularView<Eigen::StrictlyUpper>().setConstant(7.0);  // never read nor written
    ASSERT_TRUE(kernels::cholesky(n, l.data(), n));
    const Eigen::MatrixXd expected_l = spd.llt().matrixL();
    EXPECT_LT((l.triangularView<Eigen::Lower>().toDenseMatrix() - expected_l).cwiseAbs().maxCoeff(), 1e-10);
    for (int j = 1; j < n; ++j) EXPECT_EQ(l(0, j), 7.0);
    Eigen::VectorXd x = b;
    kernels::cholesky_solve(n, l.data(), n, x.data());
    EXPECT_LT((spd * x - b).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(DenseKernels, CholeskyRefusesAMatrixThatIsNotPositiveDefinite) {
  Eigen::Matrix3d m;
  m << 1, 2, 0, 2, 1, 0, 0, 0, 1;  // eigenvalues 3, -1, 1
  EXPECT_FALSE(kernels::cholesky(3, m.data(), 3));
}

}  // namespace
}  // namespace glissoir
