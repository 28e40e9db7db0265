#include "core/identity.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/box_qp.h"
#include "core/realign.h"
#include "core/targets.h"

namespace glissoir {

const char* identity_mode_name(IdentityMode mode) {
  switch (mode) {
    case IdentityMode::kNone: return "none";
    case IdentityMode::kResidual: return "residual";
    case IdentityMode::kEnvelope: return "envelope";
    case IdentityMode::kSmooth: return "smooth";
    case IdentityMode::kAuto: return "auto";
    case IdentityMode::kNeutralFrames: return "neutral-frames";
    case IdentityMode::kRest: return "rest";
  }
  return "?";
}

Eigen::MatrixXd face_smoother(const Eigen::VectorXd& neutral, double sigma) {
  const int k = static_cast<int>(neutral.size() / 3);
  Eigen::MatrixXd g(k, k);
  const double inv = 1.0 / (2.0 * sigma * sigma);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) g(i, j) = std::exp(-(neutral.segment<3>(3 * i) - neutral.segment<3>(3 * j)).squaredNorm() * inv);
    g.row(i) /= g.row(i).sum();
  }
  return g;
}

namespace {

// (I - G) applied to a 3K field, axis by axis.
Eigen::VectorXd high_pass(const Eigen::MatrixXd& smoother, const Eigen::VectorXd& field) {
  const int k = static_cast<int>(smoother.rows());
  const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> f(field.data(), 3, k);
  Eigen::VectorXd out(3 * k);
  Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic>>(out.data(), 3, k) = f - f * smoother.transpose();
  return out;
}

}  // namespace

Eigen::VectorXd smoothest_shift(const Eigen::VectorXd& delta, const Eigen::MatrixXd& jac, const Eigen::MatrixXd& smoother,
                                const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int n = static_cast<int>(jac.cols());
  Eigen::MatrixXd hj(jac.rows(), n);
  for (int j = 0; j < n; ++j) hj.col(j) = high_pass(smoother, jac.col(j));
  const Eigen::VectorXd hd = high_pass(smoother, delta);
  Eigen::MatrixXd h = hj.transpose() * hj;
  // A small ridge on the shift's own size: among equally smooth shifts, the smallest (sliders whose delta is
  // itself smooth are left where the solve put them unless the roughness says otherwise).
  const double scale = std::max(1e-300, (jac.transpose() * jac).diagonal().mean());
  h.diagonal().array() += 1e-3 * scale;
  const Eigen::VectorXd c = -hj.transpose() * hd;
  Eigen::VectorXd m = Eigen::VectorXd::Zero(n).cwiseMax(lo).cwiseMin(hi);
  BoxQpWorkspace ws;
  ws.resize(n);
  solve_box_qp(h, c, lo, hi, &m, &ws, 200);
  return m;
}

double smoothness_for_noise(double noise, double face) {
  if (!(noise > 0.0) || !(face > 0.0)) return 0.0;
  const double level = noise / (kPriorNoiseLevel * face);
  return std::min(kMaxAutoSmoothness, kSmoothPerNoiseLevel * std::max(0.0, level - kSmoothNoiseFloor));
}

void accumulate_residual(const RigSpace& space, const Eigen::MatrixXd& targets, const std::vector<unsigned char>& valid_all,
                         int t, const double* sliders, const Eigen::Matrix3d& rot, const Eigen::Vector3d& tr,
                         const Eigen::VectorXd& delta, Eigen::VectorXd* sum, std::vector<int>* seen,
                         Eigen::Vector2d* scale_fit) {
  const int k = space.point_count;
  const unsigned char* valid = valid_all.data() + static_cast<size_t>(t) * k;
  Eigen::VectorXd fit(3 * k);
  evaluate_rig(space, sliders, fit.data());
  fit += delta;
  Eigen::Vector3d ybar = Eigen::Vector3d::Zero(), fbar = Eigen::Vector3d::Zero();
  int count = 0;
  for (int i = 0; i < k; ++i) {
    if (!valid[i]) continue;
    const Eigen::Vector3d y = rot * targets.block<3, 1>(3 * i, t) + tr;
    sum->segment<3>(3 * i) += y - fit.segment<3>(3 * i);
    ++(*seen)[i];
    ybar += y;
    fbar += fit.segment<3>(3 * i);
    ++count;
  }
  if (!scale_fit || count == 0) return;
  // The take's one scale: min over c of sum ||c (y - ybar) - (f - fbar)||^2, accumulated over the frames.
  ybar /= count;
  fbar /= count;
  for (int i = 0; i < k; ++i) {
    if (!valid[i]) continue;
    const Eigen::Vector3d y = rot * targets.block<3, 1>(3 * i, t) + tr - ybar;
    scale_fit->x() += y.dot(fit.segment<3>(3 * i) - fbar);
    scale_fit->y() += y.squaredNorm();
  }
}

Status check_identity_options(const IdentityOptions& options, int frames) {
  if (options.rounds < 0 || options.max_sample_frames < 1 || !(options.envelope_quantile >= 0.0 && options.envelope_quantile < 0.5) ||
      !(options.smooth_width > 0.0) || !(options.residual_share > 0.0 && options.residual_share <= 1.0) || options.rest_windows < 1)
    return Status::Error(StatusCode::kInvalidArgument,
                         "identity: rounds must be >= 0, sample frames >= 1, quantile in [0, 0.5), smooth width > 0, "
                         "residual share in (0, 1], rest windows >= 1");
  const bool marked = options.neutral_first >= 0 || options.neutral_last >= 0;
  if (marked && !(options.neutral_first >= 0 && options.neutral_first <= options.neutral_last && options.neutral_last < frames))
    return Status::Error(StatusCode::kInvalidArgument,
                         "identity: neutral frames " + std::to_string(options.neutral_first) + "-" +
                             std::to_string(options.neutral_last) + " are not a range inside the take (frames 0-" +
                             std::to_string(frames - 1) + ")");
  return Status::Ok();
}

namespace {

// The rounds' view of the take: the inputs, the targets (rebuilt by the scale refit) and the probe solver's calls.
struct Take {
  const IdentityInputs& in;
  const Eigen::MatrixXd& targets;  // 3K by P, rebuilt in place by the scale refit
  int p;                           // frames

  // The camera's viewing direction of frame t in the targets' space (3, unit), or null without a camera (as
  // Session::depth_axis).
  const double* depth_axis(int t) const {
    const Eigen::MatrixXd& axes = *in.depth_axes;
    if (!in.camera || t < 0 || t >= axes.cols() || axes.col(t).isZero()) return nullptr;
    return axes.col(t).data();
  }
  // The per-coordinate count a frame's depth-weighted energy is spread over: (2 + w) per valid point with a camera.
  double weighted_coordinates(int valid_points) const {
    const double w = in.camera ? std::min(1.0, std::max(0.0, in.fast.depth_weight)) : 1.0;
    return (2.0 + w) * valid_points;
  }
};

// Fast solves of the frames (in order, warm-started from each other, no smoothing) with `solver` and the offset
// delta; fills sliders (N by frames), the mean rig-space residual per point (3K) over the `share` of the frames
// whose solve moved the points least from the model's neutral (all of them at share >= 1), and, if asked, the
// scale sums (every frame). Returns the realigned energy.
double solve_sample(const Take& take, FastSolver* solver, const std::vector<int>& frames, const Eigen::VectorXd& delta,
                    double share, std::vector<unsigned char>* chosen, Eigen::MatrixXd* sliders,
                    Eigen::VectorXd* mean_residual, Eigen::Vector2d* scale_fit, Eigen::MatrixXd* squared = nullptr) {
  const RigSpace& space = *take.in.space;
  const std::vector<unsigned char>& valid = *take.in.valid;
  const int k = space.point_count, n = space.slider_count, m = static_cast<int>(frames.size());
  if (scale_fit) scale_fit->setZero();
  solver->set_model_offset(delta);
  sliders->resize(n, m);
  mean_residual->setZero(3 * k);
  Eigen::MatrixXd residuals = Eigen::MatrixXd::Zero(3 * k, m);  // each frame's residual (0 where missing)
  std::vector<std::vector<int>> seen(static_cast<size_t>(m), std::vector<int>(k, 0));
  std::vector<double> expression(static_cast<size_t>(m), 0.0);  // ||f(S_t) - f(rest)||^2 over the valid points
  Eigen::VectorXd s = space.rest_values, fit(3 * k), frame_sum(3 * k);
  double energy = 0.0;
  for (int c = 0; c < m; ++c) {
    const int t = frames[c];
    // The depth-weighted energy (= the realigned one without a camera): what the noise is measured from.
    energy += solver->solve_frame(take.targets.col(t).data(), valid.data() + static_cast<size_t>(t) * k, nullptr, s.data(),
                                  1.0, take.depth_axis(t))
                  .energy_weighted;
    sliders->col(c) = s;
    frame_sum.setZero();
    accumulate_residual(space, take.targets, valid, t, s.data(), solver->pose_rotation(), solver->pose_translation(), delta,
                        &frame_sum, &seen[static_cast<size_t>(c)], scale_fit);
    residuals.col(c) = frame_sum;
    if (squared) {
      if (c == 0) squared->setZero(k, m);
      for (int i = 0; i < k; ++i) (*squared)(i, c) = frame_sum.segment<3>(3 * i).squaredNorm();
    }
    if (share >= 1.0) continue;  // every frame counts: no ranking, no rig evaluation (the default)
    evaluate_rig(space, s.data(), fit.data());
    const unsigned char* v = valid.data() + static_cast<size_t>(t) * k;
    for (int i = 0; i < k; ++i)
      if (v[i]) expression[static_cast<size_t>(c)] += (fit.segment<3>(3 * i) - space.neutral.segment<3>(3 * i)).squaredNorm();
  }
  // The frames whose residual counts: the least expressive share (ties kept), at least one, chosen once (the first
  // call, on the offset the rounds start from) and kept: ranked again on an offset that has taken in part of an
  // expression, the frames holding that expression would look the least expressive and confirm it.
  if (chosen->size() != static_cast<size_t>(m)) {
    chosen->assign(static_cast<size_t>(m), 1);
    if (share < 1.0 && m > 1) {
      std::vector<double> sorted = expression;
      const int keep = std::max(1, static_cast<int>(std::ceil(share * m)));
      std::nth_element(sorted.begin(), sorted.begin() + (keep - 1), sorted.end());
      const double limit = sorted[static_cast<size_t>(keep - 1)];
      for (int c = 0; c < m; ++c) (*chosen)[static_cast<size_t>(c)] = expression[static_cast<size_t>(c)] <= limit;
    }
  }
  std::vector<int> count(k, 0);
  for (int c = 0; c < m; ++c) {
    if (!(*chosen)[static_cast<size_t>(c)]) continue;
    mean_residual->noalias() += residuals.col(c);
    for (int i = 0; i < k; ++i) count[i] += seen[static_cast<size_t>(c)][i];
  }
  for (int i = 0; i < k; ++i)
    if (count[i] > 0) mean_residual->segment<3>(3 * i) /= count[i];
  return energy;
}

// The tracking noise per coordinate (rig units), from how the residual changes between consecutive frames, solved
// with `solver` and the offset delta (whatever changes slowly — the identity the model misses — cancels out).
double tracking_jitter(const Take& take, FastSolver* solver, const Eigen::VectorXd& delta) {
  // White tracking noise changes from one frame to the next; what the model misses of the actor's face (its
  // identity, a marker placed off its vertex) changes slowly with the expression. So the frame-to-frame change of
  // the residual measures the noise alone: for noise sigma per coordinate, E ||r_t+1 - r_t||^2 / 2 per coordinate
  // is sigma^2 times the share the model cannot absorb, as the residual's own RMS is. Windows of consecutive frames
  // spread over the take, each solved warm-started from the frame before.
  constexpr int kWindows = 8, kWindowFrames = 9;
  const RigSpace& space = *take.in.space;
  const std::vector<unsigned char>& valid_all = *take.in.valid;
  const std::vector<int>& valid_count = *take.in.valid_count;
  const Eigen::MatrixXd& targets = take.targets;
  const int k = space.point_count, p = take.p;
  solver->set_model_offset(delta);
  Eigen::VectorXd s, fit(3 * k), previous(3 * k), current(3 * k);
  std::vector<unsigned char> previous_valid(k), current_valid(k);
  double sum = 0.0, coordinates = 0.0;
  const int windows = std::max(1, std::min(kWindows, p / kWindowFrames));
  for (int w = 0; w < windows; ++w) {
    const int first = static_cast<int>((static_cast<long long>(w) * p) / windows);
    bool have_previous = false;
    s = space.rest_values;
    for (int t = first; t < std::min(p, first + kWindowFrames); ++t) {
      if (valid_count[t] < 3) {
        have_previous = false;
        continue;
      }
      const unsigned char* valid = valid_all.data() + static_cast<size_t>(t) * k;
      solver->solve_frame(targets.col(t).data(), valid, nullptr, s.data(), 1.0, take.depth_axis(t));
      evaluate_rig(space, s.data(), fit.data());
      fit += delta;
      const Eigen::Matrix3d rot = solver->pose_rotation();
      const Eigen::Vector3d tr = solver->pose_translation();
      for (int i = 0; i < k; ++i) {
        current_valid[i] = valid[i];
        if (valid[i]) current.segment<3>(3 * i) = rot * targets.block<3, 1>(3 * i, t) + tr - fit.segment<3>(3 * i);
      }
      // With a camera, the change is measured as the solve weighs it (the depth by depth_weight).
      const double* axis = take.depth_axis(t);
      const Eigen::Vector3d depth = axis ? Eigen::Vector3d(rot * Eigen::Map<const Eigen::Vector3d>(axis)) : Eigen::Vector3d::Zero();
      const double drop = axis ? 1.0 - std::min(1.0, std::max(0.0, take.in.fast.depth_weight)) : 0.0;
      if (have_previous)
        for (int i = 0; i < k; ++i) {
          if (!current_valid[i] || !previous_valid[i]) continue;
          const Eigen::Vector3d change = current.segment<3>(3 * i) - previous.segment<3>(3 * i);
          sum += change.squaredNorm() - drop * std::pow(depth.dot(change), 2);
          coordinates += 3.0 - drop;
        }
      previous.swap(current);
      previous_valid.swap(current_valid);
      have_previous = true;
    }
  }
  return coordinates > 0.0 ? std::sqrt(sum / (2.0 * coordinates)) : 0.0;
}

// Frame t's whole-face rigid pose onto `shape` (rotation and translation, no scale, its valid points): false when the
// fit fails. Shared by the rest shape's Procrustes passes and the runs' spread.
bool rigid_pose_onto(const Take& take, int t, const double* shape, const std::vector<int>& all, const unsigned char* valid,
                     Similarity* pose) {
  SimilarityOptions rigid;
  rigid.allow_scale = false;
  return fit_similarity_subset(take.targets.col(t).data(), shape, all.data(), static_cast<int>(all.size()), valid, rigid,
                               pose) == SimilarityStatus::kOk;
}

// A rest shape in the targets' space, each point the mean over the frames chosen as its zone's rest (chosen[c * Z + z]:
// frames[c] for zone z), each frame brought onto the model by its whole-face rigid pose (generalised Procrustes: the
// frames onto their mean, three passes, from the rig's neutral): the zones' rests keep their places on one face.
Eigen::VectorXd rest_frames_shape(const Take& take, const std::vector<int>& sample, const std::vector<unsigned char>& chosen) {
  const RigSpace& space = *take.in.space;
  const Zones& zones = *take.in.zones;
  const std::vector<unsigned char>& valid_all = *take.in.valid;
  const int k = space.point_count, z_count = zones.count(), m = static_cast<int>(sample.size());
  std::vector<int> all(k);
  for (int i = 0; i < k; ++i) all[i] = i;
  Eigen::VectorXd model = space.neutral;
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(3 * k);
    std::vector<int> seen(k, 0);
    for (int c = 0; c < m; ++c) {
      const unsigned char* rest = chosen.data() + static_cast<size_t>(c) * z_count;
      if (std::none_of(rest, rest + z_count, [](unsigned char f) { return f != 0; })) continue;
      const int t = sample[static_cast<size_t>(c)];
      const unsigned char* valid = valid_all.data() + static_cast<size_t>(t) * k;
      Similarity pose;
      if (!rigid_pose_onto(take, t, model.data(), all, valid, &pose)) continue;
      for (int i = 0; i < k; ++i) {
        if (!valid[i] || !rest[zones.point_zone[static_cast<size_t>(i)]]) continue;
        sum.segment<3>(3 * i) += pose.rotation * take.targets.block<3, 1>(3 * i, t) + pose.translation;
        ++seen[i];
      }
    }
    Eigen::VectorXd next = model;
    for (int i = 0; i < k; ++i)
      if (seen[i] > 0) next.segment<3>(3 * i) = sum.segment<3>(3 * i) / seen[i];
    model = next;
  }
  return model;
}

// The user's neutral frames [first, last]: their mean shape in the targets' space, each frame brought onto the rig's
// neutral by its rigid pose (rest_frames_shape with every zone at rest in every one of them).
Eigen::VectorXd neutral_frames_shape(const Take& take, int first, int last) {
  std::vector<int> frames;
  for (int t = first; t <= last; ++t) frames.push_back(t);
  const std::vector<unsigned char> every(frames.size() * static_cast<size_t>(take.in.zones->count()), 1);
  return rest_frames_shape(take, frames, every);
}

// Each zone is judged on its own points and those within `radius` of its centre on the rig's neutral: a zone's
// expression moves its neighbours too (a smile the cheeks), and a small zone alone may be undone by an antagonist
// (a pucker undoes a smile on the lips, not on the cheeks).
std::vector<std::vector<int>> zone_neighbourhoods(const RigSpace& space, const Zones& zones, double radius) {
  const int k = space.point_count, z_count = zones.count();
  std::vector<std::vector<int>> around(static_cast<size_t>(z_count));
  for (int z = 0; z < z_count; ++z) {
    const std::vector<int>& members = zones.members[static_cast<size_t>(z)];
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int i : members) centre += space.neutral.segment<3>(3 * i);
    centre /= static_cast<double>(std::max<size_t>(1, members.size()));
    for (int i = 0; i < k; ++i)
      if (zones.point_zone[static_cast<size_t>(i)] == z || (space.neutral.segment<3>(3 * i) - centre).norm() <= radius)
        around[static_cast<size_t>(z)].push_back(i);
  }
  return around;
}

// What a neutral leaves on a zone's points (`members`), from the sample's squared residuals (K by m, solve_sample):
// the frames it explains worst, the kRestRefuteQuantile of the per-frame mean, so that a minority of frames refutes it.
double zone_refuting_cost(const Eigen::MatrixXd& squared, const std::vector<int>& members, std::vector<double>* frame_cost) {
  const Eigen::Index m = squared.cols();
  frame_cost->assign(static_cast<size_t>(m), 0.0);
  for (Eigen::Index c = 0; c < m; ++c) {
    double sum = 0.0;
    for (int i : members) sum += squared(i, c);
    (*frame_cost)[static_cast<size_t>(c)] = sum / static_cast<double>(std::max<size_t>(1, members.size()));
  }
  const size_t at = std::min(frame_cost->size() - 1, static_cast<size_t>(kRestRefuteQuantile * (frame_cost->size() - 1) + 0.5));
  std::nth_element(frame_cost->begin(), frame_cost->begin() + static_cast<long>(at), frame_cost->end());
  return (*frame_cost)[at];
}

// The RMS spread of a shape's `members` along the rig's up axis (glTF: +Y): how far apart an eye zone's lids are.
double vertical_spread(const Eigen::VectorXd& shape, const std::vector<int>& members) {
  if (members.empty()) return 0.0;
  double mean = 0.0;
  for (int i : members) mean += shape[3 * i + 1];
  mean /= static_cast<double>(members.size());
  double sum = 0.0;
  for (int i : members) sum += (shape[3 * i + 1] - mean) * (shape[3 * i + 1] - mean);
  return std::sqrt(sum / static_cast<double>(members.size()));
}

// kRest: each zone's rest frames, found by what a rest is for: the other frames are the rest plus the rig's
// expressions, each slider within its range. The sample (in time order) is cut into `windows` runs of consecutive
// frames; each run's mean shape (rest_frames_shape) is tried as the actor's neutral, the sample solved on it, and each
// zone takes the run whose neutral leaves the least residual on the zone's points. An expression taken as the rest
// is refuted by the frames without it: undoing a smile needs a negative smile, which the bounds forbid, so the
// residual stays (the frames' own slider values on a candidate cannot tell, since an offset along a slider shifts
// every frame's reading of it). Per zone, because an actor rests his eyes while he smiles, his mouth while he looks
// up, and may never rest his whole face at once. The eyes' zones (eyeL, eyeR) break near-ties (kRestLidTie) among the
// open runs (kRestOpenShare) by what the rig reads of their lids in `read`, the sample's sliders solved on the rig's
// own neutral; the other zones take only runs with neither eye shut (kRestEyesShutShare). Returns chosen[c * Z + z]:
// sample frame c is a rest frame of zone z; costs (if asked): Z by windows, each run's cost on the zone; runs (if
// asked): each zone's run.
std::vector<unsigned char> rest_frames(const Take& take, FastSolver* probe, const std::vector<int>& sample, int windows,
                                       double radius, const Eigen::MatrixXd& read, Eigen::MatrixXd* costs,
                                       std::vector<int>* runs = nullptr) {
  const RigSpace& space = *take.in.space;
  const Zones& zones = *take.in.zones;
  const int k = space.point_count, z_count = zones.count(), m = static_cast<int>(sample.size());
  const int w_count = std::max(1, std::min(windows, m));
  std::vector<int> window_of(static_cast<size_t>(m));
  for (int c = 0; c < m; ++c) window_of[static_cast<size_t>(c)] = static_cast<int>((static_cast<long long>(c) * w_count) / m);
  const std::vector<std::vector<int>> around = zone_neighbourhoods(space, zones, radius);
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(z_count, w_count, std::numeric_limits<double>::infinity());
  // A shut eye taken as the rest is not refuted by the open frames: from a shut lid the antagonist that widens the eye
  // opens it within its range, so the residual cannot tell a blink's rest from an open one's (Pexels: one eye's rest in
  // a run with her eyes shut, its blink then 0.13). What the rig reads of the lids on its own neutral can: each run's
  // mean squared move of the eye zone's points from the neutral (f(S_c) - N), a shut run's the blink's travel.
  Eigen::MatrixXd lids = Eigen::MatrixXd::Zero(z_count, w_count);
  std::vector<unsigned char> eyes_zone(static_cast<size_t>(z_count), 0);
  for (int z = 0; z < z_count; ++z) eyes_zone[static_cast<size_t>(z)] = zones.name(z) == "eyeL" || zones.name(z) == "eyeR";
  if (std::any_of(eyes_zone.begin(), eyes_zone.end(), [](unsigned char e) { return e != 0; })) {
    Eigen::VectorXd fit(3 * k);
    std::vector<int> in_run(static_cast<size_t>(w_count), 0);
    for (int c = 0; c < m; ++c) {
      evaluate_rig(space, read.col(c).data(), fit.data());
      const int w = window_of[static_cast<size_t>(c)];
      ++in_run[static_cast<size_t>(w)];
      for (int z = 0; z < z_count; ++z) {
        if (!eyes_zone[static_cast<size_t>(z)]) continue;
        const std::vector<int>& members = zones.members[static_cast<size_t>(z)];
        double sum = 0.0;
        for (int i : members) sum += (fit.segment<3>(3 * i) - space.neutral.segment<3>(3 * i)).squaredNorm();
        lids(z, w) += sum / static_cast<double>(std::max<size_t>(1, members.size()));
      }
    }
    for (int w = 0; w < w_count; ++w) lids.col(w) /= std::max(1, in_run[static_cast<size_t>(w)]);
  }
  // Each run's eye opening (kRestOpenShare): the RMS spread of the zone's points along the rig's up axis (glTF: +Y)
  // in the run's mean shape, posed on the rig's neutral.
  Eigen::MatrixXd opening = Eigen::MatrixXd::Zero(z_count, w_count);
  Eigen::MatrixXd sliders;
  Eigen::VectorXd residual;
  Eigen::MatrixXd squared;  // K by m: each frame's squared residual per point
  Eigen::VectorXd spread;   // K: the run's own frames' mean squared distance from its mean shape
  std::vector<int> all(k);
  for (int i = 0; i < k; ++i) all[i] = i;
  std::vector<unsigned char> chosen, every;
  std::vector<double> frame_cost;
  for (int w = 0; w < w_count; ++w) {
    chosen.assign(static_cast<size_t>(m) * z_count, 0);
    for (int c = 0; c < m; ++c)
      if (window_of[static_cast<size_t>(c)] == w) std::fill_n(chosen.begin() + static_cast<long>(c) * z_count, z_count, 1);
    const Eigen::VectorXd shape = rest_frames_shape(take, sample, chosen);
    const Eigen::VectorXd delta = shape - space.neutral;
    for (int z = 0; z < z_count; ++z)
      if (eyes_zone[static_cast<size_t>(z)]) opening(z, w) = vertical_spread(shape, zones.members[static_cast<size_t>(z)]);
    // How far the run's frames, posed on its mean, stray from it per point: a run across a change of expression is no
    // rest, though its mean halves what either side leaves (the high quantile below alone would prefer it).
    spread.setZero(k);
    std::vector<int> spread_seen(k, 0);
    for (int c = 0; c < m; ++c) {
      if (window_of[static_cast<size_t>(c)] != w) continue;
      const int t = sample[static_cast<size_t>(c)];
      const unsigned char* valid = take.in.valid->data() + static_cast<size_t>(t) * k;
      Similarity pose;
      if (!rigid_pose_onto(take, t, shape.data(), all, valid, &pose)) continue;
      for (int i = 0; i < k; ++i) {
        if (!valid[i]) continue;
        spread[i] += (pose.rotation * take.targets.block<3, 1>(3 * i, t) + pose.translation - shape.segment<3>(3 * i)).squaredNorm();
        ++spread_seen[i];
      }
    }
    for (int i = 0; i < k; ++i)
      if (spread_seen[i] > 0) spread[i] /= spread_seen[i];
    every.clear();
    solve_sample(take, probe, sample, delta, 1.0, &every, &sliders, &residual, nullptr, &squared);
    for (int z = 0; z < z_count; ++z) {
      const std::vector<int>& members = around[static_cast<size_t>(z)];
      // Plus how far the run's own frames stray from their mean (what of it the rig cannot take as expression): a run
      // across a change of expression is no rest, though its mean halves what either side leaves.
      double own = 0.0;
      for (int i : members) own += spread[i];
      own /= static_cast<double>(std::max<size_t>(1, members.size()));
      cost(z, w) = zone_refuting_cost(squared, members, &frame_cost) + kRestSpreadWeight * own;
    }
  }
  // The other zones rest only where no eye is shut: a run with an eye shut (a long blink, crying or laughing with
  // the eyes shut) is an expression of the whole face, whatever its cost. The residual alone cannot refute it on a
  // rig whose antagonists undo it within their ranges (Pexels on Rocketbox: her mouth's rest in a run of her crying,
  // whose corners are raised as in her laugh, her laugh's corners then 0.27 / 0.07; issue 27). Shut as
  // kRestEyesShutShare of the widest run of the take; with no eye zone, or no run without a shut eye, every run.
  std::vector<unsigned char> eyes_open(static_cast<size_t>(w_count), 1);
  for (int z = 0; z < z_count; ++z) {
    if (!eyes_zone[static_cast<size_t>(z)]) continue;
    const double widest = opening.row(z).maxCoeff();
    for (int w = 0; w < w_count; ++w)
      if (opening(z, w) < kRestEyesShutShare * widest) eyes_open[static_cast<size_t>(w)] = 0;
  }
  chosen.assign(static_cast<size_t>(m) * z_count, 0);
  if (runs) runs->assign(static_cast<size_t>(z_count), 0);
  for (int z = 0; z < z_count; ++z) {
    Eigen::Index best = 0;
    const double lowest = cost.row(z).minCoeff(&best);
    if (!eyes_zone[static_cast<size_t>(z)]) {
      Eigen::Index open_best = -1;
      for (int w = 0; w < w_count; ++w)
        if (eyes_open[static_cast<size_t>(w)] && (open_best < 0 || cost(z, w) < cost(z, open_best))) open_best = w;
      if (open_best >= 0) best = open_best;
    }
    // The eyes: among the runs the residual cannot tell apart (within kRestLidTie of the best) and open (within
    // kRestOpenShare of the widest of those), the one whose lids the rig reads least moved.
    if (eyes_zone[static_cast<size_t>(z)]) {
      double widest = 0.0;
      for (int w = 0; w < w_count; ++w)
        if (cost(z, w) <= kRestLidTie * lowest) widest = std::max(widest, opening(z, w));
      const auto open = [&](int w) { return cost(z, w) <= kRestLidTie * lowest && opening(z, w) >= kRestOpenShare * widest; };
      if (!open(static_cast<int>(best)))
        for (int w = 0; w < w_count; ++w)
          if (open(w)) { best = w; break; }
      for (int w = 0; w < w_count; ++w)
        if (open(w) && lids(z, w) < lids(z, best)) best = w;
    }
    for (int c = 0; c < m; ++c)
      if (window_of[static_cast<size_t>(c)] == best) chosen[static_cast<size_t>(c) * z_count + z] = 1;
    if (runs) (*runs)[static_cast<size_t>(z)] = static_cast<int>(best);
  }
  if (costs) *costs = cost;
  return chosen;
}

// The take's scale from a neutral shape known in the targets' space (marked frames, or the rest kRest found): the
// similarity of that shape onto the rig's neutral (eq. 3.19's fit). With the neutral known the expressions cannot
// tell the scale (a linear slider takes up any scale of its motion: s J m = J (s m)), so it is the scale that makes
// the offset smallest. Multiplies each transform's scale and rebuilds the targets; false if the fit failed.
bool scale_from_neutral(const IdentityInputs& in, const Eigen::VectorXd& shape, std::vector<Similarity>* transforms,
                        Eigen::MatrixXd* targets) {
  const RigSpace& space = *in.space;
  const int k = space.point_count;
  std::vector<int> all(k);
  for (int i = 0; i < k; ++i) all[i] = i;
  Similarity fit;
  if (fit_similarity_subset(shape.data(), space.neutral.data(), all.data(), k, nullptr, SimilarityOptions(), &fit) !=
      SimilarityStatus::kOk)
    return false;
  for (Similarity& tz : *transforms) tz.scale *= fit.scale;
  build_actor_targets(*in.track, *in.valid, (*transforms)[0], targets);
  return true;
}

double row_quantile(const Eigen::MatrixXd& m, int row, double q, std::vector<double>* scratch) {
  scratch->resize(static_cast<size_t>(m.cols()));
  for (Eigen::Index c = 0; c < m.cols(); ++c) (*scratch)[static_cast<size_t>(c)] = m(row, c);
  const size_t at = std::min(scratch->size() - 1, static_cast<size_t>(q * (scratch->size() - 1) + 0.5));
  std::nth_element(scratch->begin(), scratch->begin() + static_cast<long>(at), scratch->end());
  return (*scratch)[at];
}

// kAuto: does the take hold a rest? The largest over the zones of the chosen run's cost (rest_frames) over the envelope
// offset's cost, measured the same way (zone_refuting_cost on the sample solved on each), each less what white
// tracking noise adds to it (3 jitter^2 per point; twice in a run's cost, whose spread term holds it too): noise
// raises both costs alike and would make any take look rested. Measured: the face videos 2.6-3.5, a recorded
// performance played on another face 200-1200 (20-76 noisy), facecap's take onto Rocketbox 2.6 (its mismatch, 9x the
// jitter, dominates both). docs/tracking.md "Rest frames found from the take" gives the figures. `rest`: the rest
// frames it judged (rest_frames' choice on the sample solved on the rig's own neutral), which kRest then takes as
// they are rather than finding them again (the same solves: nine of the sample's).
double rest_against_envelope(const Take& take, FastSolver* probe, const std::vector<int>& sample, const Eigen::VectorXd& envelope,
                             int windows, double radius, std::vector<unsigned char>* rest) {
  const RigSpace& space = *take.in.space;
  const Zones& zones = *take.in.zones;
  const int k = space.point_count;
  std::vector<unsigned char> every;
  Eigen::MatrixXd read, squared, costs;
  Eigen::VectorXd residual;
  solve_sample(take, probe, sample, Eigen::VectorXd::Zero(3 * k), 1.0, &every, &read, &residual, nullptr);
  std::vector<int> runs;
  *rest = rest_frames(take, probe, sample, windows, radius, read, &costs, &runs);
  every.clear();
  solve_sample(take, probe, sample, envelope, 1.0, &every, &read, &residual, nullptr, &squared);
  const std::vector<std::vector<int>> around = zone_neighbourhoods(space, zones, radius);
  std::vector<double> frame_cost;
  const double jitter = tracking_jitter(take, probe, envelope);
  const double white = 3.0 * jitter * jitter;
  double worst = 0.0;
  for (int z = 0; z < zones.count(); ++z) {
    const double own = zone_refuting_cost(squared, around[static_cast<size_t>(z)], &frame_cost);
    const double best = costs(z, runs[static_cast<size_t>(z)]);
    worst = std::max(worst, std::max(0.0, best - 2.0 * white) / std::max(1e-12, own - white));
  }
  return worst;
}

}  // namespace

Status estimate_identity(const IdentityInputs& in, const IdentityOptions& options, std::vector<Similarity>* transforms,
                         Eigen::MatrixXd* targets, IdentityEstimate* out) {
  const RigSpace& space = *in.space;
  const std::vector<unsigned char>& valid_all = *in.valid;
  const std::vector<int>& valid_count = *in.valid_count;
  const int k = space.point_count, n = space.slider_count, p = static_cast<int>(in.track->cols());
  Status st = check_identity_options(options, p);
  if (!st.ok()) return st;
  const bool marked = options.neutral_first >= 0 || options.neutral_last >= 0;
  const Take take{in, *targets, p};
  IdentityReport rep;
  // kAuto starts as kResidual and decides after the first identity round (below). With neutral frames, kAuto takes
  // their shape as it is (kNeutralFrames); any other mode refines it by residual rounds (the method before).
  const bool exact_neutral = marked && options.mode == IdentityMode::kAuto;
  const bool automatic = !marked && options.mode == IdentityMode::kAuto;
  rep.mode = exact_neutral ? IdentityMode::kNeutralFrames : marked || automatic ? IdentityMode::kResidual : options.mode;
  Eigen::VectorXd identity = Eigen::VectorXd::Zero(3 * k);

  // The sample: frames with >= 3 valid points, evenly spread.
  std::vector<int> usable;
  for (int t = 0; t < p; ++t)
    if (valid_count[t] >= 3) usable.push_back(t);
  if (usable.empty()) return Status::Error(StatusCode::kInvalidPerformance, "identity: no frame has 3 valid points");
  std::vector<int> sample;
  const int size = std::min<int>(static_cast<int>(usable.size()), options.max_sample_frames);
  for (int c = 0; c < size; ++c) sample.push_back(usable[static_cast<size_t>((static_cast<long long>(c) * usable.size()) / size)]);
  rep.sample_frames = size;

  // The probe solver: the session's fast settings without smoothing, always with the whole-face pose (the model's).
  FastSolverOptions fo = in.fast;
  fo.smoothness = 0.0;
  fo.realign_every = std::max(1, in.fast.realign_every);
  if (fo.realign.mode == RealignMode::kZones) fo.realign.mode = RealignMode::kGlobal;
  FastSolver probe;
  probe.set_slider_prior(*in.prior);
  probe.set_model_offset(identity);
  probe.precompute(space, *in.zones, fo);

  Eigen::MatrixXd sliders;
  Eigen::VectorXd residual;
  std::vector<unsigned char> chosen;  // the sample's frames whose residual the offset takes (solve_sample)
  if (marked) {
    // The user's neutral frames: their mean shape, each frame brought onto the rig's neutral by its rigid pose.
    identity = neutral_frames_shape(take, options.neutral_first, options.neutral_last) - space.neutral;
    if (exact_neutral) {
      // The take's scale from the neutral: the similarity of the actor's neutral onto the rig's (eq. 3.19's fit, on
      // the marked frames instead of the take's most neutral tenth). With the neutral known the expressions cannot
      // tell the scale (a linear slider takes up any scale of its motion: s J m = J (s m)), so it is the scale that
      // makes the offset smallest, and no round refits it.
      if (scale_from_neutral(in, space.neutral + identity, transforms, targets))
        identity = neutral_frames_shape(take, options.neutral_first, options.neutral_last) - space.neutral;
    }
  }

  const Eigen::MatrixXd smoother = rep.mode == IdentityMode::kSmooth
                                       ? face_smoother(space.neutral, options.smooth_width * face_size(space.neutral))
                                       : Eigen::MatrixXd();
  Eigen::MatrixXd jac(3 * k, n);
  for (int j = 0; j < n; ++j) jac.col(j) = space.segment_slopes.col(space.segment_of(j, space.rest_values[j]));
  std::vector<double> scratch;
  // The exact neutral is the measurement itself: no round moves it (the residual rounds took what the solve of the
  // take's expressions left into it: docs/solver.md "Neutral frames" gives the figures).
  const int rounds = exact_neutral ? 0 : options.rounds;
  Eigen::Vector2d scale_fit;
  const double face = face_size(space.neutral);
  bool decided = false, rest_taken = false;
  // kRest: the rest frames from a solve of the sample on the rig's own neutral (`sliders`, the take's scale settled),
  // their shape the offset and the take's scale, taken as it is (as marked neutral frames: no round moves it).
  // `found`: the rest frames already found on that solve (rest_against_envelope), else found here.
  const auto take_rest = [&](const std::vector<unsigned char>* found = nullptr) {
    const std::vector<unsigned char> rest =
        found ? *found : rest_frames(take, &probe, sample, options.rest_windows, options.rest_radius * face, sliders, nullptr);
    identity = rest_frames_shape(take, sample, rest) - space.neutral;
    if (scale_from_neutral(in, space.neutral + identity, transforms, targets))
      identity = rest_frames_shape(take, sample, rest) - space.neutral;
    rest_taken = true;
    const int z_count = in.zones->count();
    rep.rest_first.assign(static_cast<size_t>(z_count), -1);
    rep.rest_last.assign(static_cast<size_t>(z_count), -1);
    for (size_t c = 0; c < sample.size(); ++c)
      for (int z = 0; z < z_count; ++z) {
        if (!rest[c * static_cast<size_t>(z_count) + static_cast<size_t>(z)]) continue;
        if (rep.rest_first[static_cast<size_t>(z)] < 0) rep.rest_first[static_cast<size_t>(z)] = sample[c];
        rep.rest_last[static_cast<size_t>(z)] = sample[c];
      }
  };
  Eigen::VectorXd before;
  double previous_step = 0.0, converged_energy = -1.0;
  for (int round = 0; round < rounds; ++round) {
    rep.rounds = round + 1;
    before = identity;
    const double energy = solve_sample(take, &probe, sample, identity, options.residual_share, &chosen, &sliders, &residual, &scale_fit);
    if (round == 0) rep.energy_start = energy;
    // One scale for the take (a per-frame scale would absorb expression): refitted while it still moves by more
    // than 0.1%, before the identity takes what is left (a uniform scale is also a smooth identity field).
    const double c = scale_fit.y() > 0.0 ? scale_fit.x() / scale_fit.y() : 1.0;
    if (std::isfinite(c) && c > 0.5 && c < 2.0 && std::abs(c - 1.0) > 1e-9) {
      // The sliders take up part of a scale error at each solve, so the refits shrink geometrically: Aitken's
      // extrapolation of that series (ratio r of successive log-steps) applies its whole sum at once.
      double step = std::log(c);
      const double r = previous_step != 0.0 ? step / previous_step : 0.0;
      previous_step = step;
      if (r > 0.0 && r < 0.9) step /= 1.0 - r;
      for (Similarity& tz : *transforms) tz.scale *= std::exp(step);
      build_actor_targets(*in.track, valid_all, (*transforms)[0], targets);
      if (std::abs(c - 1.0) > 1e-3) continue;
    }
    // kNone: the rig's own neutral, at the take's scale; the others: what no slider explained, on average. kRest
    // reads its rest off this round's solve on the rig's own neutral (below) instead.
    bool rest_now = rep.mode == IdentityMode::kRest;
    if (rep.mode != IdentityMode::kNone && !rest_now) identity += residual;
    if (automatic && !decided) {
      // The choice, from the take alone: if what the rig's own face leaves unexplained is below 1% of the face's
      // radius (about 0.5 mm), the actor is the rig (kNone: no offset); otherwise the actor's face differs and the
      // lower envelope places it along the sliders (kEnvelope). docs/solver.md gives the figures.
      decided = true;
      if (std::sqrt(identity.squaredNorm() / k) < kAutoOffsetThreshold * face) {
        rep.mode = IdentityMode::kNone;
        identity.setZero();
      } else {
        rep.mode = kAutoChoice;
        if (rep.mode == IdentityMode::kRest) {
          identity.setZero();
          rest_now = true;
        }
      }
    }
    if (rest_now) {
      take_rest();
      break;
    }
    if (rep.mode == IdentityMode::kEnvelope) {
      // Each one-sided slider relaxes at some frame: its low quantile over the take is the actor's face.
      for (int j = 0; j < n; ++j) {
        const double rest = space.rest_values[j];
        double shift = 0.0;
        if (rest <= space.range_min[j]) shift = row_quantile(sliders, j, options.envelope_quantile, &scratch) - rest;
        else if (rest >= space.range_max[j]) shift = row_quantile(sliders, j, 1.0 - options.envelope_quantile, &scratch) - rest;
        identity += shift * jac.col(j);
      }
    } else if (rep.mode == IdentityMode::kSmooth) {
      // Shifts that keep (nearly) every frame's sliders in range: S - m within [min, max].
      Eigen::VectorXd lo(n), hi(n);
      for (int j = 0; j < n; ++j) {
        lo[j] = std::min(0.0, row_quantile(sliders, j, 1.0 - options.envelope_quantile, &scratch) - space.range_max[j]);
        hi[j] = std::max(0.0, row_quantile(sliders, j, options.envelope_quantile, &scratch) - space.range_min[j]);
      }
      identity += jac * smoothest_shift(identity, jac, smoother, lo, hi);
    }
    // Converged: the scale and the offset have stopped moving (each round is a solve of the whole sample).
    const bool scale_settled = std::isfinite(c) && std::abs(c - 1.0) <= kIdentityTolerance;
    if (scale_settled && std::sqrt((identity - before).squaredNorm() / k) <= kIdentityTolerance * face) {
      converged_energy = energy;  // nothing moved since this solve: its energy is the final one
      break;
    }
  }
  // A run of fewer than kRestMinRunFrames frames is too short to tell a held rest from a passing expression (and its
  // mean carries a few frames' noise): a take that short keeps the envelope.
  if (automatic && options.find_rest && rep.mode == IdentityMode::kEnvelope && size >= options.rest_windows * kRestMinRunFrames) {
    // Does the take hold a rest? The rest kRest would take, judged as its runs are, against the envelope's offset:
    // where some run of frames explains every zone's points about as well as the envelope does, the actor rested
    // there, and the rest is measured where the envelope guesses (a video's rest frames: issue 27's targets 32 -> 37
    // of 41). Otherwise (an actor who never rests) the envelope stays.
    std::vector<unsigned char> found;
    const double ratio = rest_against_envelope(take, &probe, sample, identity, options.rest_windows, options.rest_radius * face, &found);
    if (ratio <= kRestExistsRatio) {
      take_rest(&found);
      rep.mode = IdentityMode::kRest;
      converged_energy = -1.0;
    }
  }
  if (rep.mode == IdentityMode::kRest && !rest_taken) {
    // The rounds ended before the scale settled: the rest from a solve on the rig's own neutral at the scale so far.
    identity.setZero();
    solve_sample(take, &probe, sample, identity, 1.0, &chosen, &sliders, &residual, nullptr);
    take_rest();
  }
  rep.energy_end = converged_energy >= 0.0 ? converged_energy
                                           : solve_sample(take, &probe, sample, identity, options.residual_share, &chosen, &sliders, &residual, nullptr);
  // The prior on barely seen sliders (observability.h) guards against noise and identity: scaled by the larger of
  // the tracking noise the solve leaves (per coordinate) and the identity offset, against 0.5% of the face's radius
  // (about 0.25 mm, half a good tracker's noise). A clean take of the rig's own face needs none, and gets its exact solve.
  // With neutral frames marked the offset is measured, not guessed: only the noise counts, so another actor's clean
  // take with its neutral marked solves as freely as the rig's own face (issue 28: 0.028 -> 0.020 MAE).
  double coordinates = 0.0;
  for (int t : sample) coordinates += take.weighted_coordinates(valid_count[t]);
  const double noise = coordinates > 0.0 ? std::sqrt(rep.energy_end / coordinates) : 0.0;
  const double guessed = marked ? 0.0 : std::sqrt(identity.squaredNorm() / k);
  const double level = std::max(noise, guessed) / (kPriorNoiseLevel * face);
  out->prior_scale = std::min(1.0, level * level);
  rep.prior_scale = out->prior_scale;
  rep.noise = noise;
  rep.jitter = tracking_jitter(take, &probe, identity);
  // What the model still cannot explain of this actor (the residual less its white part, the jitter) pushes the
  // sliders consistently, frame after frame: a slider combination whose full-range move changes the points by less
  // than that is not measured by this take, only pushed by the mismatch, so the threshold of the observability
  // prior rises to it (docs/solver.md, "Sliders the map cannot see"). White noise is left to the smoothing.
  const double mismatch = std::sqrt(std::max(0.0, noise * noise - rep.jitter * rep.jitter));
  rep.mismatch = mismatch;
  out->visibility_floor = kVisibilityPerMismatch * mismatch / face;
  rep.min_visibility = in.min_visibility > 0.0 ? std::max(in.min_visibility, out->visibility_floor) : 0.0;
  rep.smoothness = out->smoothness = smoothness_for_noise(rep.jitter, face);
  if (rounds == 0) rep.energy_start = rep.energy_end;
  rep.offset_rms = std::sqrt(identity.squaredNorm() / k);
  out->report = rep;
  out->offset = std::move(identity);
  return Status::Ok();
}

}  // namespace glissoir
