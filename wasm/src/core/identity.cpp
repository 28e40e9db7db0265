#include "core/identity.h"

#include <algorithm>
#include <cmath>

#include "core/box_qp.h"

namespace glissoir {

const char* identity_mode_name(IdentityMode mode) {
  switch (mode) {
    case IdentityMode::kNone: return "none";
    case IdentityMode::kResidual: return "residual";
    case IdentityMode::kEnvelope: return "envelope";
    case IdentityMode::kSmooth: return "smooth";
    case IdentityMode::kAuto: return "auto";
  }
  return "?";
}

Eigen::MatrixXd face_smoother(const Eigen::VectorXd& neutral, double sigma) {
  const int k = static_cast<int>(neutral.size() / 3);
  Eigen::MatrixXd g(k, k);
  const double inv = 1.0 / (2.0 * sigma * sigma);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) g(i, j) = std::exp(-(neutral.segment<3>(3 * i) - neutral.segment<3>(3 * j)).squaredNorm() * inv);
    g.row(i) /= g.row(i).sum();
  }
  return g;
}

namespace {

// (I - G) applied to a 3K field, axis by axis.
Eigen::VectorXd high_pass(const Eigen::MatrixXd& smoother, const Eigen::VectorXd& field) {
  const int k = static_cast<int>(smoother.rows());
  const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> f(field.data(), 3, k);
  Eigen::VectorXd out(3 * k);
  Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic>>(out.data(), 3, k) = f - f * smoother.transpose();
  return out;
}

}  // namespace

Eigen::VectorXd smoothest_shift(const Eigen::VectorXd& delta, const Eigen::MatrixXd& jac, const Eigen::MatrixXd& smoother,
                                const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int n = static_cast<int>(jac.cols());
  Eigen::MatrixXd hj(jac.rows(), n);
  for (int j = 0; j < n; ++j) hj.col(j) = high_pass(smoother, jac.col(j));
  const Eigen::VectorXd hd = high_pass(smoother, delta);
  Eigen::MatrixXd h = hj.transpose() * hj;
  // A small ridge on the shift's own size: among equally smooth shifts, the smallest (sliders whose delta is
  // itself smooth are left where the solve put them unless the roughness says otherwise).
  const double scale = std::max(1e-300, (jac.transpose() * jac).diagonal().mean());
  h.diagonal().array() += 1e-3 * scale;
  const Eigen::VectorXd c = -hj.transpose() * hd;
  Eigen::VectorXd m = Eigen::VectorXd::Zero(n).cwiseMax(lo).cwiseMin(hi);
  BoxQpWorkspace ws;
  ws.resize(n);
  solve_box_qp(h, c, lo, hi, &m, &ws, 200);
  return m;
}

double smoothness_for_noise(double noise, double face) {
  if (!(noise > 0.0) || !(face > 0.0)) return 0.0;
  const double level = noise / (kPriorNoiseLevel * face);
  return std::min(kMaxAutoSmoothness, kSmoothPerNoiseLevel * std::max(0.0, level - kSmoothNoiseFloor));
}

}  // namespace glissoir
