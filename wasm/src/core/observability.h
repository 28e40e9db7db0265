// How well a correspondence map sees each slider (beyond the thesis; METHOD.md §4: "cheek sliders never activate (no
// points there)"). A slider the tracked points barely see — eye gaze with no eyelid points, cheekPuff with no cheek
// points — is pushed around by tracking noise and by the actor's identity, and ends at its bounds. Its visibility
// is measured from the rig space alone, before any take:
//   visibility_j = sqrt(1 / (H^-1)_jj / K) * range_j / face_size,
// with H the Gauss-Newton matrix of one frame (J^T W J over the sliders' rest segments, eq. 3.12, bordered by the
// six rigid head-pose unknowns the fast solve estimates with them): 1 / (H^-1)_jj is the curvature of the energy
// along slider j once every other slider and the head pose have moved to explain what they can, so visibility_j
// is the RMS motion over the K points, of a full-range move of slider j, that nothing else can reproduce, as a
// fraction of the face's RMS radius. Sliders under `min_visibility` get a prior toward their rest value that
// lifts that curvature to the one a slider of visibility min_visibility would have (FastSolver::set_slider_prior);
// the others none, so well-seen sliders are solved exactly as before.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rig_space.h"
#include "core/zones.h"

namespace glissoir {

struct Observability {
  Eigen::VectorXd visibility;  // N, fraction of the face's RMS radius
  Eigen::VectorXd peak;        // N: the largest point displacement of a full-range move, fraction of the RMS radius
  Eigen::VectorXd prior;       // N, Hessian units (0 for well-seen sliders)
  std::vector<int> unseen;     // sliders with visibility < min_visibility
};

// Default threshold: 0.4% of the face's RMS radius (about 0.25 mm on a 147 mm-wide face, half the tracking noise
// of a good tracker); docs/solver.md gives the figures it was chosen from.
constexpr double kDefaultMinVisibility = 0.002;

void slider_observability(const RigSpace& space, const Zones& zones, double min_visibility, Observability* out);

}  // namespace glissoir
