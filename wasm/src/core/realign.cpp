#include "core/realign.h"

#include <algorithm>

namespace glissoir {

void realign_frame(const double* target, const double* fit, const unsigned char* valid, const Zones& zones,
                   const std::vector<int>& all_points, const RealignOptions& options, double* out) {
  const int k = static_cast<int>(all_points.size());
  std::copy(target, target + 3 * k, out);
  const int groups = options.per_zone ? zones.count() : 1;
  for (int g = 0; g < groups; ++g) {
    const std::vector<int>& idx = options.per_zone ? zones.members[g] : all_points;
    Similarity local;
    // eq. 3.31: min over T_local of || T_local(Target[z][t]) - V[z][t] ||.
    if (fit_similarity_subset(target, fit, idx.data(), static_cast<int>(idx.size()), valid, options.similarity,
                              &local) != SimilarityStatus::kOk)
      continue;
    apply_similarity_subset(local, target, idx.data(), static_cast<int>(idx.size()), out);  // eq. 3.30
  }
}

}  // namespace glissoir
