#include "core/targets.h"

#include <limits>

namespace glissoir {

void build_targets(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                   const Eigen::VectorXd& track_neutral, const Eigen::VectorXd& rig_neutral, const Zones& zones,
                   const std::vector<Similarity>& transforms, Eigen::MatrixXd* targets) {
  const int k = static_cast<int>(track.rows() / 3);
  const int p = static_cast<int>(track.cols());
  targets->resize(3 * k, p);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < k; ++i) {
    const Similarity& tr = transforms[zones.point_zone[i]];
    const Eigen::Matrix3d sr = tr.scale * tr.rotation;
    const Eigen::Vector3d tn = track_neutral.segment<3>(3 * i);
    const Eigen::Vector3d rn = rig_neutral.segment<3>(3 * i);
    for (int t = 0; t < p; ++t) {
      if (valid[static_cast<size_t>(t) * k + i])
        targets->block<3, 1>(3 * i, t) = sr * (track.block<3, 1>(3 * i, t) - tn) + rn;  // eq. 3.17
      else
        targets->block<3, 1>(3 * i, t).setConstant(nan);
    }
  }
}

void build_actor_targets(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                         const Similarity& transform, Eigen::MatrixXd* targets) {
  const Similarity& tr = transform;
  const Eigen::Matrix3d sr = tr.scale * tr.rotation;
  const int k = static_cast<int>(track.rows() / 3), p = static_cast<int>(track.cols());
  targets->resize(3 * k, p);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int t = 0; t < p; ++t)
    for (int i = 0; i < k; ++i) {
      if (valid[static_cast<size_t>(t) * k + i])
        targets->block<3, 1>(3 * i, t) = sr * track.block<3, 1>(3 * i, t) + tr.translation;
      else
        targets->block<3, 1>(3 * i, t).setConstant(nan);
    }
}

}  // namespace glissoir
