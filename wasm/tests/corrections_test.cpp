// Correction keys' two modes (core/corrections.h) on a made-up take: 3 points moving along x by one unit a frame, so
// the RBF distance between frames t and u is |t - u| and a key reaches only its neighbours.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/corrections.h"

namespace glissoir {
namespace {

struct Take {
  static constexpr int kPoints = 3, kFrames = 100, kSliders = 2;
  Eigen::MatrixXd points = Eigen::MatrixXd::Zero(3 * kPoints, kFrames);
  std::vector<unsigned char> valid = std::vector<unsigned char>(kPoints * kFrames, 1);
  Eigen::MatrixXd automatic = Eigen::MatrixXd::Zero(kSliders, kFrames);
  Eigen::VectorXd lower = Eigen::VectorXd::Zero(kSliders), upper = Eigen::VectorXd::Ones(kSliders);
  Corrections corrections;

  explicit Take(CorrectionMode mode) {
    for (int t = 0; t < kFrames; ++t) {
      for (int i = 0; i < kPoints; ++i) {
        points(3 * i, t) = i + t;
        points(3 * i + 1, t) = 2.0 * i;
      }
      automatic(0, t) = 0.3 + 0.2 * std::sin(0.7 * t);  // the frame's own detail
      automatic(1, t) = 0.6;
    }
    automatic(1, 21) = 0.9;  // near the top of the range: the key's correction would push it out
    corrections.reset(&points, &valid, kSliders);
    CorrectionOptions options;
    options.mode = mode;
    options.radius_scale = 0.1;  // sigma = 0.1 x median distance (about 5 frames)
    options.width_frames = 2.0;
    corrections.set_options(options);
  }
  Eigen::MatrixXd key_and_blend(int frame, const Eigen::Vector2d& values, Eigen::VectorXd* mask) {
    EXPECT_TRUE(corrections.set_key(frame, values.data()).ok());
    return blend(mask);
  }
  Eigen::MatrixXd blend(Eigen::VectorXd* mask) const {
    Eigen::MatrixXd out;
    corrections.blend(automatic, &out, mask, &lower, &upper);
    return out;
  }
};

TEST(Corrections, OffsetAddsTheKeysCorrectionToEachFramesOwnSolve) {
  Take take(CorrectionMode::kOffset);
  const Eigen::Vector2d key(0.8, 0.95);
  Eigen::VectorXd mask;
  const Eigen::MatrixXd out = take.key_and_blend(20, key, &mask);
  EXPECT_EQ(out.col(20), Eigen::VectorXd(key));  // the key frame gets exactly the key
  const Eigen::Vector2d correction = key - take.automatic.col(20);
  int reached = 0, untouched = 0;
  for (int t = 0; t < Take::kFrames; ++t) {
    if (mask[t] == 0.0) {
      ++untouched;
      EXPECT_EQ(out.col(t), take.automatic.col(t)) << "frame " << t;  // bit for bit
      continue;
    }
    if (t == 20) continue;
    ++reached;
    // One key: the normalised RBF gives its correction everywhere it reaches; the frame keeps its own detail.
    EXPECT_NEAR(out(0, t), take.automatic(0, t) + mask[t] * correction[0], 1e-12) << "frame " << t;
    if (t != 21) EXPECT_NEAR(out(1, t), take.automatic(1, t) + mask[t] * correction[1], 1e-12) << "frame " << t;
  }
  EXPECT_GT(reached, 4);
  EXPECT_GT(untouched, 80);
  ASSERT_GT(take.automatic(1, 21) + mask[21] * correction[1], 1.0);
  EXPECT_EQ(out(1, 21), 1.0);  // clamped to the slider's range
}

TEST(Corrections, OffsetFollowsANewSolveAndReproducesEveryKey) {
  Take take(CorrectionMode::kOffset);
  const Eigen::Vector2d a(0.8, 0.2), b(0.1, 0.7);
  ASSERT_TRUE(take.corrections.set_key(20, a.data()).ok());
  ASSERT_TRUE(take.corrections.set_key(24, b.data()).ok());
  Eigen::VectorXd mask;
  Eigen::MatrixXd out = take.blend(&mask);
  EXPECT_EQ(out.col(20), Eigen::VectorXd(a));
  EXPECT_EQ(out.col(24), Eigen::VectorXd(b));
  // A re-solve moves the automatic curves: the corrections are taken against the new solve, the keys still hold.
  const Eigen::MatrixXd before = out;
  take.automatic.array() += 0.05;
  out = take.blend(&mask);
  EXPECT_EQ(out.col(20), Eigen::VectorXd(a));
  EXPECT_EQ(out.col(24), Eigen::VectorXd(b));
  EXPECT_GT((out - before).cwiseAbs().maxCoeff(), 0.01);  // the frames around them follow the new solve
  for (int t = 0; t < Take::kFrames; ++t)
    if (mask[t] == 0.0) EXPECT_EQ(out.col(t), take.automatic.col(t)) << "frame " << t;
}

TEST(Corrections, BlendTakesTheKeysValues) {
  Take take(CorrectionMode::kBlend);
  const Eigen::Vector2d key(0.8, 0.95);
  Eigen::VectorXd mask;
  const Eigen::MatrixXd out = take.key_and_blend(20, key, &mask);
  EXPECT_EQ(out.col(20), Eigen::VectorXd(key));
  for (int t = 0; t < Take::kFrames; ++t) {
    if (mask[t] == 0.0) EXPECT_EQ(out.col(t), take.automatic.col(t)) << "frame " << t;
    else
      EXPECT_NEAR(out(0, t), (1.0 - mask[t]) * take.automatic(0, t) + mask[t] * key[0], 1e-12) << "frame " << t;
  }
}

TEST(Corrections, TheChecksumNamesTheKeysNotTheOrderTheyWereSetIn) {
  Take a(CorrectionMode::kOffset), b(CorrectionMode::kOffset);
  EXPECT_EQ(a.corrections.checksum(), 0.0);
  const Eigen::Vector2d first(0.2, 0.7), second(0.5, 0.1);
  ASSERT_TRUE(a.corrections.set_key(20, first.data()).ok());
  ASSERT_TRUE(a.corrections.set_key(60, second.data()).ok());
  ASSERT_TRUE(b.corrections.set_key(60, second.data()).ok());
  ASSERT_TRUE(b.corrections.set_key(20, first.data()).ok());
  EXPECT_EQ(a.corrections.checksum(), b.corrections.checksum());
  const Eigen::Vector2d edited(0.2, 0.7000001);
  ASSERT_TRUE(b.corrections.set_key(20, edited.data()).ok());  // the same count, one value edited
  EXPECT_NE(a.corrections.checksum(), b.corrections.checksum());
  ASSERT_TRUE(b.corrections.set_key(20, first.data()).ok());
  EXPECT_EQ(a.corrections.checksum(), b.corrections.checksum());
  EXPECT_LT(a.corrections.checksum(), 9007199254740992.0);  // 2^53: exact as a double
}

TEST(Corrections, KeysOnFramesThatLookTheSameBlendTheSameInAnyOrderTheyWereSet) {
  // Frame 80 shows exactly frame 20's points (a take that repeats itself): the two keys' activation rows are equal,
  // the keys' RBF system is singular. Whatever the order the keys were set in, the same curves, bit for bit; a frame
  // both reach gets the mean of their corrections.
  Take a(CorrectionMode::kOffset), b(CorrectionMode::kOffset);
  for (Take* take : {&a, &b}) {
    take->points.col(80) = take->points.col(20);
    take->corrections.reset(&take->points, &take->valid, Take::kSliders);
  }
  const Eigen::Vector2d first(0.2, 0.7), second(0.5, 0.1), far(0.4, 0.4);
  ASSERT_TRUE(a.corrections.set_key(20, first.data()).ok());
  ASSERT_TRUE(a.corrections.set_key(80, second.data()).ok());
  ASSERT_TRUE(a.corrections.set_key(50, far.data()).ok());
  ASSERT_TRUE(b.corrections.set_key(50, far.data()).ok());
  ASSERT_TRUE(b.corrections.set_key(80, second.data()).ok());
  ASSERT_TRUE(b.corrections.set_key(20, first.data()).ok());
  Eigen::VectorXd mask_a, mask_b;
  const Eigen::MatrixXd out_a = a.blend(&mask_a), out_b = b.blend(&mask_b);
  EXPECT_EQ(mask_a, mask_b);
  for (int t = 0; t < Take::kFrames; ++t) EXPECT_EQ(out_a.col(t), out_b.col(t)) << "frame " << t;
  // Each key frame its own values; frame 21, a frame from both, the mean of the two keys' corrections (their own
  // frames' automatic values are the same face's here only in the points, so each key's correction is its own).
  EXPECT_EQ(out_a.col(20), first);
  EXPECT_EQ(out_a.col(80), second);
  ASSERT_GT(mask_a[21], 0.0);
  const Eigen::Vector2d mean = 0.5 * ((first - a.automatic.col(20)) + (second - a.automatic.col(80)));
  for (int j = 0; j < Take::kSliders; ++j)
    EXPECT_NEAR(out_a(j, 21), std::clamp(a.automatic(j, 21) + mask_a[21] * mean[j], 0.0, 1.0), 0.02) << "slider " << j;
  for (int t = 0; t < Take::kFrames; ++t)
    for (int j = 0; j < Take::kSliders; ++j) ASSERT_TRUE(std::isfinite(out_a(j, t)));
}

}  // namespace
}  // namespace glissoir
