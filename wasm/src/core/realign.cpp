#include "core/realign.h"

#include <algorithm>
#include <cmath>

namespace glissoir {

double face_size(const Eigen::VectorXd& neutral) {
  const int k = static_cast<int>(neutral.size() / 3);
  if (k == 0) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < k; ++i) mean += neutral.segment<3>(3 * i);
  mean /= k;
  double sum = 0.0;
  for (int i = 0; i < k; ++i) sum += (neutral.segment<3>(3 * i) - mean).squaredNorm();
  return std::sqrt(sum / k);
}

void realign_frame(const double* target, const double* fit, const unsigned char* valid, const Zones& zones,
                   const std::vector<int>& all_points, const RealignOptions& options, double size, double* out) {
  const int k = static_cast<int>(all_points.size());
  std::copy(target, target + 3 * k, out);
  if (options.mode != RealignMode::kZones) {
    Similarity whole;
    if (fit_similarity_subset(target, fit, all_points.data(), k, valid, options.global, &whole) == SimilarityStatus::kOk)
      apply_similarity_subset(whole, target, all_points.data(), k, out);
  }
  if (options.mode == RealignMode::kGlobal) return;
  SimilarityOptions zone = options.zone;
  zone.max_shift = options.zone.max_shift * size;
  for (int g = 0; g < zones.count(); ++g) {
    const std::vector<int>& idx = zones.members[g];
    Similarity local;
    // eq. 3.31: min over T_local of || T_local(Target[z][t]) - V[z][t] ||, on top of the whole-face transform.
    if (fit_similarity_subset(out, fit, idx.data(), static_cast<int>(idx.size()), valid, zone, &local) !=
        SimilarityStatus::kOk)
      continue;
    apply_similarity_subset(local, out, idx.data(), static_cast<int>(idx.size()), out);  // eq. 3.30
  }
}

}  // namespace glissoir
