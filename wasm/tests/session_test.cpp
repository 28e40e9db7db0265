#include "core/session.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "test_rigs.h"

namespace glissoir {
namespace {

using testing_rigs::make_rig;

// A session on a synthetic rig whose take the rig itself produced (so the rig neutral is the actor's neutral).
struct Fixture {
  testing_rigs::FlatRig flat = make_rig(24, 6, 21);
  Session session;
  Eigen::MatrixXd truth;
  std::vector<float> positions;

  Status load(int frames, bool (*expressive)(int) = [](int t) { return t % 2 == 1; }) {
    Status st = set_space();
    if (!st.ok()) return st;
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Eigen::MatrixXd sliders = Eigen::MatrixXd::Zero(flat.n, frames);
    for (int t = 0; t < frames; ++t)
      // Half of the frames neutral, so that the neutral estimate is exact.
      if (expressive(t))
        for (int j = 0; j < flat.n; ++j) sliders(j, t) = session.rig_space().range_min[j] == 0.0 ? u(rng) : u(rng) - 0.5;
    pose(sliders);
    return Status::Ok();
  }

  // The take (positions) into the session, its neutral (mean: the take's neutral frames), and the solve options;
  // without realignment unless asked, the rig's own take needing none.
  Status prepare(SolveOptions options = no_realign()) {
    const int frames = static_cast<int>(positions.size() / (3 * flat.k));
    Status st = session.set_performance(flat.k, frames, positions.data());
    if (st.ok()) st = session.estimate_neutral(NeutralMethod::kMean);
    if (st.ok()) st = session.set_solve_options(options);
    return st;
  }

  static SolveOptions no_realign() {
    SolveOptions o;
    o.realign_every = 0;
    return o;
  }

  Status set_space() {
    return session.set_rig_space(flat.k, flat.n, flat.offsets.data(), flat.values.data(), flat.positions.data(),
                                 flat.neutral.data(), flat.rest.data());
  }

  // The take the rig produces with these sliders (N by P), after set_space.
  void pose(const Eigen::MatrixXd& sliders) {
    truth = sliders;
    const int frames = static_cast<int>(sliders.cols());
    positions.assign(static_cast<size_t>(3) * flat.k * frames, 0.0f);
    Eigen::VectorXd f(3 * flat.k);
    for (int t = 0; t < frames; ++t) {
      evaluate_rig(session.rig_space(), truth.col(t).data(), f.data());
      for (int r = 0; r < 3 * flat.k; ++r) positions[static_cast<size_t>(t) * 3 * flat.k + r] = static_cast<float>(f[r]);
    }
  }
};

TEST(Session, SolvesBackTheSlidersInChunks) {
  Fixture fx;
  ASSERT_TRUE(fx.load(40).ok());
  ASSERT_TRUE(fx.prepare().ok());
  ASSERT_TRUE(fx.session.solve_range(0, 15).ok());
  ASSERT_TRUE(fx.session.solve_range(15, 25).ok());
  EXPECT_LT((fx.session.automatic_curves() - fx.truth).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(fx.session.summary().frames_solved, 40);
}

TEST(Session, HeadRotationsAreTheHeadMotionTheRealignmentRemoved) {
  Fixture fx;
  const int frames = 30;
  ASSERT_TRUE(fx.load(frames).ok());
  // The actor turns their head in the expressive frames (up to ~6 degrees about a tilted axis); neutral frames stay
  // put, so the neutral is the unturned face.
  std::vector<Eigen::Quaterniond> turned(frames, Eigen::Quaterniond::Identity());
  const int k = fx.flat.k;
  for (int t = 1; t < frames; t += 2) {
    turned[t] = Eigen::AngleAxisd(0.1 * std::sin(0.7 * t), Eigen::Vector3d(0.2, 1.0, 0.3).normalized());
    for (int i = 0; i < k; ++i) {
      float* p = &fx.positions[(static_cast<size_t>(t) * k + i) * 3];
      const Eigen::Vector3d v = turned[t] * Eigen::Vector3d(p[0], p[1], p[2]);
      for (int a = 0; a < 3; ++a) p[a] = static_cast<float>(v[a]);
    }
  }
  ASSERT_TRUE(fx.prepare(SolveOptions()).ok());  // whole-face realignment every iteration
  ASSERT_TRUE(fx.session.solve_range(0, frames).ok());
  const Eigen::MatrixXd head = fx.session.head_rotations();
  ASSERT_EQ(head.cols(), frames);
  for (int t = 0; t < frames; ++t) {
    const Eigen::Quaterniond q(head(3, t), head(0, t), head(1, t), head(2, t));
    EXPECT_NEAR(q.norm(), 1.0, 1e-9);
    EXPECT_LT(q.angularDistance(turned[t]), 2e-3) << "frame " << t;  // radians
  }
}

TEST(Session, AnAllNanFrameIsHeldAndReported) {
  Fixture fx;
  ASSERT_TRUE(fx.load(10).ok());
  for (int r = 0; r < 3 * fx.flat.k; ++r) fx.positions[static_cast<size_t>(7) * 3 * fx.flat.k + r] = std::nanf("");
  ASSERT_TRUE(fx.prepare().ok());
  ASSERT_TRUE(fx.session.solve_range(0, 10).ok());
  EXPECT_NE(fx.session.warnings().find("frame 7: no tracked point (all NaN); sliders held from the previous frame"),
            std::string::npos)
      << fx.session.warnings();
  EXPECT_EQ(fx.session.automatic_curves().col(7), fx.session.automatic_curves().col(6));
  EXPECT_TRUE(fx.session.automatic_curves().allFinite());
  EXPECT_EQ(fx.session.summary().held_frames, 1);
}

TEST(Session, BadInputsAreRefusedWithTheirNames) {
  Fixture fx;
  ASSERT_TRUE(fx.load(4).ok());
  Status st = fx.session.set_performance(fx.flat.k, 0, fx.positions.data());
  EXPECT_EQ(st.message, "performance: the take is empty (0 frames)");
  st = fx.session.set_performance(fx.flat.k - 1, 4, fx.positions.data());
  EXPECT_EQ(st.message, "performance: 23 points per frame, but the rig space has 24");
  st = fx.session.solve_range(0, 4);
  EXPECT_EQ(st.code, StatusCode::kNotReady);
  std::vector<int> zone(fx.flat.k, 0);
  zone[0] = zone[1] = 1;
  st = fx.session.set_zones(2, zone.data(), {"face", "jaw"}, nullptr);
  EXPECT_EQ(st.message, "zones: zone \"jaw\" has 2 point(s); a zone needs at least 3 for its alignment");
}

TEST(Session, CorrectionsReproduceTheKeyAndLeaveFarFramesAlone) {
  Fixture fx;
  // Expressions only in frames 20..39: the rest of the take is neutral, far from the key in point space.
  ASSERT_TRUE(fx.load(60, [](int t) { return t >= 20 && t < 40; }).ok());
  ASSERT_TRUE(fx.prepare().ok());
  ASSERT_TRUE(fx.session.solve_range(0, 60).ok());
  Eigen::VectorXd key = fx.session.automatic_curves().col(31);
  key[0] = 0.9;  // a slider in [0, 1]
  ASSERT_TRUE(fx.session.set_correction(31, key.data()).ok());
  Eigen::MatrixXd blended;
  Eigen::VectorXd mask;
  fx.session.blended_curves(&blended, &mask);
  EXPECT_LT((blended.col(31) - key).norm(), 1e-9);
  EXPECT_EQ(mask[31], 1.0);
  // Frames with low activation (neutral frames, far in point space) keep the automatic solve.
  int untouched = 0;
  for (int t = 0; t < 60; ++t) untouched += mask[t] == 0.0 && blended.col(t) == fx.session.automatic_curves().col(t);
  EXPECT_GT(untouched, 10);
  // The key's reach as blended: its own frame, and none of the frames the mask leaves alone.
  int frame = -1;
  std::vector<unsigned char> reached(60, 7);
  ASSERT_TRUE(fx.session.correction_reach(0, &frame, reached.data()).ok());
  EXPECT_EQ(frame, 31);
  EXPECT_EQ(reached[31], 1);
  int reachedCount = 0;
  for (int t = 0; t < 60; ++t) {
    EXPECT_LE(reached[t], 1);
    reachedCount += reached[t];
    if (mask[t] == 0.0) EXPECT_EQ(reached[t], 0) << "frame " << t;
  }
  EXPECT_GT(reachedCount, 1);
  // New values at the same frame keep its reach; a smaller radius narrows it (every key's sigma follows the radius).
  key[0] = 0.7;
  ASSERT_TRUE(fx.session.set_correction(31, key.data()).ok());
  std::vector<unsigned char> again(60);
  ASSERT_TRUE(fx.session.correction_reach(0, &frame, again.data()).ok());
  EXPECT_EQ(again, reached);
  CorrectionOptions narrow;
  narrow.radius_scale = 0.05;
  ASSERT_TRUE(fx.session.set_correction_options(narrow).ok());
  ASSERT_TRUE(fx.session.correction_reach(0, &frame, again.data()).ok());
  int narrowCount = 0;
  for (unsigned char r : again) narrowCount += r;
  EXPECT_LT(narrowCount, reachedCount);
  EXPECT_EQ(again[31], 1);
  ASSERT_TRUE(fx.session.set_correction_options(CorrectionOptions()).ok());
  ASSERT_TRUE(fx.session.correction_reach(0, &frame, again.data()).ok());
  EXPECT_EQ(again, reached);
  EXPECT_EQ(fx.session.correction_reach(1, &frame, reached.data()).message,
            "corrections: no correction number 1 (there are 1)");
  EXPECT_EQ(fx.session.set_correction(60, key.data()).message, "corrections: frame 60 is outside the take (0..59)");
  EXPECT_TRUE(fx.session.remove_correction(31).ok());
  EXPECT_EQ(fx.session.remove_correction(31).message, "corrections: no correction at frame 31");
}


// A linear ramp has no second difference: the whole take's smoothness term (fast_solver.h) leaves its interior alone,
// while the causal first pass, pulled toward the frame before, trails behind it. The two-sided sweeps remove the lag.
TEST(Session, SmoothSweepsRemoveTheLagOfTheCausalPass) {
  const int still = 12, frames = 60;
  Fixture fx;
  ASSERT_TRUE(fx.set_space().ok());
  const RigSpace& space = fx.session.rig_space();
  Eigen::MatrixXd ramp = Eigen::MatrixXd::Zero(space.slider_count, frames);
  for (int t = still; t < frames; ++t) {
    const double a = static_cast<double>(t - still) / (frames - 1 - still);
    for (int j = 0; j < space.slider_count; ++j)
      ramp(j, t) = space.range_min[j] + (space.range_max[j] - space.range_min[j]) * (0.15 + 0.7 * a);
  }
  fx.pose(ramp);
  SolveOptions o = Fixture::no_realign();
  o.smoothness = 1.0;
  ASSERT_TRUE(fx.prepare(o).ok());
  EXPECT_EQ(fx.session.smooth_sweep(0, frames, true).code, StatusCode::kNotReady);  // nothing solved yet
  ASSERT_TRUE(fx.session.solve_range(0, frames).ok());
  // On the ramp's interior (away from its start and the take's end): mean error, and its sign (the lag).
  const auto interior_error = [&](double* signed_mean) {
    double sum = 0.0, sum_signed = 0.0;
    int count = 0;
    for (int t = still + 8; t < frames - 8; ++t)
      for (int j = 0; j < space.slider_count; ++j) {
        const double slope = ramp(j, t + 1) - ramp(j, t - 1);
        const double e = fx.session.automatic_curves()(j, t) - ramp(j, t);
        sum += std::abs(e);
        sum_signed += slope > 0.0 ? e : -e;
        ++count;
      }
    *signed_mean = sum_signed / count;
    return sum / count;
  };
  double causal_signed = 0.0;
  const double causal = interior_error(&causal_signed);
  EXPECT_LT(causal_signed, -0.5 * causal);  // behind the ramp, not scattered around it
  EXPECT_EQ(fx.session.smooth_sweep(0, frames, true, 2.5).code, StatusCode::kInvalidArgument);
  // Four sweeps as the callers run them (fast-solve-steps.ts), plain and over-relaxed (the last one plain), each from
  // the causal pass (solve_range solves it again from the same start): over-relaxation gets further.
  const auto four_sweeps = [&](double relaxation) {
    EXPECT_TRUE(fx.session.solve_range(0, frames).ok());
    for (int sweep = 0; sweep < 4; ++sweep)
      EXPECT_TRUE(fx.session.smooth_sweep(0, frames, sweep % 2 == 0, sweep < 3 ? relaxation : 1.0).ok());
    double ignored = 0.0;
    return interior_error(&ignored);
  };
  const double plain = four_sweeps(1.0), relaxed = four_sweeps(1.8);
  EXPECT_LT(relaxed, plain) << "plain " << plain << ", over-relaxed " << relaxed;
  for (int sweep = 0; sweep < 8; ++sweep) ASSERT_TRUE(fx.session.smooth_sweep(0, frames, sweep % 2 == 0, sweep < 7 ? 1.8 : 1.0).ok());
  double two_sided_signed = 0.0;
  const double two_sided = interior_error(&two_sided_signed);
  EXPECT_LT(two_sided, 0.1 * causal) << "causal " << causal << ", two-sided " << two_sided;
  // Without smoothness a sweep changes nothing.
  o.smoothness = 0.0;
  ASSERT_TRUE(fx.session.set_solve_options(o).ok());
  ASSERT_TRUE(fx.session.solve_range(0, frames).ok());
  const Eigen::MatrixXd unsmoothed = fx.session.automatic_curves();
  ASSERT_TRUE(fx.session.smooth_sweep(0, frames, true).ok());
  EXPECT_EQ((fx.session.automatic_curves() - unsmoothed).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace glissoir
