#include "core/rig_space.h"

#include <gtest/gtest.h>

#include "test_rigs.h"

namespace glissoir {
namespace {

using testing_rigs::build;
using testing_rigs::make_rig;

TEST(RigSpace, PiecewiseLinearBetweenStatesAndClampedOutside) {
  const auto flat = make_rig(4, 2, 1);
  RigSpace space;
  ASSERT_TRUE(build(flat, &space).ok());
  const Eigen::Map<const Eigen::MatrixXd> a(flat.positions.data(), 12, 5);  // states: 0,1 | -1,0,1
  Eigen::VectorXd f(12);
  double s[2] = {0.0, -0.25};
  evaluate_rig(space, s, f.data());
  // Slider 1 at -0.25: a quarter of the way from state 0 (x = 0) toward state -1 (eq. 3.4 corrected).
  EXPECT_LT((f - (a.col(3) + 0.25 * (a.col(2) - a.col(3)))).norm(), 1e-12);
  s[0] = 0.5;
  s[1] = 3.0;  // clamped to 1
  evaluate_rig(space, s, f.data());
  const Eigen::VectorXd n = a.col(0);
  EXPECT_LT((f - (n + 0.5 * (a.col(1) - n) + (a.col(4) - n))).norm(), 1e-12);  // eq. 3.5: additive deltas
  EXPECT_EQ(space.segment_of(1, -0.5), 1);
  EXPECT_EQ(space.segment_of(1, 0.0), 2);
  EXPECT_EQ(space.segment_count(), 3);
}

TEST(RigSpace, RefusesUnsortedAndDuplicateStates) {
  auto flat = make_rig(3, 2, 2);
  std::swap(flat.values[2], flat.values[3]);  // slider 1: 0, -1, 1
  RigSpace space;
  Status st = build(flat, &space);
  EXPECT_EQ(st.code, StatusCode::kInvalidRigSpace);
  EXPECT_NE(st.message.find("slider 1 states are not strictly increasing"), std::string::npos) << st.message;
  flat = make_rig(3, 2, 2);
  flat.values[4] = 0.0;  // slider 1: -1, 0, 0
  st = build(flat, &space);
  EXPECT_NE(st.message.find("unsorted or duplicate"), std::string::npos) << st.message;
}

TEST(RigSpace, RefusesARestValueThatIsNotAState) {
  auto flat = make_rig(3, 1, 3);
  flat.rest[0] = 0.5;
  RigSpace space;
  const Status st = build(flat, &space);
  EXPECT_NE(st.message.find("slider 0 rest value 0.5"), std::string::npos) << st.message;
}

}  // namespace
}  // namespace glissoir
