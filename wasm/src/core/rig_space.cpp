#include "core/rig_space.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>

namespace glissoir {

int RigSpace::segment_of(int j, double x) const {
  const int first = segment_offsets[j];
  const int last = segment_offsets[j + 1] - 1;
  // Linear scan: sliders have a handful of states (2 for a morph target).
  int s = first;
  while (s < last && x >= segment_upper[s]) ++s;
  return s;
}

double RigSpace::clamp(int j, double x) const { return std::min(std::max(x, range_min[j]), range_max[j]); }

Status build_rig_space(int point_count, int slider_count, const int* state_offsets, const double* state_values,
                       const double* state_positions, const double* neutral, const double* rest_values,
                       RigSpace* out) {
  if (point_count < 1) return Status::Error(StatusCode::kInvalidRigSpace, "rig space: no points (K = 0)");
  if (slider_count < 1) return Status::Error(StatusCode::kInvalidRigSpace, "rig space: no sliders (N = 0)");
  // Sizes are ints: 3K coordinates, and at least 2 states of 3K coordinates per slider, must fit in one (checked
  // before anything is read, so a count the caller's arrays cannot hold never reaches them).
  if (6LL * point_count * slider_count > INT_MAX)
    return Status::Error(StatusCode::kInvalidRigSpace,
                         "rig space: K = " + std::to_string(point_count) + " points x N = " + std::to_string(slider_count) +
                             " sliders need more than " + std::to_string(INT_MAX) + " state coordinates");
  if (state_offsets[0] != 0)
    return Status::Error(StatusCode::kInvalidRigSpace, "rig space: stateOffsets[0] must be 0");
  const int k3 = 3 * point_count;
  RigSpace& r = *out;
  r = RigSpace();
  r.point_count = point_count;
  r.slider_count = slider_count;
  r.state_offsets.assign(state_offsets, state_offsets + slider_count + 1);
  const int state_count = state_offsets[slider_count];
  for (int j = 0; j < slider_count; ++j) {
    const int n = state_offsets[j + 1] - state_offsets[j];
    if (n < 2)
      return Status::Error(StatusCode::kInvalidRigSpace,
                           "rig space: slider " + std::to_string(j) + " has " + std::to_string(n) +
                               " state(s); at least 2 are needed");
  }
  for (int i = 0; i < k3; ++i)
    if (!std::isfinite(neutral[i]))
      return Status::Error(StatusCode::kInvalidRigSpace,
                           "rig space: neutral of point " + std::to_string(i / 3) + " is not finite");
  r.state_values = Eigen::Map<const Eigen::VectorXd>(state_values, state_count);
  r.state_positions = Eigen::Map<const Eigen::MatrixXd>(state_positions, k3, state_count);
  r.neutral = Eigen::Map<const Eigen::VectorXd>(neutral, k3);
  r.rest_values = Eigen::Map<const Eigen::VectorXd>(rest_values, slider_count);
  if (!r.state_positions.allFinite()) {
    for (int s = 0; s < state_count; ++s)
      for (int i = 0; i < k3; ++i)
        if (!std::isfinite(r.state_positions(i, s)))
          return Status::Error(StatusCode::kInvalidRigSpace, "rig space: state " + std::to_string(s) + ", point " +
                                                                 std::to_string(i / 3) + " is not finite");
  }

  const double scale = std::max(1e-12, r.neutral.cwiseAbs().maxCoeff());
  r.segment_offsets.assign(slider_count + 1, 0);
  for (int j = 0; j < slider_count; ++j)
    r.segment_offsets[j + 1] = r.segment_offsets[j] + (state_offsets[j + 1] - state_offsets[j] - 1);
  const int m = r.segment_offsets[slider_count];
  r.segment_lower.resize(m);
  r.segment_upper.resize(m);
  r.segment_slopes.resize(k3, m);
  r.segment_bases.resize(k3, m);
  r.range_min.resize(slider_count);
  r.range_max.resize(slider_count);
  for (int j = 0; j < slider_count; ++j) {
    const int first = state_offsets[j];
    const int last = state_offsets[j + 1] - 1;
    bool rest_found = false;
    for (int s = first; s <= last; ++s) {
      if (!std::isfinite(r.state_values[s]))
        return Status::Error(StatusCode::kInvalidRigSpace,
                             "rig space: slider " + std::to_string(j) + ", state " + std::to_string(s - first) +
                                 " has a non-finite value");
      if (s < last && !(r.state_values[s + 1] > r.state_values[s]))
        return Status::Error(StatusCode::kInvalidRigSpace,
                             "rig space: slider " + std::to_string(j) + " states are not strictly increasing (state " +
                                 std::to_string(s - first) + " = " + std::to_string(r.state_values[s]) + ", state " +
                                 std::to_string(s + 1 - first) + " = " + std::to_string(r.state_values[s + 1]) +
                                 "): unsorted or duplicate states");
      if (r.state_values[s] == r.rest_values[j]) {
        rest_found = true;
        // The rest state is Neutral_rig by definition (METHOD.md "RigMorph").
        if ((r.state_positions.col(s) - r.neutral).cwiseAbs().maxCoeff() > 1e-6 * scale)
          return Status::Error(StatusCode::kInvalidRigSpace,
                               "rig space: slider " + std::to_string(j) +
                                   " rest state positions differ from the neutral");
      }
    }
    if (!rest_found)
      return Status::Error(StatusCode::kInvalidRigSpace, "rig space: slider " + std::to_string(j) + " rest value " +
                                                             std::to_string(r.rest_values[j]) +
                                                             " is not one of its states");
    r.range_min[j] = r.state_values[first];
    r.range_max[j] = r.state_values[last];
    for (int s = first; s < last; ++s) {
      const int seg = r.segment_offsets[j] + (s - first);
      const double b0 = r.state_values[s];
      const double b1 = r.state_values[s + 1];
      r.segment_lower[seg] = b0;
      r.segment_upper[seg] = b1;
      r.segment_slopes.col(seg) = (r.state_positions.col(s + 1) - r.state_positions.col(s)) / (b1 - b0);  // eq. 3.12
      r.segment_bases.col(seg) = r.state_positions.col(s) - r.neutral - b0 * r.segment_slopes.col(seg);
    }
  }
  return Status::Ok();
}

void evaluate_rig(const RigSpace& space, const double* sliders, double* out) {
  const int k3 = 3 * space.point_count;
  Eigen::Map<Eigen::VectorXd> f(out, k3);
  f = space.neutral;
  for (int j = 0; j < space.slider_count; ++j) {
    const double x = space.clamp(j, sliders[j]);
    const int s = space.segment_of(j, x);
    f += space.segment_bases.col(s) + x * space.segment_slopes.col(s);  // eq. 3.4–3.5
  }
}

}  // namespace glissoir
