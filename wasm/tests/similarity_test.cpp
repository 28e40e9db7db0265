#include "core/similarity.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace glissoir {
namespace {

Eigen::Matrix3Xd random_points(int k, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix3Xd p(3, k);
  for (int i = 0; i < k; ++i) p.col(i) = Eigen::Vector3d(n(rng), n(rng), n(rng));
  return p;
}

TEST(FitSimilarity, RecoversAKnownSimilarity) {
  const Eigen::Matrix3Xd src = random_points(40, 7);
  Similarity truth;
  truth.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  truth.scale = 2.5;
  truth.translation = Eigen::Vector3d(0.3, -4.0, 10.0);
  const Eigen::Matrix3Xd dst = truth.apply(src);

  Similarity fit;
  ASSERT_EQ(fit_similarity(src, dst, Eigen::VectorXd(), SimilarityOptions(), &fit), SimilarityStatus::kOk);
  EXPECT_LT((fit.rotation - truth.rotation).norm(), 1e-10);
  EXPECT_NEAR(fit.scale, truth.scale, 1e-10);
  EXPECT_LT((fit.translation - truth.translation).norm(), 1e-9);
  EXPECT_LT((fit.inverse().apply(dst) - src).norm(), 1e-9);
}

TEST(FitSimilarity, ReflectionGuardKeepsAProperRotation) {
  const Eigen::Matrix3Xd src = random_points(20, 3);
  Eigen::Matrix3Xd dst = src;
  dst.row(0) *= -1.0;  // a mirror image: the best orthogonal map is a reflection, which must be refused
  Similarity fit;
  ASSERT_EQ(fit_similarity(src, dst, Eigen::VectorXd(), SimilarityOptions(), &fit), SimilarityStatus::kOk);
  EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
}

TEST(FitSimilarity, ZeroWeightsExcludeOutliers) {
  const Eigen::Matrix3Xd src = random_points(30, 11);
  Similarity truth;
  truth.rotation = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  truth.scale = 0.5;
  Eigen::Matrix3Xd dst = truth.apply(src);
  dst.col(4) += Eigen::Vector3d(100, 100, 100);
  Eigen::VectorXd w = Eigen::VectorXd::Ones(30);
  w[4] = 0.0;
  Similarity fit;
  ASSERT_EQ(fit_similarity(src, dst, w, SimilarityOptions(), &fit), SimilarityStatus::kOk);
  EXPECT_NEAR(fit.scale, 0.5, 1e-10);
}

TEST(FitSimilarity, CollinearPointsAreDegenerate) {
  Eigen::Matrix3Xd src(3, 5);
  for (int i = 0; i < 5; ++i) src.col(i) = Eigen::Vector3d(i, 2.0 * i, 0.5 * i);
  Similarity fit;
  EXPECT_EQ(fit_similarity(src, src, Eigen::VectorXd(), SimilarityOptions(), &fit), SimilarityStatus::kDegenerate);
  EXPECT_EQ(fit_similarity(src.leftCols(2), src.leftCols(2), Eigen::VectorXd(), SimilarityOptions(), &fit),
            SimilarityStatus::kTooFewPoints);
}

TEST(FitSimilarity, ScaleBoundsHold) {
  const Eigen::Matrix3Xd src = random_points(10, 5);
  const Eigen::Matrix3Xd dst = 3.0 * src;
  SimilarityOptions options;
  options.max_scale = 1.2;
  Similarity fit;
  ASSERT_EQ(fit_similarity(src, dst, Eigen::VectorXd(), options, &fit), SimilarityStatus::kOk);
  EXPECT_DOUBLE_EQ(fit.scale, 1.2);
}

}  // namespace
}  // namespace glissoir
