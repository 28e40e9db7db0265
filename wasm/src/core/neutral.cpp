#include "core/neutral.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace glissoir {

const char* neutral_method_name(NeutralMethod method) {
  switch (method) {
    case NeutralMethod::kMean: return "mean";
    case NeutralMethod::kMeanZones: return "mean-zones";
    case NeutralMethod::kRbf: return "rbf";
    case NeutralMethod::kRbfZones: return "rbf-zones";
    case NeutralMethod::kActor: return "actor";
  }
  return "?";
}

namespace {

struct Problem {
  const Eigen::MatrixXd& track;
  const std::vector<unsigned char>& valid;
  const Eigen::VectorXd& rig;
  int k;
  int p;
  std::vector<std::vector<int>> groups;  // point sets with one transform each
  std::vector<std::string> group_names;
};

// Per-point weighted mean of the frames (weights: P, or null for the frames in `frames`).
void weighted_mean(const Problem& pb, const std::vector<double>& weights, Eigen::VectorXd* neutral) {
  for (int i = 0; i < pb.k; ++i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (int t = 0; t < pb.p; ++t) {
      if (!pb.valid[static_cast<size_t>(t) * pb.k + i] || weights[t] <= 0.0) continue;
      sum += weights[t] * pb.track.block<3, 1>(3 * i, t);
      total += weights[t];
    }
    // A point absent from every weighted frame keeps its previous estimate.
    if (total > 0.0) neutral->segment<3>(3 * i) = sum / total;
  }
}

Status fit_groups(const Problem& pb, const Eigen::VectorXd& neutral, std::vector<Similarity>* transforms) {
  for (size_t g = 0; g < pb.groups.size(); ++g) {
    const auto& idx = pb.groups[g];
    const SimilarityStatus s = fit_similarity_subset(neutral.data(), pb.rig.data(), idx.data(),
                                                     static_cast<int>(idx.size()), nullptr, SimilarityOptions(),
                                                     &(*transforms)[g]);
    if (s != SimilarityStatus::kOk)
      return Status::Error(StatusCode::kInvalidZones,
                           "neutral: zone \"" + pb.group_names[g] + "\": " +
                               (s == SimilarityStatus::kTooFewPoints
                                    ? "fewer than 3 points"
                                    : "its points are collinear or coincident, so its alignment is undefined"));
  }
  return Status::Ok();
}

// RMS distance, over group g's valid points of frame t, between T_g(track_t) and Neutral_rig (rig units).
// Returns -1 when the group has no valid point in that frame.
double frame_distance(const Problem& pb, const Similarity& tr, int g, int t) {
  const Eigen::Matrix3d sr = tr.scale * tr.rotation;
  double sum = 0.0;
  int n = 0;
  for (int i : pb.groups[g]) {
    if (!pb.valid[static_cast<size_t>(t) * pb.k + i]) continue;
    const Eigen::Vector3d x = sr * pb.track.block<3, 1>(3 * i, t) + tr.translation;
    sum += (x - pb.rig.segment<3>(3 * i)).squaredNorm();
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : -1.0;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const size_t at = std::min(values.size() - 1, static_cast<size_t>(q * (values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + at, values.end());
  return values[at];
}

}  // namespace

Status estimate_neutral(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                        const Eigen::VectorXd& rig_neutral, const Zones& zones, NeutralMethod method,
                        const NeutralOptions& options, NeutralEstimate* out) {
  const int k = static_cast<int>(track.rows() / 3);
  const int p = static_cast<int>(track.cols());
  if (p < 1) return Status::Error(StatusCode::kInvalidPerformance, "neutral: the take has no frame");
  Problem pb{track, valid, rig_neutral, k, p, {}, {}};
  const bool per_zone = method == NeutralMethod::kMeanZones || method == NeutralMethod::kRbfZones;
  if (per_zone) {
    pb.groups = zones.members;
    pb.group_names = zones.names;
  } else {
    pb.groups.assign(1, std::vector<int>(k));
    std::iota(pb.groups[0].begin(), pb.groups[0].end(), 0);
    pb.group_names = {"all points"};
  }
  for (int i = 0; i < k; ++i) {
    bool seen = false;
    for (int t = 0; t < p && !seen; ++t) seen = valid[static_cast<size_t>(t) * k + i] != 0;
    if (!seen)
      return Status::Error(StatusCode::kInvalidPerformance,
                           "neutral: point " + std::to_string(i) + " is missing in every frame");
  }
  const int groups = static_cast<int>(pb.groups.size());

  // First estimate for every method: the plain mean of the take (eq. 3.18) and its alignment (eq. 3.19–3.24).
  NeutralEstimate est;
  est.track_neutral = Eigen::VectorXd::Zero(3 * k);
  std::vector<double> weights(p, 1.0);
  weighted_mean(pb, weights, &est.track_neutral);
  std::vector<Similarity> transforms(groups);
  Status st = fit_groups(pb, est.track_neutral, &transforms);
  if (!st.ok()) return st;

  const bool rbf = method == NeutralMethod::kRbf || method == NeutralMethod::kRbfZones;
  // Absolute floor of the stopping rule: distances at round-off level (a perfect neutral) count as converged.
  const double floor_tolerance = 1e-12 * std::sqrt((rig_neutral.array() - rig_neutral.mean()).square().mean());
  std::vector<double> dist(static_cast<size_t>(p) * groups);
  double previous = -1.0;
  std::vector<int> previous_selection;
  est.sigmas.assign(rbf ? groups : 0, 0.0);
  int iteration = 0;
  for (iteration = 1; iteration <= options.max_iterations; ++iteration) {
    for (int g = 0; g < groups; ++g)
      for (int t = 0; t < p; ++t) dist[static_cast<size_t>(g) * p + t] = frame_distance(pb, transforms[g], g, t);
    double current = 0.0;
    bool selection_repeats = false;
    if (!rbf) {
      // Closest 10% of the frames by their whole-face distance (sum over the groups' squared RMS).
      std::vector<double> total(p, 0.0);
      std::vector<int> order;
      for (int t = 0; t < p; ++t) {
        bool any = false;
        for (int g = 0; g < groups; ++g) {
          const double d = dist[static_cast<size_t>(g) * p + t];
          if (d >= 0.0) {
            total[t] += d * d * pb.groups[g].size();
            any = true;
          }
        }
        if (any) order.push_back(t);
      }
      const size_t keep = std::max<size_t>(1, static_cast<size_t>(options.keep_fraction * order.size() + 0.5));
      std::partial_sort(order.begin(), order.begin() + keep, order.end(),
                        [&](int a, int b) { return total[a] < total[b] || (total[a] == total[b] && a < b); });
      order.resize(keep);
      std::sort(order.begin(), order.end());
      selection_repeats = order == previous_selection;
      previous_selection = order;
      std::fill(weights.begin(), weights.end(), 0.0);
      for (int t : order) {
        weights[t] = 1.0;
        current += std::sqrt(total[t] / k);
      }
      current /= keep;
      weighted_mean(pb, weights, &est.track_neutral);
    } else {
      // eq. 3.25–3.29: one Gaussian weight per frame and group, in track space (distance / scale of T).
      double weighted_distance = 0.0;
      for (int g = 0; g < groups; ++g) {
        std::vector<double> d;
        for (int t = 0; t < p; ++t) {
          const double v = dist[static_cast<size_t>(g) * p + t];
          if (v >= 0.0) d.push_back(v / transforms[g].scale);
        }
        const double sigma = std::max(1e-12, quantile(d, options.rbf_quantile));
        est.sigmas[g] = sigma;
        double wsum = 0.0, dsum = 0.0;
        for (int t = 0; t < p; ++t) {
          const double v = dist[static_cast<size_t>(g) * p + t];
          const double x = v / transforms[g].scale / sigma;
          weights[t] = v >= 0.0 ? std::exp(-0.5 * x * x) : 0.0;
          wsum += weights[t];
          dsum += weights[t] * v;
        }
        weighted_distance += (wsum > 0.0 ? dsum / wsum : 0.0) * pb.groups[g].size();
        // Weighted mean of the group's points only (eq. 3.29: zones concatenated).
        for (int i : pb.groups[g]) {
          Eigen::Vector3d sum = Eigen::Vector3d::Zero();
          double total = 0.0;
          for (int t = 0; t < p; ++t) {
            if (!valid[static_cast<size_t>(t) * k + i] || weights[t] <= 0.0) continue;
            sum += weights[t] * track.block<3, 1>(3 * i, t);
            total += weights[t];
          }
          if (total > 0.0) est.track_neutral.segment<3>(3 * i) = sum / total;
        }
      }
      current = weighted_distance / k;
    }
    st = fit_groups(pb, est.track_neutral, &transforms);
    if (!st.ok()) return st;
    const bool converged =
        previous >= 0.0 && (std::abs(current - previous) <= options.relative_tolerance * std::max(current, previous) + floor_tolerance ||
                             selection_repeats);
    previous = current;
    est.distance = current;
    if (converged) break;
  }
  est.iterations = std::min(iteration, options.max_iterations);
  est.transforms.resize(zones.count());
  for (int z = 0; z < zones.count(); ++z) est.transforms[z] = transforms[per_zone ? z : 0];
  if (method == NeutralMethod::kActor) {
    // The rig's neutral in track space: T^-1(Neutral_rig), so Target = s R Track + t (eq. 3.17 with it).
    const Similarity inv = transforms[0].inverse();
    for (int i = 0; i < k; ++i)
      est.track_neutral.segment<3>(3 * i) = inv.scale * inv.rotation * rig_neutral.segment<3>(3 * i) + inv.translation;
  }
  *out = std::move(est);
  return Status::Ok();
}

}  // namespace glissoir
