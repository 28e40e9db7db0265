#include "core/observability.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/realign.h"

namespace glissoir {

void slider_observability(const RigSpace& space, const Zones& zones, double min_visibility, Observability* out) {
  const int k = space.point_count, n = space.slider_count;
  // Columns: the sliders' rest-segment slopes (eq. 3.12), then the rigid pose's rotation about the centroid and
  // translation (the unknowns the fast solve eliminates, fast_solver.h).
  Eigen::MatrixXd cols = Eigen::MatrixXd::Zero(3 * k, n + 6);
  for (int j = 0; j < n; ++j) cols.col(j) = space.segment_slopes.col(space.segment_of(j, space.rest_values[j]));
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < k; ++i) centroid += space.neutral.segment<3>(3 * i);
  centroid /= std::max(1, k);
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector3d u = space.neutral.segment<3>(3 * i) - centroid;
    // d(omega x u)/d omega = -[u]x
    cols.block<3, 3>(3 * i, n) << 0, u.z(), -u.y(), -u.z(), 0, u.x(), u.y(), -u.x(), 0;
    cols.block<3, 3>(3 * i, n + 3).setIdentity();
  }
  Eigen::VectorXd w(3 * k);
  for (int i = 0; i < k; ++i) w.segment<3>(3 * i).setConstant(zones.weights[zones.point_zone[i]]);
  Eigen::MatrixXd h = cols.transpose() * w.asDiagonal() * cols;
  const double scale = std::max(1e-300, h.diagonal().head(n).mean());
  // A ridge far below any visible slider's curvature keeps H invertible when a slider moves no point (tongueOut).
  h.diagonal().array() += 1e-9 * scale;
  const Eigen::MatrixXd inverse = h.ldlt().solve(Eigen::MatrixXd::Identity(n + 6, n + 6));
  const double size = std::max(1e-300, face_size(space.neutral));
  out->visibility.resize(n);
  out->prior.setZero(n);
  out->peak.resize(n);
  out->unseen.clear();
  for (int j = 0; j < n; ++j) {
    const double range = space.range_max[j] - space.range_min[j];
    const double curvature = 1.0 / std::max(1e-300, inverse(j, j));
    out->visibility[j] = std::sqrt(curvature / k) * range / size;
    double peak = 0.0;
    for (int i = 0; i < k; ++i) peak = std::max(peak, cols.block<3, 1>(3 * i, j).norm() * range / size);
    out->peak[j] = peak;
    if (out->visibility[j] < min_visibility) {
      out->unseen.push_back(j);
      const double wanted = k * std::pow(min_visibility * size / range, 2.0);
      out->prior[j] = std::max(0.0, wanted - curvature);
    }
  }
}

}  // namespace glissoir
