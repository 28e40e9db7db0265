#include "core/similarity.h"

#include <Eigen/LU>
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
  if (src_var <= 1e-24) return SimilarityStatus::kDegenerate;

  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  // Collinear sources leave two singular values at zero: the rotation about the line is undefined.
  if (sv[1] <= 1e-12 * std::max(1e-300, sv[0])) return SimilarityStatus::kDegenerate;

  // Reflection guard: R = U diag(1, 1, sign(det(U V^T))) V^T.
  Eigen::Vector3d d(1.0, 1.0, 1.0);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) d[2] = -1.0;
  out->rotation = svd.matrixU() * d.asDiagonal() * svd.matrixV().transpose();

  double scale = options.allow_scale ? sv.dot(d) / src_var : 1.0;
  if (options.min_scale > 0.0) scale = std::max(scale, options.min_scale);
  if (options.max_scale > 0.0) scale = std::min(scale, options.max_scale);
  out->scale = scale;
  out->translation = dst_mean - scale * (out->rotation * src_mean);
  return SimilarityStatus::kOk;
}

}  // namespace glissoir
