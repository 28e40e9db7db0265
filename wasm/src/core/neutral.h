// Estimation of the actor's neutral Neutral_track and of the alignment T into rig space (thesis §3.3.1), four ways:
//   kMean       global mean, then the closest-10% iteration (eq. 3.18–3.23);
//   kMeanZones  the same with one T[z] per zone (eq. 3.24);
//   kRbf        weighted mean of all frames, each weighted by a Gaussian of its distance to T^-1(Neutral_rig)
//               (eq. 3.25–3.27);
//   kRbfZones   the same per zone, weights from each zone's points alone, zones concatenated (eq. 3.28–3.29);
//   kActor      beyond the thesis (identity.h): the rig's own neutral mapped into the track's space by kMean's
//               similarity T, so that every target is the track itself carried into rig units (s R Track + t) and
//               the actor's face enters the model as an identity offset, estimated with the solve.
//
// Notes (what was tried, how it measured):
// - Stopping rule. The thesis stops when the distance changes by less than 0.001 between iterations (its units,
//   probably centimetres). Units vary here (facecap is in decimetres, OpenFace in millimetres), so the rule is made
//   relative: stop when |dist_k - dist_{k-1}| < 0.001 * dist_k, or when the set of selected frames repeats; 50
//   iterations at most. On facecap's take the mean methods stop after 3–5 iterations, as the thesis reports (~4).
// - RBF width. The thesis writes exp(-d) with no width, which depends on the units. We use
//   G_t = exp(-(d_t / sigma)^2 / 2) with sigma = the 10th percentile of the per-frame distances d_t (RMS over the
//   zone's valid points, in track space): the same "closest tenth" the mean method keeps, but soft. The median
//   (METHOD.md's suggestion) weights most of the take and drifts back toward the plain mean. The RBF methods iterate
//   the same way as the mean ones (new neutral -> new T -> new weights) with the same stopping rule.
// - Distances are RMS over the valid points of a frame, so that missing points (NaN) do not make a frame look closer.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/similarity.h"
#include "core/status.h"
#include "core/zones.h"

namespace glissoir {

enum class NeutralMethod { kMean = 0, kMeanZones = 1, kRbf = 2, kRbfZones = 3, kActor = 4 };

struct NeutralOptions {
  double keep_fraction = 0.10;     // closest frames kept by the mean methods (thesis: 10%)
  double relative_tolerance = 1e-3;  // stopping rule, relative form of the thesis' 0.001
  int max_iterations = 50;
  double rbf_quantile = 0.10;      // sigma = this quantile of the per-frame distances
};

struct NeutralEstimate {
  Eigen::VectorXd track_neutral;          // 3K, in track space
  std::vector<Similarity> transforms;     // Z: track -> rig per zone (the same one for the global methods)
  std::vector<double> sigmas;             // RBF widths used, per group (one for kRbf, Z for kRbfZones)
  int iterations = 0;
  double distance = 0.0;                  // final mean RMS distance to Neutral_rig, rig units
};

// track: 3K by P (column t = frame t, xyz triples); valid: K*P flags, valid[t * K + i]; rig_neutral: 3K.
// Errors name the zone (collinear or too few valid points) or the point (missing in every frame).
Status estimate_neutral(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                        const Eigen::VectorXd& rig_neutral, const Zones& zones, NeutralMethod method,
                        const NeutralOptions& options, NeutralEstimate* out);

const char* neutral_method_name(NeutralMethod method);

}  // namespace glissoir
