#include "core/teach.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/identity.h"
#include "core/realign.h"
#include "core/similarity.h"

namespace glissoir {

const char* teach_mode_name(TeachMode mode) {
  switch (mode) {
    case TeachMode::kOff: return "off";
    case TeachMode::kPoints: return "points";
    case TeachMode::kSliders: return "sliders";
  }
  return "?";
}

namespace {

// RMS per coordinate of Pose(Target) - (model + delta) at one key, the pose refitted; -1 when the frame has < 3 points.
double key_residual(const Eigen::MatrixXd& targets, const unsigned char* valid, int t, const Eigen::VectorXd& model,
                    const Eigen::VectorXd& delta, const std::vector<int>& all, Eigen::VectorXd* r) {
  const int k = static_cast<int>(all.size());
  const Eigen::VectorXd dst = model + delta;
  Similarity pose;
  SimilarityOptions rigid;
  rigid.allow_scale = false;  // the take's one scale is in the targets already (identity.h)
  if (fit_similarity_subset(targets.col(t).data(), dst.data(), all.data(), k, valid, rigid, &pose) != SimilarityStatus::kOk)
    return -1.0;
  r->setZero(3 * k);
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < k; ++i) {
    if (!valid[i]) continue;
    const Eigen::Vector3d y = pose.rotation * targets.block<3, 1>(3 * i, t) + pose.translation;
    r->segment<3>(3 * i) = y - model.segment<3>(3 * i);
    sum += (y - dst.segment<3>(3 * i)).squaredNorm();
    ++count;
  }
  return std::sqrt(sum / (3.0 * count));
}

}  // namespace

Eigen::VectorXd taught_offset(const RigSpace& space, const Eigen::MatrixXd& targets, const std::vector<unsigned char>& valid,
                              std::vector<TeachKey> keys, const Eigen::VectorXd& prior, const TeachOptions& options,
                              TeachReport* report) {
  const int k = space.point_count, n = space.slider_count;
  TeachReport rep;
  std::sort(keys.begin(), keys.end(), [](const TeachKey& a, const TeachKey& b) { return a.frame < b.frame; });
  std::vector<int> all(k);
  for (int i = 0; i < k; ++i) all[i] = i;
  std::vector<Eigen::VectorXd> models;
  std::vector<int> frames;
  for (const TeachKey& key : keys) {
    int seen = 0;
    const unsigned char* v = valid.data() + static_cast<size_t>(key.frame) * k;
    for (int i = 0; i < k; ++i) seen += v[i];
    if (seen < 3) continue;
    Eigen::VectorXd model(3 * k);
    evaluate_rig(space, key.values, model.data());
    models.push_back(model);
    frames.push_back(key.frame);
  }
  rep.keys = static_cast<int>(frames.size());
  Eigen::VectorXd delta = prior;
  if (options.mode == TeachMode::kOff || frames.empty()) {
    if (report) *report = rep;
    return delta;
  }
  Eigen::VectorXd r;
  double before = 0.0;
  for (size_t c = 0; c < frames.size(); ++c)
    before += std::pow(std::max(0.0, key_residual(targets, valid.data() + static_cast<size_t>(frames[c]) * k, frames[c], models[c], prior, all, &r)), 2);
  rep.key_fit_before = std::sqrt(before / frames.size());

  Eigen::MatrixXd jac;
  Eigen::LDLT<Eigen::MatrixXd> normal;
  if (options.mode == TeachMode::kSliders) {
    jac.resize(3 * k, n);
    for (int j = 0; j < n; ++j) jac.col(j) = space.segment_slopes.col(space.segment_of(j, space.rest_values[j]));
    Eigen::MatrixXd jtj = jac.transpose() * jac;
    // A small ridge (1e-6 of the mean diagonal) keeps sliders that move no point (or move the same ones) defined.
    const double ridge = 1e-6 * std::max(1e-300, jtj.diagonal().mean());
    jtj.diagonal().array() += ridge;
    normal.compute(jtj);
  }
  const double noise_units = options.noise / (kPriorNoiseLevel * face_size(space.neutral));
  const double lambda = options.prior_weight + kTeachNoiseWeight * noise_units * noise_units;
  // The pose of each key depends on delta and delta on the poses: a few alternations settle both.
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::VectorXd sum = lambda * prior;
    Eigen::VectorXd weight = Eigen::VectorXd::Constant(k, lambda);
    for (size_t c = 0; c < frames.size(); ++c) {
      const unsigned char* v = valid.data() + static_cast<size_t>(frames[c]) * k;
      if (key_residual(targets, v, frames[c], models[c], delta, all, &r) < 0.0) continue;
      for (int i = 0; i < k; ++i)
        if (v[i]) {
          sum.segment<3>(3 * i) += r.segment<3>(3 * i);
          weight[i] += 1.0;
        }
    }
    Eigen::VectorXd points = prior;
    for (int i = 0; i < k; ++i)
      if (weight[i] > 0.0) points.segment<3>(3 * i) = sum.segment<3>(3 * i) / weight[i];
    if (options.mode == TeachMode::kPoints) {
      delta = points;
    } else {
      const Eigen::VectorXd m = normal.solve(jac.transpose() * (points - prior));
      delta = prior + jac * m;
    }
  }
  double after = 0.0;
  for (size_t c = 0; c < frames.size(); ++c)
    after += std::pow(std::max(0.0, key_residual(targets, valid.data() + static_cast<size_t>(frames[c]) * k, frames[c], models[c], delta, all, &r)), 2);
  rep.key_fit_after = std::sqrt(after / frames.size());
  rep.offset_change = std::sqrt((delta - prior).squaredNorm() / k);
  if (report) *report = rep;
  return delta;
}

}  // namespace glissoir
