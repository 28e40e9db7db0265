#include "core/similarity.h"

#include <Eigen/LU>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace glissoir {

Eigen::Matrix3Xd Similarity::apply(const Eigen::Matrix3Xd& points) const {
  return ((scale * rotation) * points).colwise() + translation;
}

Similarity Similarity::inverse() const {
  Similarity inv;
  inv.rotation = rotation.transpose();
  inv.scale = 1.0 / scale;
  inv.translation = -(inv.scale * (inv.rotation * translation));
  return inv;
}

namespace {

// Umeyama's closed form from the weighted moments: sigma = cross-covariance (dst x src^T), src_var = trace of the
// source covariance. Shared by the two entry points so they agree to the last bit.
SimilarityStatus similarity_from_moments(const Eigen::Matrix3d& sigma, double src_var, const Eigen::Vector3d& src_mean,
                                         const Eigen::Vector3d& dst_mean, const SimilarityOptions& options,
                                         Similarity* out) {
  if (src_var <= 1e-24) return SimilarityStatus::kDegenerate;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  // Collinear sources leave two singular values at zero: the rotation about the line is undefined.
  if (sv[1] <= 1e-12 * std::max(1e-300, sv[0])) return SimilarityStatus::kDegenerate;
  // Reflection guard: R = U diag(1, 1, sign(det(U V^T))) V^T.
  Eigen::Vector3d d(1.0, 1.0, 1.0);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) d[2] = -1.0;
  Eigen::Matrix3d rotation = svd.matrixU() * d.asDiagonal() * svd.matrixV().transpose();
  if (options.max_rotation > 0.0) {
    Eigen::AngleAxisd aa(rotation);
    if (aa.angle() > options.max_rotation) {
      aa.angle() = options.max_rotation;
      rotation = aa.toRotationMatrix();
    }
  }
  out->rotation = rotation;
  // With a bounded rotation the optimal scale is trace(R^T sigma) / var, which is sv . d when R is unbounded.
  double scale = options.allow_scale ? (rotation.transpose() * sigma).trace() / src_var : 1.0;
  if (options.min_scale > 0.0) scale = std::max(scale, options.min_scale);
  if (options.max_scale > 0.0) scale = std::min(scale, options.max_scale);
  if (!(scale > 0.0)) return SimilarityStatus::kDegenerate;
  out->scale = scale;
  Eigen::Vector3d shift = dst_mean - src_mean;
  if (options.max_shift > 0.0 && shift.norm() > options.max_shift) shift *= options.max_shift / shift.norm();
  // The centroid goes to src_mean + shift (dst_mean when unbounded).
  out->translation = src_mean + shift - scale * (out->rotation * src_mean);
  return SimilarityStatus::kOk;
}

}  // namespace

SimilarityStatus fit_similarity_subset(const double* src, const double* dst, const int* idx, int n,
                                       const unsigned char* valid, const SimilarityOptions& options, Similarity* out) {
  int used = 0;
  Eigen::Vector3d src_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d dst_mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const int p = idx[i];
    if (valid && !valid[p]) continue;
    src_mean += Eigen::Map<const Eigen::Vector3d>(src + 3 * p);
    dst_mean += Eigen::Map<const Eigen::Vector3d>(dst + 3 * p);
    ++used;
  }
  if (used < 3) return SimilarityStatus::kTooFewPoints;
  src_mean /= used;
  dst_mean /= used;
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
  double src_var = 0.0;
  for (int i = 0; i < n; ++i) {
    const int p = idx[i];
    if (valid && !valid[p]) continue;
    const Eigen::Vector3d a = Eigen::Map<const Eigen::Vector3d>(src + 3 * p) - src_mean;
    const Eigen::Vector3d b = Eigen::Map<const Eigen::Vector3d>(dst + 3 * p) - dst_mean;
    sigma += b * a.transpose();
    src_var += a.squaredNorm();
  }
  return similarity_from_moments(sigma / used, src_var / used, src_mean, dst_mean, options, out);
}

void apply_similarity_subset(const Similarity& fit, const double* src, const int* idx, int n, double* dst) {
  const Eigen::Matrix3d sr = fit.scale * fit.rotation;
  for (int i = 0; i < n; ++i) {
    const int p = idx[i];
    const Eigen::Vector3d x = Eigen::Map<const Eigen::Vector3d>(src + 3 * p);
    Eigen::Map<Eigen::Vector3d>(dst + 3 * p) = sr * x + fit.translation;
  }
}

SimilarityStatus fit_similarity(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                                const Eigen::VectorXd& weights, const SimilarityOptions& options,
                                Similarity* out) {
  const Eigen::Index k = src.cols();
  Eigen::VectorXd w = weights.size() == k ? weights : Eigen::VectorXd::Ones(k);
  int used = 0;
  for (Eigen::Index i = 0; i < k; ++i) used += w[i] > 0.0 ? 1 : 0;
  if (used < 3) return SimilarityStatus::kTooFewPoints;

  const double total = w.sum();
  const Eigen::Vector3d src_mean = (src * w) / total;
  const Eigen::Vector3d dst_mean = (dst * w) / total;
  const Eigen::Matrix3Xd src_c = src.colwise() - src_mean;
  const Eigen::Matrix3Xd dst_c = dst.colwise() - dst_mean;

  // Cross-covariance Sigma = sum_i w_i dst_i src_i^T (Umeyama eq. 38).
  const Eigen::Matrix3d sigma = dst_c * w.asDiagonal() * src_c.transpose() / total;
  const double src_var = (src_c.array().square().rowwise() * w.transpose().array()).sum() / total;
  return similarity_from_moments(sigma, src_var, src_mean, dst_mean, options, out);
}

}  // namespace glissoir
