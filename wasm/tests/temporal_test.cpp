// The directional temporal model (temporal.h T6-T9): the metric in the fast solver, the model's fit and its smoother.
#include "core/temporal.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <random>

#include "core/fast_solver.h"
#include "test_rigs.h"

namespace glissoir {
namespace {

using testing_rigs::build;
using testing_rigs::make_rig;

// (T9) A metric W_s g I is the smoothness option itself: the same frame solved both ways lands on the same sliders,
// escapes across a multi-state slider's segments included (the rig's slider 1 has states {-1, 0, 1}).
TEST(Temporal, AnIsotropicMetricIsTheSmoothnessOption) {
  RigSpace space;
  ASSERT_TRUE(build(make_rig(30, 4, 8), &space).ok());
  const Zones zones = single_zone(space.point_count);
  FastSolverOptions options;
  options.realign_every = 0;
  options.smoothness = 20.0;
  FastSolver scalar, metric;
  scalar.precompute(space, zones, options);
  FastSolverOptions without = options;
  without.smoothness = 0.0;
  metric.precompute(space, zones, without);
  const double g = space.segment_slopes.colwise().squaredNorm().mean();
  metric.set_temporal_metric(options.smoothness * g * Eigen::MatrixXd::Identity(space.slider_count, space.slider_count));
  std::vector<unsigned char> valid(space.point_count, 1);
  Eigen::VectorXd posed = space.rest_values;
  posed[1] = -1.0;
  posed[2] = 0.4;
  Eigen::VectorXd target(3 * space.point_count);
  evaluate_rig(space, posed.data(), target.data());
  Eigen::VectorXd anchor = space.rest_values;
  anchor[1] = 0.5;
  for (const double m : {1.0, 2.0}) {
    Eigen::VectorXd a = anchor, b = anchor;
    scalar.solve_frame(target.data(), valid.data(), anchor.data(), a.data(), m);
    metric.solve_frame(target.data(), valid.data(), anchor.data(), b.data(), m);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9) << "anchor weight " << m;
  }
}

// (T6) Without an anchor and away from the bounds, the unbounded estimate is the bounded solution; against a bound it
// goes past it, where the points ask.
TEST(Temporal, TheUnboundedEstimateGoesPastABound) {
  RigSpace space;
  ASSERT_TRUE(build(make_rig(40, 6, 3), &space).ok());
  const Zones zones = single_zone(space.point_count);
  FastSolverOptions options;
  options.realign_every = 0;
  FastSolver solver;
  solver.precompute(space, zones, options);
  std::vector<unsigned char> valid(space.point_count, 1);
  Eigen::VectorXd posed = space.rest_values;
  posed[3] = 0.5 * (space.range_min[3] + space.range_max[3]) + 0.25;
  Eigen::VectorXd target(3 * space.point_count);
  evaluate_rig(space, posed.data(), target.data());
  Eigen::VectorXd s = space.rest_values, y(space.slider_count);
  solver.solve_frame(target.data(), valid.data(), nullptr, s.data());
  solver.unbounded_estimate(y.data());
  EXPECT_LT((y - s).cwiseAbs().maxCoeff(), 1e-6);
  // The points ask for 1.5 of a slider whose range ends at 1: its one segment's straight continuation.
  int j = 0;
  while (j < space.slider_count && space.segment_offsets[j + 1] - space.segment_offsets[j] != 1) ++j;
  ASSERT_LT(j, space.slider_count) << "the rig has a slider with one segment";
  const int seg = space.segment_offsets[j];
  // f = neutral + base + S slope inside the segment (rig_space.h), the other sliders at rest.
  const Eigen::VectorXd beyond = space.neutral + space.segment_bases.col(seg) + 1.5 * space.segment_slopes.col(seg);
  s = space.rest_values;
  solver.solve_frame(beyond.data(), valid.data(), nullptr, s.data());
  solver.unbounded_estimate(y.data());
  EXPECT_NEAR(s[j], space.segment_upper[seg], 1e-9);
  EXPECT_NEAR(y[j], 1.5, 1e-6);
}

// (T8) On a take made by the model itself — two directions, one moving fast and seen well, one barely moving and
// barely seen — the innovations' likelihood finds each direction's process noise, and the smoother's curves are
// closer to the truth than the measurements, most for the barely seen direction.
TEST(Temporal, TheModelFindsEachDirectionsMotionAndTheSmootherBeatsTheMeasurements) {
  const int n = 2, p = 3000;
  const double sigma = 0.01;
  // H_bar = U diag(mu) U^T with U a rotation by 30 degrees: directions that are not the sliders.
  const double c = std::cos(0.5236), s = std::sin(0.5236);
  Eigen::Matrix2d u;
  u << c, -s, s, c;
  const Eigen::Vector2d mu(4.0, 0.04);  // info mu / sigma^2: measurement std sigma / sqrt(mu) = 0.005 and 0.05
  const Eigen::Vector2d q(1e-3, 2.5e-4);  // the truth's change per frame: std 0.032 and 0.016 (reach 0.16, 3.2 frames)
  const Eigen::Matrix2d h = u * mu.asDiagonal() * u.transpose();
  std::mt19937 rng(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd truth(n, p), measured(n, p);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  std::vector<double> share(p, 1.0);
  for (int t = 0; t < p; ++t) {
    for (int k = 0; k < n; ++k) x[k] += std::sqrt(q[k]) * normal(rng);
    Eigen::Vector2d z;
    for (int k = 0; k < n; ++k) z[k] = x[k] + sigma / std::sqrt(mu[k]) * normal(rng);
    truth.col(t) = u * x;
    measured.col(t) = u * z;
  }
  share[1500] = 0.0;  // a held frame measures nothing
  const DirectionalModel model = fit_directional_model(measured, share, h, sigma);
  // Eigen sorts the eigenvalues ascending: direction 0 is the barely seen one.
  ASSERT_NEAR(model.info[0] * sigma * sigma, mu[1], 1e-9);
  EXPECT_NEAR(std::log10(model.process[0]), std::log10(q[1]), 0.3);
  EXPECT_NEAR(std::log10(model.process[1]), std::log10(q[0]), 0.15);
  Eigen::MatrixXd smoothed;
  smooth_directions(model, measured, share, &smoothed);
  const double measured_error = (measured - truth).cwiseAbs().mean(), smoothed_error = (smoothed - truth).cwiseAbs().mean();
  std::printf("directional model: q %.2g / %.2g (truth %.2g / %.2g), reach %.1f / %.1f frames, |error| measured %.4f, smoothed %.4f\n",
              model.process[1], model.process[0], q[0], q[1], model.reach(1), model.reach(0), measured_error, smoothed_error);
  EXPECT_LT(smoothed_error, 0.6 * measured_error);
  // The barely seen direction is averaged over several frames (within kMaxSmoothingFrames), the well-seen one over few.
  EXPECT_GT(model.reach(0), 2.0);
  EXPECT_LE(model.reach(0), kMaxSmoothingFrames + 1e-9);
  EXPECT_LT(model.reach(1), 2.0);
  // (T9) The metric is sigma^2 U diag(1 / q) U^T.
  const Eigen::MatrixXd a = model.metric();
  EXPECT_NEAR((model.basis.transpose() * a * model.basis)(0, 0), sigma * sigma / model.process[0], 1e-6 * sigma * sigma / model.process[0]);
}

// A random walk x_t = x_t-1 + L e_t (e_t standard normal) measured along U's axes with the standard errors `error`:
// y_t = U (U^T x_t + error .* e'_t).
void simulate_motion(const Eigen::Matrix2d& l, const Eigen::Matrix2d& u, const Eigen::Vector2d& error, int p,
                     unsigned seed, Eigen::MatrixXd* truth, Eigen::MatrixXd* measured) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  truth->resize(2, p);
  measured->resize(2, p);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  for (int t = 0; t < p; ++t) {
    const Eigen::Vector2d step(normal(rng), normal(rng));
    x += l * step;
    truth->col(t) = x;
    const Eigen::Vector2d noise(normal(rng), normal(rng));
    measured->col(t) = u * (u.transpose() * x + error.cwiseProduct(noise));
  }
}

// (T12) The coupled model: two sliders that move together (the truth's process covariance Q has one strong
// direction at 45 degrees and one 100x weaker, neither an axis of H_bar, the sliders' measurement precision): EM
// finds Q from the measurements, and smoothing the motion the take shows together beats T8's directions of H_bar.
TEST(Temporal, TheCoupledModelFindsTheMotionsCovarianceAndBeatsTheDirections) {
  const int n = 2, p = 3000;
  const double sigma = 0.01;
  // H_bar's directions: the sliders turned by 30 degrees; measurement std 0.005 and 0.05 along them.
  const Eigen::Matrix2d u = Eigen::Rotation2Dd(0.5236).toRotationMatrix();
  const Eigen::Vector2d mu(4.0, 0.04);
  const Eigen::Matrix2d h = u * mu.asDiagonal() * u.transpose();
  Eigen::Matrix2d v;  // the truth's motion: along (1, 1) / sqrt 2 with variance 1e-3, across it 1e-5
  v << M_SQRT1_2, -M_SQRT1_2, M_SQRT1_2, M_SQRT1_2;
  const Eigen::Vector2d lambda(1e-3, 1e-5);
  const Eigen::Matrix2d q = v * lambda.asDiagonal() * v.transpose();
  Eigen::MatrixXd truth, measured;
  simulate_motion(v * lambda.cwiseSqrt().asDiagonal(), u, mu.cwiseSqrt().cwiseInverse() * sigma, p, 11, &truth, &measured);
  const std::vector<double> share(p, 1.0);
  const DirectionalModel directional = fit_directional_model(measured, share, h, sigma);
  const DirectionalModel coupled = fit_coupled_model(measured, share, h, sigma, kUncappedSmoothingFrames);
  Eigen::MatrixXd by_directions, by_coupled;
  smooth_directions(directional, measured, share, &by_directions);
  smooth_directions(coupled, measured, share, &by_coupled);
  const double e_directions = (by_directions - truth).cwiseAbs().mean(), e_coupled = (by_coupled - truth).cwiseAbs().mean();
  // The fitted Q in slider units: F diag(lambda) F^T.
  const Eigen::MatrixXd fitted = coupled.synthesis * coupled.process.asDiagonal() * coupled.synthesis.transpose();
  std::printf("coupled model: |error| directions %.4f, coupled %.4f; Q fitted [%.2g %.2g; %.2g %.2g], truth [%.2g %.2g; %.2g %.2g]\n",
              e_directions, e_coupled, fitted(0, 0), fitted(0, 1), fitted(1, 0), fitted(1, 1), q(0, 0), q(0, 1), q(1, 0), q(1, 1));
  EXPECT_LT(e_coupled, 0.9 * e_directions);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) EXPECT_NEAR(fitted(i, j), q(i, j), 0.2 * q(0, 0)) << i << "," << j;
  // (T9) in the coupled model's directions: the metric is sigma^2 Q^-1.
  const Eigen::MatrixXd expected = sigma * sigma * fitted.inverse();
  EXPECT_LT((coupled.metric() - expected).norm(), 1e-6 * expected.norm());
  // The reach bound holds where the identity's mismatch exceeds the noise, and is lifted under it.
  EXPECT_EQ(coupled_reach_bound(2.0, 1.0), kMaxSmoothingFrames);
  EXPECT_EQ(coupled_reach_bound(0.1, 1.0), kUncappedSmoothingFrames);
}

// (T10) The live solve's causal filter: the anchored solve against the frame before in filter_metric() is the
// steady-state Kalman filter of the same model, and it beats the measurements (not the smoother, which sees both
// sides).
TEST(Temporal, TheFilterMetricIsTheSteadyKalmanFilter) {
  const int n = 2, p = 3000;
  const double sigma = 0.01;
  const double c = std::cos(0.5236), s = std::sin(0.5236);
  Eigen::Matrix2d u;
  u << c, -s, s, c;
  const Eigen::Vector2d mu(4.0, 0.04);
  const Eigen::Vector2d q(1e-3, 2.5e-4);
  const Eigen::Matrix2d h = u * mu.asDiagonal() * u.transpose();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd truth(n, p), measured(n, p);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  std::vector<double> share(p, 1.0);
  for (int t = 0; t < p; ++t) {
    for (int k = 0; k < n; ++k) x[k] += std::sqrt(q[k]) * normal(rng);
    Eigen::Vector2d z;
    for (int k = 0; k < n; ++k) z[k] = x[k] + sigma / std::sqrt(mu[k]) * normal(rng);
    truth.col(t) = u * x;
    measured.col(t) = u * z;
  }
  const DirectionalModel model = fit_directional_model(measured, share, h, sigma);
  // The scalar filter's predicted variance, iterated to its fixed point, per direction.
  const Eigen::MatrixXd af = model.filter_metric();
  for (int k = 0; k < n; ++k) {
    const double r = 1.0 / model.info[k], qk = model.process[k];
    double v = r;
    for (int it = 0; it < 10000; ++it) v = (v + qk) * r / (v + qk + r);
    const double weight = (model.basis.col(k).transpose() * af * model.basis.col(k))(0, 0);
    EXPECT_NEAR(weight, sigma * sigma / (v + qk), 1e-9 * sigma * sigma / (v + qk));
  }
  // The anchored solve S_t = argmin (S - y_t)^T H (S - y_t) / sigma^2-scaled + (S - S_t-1)^T A_f (S - S_t-1): the
  // data term of a frame is (S - y)^T H (S - y) in the fast solver's units (temporal.h T6).
  Eigen::MatrixXd filtered(n, p);
  filtered.col(0) = measured.col(0);
  const Eigen::Matrix2d sum = h + af;
  const Eigen::Matrix2d lhs = sum.inverse();
  for (int t = 1; t < p; ++t) filtered.col(t) = lhs * (h * measured.col(t) + af * filtered.col(t - 1));
  Eigen::MatrixXd smoothed;
  smooth_directions(model, measured, share, &smoothed);
  const double measured_error = (measured - truth).cwiseAbs().mean(), filtered_error = (filtered - truth).cwiseAbs().mean(),
               smoothed_error = (smoothed - truth).cwiseAbs().mean();
  std::printf("causal filter: |error| measured %.4f, filtered %.4f, smoothed %.4f\n", measured_error, filtered_error, smoothed_error);
  EXPECT_LT(filtered_error, 0.8 * measured_error);
  EXPECT_GT(filtered_error, smoothed_error);
}

}  // namespace
}  // namespace glissoir
