#include "core/neutral.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/session.h"

namespace glissoir {
namespace {

// A take whose neutral is planted: 30% of the frames are exactly the actor's neutral, the rest carry random
// expressions; the actor's face is the rig's neutral moved by a known similarity (and, per zone, slightly reshaped).
struct PlantedTake {
  Eigen::VectorXd rig_neutral, actor_neutral;
  Eigen::MatrixXd track;
  std::vector<unsigned char> valid;
  Zones zones;
};

PlantedTake make_take(int k, int p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  PlantedTake take;
  take.rig_neutral.resize(3 * k);
  for (int i = 0; i < 3 * k; ++i) take.rig_neutral[i] = g(rng);
  std::vector<int> zone(k);
  for (int i = 0; i < k; ++i) zone[i] = i % 3;
  build_zones(k, 3, zone.data(), {"brows", "eyes", "lips"}, nullptr, &take.zones);
  Similarity to_actor;
  to_actor.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 0.5, 0).normalized()).toRotationMatrix();
  to_actor.scale = 12.0;  // e.g. rig in decimetres, tracker in centimetres
  to_actor.translation = Eigen::Vector3d(5, -3, 40);
  take.actor_neutral.resize(3 * k);
  for (int i = 0; i < k; ++i)
    take.actor_neutral.segment<3>(3 * i) =
        to_actor.scale * to_actor.rotation * take.rig_neutral.segment<3>(3 * i) + to_actor.translation;
  take.track.resize(3 * k, p);
  for (int t = 0; t < p; ++t) {
    take.track.col(t) = take.actor_neutral;
    if (t % 10 >= 3)
      for (int i = 0; i < 3 * k; ++i) take.track(i, t) += 2.0 * g(rng);
  }
  take.valid.assign(static_cast<size_t>(k) * p, 1);
  return take;
}

class NeutralMethods : public ::testing::TestWithParam<NeutralMethod> {};

TEST_P(NeutralMethods, RecoverAPlantedNeutral) {
  const PlantedTake take = make_take(30, 200, 12);
  NeutralEstimate est;
  ASSERT_TRUE(estimate_neutral(take.track, take.valid, take.rig_neutral, take.zones, GetParam(), NeutralOptions(),
                               &est)
                  .ok());
  EXPECT_LT((est.track_neutral - take.actor_neutral).cwiseAbs().maxCoeff(), 1e-6) << neutral_method_name(GetParam());
  for (const Similarity& t : est.transforms) EXPECT_NEAR(t.scale, 1.0 / 12.0, 1e-8);
  EXPECT_GE(est.iterations, 2);
  EXPECT_LT(est.iterations, 10);
}

INSTANTIATE_TEST_SUITE_P(AllFour, NeutralMethods,
                         ::testing::Values(NeutralMethod::kMean, NeutralMethod::kMeanZones, NeutralMethod::kRbf,
                                           NeutralMethod::kRbfZones));

TEST(Neutral, CollinearZoneIsRefusedByName) {
  PlantedTake take = make_take(9, 20, 3);
  // Zone "eyes" (points 1, 4, 7) put on a line in every frame.
  for (int t = 0; t < take.track.cols(); ++t)
    for (int i : {1, 4, 7}) take.track.block<3, 1>(3 * i, t) = Eigen::Vector3d(i, 2.0 * i, 3.0 * i);
  NeutralEstimate est;
  const Status st =
      estimate_neutral(take.track, take.valid, take.rig_neutral, take.zones, NeutralMethod::kMeanZones,
                       NeutralOptions(), &est);
  EXPECT_EQ(st.code, StatusCode::kInvalidZones);
  EXPECT_NE(st.message.find("zone \"eyes\": its points are collinear"), std::string::npos) << st.message;
}

TEST(Neutral, APointMissingInEveryFrameIsNamed) {
  PlantedTake take = make_take(9, 20, 4);
  for (int t = 0; t < 20; ++t) take.valid[static_cast<size_t>(t) * 9 + 5] = 0;
  NeutralEstimate est;
  const Status st = estimate_neutral(take.track, take.valid, take.rig_neutral, take.zones, NeutralMethod::kMean,
                                     NeutralOptions(), &est);
  EXPECT_NE(st.message.find("point 5 is missing in every frame"), std::string::npos) << st.message;
}

}  // namespace
}  // namespace glissoir
