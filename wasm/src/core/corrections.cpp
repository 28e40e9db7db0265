#include "core/corrections.h"

#include <cstdint>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <string>

namespace glissoir {

namespace {
// A pivot of the keys' system smaller than this times the largest counts as zero: two activation rows that equal to
// rounding are one key's (the rows sum to 1, so rounding leaves about 1e-16, far under 1e-10); rows that differ by
// more are solved exactly, as before.
constexpr double kKeySystemRankThreshold = 1e-10;
}  // namespace

void Corrections::reset(const Eigen::MatrixXd* points, const std::vector<unsigned char>* valid, int slider_count) {
  points_ = points;
  valid_ = valid;
  n_ = slider_count;
  keys_.clear();
}

double Corrections::checksum() const {
  // FNV-1a over each key's frame and value bytes; the keys' hashes summed, so the order they were set in is moot.
  uint64_t total = 0;
  for (const CorrectionKey& key : keys_) {
    uint64_t h = 14695981039346656037ull;
    auto mix = [&h](const void* data, size_t bytes) {
      const unsigned char* p = static_cast<const unsigned char*>(data);
      for (size_t b = 0; b < bytes; ++b) h = (h ^ p[b]) * 1099511628211ull;
    };
    mix(&key.frame, sizeof key.frame);
    mix(key.values.data(), sizeof(double) * static_cast<size_t>(key.values.size()));
    total += h;
  }
  return static_cast<double>(total & ((1ull << 53) - 1));
}

Status Corrections::set_key(int frame, const double* values) {
  if (!points_) return Status::Error(StatusCode::kNotReady, "corrections: no performance loaded");
  const int p = static_cast<int>(points_->cols());
  if (frame < 0 || frame >= p)
    return Status::Error(StatusCode::kInvalidArgument, "corrections: frame " + std::to_string(frame) +
                                                           " is outside the take (0.." + std::to_string(p - 1) + ")");
  for (int j = 0; j < n_; ++j)
    if (!std::isfinite(values[j]))
      return Status::Error(StatusCode::kInvalidArgument, "corrections: frame " + std::to_string(frame) + ", slider " +
                                                             std::to_string(j) + " value is not finite");
  for (auto& existing : keys_)
    if (existing.frame == frame) {
      // Same frame, new values: its activation row depends on the frame and the radius only.
      existing.values = Eigen::Map<const Eigen::VectorXd>(values, n_);
      return Status::Ok();
    }
  CorrectionKey key;
  key.frame = frame;
  key.values = Eigen::Map<const Eigen::VectorXd>(values, n_);
  compute_activation(&key);
  // Kept in frame order: the blend below solves the keys' system in the order of keys_, so the order the keys were set
  // in must not reach it (the same keys give the same curves, bit for bit, whatever the history of edits).
  const auto at = std::lower_bound(keys_.begin(), keys_.end(), frame, [](const CorrectionKey& k, int f) { return k.frame < f; });
  keys_.insert(at, std::move(key));
  return Status::Ok();
}

void Corrections::set_options(const CorrectionOptions& options) {
  const bool radius_changed = options.radius_scale != options_.radius_scale;
  options_ = options;
  // sigma_k = radius_scale * median_t d(t, k): every key's row follows a new radius.
  if (radius_changed)
    for (auto& key : keys_) compute_activation(&key);
}

double rbf_width(const std::vector<double>& distances, double radius_scale) {
  std::vector<double> finite;
  for (double v : distances)
    if (v > 0.0) finite.push_back(v);
  double median = 0.0;
  if (!finite.empty()) {
    std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
    median = finite[finite.size() / 2];
  }
  return std::max(1e-12, radius_scale * median);
}

void Corrections::compute_activation(CorrectionKey* key) const {
  const int p = static_cast<int>(points_->cols());
  const int k = static_cast<int>(points_->rows() / 3);
  const int frame = key->frame;
  key->activation.resize(p);
  // Distances to every frame over the points valid in both (RMS).
  std::vector<double> d(p, -1.0);
  const unsigned char* vk = valid_->data() + static_cast<size_t>(frame) * k;
  for (int t = 0; t < p; ++t) {
    const unsigned char* vt = valid_->data() + static_cast<size_t>(t) * k;
    double sum = 0.0;
    int used = 0;
    for (int i = 0; i < k; ++i) {
      if (!vk[i] || !vt[i]) continue;
      sum += (points_->block<3, 1>(3 * i, t) - points_->block<3, 1>(3 * i, frame)).squaredNorm();
      ++used;
    }
    if (used > 0) d[t] = std::sqrt(sum / used);
  }
  key->sigma = rbf_width(d, options_.radius_scale);
  for (int t = 0; t < p; ++t) {
    const double x = d[t] / key->sigma;
    key->activation[t] = d[t] >= 0.0 ? std::exp(-0.5 * x * x) : 0.0;
  }
  key->activation[frame] = 1.0;
}

bool Corrections::remove_key(int frame) {
  const auto it = std::find_if(keys_.begin(), keys_.end(), [&](const CorrectionKey& k) { return k.frame == frame; });
  if (it == keys_.end()) return false;
  keys_.erase(it);
  return true;
}

void Corrections::blend(const Eigen::MatrixXd& automatic, Eigen::MatrixXd* out, Eigen::VectorXd* mask_out,
                        const Eigen::VectorXd* lower, const Eigen::VectorXd* upper) const {
  out->resize(automatic.rows(), automatic.cols());
  blend(automatic, Eigen::Ref<Eigen::MatrixXd>(*out), mask_out, lower, upper);
}

void Corrections::blend(const Eigen::MatrixXd& automatic, Eigen::Ref<Eigen::MatrixXd> out, Eigen::VectorXd* mask_out,
                        const Eigen::VectorXd* lower, const Eigen::VectorXd* upper, bool clamp_every_frame) const {
  const int p = static_cast<int>(automatic.cols());
  const int m = key_count();
  const bool clamp = lower && upper;
  // Every frame is written once, here, straight into `out` (the caller's buffer: the worker's reply): the blend of
  // a 5,220-frame take was a copy of the automatic curves, an N x P product and a pass over both, then the session's
  // clamp and a copy out, each a pass over 271,440 values (20 ms of the worker's reply in WASM, issue 31 item 11).
  const auto finish = [&](int t) {
    if (clamp_every_frame && clamp) out.col(t) = out.col(t).cwiseMax(*lower).cwiseMin(*upper);
  };
  Eigen::VectorXd mask = Eigen::VectorXd::Zero(p);
  if (m == 0) {
    for (int t = 0; t < p; ++t) {
      out.col(t) = automatic.col(t);
      finish(t);
    }
    if (mask_out) *mask_out = mask;
    return;
  }
  // Normalised activations at the keys, psi(keys), and the weights reproducing each key exactly.
  Eigen::MatrixXd psi_keys(m, m);
  for (int a = 0; a < m; ++a) {
    double total = 0.0;
    for (int b = 0; b < m; ++b) total += keys_[b].activation[keys_[a].frame];
    for (int b = 0; b < m; ++b) psi_keys(a, b) = keys_[b].activation[keys_[a].frame] / total;
  }
  Eigen::MatrixXd values(m, n_);
  const bool offset = options_.mode == CorrectionMode::kOffset;
  // Offset: the key carries its correction against the current automatic solve at its frame.
  for (int a = 0; a < m; ++a) {
    values.row(a) = keys_[a].values.transpose();
    if (offset) values.row(a) -= automatic.col(keys_[a].frame).transpose();
  }
  // Two keys on frames whose points are the same (a take that repeats itself, a held face) have the same activation
  // row: psi(keys) is singular and no weights reproduce both. The minimum-norm least-squares weights are the one
  // answer that does not depend on which key the factorisation pivots on first: such keys share the mean of their
  // corrections at the frames they both reach (each key frame still gets its own values below). A full-rank
  // system gets its exact solution, as before.
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> system(psi_keys.rows(), psi_keys.cols());
  system.setThreshold(kKeySystemRankThreshold);
  system.compute(psi_keys);
  const Eigen::MatrixXd weights_t = system.solve(values).transpose();  // N by m
  // Raw mask: frames some key activates past the threshold.
  Eigen::VectorXd raw = Eigen::VectorXd::Zero(p);
  for (int t = 0; t < p; ++t) {
    double best = 0.0;
    for (int a = 0; a < m; ++a) best = std::max(best, keys_[a].activation[t]);
    raw[t] = best >= options_.threshold ? 1.0 : 0.0;
  }
  // Gaussian smoothing of the mask, FWHM = width_frames, truncated at 3 sigma.
  const double sigma = std::max(1e-6, options_.width_frames / 2.354820045);
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> kernel(2 * radius + 1);
  double ksum = 0.0;
  for (int o = -radius; o <= radius; ++o) ksum += kernel[o + radius] = std::exp(-0.5 * (o / sigma) * (o / sigma));
  for (int t = 0; t < p; ++t) {
    double acc = 0.0;
    for (int o = -radius; o <= radius; ++o) {
      const int u = std::min(std::max(t + o, 0), p - 1);  // clamp at the ends of the take
      acc += kernel[o + radius] * raw[u];
    }
    mask[t] = acc / ksum;
  }
  for (const auto& key : keys_) mask[key.frame] = 1.0;
  // Each frame the mask reaches: psi_k(t), then rbf(t) = sum_k w_k psi_k(t); the others exactly the automatic solve.
  Eigen::VectorXd psi(m), rbf(n_);
  for (int t = 0; t < p; ++t) {
    double total = 0.0;
    if (mask[t] > 0.0)
      for (int a = 0; a < m; ++a) total += keys_[a].activation[t];
    if (total <= 0.0) {
      mask[t] = 0.0;  // unreached: exactly the automatic solve
      out.col(t) = automatic.col(t);
      finish(t);
      continue;
    }
    for (int a = 0; a < m; ++a) psi[a] = keys_[a].activation[t] / total;
    rbf.noalias() = weights_t * psi;
    if (offset) {
      out.col(t) = automatic.col(t) + mask[t] * rbf;
      if (clamp) out.col(t) = out.col(t).cwiseMax(*lower).cwiseMin(*upper);
    } else {
      out.col(t) = (1.0 - mask[t]) * automatic.col(t) + mask[t] * rbf;
    }
    finish(t);
  }
  // The key frames get exactly their values (the solve above reproduces them up to rounding).
  for (const auto& key : keys_) {
    out.col(key.frame) = key.values;
    finish(key.frame);
  }
  if (mask_out) *mask_out = mask;
}

}  // namespace glissoir
