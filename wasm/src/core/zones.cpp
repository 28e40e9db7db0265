#include "core/zones.h"

#include <cmath>

namespace glissoir {

Zones single_zone(int point_count) {
  Zones z;
  z.names = {"all"};
  z.point_zone.assign(point_count, 0);
  z.members.assign(1, {});
  for (int i = 0; i < point_count; ++i) z.members[0].push_back(i);
  z.weights = {1.0};
  return z;
}

Status build_zones(int point_count, int zone_count, const int* point_zone, const std::vector<std::string>& names,
                   const double* weights, Zones* out) {
  if (zone_count < 1) return Status::Error(StatusCode::kInvalidZones, "zones: at least one zone is needed");
  // Before anything is sized or read by zone_count: a zone needs 3 points (below), so K / 3 zones at most.
  if (zone_count > point_count / 3)
    return Status::Error(StatusCode::kInvalidZones, "zones: " + std::to_string(zone_count) + " zones for " +
                                                        std::to_string(point_count) +
                                                        " points; each zone needs at least 3 points for its alignment");
  Zones z;
  z.names.resize(zone_count);
  for (int i = 0; i < zone_count; ++i)
    z.names[i] = i < static_cast<int>(names.size()) && !names[i].empty() ? names[i] : "zone " + std::to_string(i);
  z.members.assign(zone_count, {});
  z.point_zone.assign(point_zone, point_zone + point_count);
  for (int i = 0; i < point_count; ++i) {
    if (point_zone[i] < 0 || point_zone[i] >= zone_count)
      return Status::Error(StatusCode::kInvalidZones, "zones: point " + std::to_string(i) + " has zone index " +
                                                          std::to_string(point_zone[i]) + ", outside [0, " +
                                                          std::to_string(zone_count) + ")");
    z.members[point_zone[i]].push_back(i);
  }
  z.weights.assign(zone_count, 1.0);
  for (int i = 0; i < zone_count; ++i) {
    if (weights) {
      if (!(weights[i] >= 0.0) || !std::isfinite(weights[i]))
        return Status::Error(StatusCode::kInvalidZones, "zones: zone \"" + z.names[i] + "\" has an invalid weight");
      z.weights[i] = weights[i];
    }
    // A similarity needs 3 non-collinear points (eq. 3.24): refuse a zone that cannot have one.
    if (z.members[i].size() < 3)
      return Status::Error(StatusCode::kInvalidZones, "zones: zone \"" + z.names[i] + "\" has " +
                                                          std::to_string(z.members[i].size()) +
                                                          " point(s); a zone needs at least 3 for its alignment");
  }
  *out = std::move(z);
  return Status::Ok();
}

}  // namespace glissoir
