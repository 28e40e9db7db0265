#include "core/fast_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "core/reference_solver.h"
#include "test_rigs.h"

namespace glissoir {
namespace {

using testing_rigs::build;
using testing_rigs::make_rig;

Eigen::VectorXd random_sliders(const RigSpace& space, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd s(space.slider_count);
  for (int j = 0; j < space.slider_count; ++j) {
    const double x = u(*rng);
    // A quarter of the sliders sit on a bound, to exercise the active set.
    s[j] = x < 0.25 ? space.range_max[j] : space.range_min[j] + u(*rng) * (space.range_max[j] - space.range_min[j]);
  }
  return s;
}

// A made-up rig's space (test_rigs.h) in one zone, and a fast solver precomputed on it with `options`.
struct SolverOnRig {
  RigSpace space;
  Zones zones;
  FastSolver solver;
  std::vector<unsigned char> valid;

  SolverOnRig(int points, int sliders, unsigned seed, const FastSolverOptions& options) {
    EXPECT_TRUE(build(make_rig(points, sliders, seed), &space).ok());
    zones = single_zone(space.point_count);
    solver.precompute(space, zones, options);
    valid.assign(space.point_count, 1);
  }
};

FastSolverOptions without_realignment() {
  FastSolverOptions options;
  options.realign_every = 0;
  return options;
}

TEST(FastSolver, RecoversSlidersFromPointsTheRigProduced) {
  SolverOnRig fx(40, 12, 5, without_realignment());
  const RigSpace& space = fx.space;
  std::vector<unsigned char>& valid = fx.valid;
  std::mt19937 rng(9);
  Eigen::VectorXd sliders = space.rest_values;
  for (int frame = 0; frame < 20; ++frame) {
    const Eigen::VectorXd truth = random_sliders(space, &rng);
    Eigen::VectorXd target(3 * space.point_count);
    evaluate_rig(space, truth.data(), target.data());
    // Some frames lose points (NaN), which must be excluded, not fitted.
    std::fill(valid.begin(), valid.end(), 1);
    if (frame % 3 == 0)
      for (int i = 0; i < 6; ++i) {
        valid[(frame + 5 * i) % space.point_count] = 0;
        target.segment<3>(3 * ((frame + 5 * i) % space.point_count)).setConstant(std::nan(""));
      }
    const FrameResult r = fx.solver.solve_frame(target.data(), valid.data(), nullptr, sliders.data());
    EXPECT_LT((sliders - truth).cwiseAbs().maxCoeff(), 1e-6) << "frame " << frame;
    EXPECT_LT(r.energy_fixed, 1e-12);
    EXPECT_TRUE(std::isfinite(r.energy_fixed));
  }
}

TEST(FastSolver, BoundsHoldWhenTheTargetAsksForMore) {
  SolverOnRig fx(20, 4, 6, without_realignment());
  const RigSpace& space = fx.space;
  // Twice the full delta of slider 0 and of slider 1's +1 state: the best bounded answer is the bound.
  Eigen::VectorXd target = space.neutral + 2.0 * (space.state_positions.col(1) - space.neutral) +
                           2.0 * (space.state_positions.col(4) - space.neutral);
  Eigen::VectorXd s = space.rest_values;
  fx.solver.solve_frame(target.data(), fx.valid.data(), nullptr, s.data());
  for (int j = 0; j < space.slider_count; ++j) {
    EXPECT_GE(s[j], space.range_min[j]);
    EXPECT_LE(s[j], space.range_max[j]);
  }
  EXPECT_NEAR(s[0], 1.0, 0.05);
  EXPECT_NEAR(s[1], 1.0, 0.05);
}

TEST(FastSolver, GlobalRealignmentRemovesARigidHeadMotion) {
  FastSolverOptions options;
  options.realign_every = 1;
  options.realign.mode = RealignMode::kGlobal;
  options.realign.global.allow_scale = false;
  options.max_iterations = 200;
  options.relative_tolerance = 1e-12;
  SolverOnRig fx(60, 8, 7, options);
  const RigSpace& space = fx.space;
  std::mt19937 rng(3);
  const Eigen::VectorXd truth = random_sliders(space, &rng) * 0.5;
  Eigen::VectorXd clean(3 * space.point_count);
  evaluate_rig(space, truth.data(), clean.data());
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.08, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  Eigen::VectorXd moved(3 * space.point_count);
  for (int i = 0; i < space.point_count; ++i)
    moved.segment<3>(3 * i) = rot * clean.segment<3>(3 * i) + Eigen::Vector3d(0.1, -0.05, 0.02);
  Eigen::VectorXd s = space.rest_values;
  const FrameResult r = fx.solver.solve_frame(moved.data(), fx.valid.data(), nullptr, s.data());
  EXPECT_LT((s - truth).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(r.energy_realigned, 1e-6 * r.energy_fixed);  // the fixed target still carries the head motion
}

// A made-up face ten radii (RMS radius ~1.7) above its rig's origin, as a full-body rig's head is (Rocketbox's 1.6 m
// up, its face 0.15 m across): its neutral and every state moved up by 16; one expression of it, and its centre.
struct FarFace {
  RigSpace space;
  Eigen::VectorXd truth, clean;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;

  FarFace() {
    testing_rigs::FlatRig flat = make_rig(60, 8, 7);
    for (size_t i = 1; i < flat.neutral.size(); i += 3) flat.neutral[i] += 16.0;
    for (size_t i = 1; i < flat.positions.size(); i += 3) flat.positions[i] += 16.0;
    EXPECT_TRUE(build(flat, &space).ok());
    std::mt19937 rng(3);
    truth = random_sliders(space, &rng) * 0.5;
    clean.resize(3 * space.point_count);
    evaluate_rig(space, truth.data(), clean.data());
    for (int i = 0; i < space.point_count; ++i) centre += clean.segment<3>(3 * i) / space.point_count;
    for (int i = 0; i < space.point_count; ++i) radius += (clean.segment<3>(3 * i) - centre).squaredNorm() / space.point_count;
    radius = std::sqrt(radius);
  }
  // The expression with the head turned by `degrees` about its centre (and moved by `shift`).
  Eigen::VectorXd turned(int degrees, const Eigen::Vector3d& shift) const {
    const Eigen::Matrix3d rot =
        Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d(0.4, 1.0, 0.6).normalized()).toRotationMatrix();
    Eigen::VectorXd moved(clean.size());
    for (int i = 0; i < space.point_count; ++i) moved.segment<3>(3 * i) = rot * (clean.segment<3>(3 * i) - centre) + centre + shift;
    return moved;
  }
};

// An actor turns her head more than 30 degrees from her neutral (the Pexels clip: 32 over frames 396-436, where the
// bound of 30 held the pose and, bounding the rotation about the origin, threw Rocketbox's face 10-13 cm off its
// points: every point rejected as a glitch). Turned gradually to 50 degrees, frame after frame, the pose follows.
TEST(FastSolver, AHeadTurnedFarFromTheRigsOriginIsFollowedPast30Degrees) {
  const FarFace face;
  FastSolver solver;
  solver.precompute(face.space, single_zone(face.space.point_count), FastSolverOptions{});
  std::vector<unsigned char> valid(face.space.point_count, 1);
  Eigen::VectorXd s = face.space.rest_values;
  for (int degrees = 0; degrees <= 50; degrees += 5) {
    const Eigen::VectorXd moved = face.turned(degrees, Eigen::Vector3d(0.1, -0.05, 0.02));
    const FrameResult r = solver.solve_frame(moved.data(), valid.data(), nullptr, s.data());
    EXPECT_LT((s - face.truth).cwiseAbs().maxCoeff(), 1e-3) << degrees << " degrees";
    EXPECT_LT(r.energy_realigned, 1e-6 * r.energy_fixed) << degrees << " degrees";
  }
}

// Where the bound does hold the pose (a rotation past it), it turns the face about its centroid, not about the
// rig's origin: the face stays on its points, missing them only by the rotation the bound refuses.
TEST(FastSolver, ABoundedPoseTurnsAboutTheFaceNotTheRigsOrigin) {
  const FarFace face;
  FastSolverOptions options;
  options.realign.global.max_rotation = 30.0 * M_PI / 180.0;
  FastSolver solver;
  solver.precompute(face.space, single_zone(face.space.point_count), options);
  std::vector<unsigned char> valid(face.space.point_count, 1);
  Eigen::VectorXd s = face.space.rest_values;
  FrameResult r;
  for (int degrees = 0; degrees <= 40; degrees += 5) {
    const Eigen::VectorXd moved = face.turned(degrees, Eigen::Vector3d::Zero());
    r = solver.solve_frame(moved.data(), valid.data(), nullptr, s.data());
  }
  // 10 degrees refused: at most that rotation's residual over the face, RMS theta x radius per point (about 0.3),
  // not the face thrown by theta x its height (16: about 2.8 per point).
  const double refused = 10.0 * M_PI / 180.0 * face.radius;
  EXPECT_LT(r.energy_realigned, 2.0 * face.space.point_count * refused * refused);
}

// The depth weight (a monocular tracker's points): W = I - (1 - w) c c^T per point is the same as an isotropic
// solve of the problem carried by A = W^(1/2) = I - (1 - sqrt w) c c^T, rig and target alike.
TEST(FastSolver, ADepthWeightSolvesTheWeightedProblem) {
  FastSolverOptions options = without_realignment();
  options.depth_weight = 0.05;
  const testing_rigs::FlatRig flat = make_rig(30, 10, 21);
  const Eigen::Vector3d c = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  const Eigen::Matrix3d a = Eigen::Matrix3d::Identity() - (1.0 - std::sqrt(options.depth_weight)) * c * c.transpose();
  testing_rigs::FlatRig carried = flat;
  for (size_t at = 0; at + 3 <= carried.positions.size(); at += 3)
    Eigen::Map<Eigen::Vector3d>(carried.positions.data() + at) = a * Eigen::Map<const Eigen::Vector3d>(flat.positions.data() + at);
  for (size_t at = 0; at + 3 <= carried.neutral.size(); at += 3)
    Eigen::Map<Eigen::Vector3d>(carried.neutral.data() + at) = a * Eigen::Map<const Eigen::Vector3d>(flat.neutral.data() + at);
  RigSpace space, carried_space;
  ASSERT_TRUE(build(flat, &space).ok());
  ASSERT_TRUE(build(carried, &carried_space).ok());
  const Zones zones = single_zone(space.point_count);
  FastSolver weighted, isotropic;
  weighted.precompute(space, zones, options);
  isotropic.precompute(carried_space, zones, without_realignment());
  std::vector<unsigned char> valid(space.point_count, 1);
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int frame = 0; frame < 6; ++frame) {
    const Eigen::VectorXd truth = random_sliders(space, &rng) * 0.7;
    Eigen::VectorXd target(3 * space.point_count), carried_target(3 * space.point_count);
    evaluate_rig(space, truth.data(), target.data());
    for (int i = 0; i < space.point_count; ++i) {
      // Much more noise along the axis than across it.
      target.segment<3>(3 * i) += 0.3 * g(rng) * c + 0.02 * Eigen::Vector3d(g(rng), g(rng), g(rng));
      carried_target.segment<3>(3 * i) = a * target.segment<3>(3 * i);
    }
    if (frame == 3) {
      valid[7] = 0;  // a missing point's depth term leaves the Hessian with it
      target.segment<3>(21).setConstant(std::nan(""));
      carried_target.segment<3>(21).setConstant(std::nan(""));
    }
    Eigen::VectorXd s = space.rest_values, s_iso = space.rest_values;
    const FrameResult r = weighted.solve_frame(target.data(), valid.data(), nullptr, s.data(), 1.0, c.data());
    const FrameResult r_iso = isotropic.solve_frame(carried_target.data(), valid.data(), nullptr, s_iso.data());
    EXPECT_LT((s - s_iso).cwiseAbs().maxCoeff(), 1e-7) << "frame " << frame;
    EXPECT_NEAR(r.energy_weighted, r_iso.energy_realigned, 1e-7 * (1.0 + r_iso.energy_realigned));
  }
}

// With the whole-face pose solved jointly, the weighted solution is a minimum of the weighted energy over the
// sliders and the pose (W along the frame's starting direction R c), and it finds the truth better than the
// isotropic solve when the noise is mostly along the axis.
TEST(FastSolver, ADepthWeightWithThePoseMinimisesTheWeightedEnergy) {
  FastSolverOptions options;
  options.realign_every = 1;
  options.realign.mode = RealignMode::kGlobal;
  options.realign.global.allow_scale = false;
  options.max_iterations = 200;
  options.relative_tolerance = 1e-12;
  FastSolverOptions weighted_options = options;
  weighted_options.depth_weight = 0.02;
  SolverOnRig fx(80, 6, 8, weighted_options);
  SolverOnRig iso(80, 6, 8, options);
  const RigSpace& space = fx.space;
  std::mt19937 rng(12);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Vector3d c = Eigen::Vector3d(0.1, 0.2, 1.0).normalized();
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.15, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(0.1, -0.05, 0.02);
  double error_weighted = 0.0, error_iso = 0.0;
  for (int frame = 0; frame < 8; ++frame) {
    Eigen::VectorXd truth = random_sliders(space, &rng) * 0.5;
    Eigen::VectorXd clean(3 * space.point_count), moved(3 * space.point_count);
    evaluate_rig(space, truth.data(), clean.data());
    for (int i = 0; i < space.point_count; ++i)
      moved.segment<3>(3 * i) = rot * clean.segment<3>(3 * i) + shift + 0.2 * g(rng) * c +
                                0.005 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    // Both start from the true pose (realigned y = R^T (x - shift)), so the weight's direction is R^T c.
    fx.solver.warm_start_pose(rot.transpose(), -rot.transpose() * shift);
    iso.solver.warm_start_pose(rot.transpose(), -rot.transpose() * shift);
    Eigen::VectorXd s = space.rest_values, s_iso = space.rest_values;
    const FrameResult r = fx.solver.solve_frame(moved.data(), fx.valid.data(), nullptr, s.data(), 1.0, c.data());
    iso.solver.solve_frame(moved.data(), iso.valid.data(), nullptr, s_iso.data());
    error_weighted += (s - truth).cwiseAbs().sum();
    error_iso += (s_iso - truth).cwiseAbs().sum();
    const Eigen::Vector3d d = rot.transpose() * c;
    const Eigen::Matrix3d w = Eigen::Matrix3d::Identity() - (1.0 - weighted_options.depth_weight) * d * d.transpose();
    const auto energy = [&](const Eigen::VectorXd& sliders, const Eigen::Matrix3d& r_pose, const Eigen::Vector3d& t_pose) {
      Eigen::VectorXd fit(3 * space.point_count);
      evaluate_rig(space, sliders.data(), fit.data());
      double e = 0.0;
      for (int i = 0; i < space.point_count; ++i) {
        const Eigen::Vector3d res = r_pose * moved.segment<3>(3 * i) + t_pose - fit.segment<3>(3 * i);
        e += res.dot(w * res);
      }
      return e;
    };
    const Eigen::Matrix3d r_star = fx.solver.pose_rotation();
    const Eigen::Vector3d t_star = fx.solver.pose_translation();
    const double e_star = energy(s, r_star, t_star);
    EXPECT_NEAR(e_star, r.energy_weighted, 1e-9 * (1.0 + e_star));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd s2 = s;
      for (int j = 0; j < space.slider_count; ++j) s2[j] = space.clamp(j, s2[j] + 1e-3 * u(rng));
      const Eigen::Matrix3d r2 =
          Eigen::AngleAxisd(1e-3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix() * r_star;
      const Eigen::Vector3d t2 = t_star + 1e-3 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      EXPECT_GE(energy(s2, r2, t2), e_star * (1.0 - 1e-9)) << "frame " << frame << " trial " << trial;
    }
  }
  EXPECT_LT(error_weighted, 0.5 * error_iso);
}

// An escape (a jump to another segment of a multi-state slider) is judged on the whole energy the bounded solve
// minimises, the smoothness anchor and the prior on combinations included (one code path: the anchor here). Judged
// on the data alone it was taken, undone by the solve and the segment move back, taken again, n + 1 times per solve,
// and the frame ended on the jump's value: the
// data's -1 here, against an anchor at +0.5 that outweighs it (README "Benchmark", Rocketbox with 468 points).
TEST(FastSolver, EscapesWeighTheWholeEnergy) {
  FastSolverOptions options = without_realignment();
  options.smoothness = 20.0;
  SolverOnRig fx(30, 4, 8, options);
  const RigSpace& space = fx.space;
  // Slider 1 has states {-1, 0, 1}: the points ask for its -1 state, the anchor for +0.5.
  Eigen::VectorXd posed = space.rest_values;
  posed[1] = -1.0;
  Eigen::VectorXd target(3 * space.point_count);
  evaluate_rig(space, posed.data(), target.data());
  Eigen::VectorXd anchor = space.rest_values;
  anchor[1] = 0.5;
  // The whole energy at the solve's answer and at the points' answer: data + W_s g ||S - anchor||^2, g the mean
  // squared slope (fast_solver.h).
  const double g = space.segment_slopes.colwise().squaredNorm().mean();
  auto energy = [&](const Eigen::VectorXd& s) {
    Eigen::VectorXd f(3 * space.point_count);
    evaluate_rig(space, s.data(), f.data());
    return (f - target).squaredNorm() + options.smoothness * g * (s - anchor).squaredNorm();
  };
  Eigen::VectorXd s = anchor;
  fx.solver.solve_frame(target.data(), fx.valid.data(), anchor.data(), s.data());
  EXPECT_GT(s[1], 0.0);
  // No higher than where it started (the energy cannot rise: fast_solver.h), nor than the points' answer.
  EXPECT_LE(energy(s), energy(anchor));
  EXPECT_LT(energy(s), energy(posed));
}

// Robust points (fast_solver.h): one point thrown 20x the noise off its place, with the whole-face pose solved as
// the default does. The plain least squares moves the sliders by more than the noise does; with the robust weights
// (scale: 3 sqrt(3) x the noise, as Session sets it; the default Cauchy tail) the glitch moves them by less than the
// noise, close to the solve without the point, the point is counted as rejected, and a frame with no glitch solves exactly as without them.
TEST(FastSolver, AGlitchedPointDoesNotMoveTheSliders) {
  FastSolverOptions plain;
  plain.realign.mode = RealignMode::kGlobal;
  FastSolverOptions robust = plain;
  const testing_rigs::FlatRig flat = make_rig(24, 6, 31);
  RigSpace space;
  ASSERT_TRUE(build(flat, &space).ok());
  const double sigma = 1e-3 * face_size(space.neutral);
  robust.robust_scale = 3.0 * std::sqrt(3.0) * sigma;
  for (const RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    robust.robust_loss = loss;
    const Zones zones = single_zone(space.point_count);
    std::mt19937 rng(12);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<unsigned char> valid(space.point_count, 1);
    double noise_error = 0.0, plain_move = 0.0, robust_move = 0.0, from_dropped = 0.0;
    for (int frame = 0; frame < 12; ++frame) {
      const Eigen::VectorXd truth = random_sliders(space, &rng) * 0.6;
      Eigen::VectorXd noisy(3 * space.point_count);
      evaluate_rig(space, truth.data(), noisy.data());
      for (int r = 0; r < noisy.size(); ++r) noisy[r] += sigma * g(rng);
      Eigen::VectorXd glitched = noisy;
      const Eigen::Vector3d direction = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      glitched.segment<3>(3 * (frame % space.point_count)) += 20.0 * sigma * direction;
      // Each solve from the truth with a fresh solver, so the frames are independent.
      auto solve = [&](const FastSolverOptions& options, const Eigen::VectorXd& target, FrameResult* result,
                       const std::vector<unsigned char>& points) {
        FastSolver solver;
        solver.precompute(space, zones, options);
        Eigen::VectorXd s = truth;
        *result = solver.solve_frame(target.data(), points.data(), nullptr, s.data());
        return s;
      };
      std::vector<unsigned char> without = valid;
      without[frame % space.point_count] = 0;
      FrameResult r_plain, r_noisy, r_robust_noisy, r_robust, r_dropped;
      const Eigen::VectorXd s_noisy = solve(plain, noisy, &r_noisy, valid);
      const Eigen::VectorXd s_plain = solve(plain, glitched, &r_plain, valid);
      const Eigen::VectorXd s_robust_noisy = solve(robust, noisy, &r_robust_noisy, valid);
      const Eigen::VectorXd s_robust = solve(robust, glitched, &r_robust, valid);
      const Eigen::VectorXd s_dropped = solve(plain, noisy, &r_dropped, without);
      from_dropped = std::max(from_dropped, (s_robust - s_dropped).cwiseAbs().maxCoeff());
      noise_error = std::max(noise_error, (s_noisy - truth).cwiseAbs().maxCoeff());
      plain_move = std::max(plain_move, (s_plain - s_noisy).cwiseAbs().maxCoeff());
      robust_move = std::max(robust_move, (s_robust - s_noisy).cwiseAbs().maxCoeff());
      EXPECT_EQ(r_plain.rejected_points, 0);
      EXPECT_EQ(r_robust.rejected_points, 1) << "frame " << frame;
      EXPECT_GE(r_robust.robust_rounds, 1);
      // The noise alone stays under the scale: no re-solve, the plain solve bit for bit.
      EXPECT_EQ(r_robust_noisy.robust_rounds, 0) << "frame " << frame;
      EXPECT_EQ((s_robust_noisy - s_noisy).cwiseAbs().maxCoeff(), 0.0) << "frame " << frame;
    }
    SCOPED_TRACE(loss == RobustLoss::kHuber ? "Huber" : "Cauchy");
    EXPECT_GT(plain_move, noise_error);
    // Huber's weight keeps the pull of a point at the scale (5.2 sigma here: a quarter of the glitch's), the Cauchy
    // tail's lets it fall: nearly the solve without the point, within the noise.
    if (loss == RobustLoss::kCauchy) {
      EXPECT_LT(robust_move, noise_error);
      EXPECT_LT(from_dropped, 0.2 * plain_move);
    } else {
      EXPECT_LT(robust_move, 0.6 * plain_move);
    }
    std::printf("glitch 20x the noise (%s): sliders' noise error %.4f, moved by the glitch %.4f plain, %.4f robust "
                "(%.4f from the solve without the point)\n",
                loss == RobustLoss::kHuber ? "Huber" : "Cauchy", noise_error, plain_move, robust_move, from_dropped);
  }
}

// FastSolver::warm_start_weights: a glitched frame re-solved from its own solution (as a sweep does) starts from the
// robust weights of its own residual, so it needs no IRLS round, where weights 1 need one or more again; the two
// re-solves agree to the IRLS tolerance, and a clean frame is the same either way.
TEST(FastSolver, AReSolveFromItsOwnSolutionKeepsItsRobustWeights) {
  FastSolverOptions options;
  options.realign.mode = RealignMode::kGlobal;
  const testing_rigs::FlatRig flat = make_rig(24, 6, 31);
  RigSpace space;
  ASSERT_TRUE(build(flat, &space).ok());
  const double sigma = 1e-3 * face_size(space.neutral);
  options.robust_scale = 3.0 * std::sqrt(3.0) * sigma;
  const Zones zones = single_zone(space.point_count);
  std::mt19937 rng(21);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<unsigned char> valid(space.point_count, 1);
  for (int frame = 0; frame < 8; ++frame) {
    const Eigen::VectorXd truth = random_sliders(space, &rng) * 0.6;
    Eigen::VectorXd target(3 * space.point_count);
    evaluate_rig(space, truth.data(), target.data());
    for (int r = 0; r < target.size(); ++r) target[r] += sigma * g(rng);
    const bool glitched = frame % 2 == 0;
    if (glitched) target.segment<3>(3 * (frame % space.point_count)) += 20.0 * sigma * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    FastSolver solver;
    solver.precompute(space, zones, options);
    Eigen::VectorXd first = truth;
    const FrameResult r0 = solver.solve_frame(target.data(), valid.data(), nullptr, first.data());
    const Eigen::Matrix3d rot = solver.pose_rotation();
    const Eigen::Vector3d tr = solver.pose_translation();
    // The same re-solve twice from the frame's own solution and pose: weights 1, then its own weights.
    Eigen::VectorXd cold = first, warm = first;
    solver.warm_start_pose(rot, tr);
    const FrameResult r_cold = solver.solve_frame(target.data(), valid.data(), nullptr, cold.data());
    solver.warm_start_pose(rot, tr);
    solver.warm_start_weights();
    const FrameResult r_warm = solver.solve_frame(target.data(), valid.data(), nullptr, warm.data());
    EXPECT_EQ(r_warm.rejected_points, r_cold.rejected_points) << "frame " << frame;
    EXPECT_EQ(r_warm.robust_rounds, 0) << "frame " << frame;
    EXPECT_LT((warm - cold).cwiseAbs().maxCoeff(), 0.05 * (first - truth).cwiseAbs().maxCoeff() + 1e-9) << "frame " << frame;
    if (glitched) {
      EXPECT_EQ(r0.rejected_points, 1) << "frame " << frame;
      EXPECT_GE(r_cold.robust_rounds, 1) << "frame " << frame;
      EXPECT_LT(r_warm.iterations, r_cold.iterations) << "frame " << frame;
    } else {
      EXPECT_EQ(r_cold.robust_rounds, 0);
      EXPECT_EQ((warm - cold).cwiseAbs().maxCoeff(), 0.0) << "frame " << frame;
    }
  }
}

TEST(ReferenceSolver, Algorithm2LowersTheEnergyAndApproachesTheAnswer) {
  const auto flat = make_rig(30, 6, 8);
  RigSpace space;
  ASSERT_TRUE(build(flat, &space).ok());
  const Zones zones = single_zone(space.point_count);
  std::mt19937 rng(4);
  const int frames = 10;
  Eigen::MatrixXd truth(space.slider_count, frames), targets(3 * space.point_count, frames);
  for (int t = 0; t < frames; ++t) {
    truth.col(t) = random_sliders(space, &rng);
    evaluate_rig(space, truth.col(t).data(), targets.col(t).data());
  }
  std::vector<unsigned char> valid(static_cast<size_t>(space.point_count) * frames, 1);
  Eigen::MatrixXd start(space.slider_count, frames);
  for (int t = 0; t < frames; ++t) start.col(t) = space.rest_values;
  ReferenceOptions options;
  options.realign_every = 0;
  options.gamma = 1e-10;  // run to convergence for the test (the thesis' 10 / Z is in its own units)
  options.max_iterations = 3000;
  ReferenceSolver solver;
  solver.begin(space, zones, targets, valid, start, options);
  const double e0 = solver.energy_fixed();
  solver.iterate(options.max_iterations);
  EXPECT_LT(solver.energy_fixed(), 1e-3 * e0);
  EXPECT_LT((solver.sliders() - truth).cwiseAbs().mean(), 0.05);
  for (int t = 0; t < frames; ++t)
    for (int j = 0; j < space.slider_count; ++j) {
      EXPECT_GE(solver.sliders()(j, t), space.range_min[j]);
      EXPECT_LE(solver.sliders()(j, t), space.range_max[j]);
    }
}

}  // namespace
}  // namespace glissoir
