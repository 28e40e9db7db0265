// Keys that teach (beyond the thesis; issue 13, docs/corrections.md "Keys that teach"). A correction key says what
// the actor's face is at its frame: the model at the key's sliders, f(S_key) + delta (identity.h). The offset delta
// that makes the model meet the tracked points there is read off each key frame:
//   r_k = Pose_k(Target_k) - f(S_key),    Pose_k the rigid fit of the frame's target onto f(S_key) + delta,
// and combined over the keys, per point, with the take's own estimate delta_0 (the identity estimation's) as a prior
// of weight lambda (in keys; more on a noisy take, TeachOptions):
//   delta_i = (sum_k r_k,i + lambda delta_0,i) / (n_i + lambda),   n_i = keys where point i is tracked.
// kSliders keeps of the keys' change only its part along the sliders' directions, J m with
//   m = argmin ||delta_points - delta_0 - J m||^2 + ridge ||m||^2   (J: the slopes at rest, as identity.h),
// the part the take alone cannot tell from a constant expression (METHOD.md "The actor is not the rig"); what no
// slider explains stays the take-wide average, estimated on hundreds of frames, not one key's tracking noise.
// Where a key keeps the solve's own values (sliders the artist did not touch), r_k is the current delta plus that
// frame's residual, so the untouched part of the face is not pulled anywhere. The session re-solves the take with
// the taught delta; keys are taken in frame order so the same keys always teach the same delta (exact undo).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rig_space.h"

namespace glissoir {

enum class TeachMode { kOff = 0, kPoints = 1, kSliders = 2 };

// lambda's noise term per squared noise unit (TeachOptions). Chosen on facecap's take as another actor with 0.5 mm
// of tracking noise (docs/corrections.md): at 1 the take's MAE rose at some keys (a noisy key pulled the face), at 3
// it falls with nearly every key; on clean takes the term is about 0 and one key teaches the face in full.
constexpr double kTeachNoiseWeight = 3.0;

struct TeachOptions {
  TeachMode mode = TeachMode::kPoints;
  // lambda = prior_weight + kTeachNoiseWeight (noise / kPriorNoiseLevel x face radius)^2: the take's own estimate counts as this many
  // keys, more on a noisy take, where one key's tracking noise would otherwise become the actor's face.
  double prior_weight = 0.1;
  double noise = 0.0;  // the tracking noise per coordinate, rig units (the identity estimation's jitter)
};

struct TeachReport {
  int keys = 0;               // keys that taught (a frame with >= 3 tracked points)
  double offset_change = 0.0; // RMS over the points of delta - delta_0, rig units
  double key_fit_before = 0.0;  // RMS residual per coordinate at the key frames: model f(S_key) + delta_0 ...
  double key_fit_after = 0.0;   // ... and with the taught delta
};

const char* teach_mode_name(TeachMode mode);

struct TeachKey {
  int frame = 0;
  const double* values = nullptr;  // N sliders
};

// targets: 3K by P (rig space, NaN where missing); valid: K * P flags; prior: delta_0 (3K). Keys in any order
// (sorted by frame inside). Returns the taught delta; with no usable key, delta_0.
Eigen::VectorXd taught_offset(const RigSpace& space, const Eigen::MatrixXd& targets, const std::vector<unsigned char>& valid,
                              std::vector<TeachKey> keys, const Eigen::VectorXd& prior, const TeachOptions& options,
                              TeachReport* report);

}  // namespace glissoir
