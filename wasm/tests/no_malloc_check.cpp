// Proof that the fast solver allocates nothing while solving (STYLE.md: all allocation up front): this file and
// the core sources are compiled with EIGEN_RUNTIME_NO_MALLOC (CMakeLists.txt, glissoir_no_malloc_tests), so any
// heap allocation by Eigen inside solve_frame aborts the test.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/fast_solver.h"
#include "test_rigs.h"

namespace glissoir {
namespace {

TEST(FastSolverNoMalloc, SolveFrameAllocatesNothing) {
  const auto flat = testing_rigs::make_rig(40, 10, 17);
  RigSpace space;
  ASSERT_TRUE(testing_rigs::build(flat, &space).ok());
  std::vector<int> zone(space.point_count);
  for (int i = 0; i < space.point_count; ++i) zone[i] = i % 4;
  Zones zones;
  ASSERT_TRUE(build_zones(space.point_count, 4, zone.data(), {}, nullptr, &zones).ok());
  for (RealignMode mode : {RealignMode::kGlobal, RealignMode::kZones, RealignMode::kGlobalThenZones}) {
    FastSolverOptions options;
    options.realign.mode = mode;
    options.smoothness = 0.1;
    options.sparsity = 0.01;
    options.robust_scale = 1e-3 * face_size(space.neutral);  // every frame's glitch below re-solved with weights
    FastSolver solver;
    solver.precompute(space, zones, options);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Eigen::VectorXd truth(space.slider_count), target(3 * space.point_count), sliders = space.rest_values,
        previous = space.rest_values;
    std::vector<unsigned char> valid(space.point_count, 1);
    for (int frame = 0; frame < 10; ++frame) {
      for (int j = 0; j < space.slider_count; ++j) truth[j] = space.range_min[j] + u(rng) * (space.range_max[j] - space.range_min[j]);
      evaluate_rig(space, truth.data(), target.data());
      valid[frame % space.point_count] = frame % 2;  // missing points too
      if (!valid[frame % space.point_count]) target.segment<3>(3 * (frame % space.point_count)).setConstant(NAN);
      target.segment<3>(3 * ((frame + 7) % space.point_count)).array() += 0.05 * face_size(space.neutral);  // a glitch
      Eigen::internal::set_is_malloc_allowed(false);
      const FrameResult r = solver.solve_frame(target.data(), valid.data(), previous.data(), sliders.data());
      Eigen::internal::set_is_malloc_allowed(true);
      EXPECT_TRUE(std::isfinite(r.energy_fixed));
      // Re-solved from its own solution, pose and robust weights (a sweep's re-solve, FastSolver::warm_start_weights).
      solver.warm_start_weights();
      Eigen::internal::set_is_malloc_allowed(false);
      const FrameResult again = solver.solve_frame(target.data(), valid.data(), previous.data(), sliders.data());
      Eigen::internal::set_is_malloc_allowed(true);
      EXPECT_TRUE(std::isfinite(again.energy_fixed));
      previous = sliders;
    }
  }
}

}  // namespace
}  // namespace glissoir
