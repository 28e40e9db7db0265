// Correction keyframes (thesis §3.4): the artist sets slider values at a frame; frames whose tracked points are
// close to a key frame's, in an RBF space over all frames, take the RBF blend of the keys' values; the others keep
// the automatic solve; a Gaussian-smoothed mask (10 frames wide by default) blends the two so nothing jumps.
//
//   phi_k(t) = exp(-(d(t, k) / sigma_k)^2 / 2),  d = RMS distance between the frames' target points (rig space),
//   sigma_k = radius_scale * median_t d(t, k)   (derived from the data, like the neutral's RBF width);
//   rbf(t) = sum_k w_k psi_k(t), psi_k = phi_k / sum_l phi_l   (normalised RBF: one key gives its values
//            everywhere it reaches; the weights w solve psi(keys) w = values so every key is reproduced exactly;
//            keys on frames that look the same make psi(keys) singular: then the minimum-norm least-squares w, and
//            the keys are always taken in frame order, so the same keys give the same curves whatever the edits);
//   mask(t) = Gaussian(width) * [max_k phi_k(t) >= threshold], and 1 at the key frames themselves;
//   blend (the thesis'): out(t) = (1 - mask(t)) auto(t) + mask(t) rbf(t), the keys' values;
//   offset:              out(t) = clamp(auto(t) + mask(t) rbf(t)), rbf built from the keys' corrections
//                        c_k = values_k - auto(k), so each reached frame keeps its own detail (its blink, its jaw)
//                        and gains the correction; c_k is taken from the automatic curves at every blend, so a
//                        re-solve moves it. Both: key frames get exactly their values, mask-0 frames exactly auto.
//   Measured on facecap's take with keys at the worst frames (docs/corrections.md): offset is the default.
// Incremental: each key caches its activation row phi_k (P values); adding or moving a key computes one row
// (P x 3K operations) and the blend (keys^3 + N P + P * width), never a re-solve.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/status.h"

namespace glissoir {

enum class CorrectionMode {
  kBlend = 0,   // the thesis' §3.4: reached frames take the blend of the keys' values
  kOffset = 1,  // reached frames add the blend of the keys' corrections (values - auto) to their own solve
};

struct CorrectionOptions {
  CorrectionMode mode = CorrectionMode::kOffset;
  double threshold = 0.5;
  double width_frames = 10.0;  // full width at half maximum of the mask's Gaussian
  double radius_scale = 0.5;
};

struct CorrectionKey {
  int frame = 0;
  Eigen::VectorXd values;     // N
  Eigen::VectorXd activation; // P: phi_k(t)
  double sigma = 0.0;
};

// sigma = radius_scale * the median of the positive distances (a negative one: no distance, a frame without a
// shared point), floored at 1e-12: a key's RBF width from the data (sigma_k above; teach.h's reach uses it too).
double rbf_width(const std::vector<double>& distances, double radius_scale);

class Corrections {
 public:
  // points: 3K by P (targets, NaN where missing); valid: K*P flags. Both must outlive this object.
  void reset(const Eigen::MatrixXd* points, const std::vector<unsigned char>* valid, int slider_count);
  // A new radius recomputes every key's activation row (sigma_k depends on it).
  void set_options(const CorrectionOptions& options);
  const CorrectionOptions& options() const { return options_; }
  // Adds the key at `frame` or replaces its values (keeping its activation row). Errors name the frame or the slider.
  Status set_key(int frame, const double* values);
  // False when there is no key at `frame`.
  bool remove_key(int frame);
  void clear() { keys_.clear(); }
  int key_count() const { return static_cast<int>(keys_.size()); }
  // A checksum of the keys' frames and values, whatever the order they were set in (an integer below 2^53, exact
  // as a double): two sessions with the same count but one key's values edited differ.
  double checksum() const;
  const std::vector<CorrectionKey>& keys() const { return keys_; }
  // automatic: N by P; out: N by P (may not alias); mask: P (may be null). lower/upper: N slider ranges or null;
  // with them the offset mode clamps the frames it moves (the session clamps every frame after the blend anyway).
  void blend(const Eigen::MatrixXd& automatic, Eigen::MatrixXd* out, Eigen::VectorXd* mask,
             const Eigen::VectorXd* lower = nullptr, const Eigen::VectorXd* upper = nullptr) const;
  // The same into `out` (N by P, already that size: a caller's buffer, the frame-major curves the C ABI returns),
  // each frame written once; clamp_every_frame (with lower and upper) clamps every frame to the ranges too, as the
  // session does, in the same pass.
  void blend(const Eigen::MatrixXd& automatic, Eigen::Ref<Eigen::MatrixXd> out, Eigen::VectorXd* mask,
             const Eigen::VectorXd* lower, const Eigen::VectorXd* upper, bool clamp_every_frame = false) const;

 private:
  // phi_k over the take and sigma_k for the key's frame, at the current radius.
  void compute_activation(CorrectionKey* key) const;

  const Eigen::MatrixXd* points_ = nullptr;
  const std::vector<unsigned char>* valid_ = nullptr;
  int n_ = 0;
  CorrectionOptions options_;
  std::vector<CorrectionKey> keys_;
};

}  // namespace glissoir
