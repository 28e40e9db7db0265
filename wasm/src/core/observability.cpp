#include "core/observability.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/realign.h"

namespace glissoir {

void slider_observability(const RigSpace& space, const Zones& zones, double min_visibility, Observability* out,
                          double mismatch_visibility) {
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
  out->peak.resize(n);
  out->unseen.clear();
  Eigen::VectorXd range(n);
  for (int j = 0; j < n; ++j) {
    range[j] = std::max(1e-300, space.range_max[j] - space.range_min[j]);
    const double curvature = 1.0 / std::max(1e-300, inverse(j, j));
    out->visibility[j] = std::sqrt(curvature / k) * range[j] / size;
    double peak = 0.0;
    for (int i = 0; i < k; ++i) peak = std::max(peak, cols.block<3, 1>(3 * i, j).norm() * range[j] / size);
    out->peak[j] = peak;
  }
  // The prior acts on combinations, not on sliders one by one: two antagonists pulling at once (a mouth corner's
  // up and down bones) move the points as little as a slider no point sees, while each alone is well seen. The
  // sliders' curvature once the pose has explained what it can (the Schur complement of the pose block), per
  // full-range move, is split into its eigen-directions; each direction whose RMS motion over the points is under
  // min_visibility is lifted to it: P = sum (wanted - lambda_e) v_e v_e^T, in slider units D^-1 P D^-1.
  const Eigen::MatrixXd pose_inverse = h.bottomRightCorner(6, 6).ldlt().solve(Eigen::MatrixXd::Identity(6, 6));
  Eigen::MatrixXd reduced = h.topLeftCorner(n, n) - h.topRightCorner(n, 6) * pose_inverse * h.bottomLeftCorner(6, n);
  reduced = range.asDiagonal() * reduced * range.asDiagonal();
  reduced = 0.5 * (reduced + reduced.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(reduced);
  const double wanted = k * std::pow(min_visibility * size, 2.0);
  // The mismatch threshold holds only the combinations the points cannot tell apart: a direction whose motion is
  // under kAmbiguousShare of what its sliders move alone (the pose eliminated; their weighted sum) — they cancel:
  // antagonists, a slider another mimics. A slider whose own motion the points see (a blink, a mouth corner) keeps
  // min_visibility's threshold however far the model misses the actor.
  const double wanted_ambiguous = k * std::pow(std::max(min_visibility, mismatch_visibility) * size, 2.0);
  const Eigen::VectorXd alone = reduced.diagonal().cwiseMax(0.0);
  Eigen::MatrixXd lifted = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd held_share = Eigen::VectorXd::Zero(n);  // per slider, how much of its axis the held directions span
  for (int e = 0; e < n; ++e) {
    const double lambda = std::max(0.0, eigen.eigenvalues()[e]);
    const auto v = eigen.eigenvectors().col(e);
    const double own = v.cwiseAbs2().dot(alone);
    const double target = lambda < kAmbiguousShare * own ? std::max(wanted, wanted_ambiguous) : wanted;
    if (lambda < target) {
      lifted += (target - lambda) * v * v.transpose();
      held_share += v.cwiseAbs2();
    }
  }
  out->prior = range.cwiseInverse().asDiagonal() * lifted * range.cwiseInverse().asDiagonal();
  // Held: three quarters of the slider's axis lie in the held directions (a slider no point sees, a gaze only the
  // lids' sliders reproduce), not a slider that shares a held direction with an antagonist (half its axis) and moves
  // freely against it.
  for (int j = 0; j < n; ++j)
    if (held_share[j] > kHeldShare) out->unseen.push_back(j);
}

}  // namespace glissoir
