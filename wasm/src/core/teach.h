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

enum class TeachMode { kOff = 0, kPoints = 1, kSliders = 2, kReach = 3, kSplit = 4 };

// lambda's noise term per squared noise unit (TeachOptions). Chosen on facecap's take as another actor with 0.5 mm
// of tracking noise (docs/corrections.md): at 1 the take's MAE rose at some keys (a noisy key pulled the face), at 3
// it falls with nearly every key; on clean takes the term is about 0 and one key teaches the face in full.
constexpr double kTeachNoiseWeight = 3.0;

// The reach method (kReach, below): frames either side of a key whose residuals it averages, and the share of the
// artist's edit by which the actor's own version of the edited expression may differ from the rig's (alpha).
constexpr int kTeachNeighbours = 0;
constexpr double kTeachExpressionShare = 0.3;

// The split method (kSplit, below): the take's rest is read on this share of its frames (those the solve holds
// nearest the rig's rest), and a correction may move that rest by this much (slider units) before it contradicts it.
constexpr double kSplitRestShare = 0.1;
constexpr double kSplitRestSlack = 0.15;
constexpr double kSplitReachScale = 1.5;

struct TeachOptions {
  TeachMode mode = TeachMode::kPoints;
  // lambda = prior_weight + kTeachNoiseWeight (noise / kPriorNoiseLevel x face radius)^2: the take's own estimate counts as this many
  // keys, more on a noisy take, where one key's tracking noise would otherwise become the actor's face.
  double prior_weight = 0.1;
  double noise = 0.0;  // the tracking noise per coordinate, rig units (the identity estimation's jitter)
  // kReach and kSplit only (below).
  int neighbours = kTeachNeighbours;
  double expression_share = kTeachExpressionShare;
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

// Teaching that stays with its expression (kReach; issue 28 item 3). A key says two things: what the actor's face is
// (true at every frame) and how her version of the edited expression differs from the rig's (true only where she
// makes that expression). Per key a at frame k, with the artist's edit E_a,i = ||f(S_key) - f(S_base,k)||_i per point:
//   1. Noise averaged: r_a = mean over the frames u in [k - h, k + h] of Pose_u(Target_u) - f(S_u), S_u = S_key +
//      S_base,u - S_base,k clamped (the key's correction carried to its neighbours, as the offset blend carries it),
//      n_a,i the frames where point i is tracked; its variance sigma_f^2 / n_a,i.
//   2. Split by a Gaussian model per point: r_a,i = d_i + e_a,i + noise, d the actor's face with the prior
//      N(delta_0,i, tau^2), e_a the key's expression part with the prior N(0, (alpha E_a,i)^2): a point the artist's
//      edit did not move carries no expression part. Posterior means (per coordinate):
//        d_i = (sum_a r_a,i / v_a,i + delta_0,i / tau^2) / (sum_a 1 / v_a,i + 1 / tau^2),  v_a,i = sigma_f^2 / n_a,i
//              + (alpha E_a,i)^2;
//        e_a,i = (r_a,i - d_i) (alpha E_a,i)^2 / v_a,i.
//      In noise units (nu = (kPriorNoiseLevel x face radius)^2, u the tracking noise in units): one frame's variance
//      sigma_f^2 = nu (u^2 + prior_weight / kTeachNoiseWeight), tau^2 = nu / kTeachNoiseWeight, so sigma_f^2 / tau^2
//      is taught_offset's lambda and a key of one frame (h = 0) with no edit teaches what taught_offset teaches.
//   3. Reach: e_a applies at frame t by g_a(t) in [0, 1], the thesis' reach (§3.4: an RBF activation past the
//      threshold, smoothed by the Gaussian mask) measured along the edit: the frames' posed targets (the base poses)
//      minus the key frame's, projected per point on the edit u_i = f(S_key)_i - f(S_base,k)_i,
//      d(t)^2 = sum_i ((y_t,i - y_k,i) . u_i)^2 / sum_i |u_i|^2, the radius radius_scale x its median over the take.
//      A blink key reaches the frames whose lids sit where the key's do; open eyes are far along the lids' drop,
//      and what else the face does (the mouth, a squint across the drop) does not count.
//   delta(t) = d + sum_a g_a(t) e_a / max(1, sum_b g_b(t)).
// kSplit (issue 28 item 3): the same model, with the edit split first into what belongs to the actor's face and what
// to the key's expression, in slider space, by what the solve already believes the actor's rest is. Taught as the
// face, the key's correction c_j = S_key,j - S_base,k,j would move every frame by c_j, the take's rest too. The
// take's rest n_j: the mean of the solve over the frames it holds nearest the rig's rest (kSplitRestShare of the
// take), plus their fit residual projected on slider j's slope (a rest its bound holds is read past the bound). The
// part of c_j that takes n_j further from the slider's rest r_j than it is (beyond kSplitRestSlack) contradicts
// the take's own neutral, so it is the key's expression; the rest of c_j (back towards r_j, or along it) is the face:
//   x_j = sign(c_j) min(|c_j|, max(0, |n_j + c_j - r_j| - max(|n_j - r_j|, slack))),
//   u_i = f(clamp(S_base,k + x))_i - f(S_base,k)_i   (the expression part of the edit)
// takes the place of the whole edit in E_a,i and in the reach: the points only the face's part moved are taught at
// every frame as kPoints teaches them (shrunk by the noise), the expression's only where the frames look like the
// key along the expression's part. A blink key at a shut frame: her open frames rest at 0, the key's +0.5 would
// hold them half shut, so it is the blink's; an actor whose face reads as +0.25 of a slider at rest: a key's -0.25
// there takes the rest back to 0, so it is the face's. kSplit also reads the expression part's prior along the edit
// off the key itself: the key's gain, the least-squares share of its edit by which the key frame's residual falls
// short of it (< 0) or passes it, g_a = sum_i (r_a,i - delta_0,i) . u_i / sum_i |u_i|^2, and with it
//   C_a,i = (alpha E_a,i)^2 I + (clamp(g_a^2, alpha^2, 1) - alpha^2) u_i u_i^T
// in the place of (alpha E_a,i)^2 in step 2 (V_a,i = sigma_f^2 / n_a,i I + C_a,i; d and e_a the same posterior means
// with 3 x 3 matrices): her version of the edited motion may fall short of the whole edit (tracked lids that do not
// close as far as the rig's) or pass it, never by more than the edit, and that shortfall is the key's expression,
// not her face. With (alpha E)^2 alone a blink key taught a few per cent of the lids' shortfall as her face, which
// every open frame reads as a blink (docs/corrections.md); one gain per key, not per point, so a face that differs
// from the rig's across the edited points in no common way (an identity) is still taught as the face.
struct TeachReachInputs {
  const Eigen::MatrixXd* base_curves = nullptr;  // N by P: the solve the keys teach from
  const Eigen::MatrixXd* base_poses = nullptr;   // 12 by P: its whole-face poses (R column-major, t); 0: unposed
  double threshold = 0.5, width_frames = 10.0, radius_scale = 0.5;  // the corrections' reach (corrections.h)
};

struct TaughtReach {
  Eigen::VectorXd face;    // 3K: d, at every frame
  Eigen::MatrixXd local;   // 3K by keys: e_a (keys in frame order, the usable ones)
  Eigen::MatrixXd reach;   // keys by P: g_a(t) / max(1, sum_b g_b(t))
  // The frame's offset, d + local reach(:, t), into out (3K).
  void offset_at(int t, Eigen::VectorXd* out) const;
  bool local_at(int t) const { return reach.rows() > 0 && reach.col(t).cwiseAbs().maxCoeff() > 0.0; }
};

TaughtReach taught_reach(const RigSpace& space, const Eigen::MatrixXd& targets, const std::vector<unsigned char>& valid,
                         std::vector<TeachKey> keys, const Eigen::VectorXd& prior, const TeachOptions& options,
                         const TeachReachInputs& in, TeachReport* report);

}  // namespace glissoir
