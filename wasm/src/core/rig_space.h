// The animation space {A, B} of the thesis (METHOD.md "RigMorph", eq. 3.4–3.5) in solver form.
//
// For K points and N sliders, slider j has states B[j][0] < ... < B[j][L_j]; A[j][l] are the 3K coordinates of the
// points with only slider j at B[j][l]. g(A[j], B[j], x) is piecewise linear between states and clamped outside
// [B_0, B_L] (eq. 3.4 with the weights the right way round). The face is additive in deltas:
//   f(S) = Neutral_rig + sum_j (g(A[j], B[j], S_j) - Neutral_rig)                                  (eq. 3.5)
// Each segment l of slider j is stored as a slope a = (A[l+1] - A[l]) / (B[l+1] - B[l]) (the piecewise-constant
// Jacobian column, eq. 3.12) and a base so that g(x) - Neutral_rig = base + a x on that segment.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/status.h"

namespace glissoir {

struct RigSpace {
  int point_count = 0;   // K
  int slider_count = 0;  // N
  std::vector<int> state_offsets;    // N + 1: slider j owns states [state_offsets[j], state_offsets[j + 1])
  Eigen::VectorXd state_values;      // B, all sliders concatenated
  Eigen::MatrixXd state_positions;   // A: 3K by #states
  Eigen::VectorXd neutral;           // Neutral_rig: 3K
  Eigen::VectorXd rest_values;       // N

  // Derived by build_rig_space: segment s of slider j is s in [segment_offsets[j], segment_offsets[j + 1]).
  std::vector<int> segment_offsets;  // N + 1
  Eigen::VectorXd segment_lower;     // B_l of each segment (M)
  Eigen::VectorXd segment_upper;     // B_{l+1} of each segment (M)
  Eigen::MatrixXd segment_slopes;    // 3K by M (eq. 3.12)
  Eigen::MatrixXd segment_bases;     // 3K by M: A[l] - Neutral_rig - B_l * slope
  Eigen::VectorXd range_min;         // N: B_0
  Eigen::VectorXd range_max;         // N: B_L

  int segment_count() const { return static_cast<int>(segment_lower.size()); }
  // The segment of slider j that holds x (x clamped to the range; at an inner state, the upper segment).
  int segment_of(int j, double x) const;
  // Slider values S (N) clamped to their ranges.
  double clamp(int j, double x) const;
};

// Validates the flat arrays (shapes as in RigSpace) and derives the segments. Errors name the slider and state:
// states not strictly increasing (unsorted or duplicate), fewer than 2 states, rest value not one of the states,
// non-finite positions, or a rest state whose positions differ from Neutral_rig.
Status build_rig_space(int point_count, int slider_count, const int* state_offsets, const double* state_values,
                       const double* state_positions, const double* neutral, const double* rest_values,
                       RigSpace* out);

// f(S) of eq. 3.5 for one frame: S (N) -> out (3K). Sliders outside their range are clamped (g is flat there).
void evaluate_rig(const RigSpace& space, const double* sliders, double* out);

}  // namespace glissoir
