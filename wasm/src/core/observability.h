// How well a correspondence map sees each slider (beyond the thesis; METHOD.md §4: "cheek sliders never activate (no
// points there)"). A slider the tracked points barely see — eye gaze with no eyelid points, cheekPuff with no cheek
// points — is pushed around by tracking noise and by the actor's identity, and ends at its bounds. Its visibility
// is measured from the rig space alone, before any take:
//   visibility_j = sqrt(1 / (H^-1)_jj / K) * range_j / face_size,
// with H the Gauss-Newton matrix of one frame (J^T W J over the sliders' rest segments, eq. 3.12, bordered by the
// six rigid head-pose unknowns the fast solve estimates with them): 1 / (H^-1)_jj is the curvature of the energy
// along slider j once every other slider and the head pose have moved to explain what they can, so visibility_j
// is the RMS motion over the K points, of a full-range move of slider j, that nothing else can reproduce, as a
// fraction of the face's RMS radius; sliders under `min_visibility` are reported as unseen.
// The prior acts on slider combinations, not on sliders one by one: the sliders' curvature once the head pose has
// explained what it can (the Schur complement of the pose block, per full-range move) is split into eigen-
// directions, and each direction whose RMS motion over the points is under min_visibility is lifted to it. Two
// antagonists pulling at once (a mouth corner's up and down bones: each alone well seen, together no motion) are
// held at rest while their difference is free; two sliders doing the same thing keep their sum exact; a slider no
// point sees is held at rest, as before. Well-seen combinations are solved exactly as without the prior.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rig_space.h"
#include "core/zones.h"

namespace glissoir {

struct Observability {
  Eigen::VectorXd visibility;  // N, fraction of the face's RMS radius
  Eigen::VectorXd peak;        // N: the largest point displacement of a full-range move, fraction of the RMS radius
  Eigen::MatrixXd prior;       // N by N, Hessian units: the prior on the slider combinations the map cannot see
  std::vector<int> unseen;     // sliders the prior holds: most of the slider's axis in the lifted directions
};

// The mismatch threshold (what the model misses of the actor, identity.h) holds only the combinations the points
// cannot tell from another combination: a direction whose motion is under this share of what its sliders move
// alone (they cancel: two antagonists, a slider another one mimics). A slider whose own motion the points see — a
// blink, a mouth corner — is never held by the mismatch, only by min_visibility.
constexpr double kAmbiguousShare = 0.25;
// A slider is reported held (Observability::unseen) when this share of its axis lies in the directions the prior
// lifts.
constexpr double kHeldShare = 0.75;

// Default threshold: 0.2% of the face's RMS radius (about 0.1 mm on a 147 mm-wide face, a fifth of a good
// tracker's noise); the actor's identity estimate raises it to what the model misses of the actor (identity.h
// kVisibilityPerMismatch). docs/solver.md gives the figures.
constexpr double kDefaultMinVisibility = 0.002;

// min_visibility holds every combination under it; mismatch_visibility (>= 0; the identity's raised threshold) only
// the ambiguous ones (kAmbiguousShare).
void slider_observability(const RigSpace& space, const Zones& zones, double min_visibility, Observability* out,
                          double mismatch_visibility = 0.0);

}  // namespace glissoir
