// Zones of tracked points (METHOD.md "Correspondence"): brows, eyes, lips, ... Each point belongs to one zone; a
// zone has its own alignment (eq. 3.24, 3.28) and realignment (eq. 3.30) and a weight in the fast solver's energy.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace glissoir {

struct Zones {
  std::vector<std::string> names;         // Z
  std::vector<int> point_zone;            // K: zone index of each point
  std::vector<std::vector<int>> members;  // Z lists of point indices
  std::vector<double> weights;            // Z energy weights (1 by default; raise the jaw's, METHOD.md §4)

  int count() const { return static_cast<int>(names.size()); }
  const std::string& name(int z) const { return names[z]; }
};

// One zone named "all" holding every point.
Zones single_zone(int point_count);

// Builds zones from a per-point zone index; names may be empty (then "zone <z>"), weights may be null (all 1).
// Errors: a point's zone out of range, an empty zone, a zone with fewer than 3 points, a negative weight.
Status build_zones(int point_count, int zone_count, const int* point_zone, const std::vector<std::string>& names,
                   const double* weights, Zones* out);

}  // namespace glissoir
