// Per-frame, per-zone realignment (thesis §3.3.2, eq. 3.30–3.31): for each zone, the similarity T_local that best
// maps the zone's target points onto the rig's currently fitted points, applied to the target, so that targets the
// rig cannot reach become reachable. It must not absorb the expression (METHOD.md): the scale and the rotation are
// bounded (SimilarityOptions), and T_local is always fitted from the fixed target, never compounded.
// A zone with fewer than 3 valid points in the frame keeps its fixed target.
#pragma once

#include <vector>

#include "core/similarity.h"
#include "core/zones.h"

namespace glissoir {

struct RealignOptions {
  bool per_zone = true;  // false: one transform for all points of the frame (a rigid head-motion removal)
  SimilarityOptions similarity;
  RealignOptions() {
    similarity.min_scale = 0.95;
    similarity.max_scale = 1.05;
    similarity.max_rotation = 0.35;  // about 20 degrees
  }
};

// target, fit, out: 3K (out may not alias target); valid: K flags; all_points: 0..K-1 (for per_zone = false).
void realign_frame(const double* target, const double* fit, const unsigned char* valid, const Zones& zones,
                   const std::vector<int>& all_points, const RealignOptions& options, double* out);

}  // namespace glissoir
