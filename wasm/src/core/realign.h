// Per-frame, per-zone realignment (thesis §3.3.2, eq. 3.30–3.31): for each zone, the similarity T_local that best
// maps the zone's target points onto the rig's currently fitted points, applied to the target, so that targets the
// rig cannot reach become reachable. It must not absorb the expression (METHOD.md): the scale and the rotation are
// bounded (SimilarityOptions: scale, rotation, centroid shift), and T_local is always fitted from the fixed target,
// never compounded. Tried (facecap's own take, 97 points, recorded head motion; weight MAE against the recorded
// weights, mean neutral): per-zone only with 20-degree bounds 0.117, global only 0.098; see README for the default.
// A zone with fewer than 3 valid points in the frame keeps its fixed target.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/similarity.h"
#include "core/zones.h"

namespace glissoir {

enum class RealignMode {
  kGlobal = 0,        // one transform per frame for the whole face (removes the rigid head motion; default)
  kZones = 1,         // one transform per zone (the thesis, eq. 3.30)
  kGlobalThenZones = 2,  // the global one, then a tightly bounded one per zone on top
};

struct RealignOptions {
  RealignMode mode = RealignMode::kGlobal;
  SimilarityOptions global;  // bounds of the whole-face transform
  SimilarityOptions zone;    // bounds of the per-zone transforms; zone.max_shift is a fraction of the face size
  RealignOptions() {
    global.min_scale = 1.0 / 1.05;
    global.max_scale = 1.05;
    // 80 degrees from the neutral's orientation: a safety bound, not a head's reach. 30 (the bound before) is less
    // than a head turns in a real take: the Pexels clip's laugh, turned and tilted, is 32 degrees from her neutral
    // over frames 396-436, and a look over the shoulder is 60 or more.
    global.max_rotation = 1.3963;
    zone.min_scale = 1.0 / 1.02;
    zone.max_scale = 1.02;
    zone.max_rotation = 0.0524;  // 3 degrees: a jaw opening turns its zone by 10 or more, so it stays expression
    zone.max_shift = 0.01;
  }
};

// target, fit, out: 3K (out may not alias target); valid: K flags; all_points: 0..K-1; face_size: RMS radius of
// the rig's neutral (scales zone.max_shift).
void realign_frame(const double* target, const double* fit, const unsigned char* valid, const Zones& zones,
                   const std::vector<int>& all_points, const RealignOptions& options, double face_size, double* out);

// RMS distance of the neutral's points to their centroid: the face's size, in rig units.
double face_size(const Eigen::VectorXd& neutral);

}  // namespace glissoir
