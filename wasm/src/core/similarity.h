// Similarity Procrustes (Schönemann 1966 / Umeyama 1991): the rotation R, uniform scale s and translation t that
// minimise sum_i || s R src_i + t - dst_i ||^2. Used by the neutral estimation (thesis §3.3.1, eq. 3.16–3.24) and
// by the per-frame realignment (eq. 3.30–3.31).
#pragma once

#include <Eigen/Core>

namespace glissoir {

struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  // Applies x -> s R x + t to each column of a 3 x K matrix.
  Eigen::Matrix3Xd apply(const Eigen::Matrix3Xd& points) const;
  Similarity inverse() const;
};

enum class SimilarityStatus {
  kOk = 0,
  kTooFewPoints,  // fewer than 3 points with weight > 0
  kDegenerate,    // the weighted source points are collinear or coincident: the rotation is not defined
};

struct SimilarityOptions {
  bool allow_scale = true;
  // Bounds on the scale, so that a realignment cannot absorb an expression (eq. 3.30 guard). Ignored if <= 0.
  double min_scale = 0.0;
  double max_scale = 0.0;
  // Bound on the rotation angle (radians), same purpose; the rotation is shortened along its axis. Ignored if <= 0.
  double max_rotation = 0.0;
  // Bound on the displacement of the points' centroid (the translation's effect), in the points' units.
  // Ignored if <= 0.
  double max_shift = 0.0;
};

// src, dst: 3 x K. weights: K (empty means all 1); a weight of 0 excludes the point (missing marker).
// Writes the fit to *out. The reflection guard forces det(R) = +1.
SimilarityStatus fit_similarity(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                                const Eigen::VectorXd& weights, const SimilarityOptions& options,
                                Similarity* out);

// The same fit, allocation-free, on a subset of points of two flat 3K arrays (xyz triples): the points idx[0..n)
// with valid[idx[i]] != 0 (valid may be null: all valid). Used per zone and per frame while solving (eq. 3.24,
// eq. 3.31), where nothing may allocate.
SimilarityStatus fit_similarity_subset(const double* src, const double* dst, const int* idx, int n,
                                       const unsigned char* valid, const SimilarityOptions& options, Similarity* out);

// Applies fit to the subset idx[0..n) of a flat 3K array, in place of dst (src and dst may alias).
void apply_similarity_subset(const Similarity& fit, const double* src, const int* idx, int n, double* dst);

}  // namespace glissoir
