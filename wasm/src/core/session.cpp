#include "core/session.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace glissoir {

namespace {
// Gauss-Newton iterations per frame in a re-solve after teach (resolve_range and the sweeps that follow teach), each
// frame warm-started from its own solve: one pose-and-sliders step, then the bounded solve at the new pose. Measured
// (2026-12-17, correction-modes.test.ts): the same MAE after 1, 3 and 10 keys as iterating to convergence (to 1e-3 on
// every case), with a fifth fewer iterations; holding the pose instead doubled the error after one key (0.026 ->
// 0.054 on facecap's take): the taught face moves every frame's pose.
constexpr int kResolveIterations = 1;
}  // namespace

Status Session::set_rig_space(int k, int n, const int* state_offsets, const double* state_values,
                              const double* state_positions, const double* neutral, const double* rest_values) {
  RigSpace space;
  Status st = build_rig_space(k, n, state_offsets, state_values, state_positions, neutral, rest_values, &space);
  if (!st.ok()) return st;
  space_ = std::move(space);
  has_space_ = true;
  if (!zones_explicit_ || static_cast<int>(zones_.point_zone.size()) != k) {
    zones_ = single_zone(k);
    zones_explicit_ = false;
  }
  fast_ready_ = false;
  observability_ready_ = false;
  has_neutral_ = false;
  has_base_ = taught_ = false;
  reach_ = TaughtReach();
  reference_count_ = 0;
  part_count_ = 0;
  track_.resize(0, 0);
  return Status::Ok();
}

Status Session::set_zones(int zone_count, const int* point_zone, const std::vector<std::string>& names,
                          const double* weights) {
  if (!has_space_) return Status::Error(StatusCode::kNotReady, "zones: set the rig space first");
  Zones z;
  Status st = build_zones(space_.point_count, zone_count, point_zone, names, weights, &z);
  if (!st.ok()) return st;
  zones_ = std::move(z);
  zones_explicit_ = true;
  fast_ready_ = false;
  observability_ready_ = false;
  has_neutral_ = false;
  reference_count_ = 0;  // the reference block realigns per zone: begin it again with these
  return Status::Ok();
}

Status Session::set_performance(int k, int p, const float* positions) {
  if (!has_space_) return Status::Error(StatusCode::kNotReady, "performance: set the rig space first");
  if (p < 1) return Status::Error(StatusCode::kInvalidPerformance, "performance: the take is empty (0 frames)");
  if (k != space_.point_count)
    return Status::Error(StatusCode::kInvalidPerformance,
                         "performance: " + std::to_string(k) + " points per frame, but the rig space has " +
                             std::to_string(space_.point_count));
  // Refused before anything changes: a half-replaced take (new frame count, old curves) keeps nothing consistent.
  bool any_point = false;
  for (size_t i = 0; i < static_cast<size_t>(k) * p && !any_point; ++i)
    any_point = std::isfinite(positions[3 * i]) && std::isfinite(positions[3 * i + 1]) && std::isfinite(positions[3 * i + 2]);
  if (!any_point)
    return Status::Error(StatusCode::kInvalidPerformance, "performance: every frame is empty (all points NaN)");
  track_.resize(3 * k, p);
  valid_.assign(static_cast<size_t>(k) * p, 0);
  valid_count_.assign(p, 0);
  int empty_frames = 0, first_empty = -1;
  for (int t = 0; t < p; ++t) {
    for (int i = 0; i < k; ++i) {
      const float* x = positions + (static_cast<size_t>(t) * k + i) * 3;
      const bool ok = std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
      valid_[static_cast<size_t>(t) * k + i] = ok ? 1 : 0;
      valid_count_[t] += ok ? 1 : 0;
      for (int a = 0; a < 3; ++a) track_(3 * i + a, t) = ok ? x[a] : 0.0;
    }
    if (valid_count_[t] == 0 && empty_frames++ == 0) first_empty = t;
  }
  if (empty_frames == p)
    return Status::Error(StatusCode::kInvalidPerformance, "performance: every frame is empty (all points NaN)");
  warnings_.clear();
  held_reported_ = 0;
  if (empty_frames > 0)
    warnings_ += "performance: " + std::to_string(empty_frames) + " frame(s) with every point missing (all NaN), first " +
                 "frame " + std::to_string(first_empty) + "; their sliders are held from the previous frame\n";
  has_neutral_ = false;
  curves_.resize(space_.slider_count, p);
  for (int t = 0; t < p; ++t) curves_.col(t) = space_.rest_values;
  frame_energy_.setZero(2, p);
  poses_.setZero(12, p);
  solved_.assign(p, 0);
  held_.assign(p, 0);
  rejected_.assign(p, 0);
  corrections_.reset(nullptr, nullptr, space_.slider_count);
  has_base_ = taught_ = false;
  reach_ = TaughtReach();
  // A reference block begun on the old take names its frames: begin again (found by c_abi_random_test: a shorter
  // take, then reference_iterate, wrote past the curves).
  reference_count_ = 0;
  part_count_ = 0;
  camera_ = false;
  depth_axes_.resize(3, 0);
  return Status::Ok();
}

Status Session::set_camera(bool present) {
  if (track_.cols() == 0) return Status::Error(StatusCode::kNotReady, "camera: set the performance first");
  if (present == camera_) return Status::Ok();
  camera_ = present;
  build_depth_axes();
  fast_ready_ = false;
  return Status::Ok();
}

namespace {

// The camera is at the track's origin: a frame's viewing direction is the ray to its points' centroid, carried
// into the targets' space by rot (track -> rig). track: 3K by P; valid: K * P flags; *axes: 3 by P (0: no point).
void viewing_directions(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid, const Eigen::Matrix3d& rot,
                        Eigen::MatrixXd* axes) {
  const int k = static_cast<int>(track.rows() / 3), p = static_cast<int>(track.cols());
  axes->setZero(3, p);
  for (int t = 0; t < p; ++t) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int i = 0; i < k; ++i)
      if (valid[static_cast<size_t>(t) * k + i]) centroid += track.block<3, 1>(3 * i, t);
    if (centroid.norm() > 0.0) axes->col(t) = rot * centroid.normalized();
  }
}

}  // namespace

void Session::build_depth_axes() {
  // The first zone's rotation for the per-zone neutrals.
  if (!camera_) {
    depth_axes_.setZero(3, 0);
    return;
  }
  viewing_directions(track_, valid_,
                     has_neutral_ && !neutral_.transforms.empty() ? neutral_.transforms[0].rotation : Eigen::Matrix3d::Identity(),
                     &depth_axes_);
}

const double* Session::depth_axis(int t) const {
  if (!camera_ || t < 0 || t >= depth_axes_.cols() || depth_axes_.col(t).isZero()) return nullptr;
  return depth_axes_.col(t).data();
}

Status Session::need(bool performance, bool neutral) const {
  if (!has_space_) return Status::Error(StatusCode::kNotReady, "session: no rig space set");
  if (performance && track_.cols() == 0) return Status::Error(StatusCode::kNotReady, "session: no performance set");
  if (neutral && !has_neutral_)
    return Status::Error(StatusCode::kNotReady, "session: estimate the neutral before solving");
  return Status::Ok();
}

Status Session::estimate_neutral(NeutralMethod method, const NeutralOptions& options) {
  Status st = need(true, false);
  if (!st.ok()) return st;
  drop_teaching();
  NeutralEstimate est;
  st = glissoir::estimate_neutral(track_, valid_, space_.neutral, zones_, method, options, &est);
  if (!st.ok()) return st;
  neutral_ = std::move(est);
  neutral_method_ = method;
  identity_.setZero(3 * space_.point_count);
  identity_report_ = IdentityReport();
  prior_scale_ = 1.0;
  set_visibility_floor(0.0);
  auto_smoothness_ = 0.0;
  if (method == NeutralMethod::kActor)
    build_actor_targets(track_, valid_, neutral_.transforms[0], &targets_);
  else
    build_targets(track_, valid_, neutral_.track_neutral, space_.neutral, zones_, neutral_.transforms, &targets_);
  has_neutral_ = true;
  build_depth_axes();
  iterations_ = evaluations_ = 0;
  const int p = frame_count();
  for (int t = 0; t < p; ++t) curves_.col(t) = space_.rest_values;
  frame_energy_.setZero(2, p);
  std::fill(solved_.begin(), solved_.end(), 0);
  std::fill(held_.begin(), held_.end(), 0);
  corrections_.reset(&targets_, &valid_, space_.slider_count);
  return Status::Ok();
}

Status Session::set_solve_options(const SolveOptions& options) {
  if (options.realign_every < 0 || !std::isfinite(options.smoothness) || !(options.sparsity >= 0.0) ||
      options.max_iterations < 1)
    return Status::Error(StatusCode::kInvalidArgument,
                         "solve options: realign must be >= 0, smooth a number (< 0: automatic), sparsity >= 0, "
                         "iterations >= 1");
  if (options.min_visibility != options_.min_visibility) observability_ready_ = false;
  options_ = options;
  fast_ready_ = false;
  return Status::Ok();
}

void Session::set_visibility_floor(double floor) {
  if (floor == visibility_floor_) return;
  visibility_floor_ = floor;
  observability_ready_ = false;
  fast_ready_ = false;
}

const Observability& Session::observability() {
  if (!observability_ready_ && has_space_) {
    // The identity's raised threshold holds only what the points cannot tell apart (observability.h).
    slider_observability(space_, zones_, std::max(0.0, options_.min_visibility), &observability_,
                         options_.min_visibility > 0.0 ? visibility_floor_ : 0.0);
    observability_ready_ = true;
  }
  return observability_;
}

double Session::robust_scale() const {
  if (!options_.robust || options_.method != SolveMethod::kFast || neutral_method_ != NeutralMethod::kActor) return 0.0;
  // On when the take has tracking noise (its white part, the jitter); the scale is the whole residual the model
  // leaves, the jitter and the mismatch together: what the model misses of another actor on another rig (a brow the
  // rig cannot shape as she does) is no glitch, and a scale from the jitter alone rejected it (the 97-point take on
  // Rocketbox: browInnerUp_L r 0.95 -> 0.15).
  const double jitter = identity_report_.jitter;
  if (!(jitter >= kSmoothNoiseFloor * kPriorNoiseLevel * face_size(space_.neutral))) return 0.0;
  const double sigma = std::max(jitter, identity_report_.noise);
  return kRobustScalePerNoise * std::sqrt(3.0) * sigma;
}

double Session::smoothness() const { return options_.smoothness >= 0.0 ? options_.smoothness : auto_smoothness_; }

FastSolverOptions Session::fast_solver_options() const {
  FastSolverOptions fo;
  fo.smoothness = smoothness();
  fo.sparsity = options_.sparsity;
  fo.realign_every = options_.realign_every;
  fo.realign = options_.realign;
  fo.max_iterations = options_.max_iterations;
  fo.depth_weight = options_.depth_weight;
  fo.robust_scale = robust_scale();
  return fo;
}

void Session::prepare_fast() {
  if (fast_ready_) return;
  const FastSolverOptions fo = fast_solver_options();
  fast_.set_model_offset(identity_);
  solver_local_ = false;
  fast_.set_slider_prior(Eigen::MatrixXd(prior_scale_ * observability().prior));
  fast_.precompute(space_, zones_, fo);
  fast_ready_ = true;
}

void Session::note_held_frame(int t) {
  held_[t] = 1;
  if (held_reported_++ < 5)
    warnings_ += "frame " + std::to_string(t) + ": no tracked point (all NaN); sliders held from the previous frame\n";
}

Status Session::need_frames(const char* what, int first, int count) const {
  Status st = need(true, true);
  if (!st.ok()) return st;
  const int p = frame_count();
  if (first < 0 || count < 0 || first + count > p)
    return Status::Error(StatusCode::kInvalidArgument, std::string(what) + ": frames [" + std::to_string(first) + ", " +
                                                           std::to_string(first + count) + ") are outside the take (" +
                                                           std::to_string(p) + " frames)");
  return Status::Ok();
}

Status Session::solve_range(int first, int count) {
  Status st = need_frames("solve", first, count);
  if (!st.ok()) return st;
  if (options_.method != SolveMethod::kFast)
    return Status::Error(StatusCode::kInvalidArgument, "solve: solve_range runs the fast method; use reference_*");
  drop_teaching();
  prepare_fast();
  // The directional model's first pass solves each frame alone and keeps its measurement (temporal.h T6).
  const bool directional = directional_active();
  if (first == 0) {
    // A new solve of the take: the metric of the last one goes, and with it its model.
    fast_.set_temporal_metric(Eigen::MatrixXd());
    directional_ = DirectionalModel();
    hessian_sum_.setZero(space_.slider_count, space_.slider_count);
    hessian_frames_ = 0;
    if (directional) {
      measured_.setZero(space_.slider_count, frame_count());
      measured_share_.assign(frame_count(), 0.0);
    }
  }
  for (int t = first; t < first + count; ++t) {
    // Warm start from the frame before (solved just now, or in the previous chunk).
    const bool has_previous = t > 0 && solved_[t - 1];
    if (has_previous) curves_.col(t) = curves_.col(t - 1);
    if (valid_count_[t] == 0) {
      note_held_frame(t);
      frame_energy_.col(t).setZero();
      solved_[t] = 1;
      continue;
    }
    if (directional) {
      solve_fast_frame(t, nullptr, 1.0);
      record_measurement(t);
    } else {
      solve_fast_frame(t, causal_anchor(t, solved_, smoothness(), [this](int u) { return curves_.col(u).data(); }), 1.0);
    }
  }
  return Status::Ok();
}

bool Session::directional_active() const {
  return options_.temporal != TemporalModel::kGlobal && options_.method == SolveMethod::kFast &&
         smoothness() > 0.0 && identity_report_.jitter > 0.0;
}

void Session::record_measurement(int t) {
  if (measured_.cols() != frame_count()) return;
  fast_.unbounded_estimate(measured_.col(t).data());
  measured_share_[t] = static_cast<double>(valid_count_[t]) / space_.point_count;
  hessian_sum_ += fast_.frame_hessian();
  ++hessian_frames_;
}

Status Session::smooth_take() {
  Status st = need_frames("smooth take", 0, frame_count());
  if (!st.ok()) return st;
  if (!directional_active()) return Status::Ok();
  const int p = frame_count();
  for (int t = 0; t < p; ++t)
    if (!solved_[t]) return Status::Error(StatusCode::kNotReady, "smooth take: frame " + std::to_string(t) + " is not solved yet");
  if (hessian_frames_ == 0 || measured_.cols() != p)
    return Status::Error(StatusCode::kNotReady, "smooth take: solve the take with solve_range first");
  const Eigen::MatrixXd mean_hessian = hessian_sum_ / hessian_frames_;
  directional_ = options_.temporal == TemporalModel::kCoupled
                     ? fit_coupled_model(measured_, measured_share_, mean_hessian, identity_report_.jitter,
                                         coupled_reach_bound(identity_report_.mismatch, identity_report_.jitter))
                     : fit_directional_model(measured_, measured_share_, mean_hessian, identity_report_.jitter);
  Eigen::MatrixXd smoothed;
  smooth_directions(directional_, measured_, measured_share_, &smoothed);
  for (int t = 0; t < p; ++t) {
    if (held_[t]) continue;
    for (int j = 0; j < space_.slider_count; ++j) curves_(j, t) = space_.clamp(j, smoothed(j, t));
  }
  fast_.set_temporal_metric(directional_.metric());
  return Status::Ok();
}

void Session::drop_teaching() {
  if (!has_base_) return;
  if (taught_) {
    identity_ = base_identity_;
    prior_scale_ = base_prior_scale_;
    fast_ready_ = false;
  }
  reach_ = TaughtReach();
  has_base_ = taught_ = false;
}

void Session::offset_at(int t, Eigen::VectorXd* out) const {
  if (reach_.local_at(t)) {
    // reach_.face is identity_ (teach sets both).
    reach_.offset_at(t, out);
  } else {
    *out = identity_;
  }
}

void Session::apply_frame_offset(int t) {
  if (reach_.local_at(t)) {
    reach_.offset_at(t, &frame_offset_);
    fast_.set_model_offset(frame_offset_);
    solver_local_ = true;
  } else if (solver_local_) {
    fast_.set_model_offset(identity_);
    solver_local_ = false;
  }
}

Status Session::teach(const TeachOptions& options, TeachReport* report, bool* resolve) {
  *resolve = false;
  Status st = need(true, true);
  if (!st.ok()) return st;
  if (options.mode != TeachMode::kOff && options.mode != TeachMode::kPoints && options.mode != TeachMode::kSliders &&
      options.mode != TeachMode::kReach && options.mode != TeachMode::kSplit)
    return Status::Error(StatusCode::kInvalidArgument, "teach: mode must be off (0), points (1), sliders (2), reach (3) or split (4)");
  if (options.neighbours < 0 || !(options.expression_share >= 0.0) || !std::isfinite(options.expression_share))
    return Status::Error(StatusCode::kInvalidArgument, "teach: neighbours must be >= 0 and the expression share a number >= 0");
  if (!(options.prior_weight >= 0.0) || !std::isfinite(options.prior_weight))
    return Status::Error(StatusCode::kInvalidArgument, "teach: the prior weight must be a number >= 0");
  if (options_.method != SolveMethod::kFast)
    return Status::Error(StatusCode::kNotReady, "teach: keys teach the fast solve; the reference method has none");
  const int p = frame_count();
  for (int t = 0; t < p; ++t)
    if (!solved_[t]) return Status::Error(StatusCode::kNotReady, "teach: solve the whole take first (frame " + std::to_string(t) + " is not solved)");
  if (!has_base_) {
    base_identity_ = identity_;
    base_curves_ = curves_;
    base_energy_ = frame_energy_;
    base_poses_ = poses_;
    base_prior_scale_ = prior_scale_;
    has_base_ = true;
    taught_ = false;
  }
  std::vector<TeachKey> keys;
  for (const CorrectionKey& key : corrections_.keys()) keys.push_back({key.frame, key.values.data()});
  TeachReport rep;
  reach_ = TaughtReach();
  if (options.mode == TeachMode::kOff || keys.empty()) {
    rep.keys = 0;
  } else if (options.mode == TeachMode::kReach || options.mode == TeachMode::kSplit) {
    TeachOptions o = options;
    o.noise = identity_report_.jitter;
    TeachReachInputs in;
    in.base_curves = &base_curves_;
    in.base_poses = &base_poses_;
    const CorrectionOptions& co = corrections_.options();
    in.threshold = co.threshold;
    in.width_frames = co.width_frames;
    in.radius_scale = co.radius_scale;
    reach_ = glissoir::taught_reach(space_, targets_, valid_, keys, base_identity_, o, in, &rep);
    identity_ = reach_.face;
  } else {
    TeachOptions o = options;
    o.noise = identity_report_.jitter;
    identity_ = taught_offset(space_, targets_, valid_, keys, base_identity_, o, &rep);
  }
  if (report) *report = rep;
  if (rep.keys == 0) {
    reach_ = TaughtReach();
    // Back to the base exactly: its delta, curves, energies and poses.
    identity_ = base_identity_;
    prior_scale_ = base_prior_scale_;
    curves_ = base_curves_;
    frame_energy_ = base_energy_;
    poses_ = base_poses_;
    if (taught_) fast_ready_ = false;
    taught_ = false;
    return Status::Ok();
  }
  // The prior on barely seen sliders guarded against the tracking noise and the identity the take could not tell
  // from an expression (estimate_identity); the keys have told it, so only the noise part stays.
  if (neutral_method_ == NeutralMethod::kActor) {
    const double unit = kPriorNoiseLevel * face_size(space_.neutral);
    const double level = std::max(identity_report_.noise, identity_report_.jitter) / unit;
    prior_scale_ = std::min(base_prior_scale_, level * level);
  }
  // Every re-solve starts from the base (its sliders and poses), so the same keys give the same curves, bit for bit.
  curves_ = base_curves_;
  poses_ = base_poses_;
  frame_energy_ = base_energy_;
  taught_ = true;
  fast_ready_ = false;
  *resolve = true;
  return Status::Ok();
}

Status Session::resolve_range(int first, int count) {
  Status st = need_frames("re-solve", first, count);
  if (!st.ok()) return st;
  if (options_.method != SolveMethod::kFast || !has_base_)
    return Status::Error(StatusCode::kNotReady, "re-solve: teach the fast solve first (resolve_range follows teach)");
  prepare_fast();
  fast_.set_iteration_cap(kResolveIterations);
  for (int t = first; t < first + count; ++t) {
    if (valid_count_[t] == 0) {
      if (t > 0) curves_.col(t) = curves_.col(t - 1);  // held, as solve_range holds it
      frame_energy_.col(t).setZero();
      continue;
    }
    // Its own earlier pose too (the base solve's): with the sliders, most of the answer already.
    if (poses_.col(t).head<9>().squaredNorm() > 0.0)
      fast_.warm_start_pose(Eigen::Map<const Eigen::Matrix3d>(poses_.col(t).data()), poses_.col(t).tail<3>());
    solve_fast_frame(t, causal_anchor(t, solved_, smoothness(), [this](int u) { return neighbour_sliders(u); }), 1.0);
  }
  fast_.set_iteration_cap(0);
  return Status::Ok();
}

const double* Session::neighbour_sliders(int u) const {
  const bool outside = has_base_ && part_count_ > 0 && (u < part_first_ || u >= part_first_ + part_count_);
  return outside ? base_curves_.col(u).data() : curves_.col(u).data();
}

Status Session::set_resolve_part(int first, int count) {
  if (count != 0) {
    Status st = need_frames("re-solve part", first, count);
    if (!st.ok()) return st;
  }
  part_first_ = count == 0 ? 0 : first;
  part_count_ = count;
  // Afresh, as a session re-solving only this part starts (its linearisation and pose do not come from the frame
  // another part ended on).
  fast_ready_ = false;
  return Status::Ok();
}

Status Session::frame_state(int first, int count, double* out) const {
  Status st = need_frames("frame state", first, count);
  if (!st.ok()) return st;
  const int n = space_.slider_count, size = frame_state_size();
  for (int c = 0; c < count; ++c) {
    double* o = out + static_cast<size_t>(c) * size;
    const int t = first + c;
    for (int j = 0; j < n; ++j) o[j] = curves_(j, t);
    for (int r = 0; r < 12; ++r) o[n + r] = poses_(r, t);
    o[n + 12] = frame_energy_(0, t);
    o[n + 13] = frame_energy_(1, t);
    o[n + 14] = rejected_[t];
  }
  return Status::Ok();
}

Status Session::set_frame_state(int first, int count, const double* in, long long iterations) {
  Status st = need_frames("frame state", first, count);
  if (!st.ok()) return st;
  if (!taught())
    return Status::Error(StatusCode::kNotReady, "frame state: a part re-solved elsewhere comes back only after teach");
  const int n = space_.slider_count, size = frame_state_size();
  // Checked whole before anything is written: a bad part changes nothing.
  for (int c = 0; c < count; ++c) {
    const double* v = in + static_cast<size_t>(c) * size;
    const std::string where = "frame state: frame " + std::to_string(first + c);
    for (int i = 0; i < size; ++i)
      if (!std::isfinite(v[i])) return Status::Error(StatusCode::kInvalidArgument, where + ", value " + std::to_string(i) + " is not a finite number");
    const Eigen::Map<const Eigen::Matrix3d> rotation(v + n);
    // A frame never posed (held, or solved without the pose stage) keeps a zero pose; otherwise a rotation.
    const bool unposed = rotation.squaredNorm() == 0.0;
    if (!unposed && (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() > 1e-6)
      return Status::Error(StatusCode::kInvalidArgument, where + ": its pose is not a rotation");
    if (v[n + 12] < 0.0 || v[n + 13] < 0.0) return Status::Error(StatusCode::kInvalidArgument, where + ": a negative energy");
    if (v[n + 14] < 0.0 || v[n + 14] > space_.point_count)
      return Status::Error(StatusCode::kInvalidArgument, where + ": its rejected points are not a count of its points");
  }
  for (int c = 0; c < count; ++c) {
    const double* v = in + static_cast<size_t>(c) * size;
    const int t = first + c;
    for (int j = 0; j < n; ++j) curves_(j, t) = space_.clamp(j, v[j]);
    for (int r = 0; r < 12; ++r) poses_(r, t) = v[n + r];
    frame_energy_(0, t) = v[n + 12];
    frame_energy_(1, t) = v[n + 13];
    rejected_[t] = static_cast<int>(v[n + 14]);
  }
  iterations_ += std::max(0LL, iterations);
  return Status::Ok();
}

void Session::fit_residuals(const Eigen::MatrixXd& curves, Eigen::VectorXd* out) const {
  const int k = space_.point_count, p = frame_count();
  out->setConstant(p, std::numeric_limits<double>::quiet_NaN());
  if (!has_neutral_ || curves.cols() != p) return;
  std::vector<int> all(k);
  for (int i = 0; i < k; ++i) all[i] = i;
  Eigen::VectorXd model(3 * k), offset;
  SimilarityOptions rigid;
  rigid.allow_scale = false;  // the take's one scale is in the targets (identity.h)
  for (int t = 0; t < p; ++t) {
    if (valid_count_[t] < 3) continue;
    const unsigned char* valid = valid_.data() + static_cast<size_t>(t) * k;
    evaluate_rig(space_, curves.col(t).data(), model.data());
    if (identity_.size() == model.size()) {
      offset_at(t, &offset);
      model += offset;
    }
    Similarity pose;
    if (fit_similarity_subset(targets_.col(t).data(), model.data(), all.data(), k, valid, rigid, &pose) != SimilarityStatus::kOk)
      continue;
    double sum = 0.0;
    for (int i = 0; i < k; ++i)
      if (valid[i]) sum += (pose.rotation * targets_.block<3, 1>(3 * i, t) + pose.translation - model.segment<3>(3 * i)).squaredNorm();
    (*out)[t] = std::sqrt(sum / valid_count_[t]);
  }
}

void Session::solve_fast_frame(int t, const double* anchor, double anchor_weight) {
  const int k = space_.point_count;
  apply_frame_offset(t);
  const FrameResult r = fast_.solve_frame(targets_.col(t).data(), valid_.data() + static_cast<size_t>(t) * k, anchor,
                                          curves_.col(t).data(), anchor_weight, depth_axis(t));
  frame_energy_(0, t) = r.energy_fixed;
  frame_energy_(1, t) = r.energy_realigned;
  Eigen::Map<Eigen::Matrix3d>(poses_.col(t).data()) = fast_.pose_rotation();
  poses_.col(t).tail<3>() = fast_.pose_translation();
  iterations_ += r.iterations;
  rejected_[t] = r.rejected_points;
  solved_[t] = 1;
  held_[t] = 0;
}

Status Session::smooth_sweep(int first, int count, bool backward, double relaxation) {
  Status st = need_frames("smooth sweep", first, count);
  if (!st.ok()) return st;
  if (options_.method != SolveMethod::kFast || !(fast_ready_ || has_base_))
    return Status::Error(StatusCode::kNotReady, "smooth sweep: solve the take with the fast method first");
  for (int t = first; t < first + count; ++t)
    if (!solved_[t]) return Status::Error(StatusCode::kNotReady, "smooth sweep: frame " + std::to_string(t) + " is not solved yet");
  if (!(relaxation > 0.0 && relaxation < 2.0))
    return Status::Error(StatusCode::kInvalidArgument, "smooth sweep: relaxation must be in (0, 2)");
  if (smoothness() <= 0.0) return Status::Ok();  // nothing couples the frames
  prepare_fast();  // after teach, the model changed and a re-solve may start with the sweeps
  fast_.set_iteration_cap(taught_ ? kResolveIterations : 0);
  // Block Gauss-Seidel with projected over-relaxation (temporal.h, T4-T5).
  sweep_.run(space_, solved_, held_, first, count, backward, relaxation, [this](int u) { return neighbour_sliders(u); },
             [this](int t, const double* anchor, double anchor_weight) {
               // Warm-started from its own solution: its sliders, its own pose (the solve this sweep refines found
               // it; the pose of the frame solved just before is a frame away) and the robust weights of its
               // residual there (the IRLS rounds a sweep would otherwise redo from 1). warm_resolve off: the pose
               // only in a re-solve after teach, the weights from 1 (the path before). After teach the weights start
               // from 1 too: the taught face moved the targets, so the old solution's residual is not the frame's
               // and its weights reject points that now fit — IRLS then needs more rounds, each over a reweighted
               // Hessian (measured on the app's 5,220-frame OpenFace take: the re-solve 3.7x slower with them).
               const bool warm = options_.warm_resolve;
               if ((warm || has_base_) && poses_.col(t).head<9>().squaredNorm() > 0.0)
                 fast_.warm_start_pose(Eigen::Map<const Eigen::Matrix3d>(poses_.col(t).data()), poses_.col(t).tail<3>());
               if (warm && !taught_) fast_.warm_start_weights();
               solve_fast_frame(t, anchor, anchor_weight);
             },
             &curves_);
  fast_.set_iteration_cap(0);
  return Status::Ok();
}

Eigen::MatrixXd Session::head_rotations() const {
  const int p = frame_count();
  Eigen::MatrixXd out(4, p);
  for (int t = 0; t < p; ++t) {
    const Eigen::Map<const Eigen::Matrix3d> rot(poses_.col(t).data());
    // A pose is a rotation only once solved (the matrix starts at zero); held frames keep no pose of their own.
    const bool posed = solved_[t] && !held_[t] && std::abs(rot.determinant() - 1.0) < 1e-6;
    const Eigen::Quaterniond q = posed ? Eigen::Quaterniond(rot.transpose()).normalized() : Eigen::Quaterniond::Identity();
    out.col(t) << q.x(), q.y(), q.z(), q.w();
  }
  return out;
}

Status Session::refine_neutral(double* shift) {
  Status st = need(true, true);
  if (!st.ok()) return st;
  has_base_ = taught_ = false;  // the refined neutral starts from the solve as it is, taught or not
  reach_ = TaughtReach();
  fast_ready_ = false;
  const int k = space_.point_count, p = frame_count();
  for (int t = 0; t < p; ++t)
    if (!solved_[t]) return Status::Error(StatusCode::kNotReady, "refine neutral: solve every frame first (frame " + std::to_string(t) + " is not solved)");
  if (neutral_method_ == NeutralMethod::kActor) {
    // The actor's neutral is the rig's plus the identity offset: the mean residual moves the offset (rig frame).
    // The residuals of the solve just made, from its curves and poses (no new solve).
    Eigen::VectorXd residual = Eigen::VectorXd::Zero(3 * k);
    std::vector<int> seen(k, 0);
    for (int t = 0; t < p; ++t) {
      if (held_[t]) continue;
      accumulate_residual(space_, targets_, valid_, t, curves_.col(t).data(),
                          Eigen::Map<const Eigen::Matrix3d>(poses_.col(t).data()), poses_.col(t).tail<3>(), identity_,
                          &residual, &seen, nullptr);
    }
    for (int i = 0; i < k; ++i)
      if (seen[i] > 0) residual.segment<3>(3 * i) /= seen[i];
    identity_ += residual;
    *shift = std::sqrt(residual.squaredNorm() / k);
    update_actor_neutral();
    std::fill(solved_.begin(), solved_.end(), 0);
    fast_ready_ = false;
    return Status::Ok();
  }
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(3 * k), f(3 * k);
  std::vector<int> count(k, 0);
  for (int t = 0; t < p; ++t) {
    if (held_[t]) continue;
    evaluate_rig(space_, curves_.col(t).data(), f.data());
    const Eigen::Map<const Eigen::Matrix3d> rot(poses_.col(t).data());
    const Eigen::Vector3d tr = poses_.col(t).tail<3>();
    for (int i = 0; i < k; ++i) {
      if (!valid_[static_cast<size_t>(t) * k + i]) continue;
      // The fit brought back to the fixed target's frame: x ~ R^T (f - t).
      sum.segment<3>(3 * i) += targets_.block<3, 1>(3 * i, t) - rot.transpose() * (f.segment<3>(3 * i) - tr);
      ++count[i];
    }
  }
  double moved = 0.0;
  for (int i = 0; i < k; ++i) {
    if (count[i] == 0) continue;
    const Eigen::Vector3d delta = sum.segment<3>(3 * i) / count[i];
    moved += delta.squaredNorm();
    // Target = sR (Track - Neutral_track) + Neutral_rig: moving Neutral_track by (sR)^-1 delta moves every target
    // of the point by -delta.
    const Similarity& tz = neutral_.transforms[zones_.point_zone[i]];
    neutral_.track_neutral.segment<3>(3 * i) += tz.rotation.transpose() * delta / tz.scale;
  }
  *shift = std::sqrt(moved / k);
  build_targets(track_, valid_, neutral_.track_neutral, space_.neutral, zones_, neutral_.transforms, &targets_);
  std::fill(solved_.begin(), solved_.end(), 0);
  fast_ready_ = false;  // the pose warm start restarts with the new targets
  return Status::Ok();
}

void Session::update_actor_neutral() {
  // Reported neutral in track space: T^-1(Neutral_rig + delta), the actor's face as the fit overlay draws it.
  const Similarity inv = neutral_.transforms[0].inverse();
  const int k = space_.point_count;
  for (int i = 0; i < k; ++i)
    neutral_.track_neutral.segment<3>(3 * i) =
        inv.scale * inv.rotation * (space_.neutral.segment<3>(3 * i) + identity_.segment<3>(3 * i)) + inv.translation;
}

IdentityInputs Session::identity_inputs(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                                        const std::vector<int>& valid_count, const Eigen::MatrixXd& depth_axes,
                                        const Eigen::MatrixXd& prior) const {
  IdentityInputs in;
  in.space = &space_;
  in.zones = &zones_;
  in.track = &track;
  in.valid = &valid;
  in.valid_count = &valid_count;
  in.camera = camera_;
  in.depth_axes = &depth_axes;
  in.prior = &prior;
  in.fast = fast_solver_options();
  in.min_visibility = options_.min_visibility;
  return in;
}

Status Session::estimate_identity(const IdentityOptions& options, IdentityReport* report) {
  Status st = need(true, true);
  if (!st.ok()) return st;
  drop_teaching();
  if (neutral_method_ != NeutralMethod::kActor)
    return Status::Error(StatusCode::kInvalidArgument,
                         std::string("identity: needs the neutral \"actor\" (the thesis' neutral \"") +
                             neutral_method_name(neutral_method_) + "\" already carries the actor's face in Neutral_track)");
  st = check_identity_options(options, frame_count());
  if (!st.ok()) return st;
  prior_scale_ = 1.0;
  set_visibility_floor(0.0);
  identity_.setZero(3 * space_.point_count);
  // The prior without the floor of an earlier estimate (reset above).
  const IdentityInputs in = identity_inputs(track_, valid_, valid_count_, depth_axes_, observability().prior);
  IdentityEstimate est;
  // The scale refit rebuilds the targets as it goes (the neutral's transforms carry the take's one scale).
  st = glissoir::estimate_identity(in, options, &neutral_.transforms, &targets_, &est);
  if (!st.ok()) return st;
  identity_ = std::move(est.offset);
  prior_scale_ = est.prior_scale;
  set_visibility_floor(est.visibility_floor);
  auto_smoothness_ = est.smoothness;
  identity_report_ = est.report;
  identity_options_ = options;
  if (report) *report = est.report;
  update_actor_neutral();
  std::fill(solved_.begin(), solved_.end(), 0);
  std::fill(held_.begin(), held_.end(), 0);
  fast_ready_ = false;
  return Status::Ok();
}

Status Session::stream_begin(const StreamOptions& options) {
  Status st = need(true, true);
  if (!st.ok()) return st;
  if (options_.method != SolveMethod::kFast)
    return Status::Error(StatusCode::kInvalidArgument, "stream: the live solve runs the fast method");
  drop_teaching();
  const int k = space_.point_count, n = space_.slider_count;
  prepare_fast();
  fast_.set_temporal_metric(Eigen::MatrixXd());
  streaming_ = true;
  stream_frames_ = 0;
  stream_previous_ = false;
  stream_target_.resize(3 * k);
  stream_valid_.assign(k, 0);
  stream_sliders_ = space_.rest_values;
  stream_measure_ = space_.rest_values;
  stream_head_ = Eigen::Vector4d(0, 0, 0, 1);
  stream_window_.setZero(n, kStreamWindow);
  stream_share_.assign(kStreamWindow, 0.0);
  stream_window_count_ = stream_window_next_ = stream_since_fit_ = stream_fits_ = 0;
  stream_hessian_sum_.setZero(n, n);
  stream_hessian_frames_ = 0;
  stream_metric_.resize(0, 0);
  // The rolling identity: with the actor neutral and its identity estimated without marked neutral frames.
  stream_options_ = options;
  const bool marked = identity_options_.neutral_first >= 0 || identity_options_.neutral_last >= 0;
  stream_rolling_ = options.rolling_identity && neutral_method_ == NeutralMethod::kActor &&
                    identity_report_.sample_frames > 0 && !marked && identity_options_.mode != IdentityMode::kNone;
  stream_identity_updates_ = stream_blend_ = 0;
  stream_request_pending_ = false;
  stream_positions_.setZero(3 * k);
  if (stream_rolling_) {
    stream_transforms_ = neutral_.transforms;
    // The prior the offline estimate starts from: the map's, without the floor the capture's estimate raised.
    Observability plain;
    slider_observability(space_, zones_, std::max(0.0, options_.min_visibility), &plain, 0.0);
    stream_prior_ = plain.prior;
    stream_sample_.reset(kStreamIdentitySample, k);
    // The capture's frames are the stream's first.
    for (int t = 0; t < frame_count(); ++t)
      if (valid_count_[t] >= 3) stream_sample_.offer(track_.col(t).data(), valid_.data() + static_cast<size_t>(t) * k);
    stream_identity_next_ = std::max(kStreamIdentityFirst, stream_sample_.seen() + 1);
  }
  return Status::Ok();
}

void Session::stream_reestimate_identity() {
  Eigen::MatrixXd track;
  std::vector<unsigned char> valid;
  std::vector<int> count;
  stream_sample_.take(&track, &valid, &count);
  Eigen::VectorXd offset;
  std::vector<double> scales;
  if (!stream_identity_on(track, valid, count, &offset, &scales)) return;  // the offset in use stays
  stream_start_blend(std::move(offset), scales);
}

bool Session::stream_identity_on(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                                 const std::vector<int>& count, Eigen::VectorXd* offset, std::vector<double>* scales) {
  // The offline estimate (identity.h) on the sample as a take of its own, from the capture's neutral transforms.
  Eigen::MatrixXd targets, axes;
  std::vector<Similarity> transforms = stream_transforms_;
  build_actor_targets(track, valid, transforms[0], &targets);
  if (camera_) viewing_directions(track, valid, transforms[0].rotation, &axes);
  IdentityInputs in = identity_inputs(track, valid, count, axes, stream_prior_);
  in.fast.robust_scale = 0.0;  // as offline: the estimate runs before any tracking noise is measured
  IdentityOptions o = identity_options_;
  o.neutral_first = o.neutral_last = -1;
  // A rolling sample that grows and forgets would find a rest run in one re-estimate and lose it in the next, and
  // the neutral would jump between two kinds of estimate under the artist's eyes: the stream keeps kAuto's envelope.
  o.find_rest = false;
  IdentityEstimate est;
  if (!glissoir::estimate_identity(in, o, &transforms, &targets, &est).ok()) return false;
  *offset = std::move(est.offset);
  scales->clear();
  for (const Similarity& t : transforms) scales->push_back(t.scale);
  return true;
}

void Session::stream_start_blend(Eigen::VectorXd offset, const std::vector<double>& scales) {
  ++stream_identity_updates_;
  stream_identity_from_ = identity_;
  stream_identity_to_ = std::move(offset);
  stream_scale_from_.clear();
  stream_scale_to_.clear();
  for (size_t z = 0; z < neutral_.transforms.size() && z < scales.size(); ++z) {
    stream_scale_from_.push_back(neutral_.transforms[z].scale);
    stream_scale_to_.push_back(scales[z]);
  }
  stream_blend_ = kStreamIdentityBlend;
}

Status Session::stream_identity_request(double* out) const {
  if (!stream_request_pending_) return Status::Error(StatusCode::kNotReady, "stream: no identity re-estimate requested");
  const int k = space_.point_count, frames = static_cast<int>(stream_request_count_.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int t = 0; t < frames; ++t)
    for (int i = 0; i < k; ++i)
      for (int c = 0; c < 3; ++c)
        out[(static_cast<size_t>(t) * k + i) * 3 + c] =
            stream_request_valid_[static_cast<size_t>(t) * k + i] ? stream_request_track_(3 * i + c, t) : nan;
  return Status::Ok();
}

Status Session::stream_estimate_identity(const double* sample, int frames, double* out) {
  if (!streaming_ || !stream_rolling_)
    return Status::Error(StatusCode::kNotReady, "stream: no rolling identity (stream_begin with it first)");
  if (frames < 1) return Status::Error(StatusCode::kInvalidArgument, "stream: the identity sample has no frame");
  const int k = space_.point_count;
  Eigen::MatrixXd track = Eigen::MatrixXd::Zero(3 * k, frames);
  std::vector<unsigned char> valid(static_cast<size_t>(k) * frames, 0);
  std::vector<int> count(frames, 0);
  for (int t = 0; t < frames; ++t)
    for (int i = 0; i < k; ++i) {
      const double* x = sample + (static_cast<size_t>(t) * k + i) * 3;
      if (!(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]))) continue;
      track.block<3, 1>(3 * i, t) = Eigen::Vector3d(x[0], x[1], x[2]);
      valid[static_cast<size_t>(t) * k + i] = 1;
      ++count[t];
    }
  Eigen::VectorXd offset;
  std::vector<double> scales;
  if (!stream_identity_on(track, valid, count, &offset, &scales))
    return Status::Error(StatusCode::kNumerical, "stream: the identity estimate on the sample failed");
  std::copy(offset.data(), offset.data() + 3 * k, out);
  for (size_t z = 0; z < neutral_.transforms.size(); ++z) out[3 * k + z] = z < scales.size() ? scales[z] : neutral_.transforms[z].scale;
  return Status::Ok();
}

Status Session::stream_apply_identity(const double* estimate) {
  if (!streaming_ || !stream_rolling_)
    return Status::Error(StatusCode::kNotReady, "stream: no rolling identity (stream_begin with it first)");
  const int k = space_.point_count, z = static_cast<int>(neutral_.transforms.size());
  for (int i = 0; i < 3 * k + z; ++i)
    if (!std::isfinite(estimate[i]) || (i >= 3 * k && !(estimate[i] > 0.0)))
      return Status::Error(StatusCode::kInvalidArgument, "stream: the identity estimate's value " + std::to_string(i) + " is not a finite offset or a positive scale");
  stream_start_blend(Eigen::Map<const Eigen::VectorXd>(estimate, 3 * k), std::vector<double>(estimate + 3 * k, estimate + 3 * k + z));
  stream_request_pending_ = false;
  return Status::Ok();
}

void Session::stream_blend_step() {
  // Linear in the offset, geometric in the scale, over kStreamIdentityBlend frames.
  --stream_blend_;
  const double a = 1.0 - static_cast<double>(stream_blend_) / kStreamIdentityBlend;
  identity_ = stream_identity_from_ + a * (stream_identity_to_ - stream_identity_from_);
  for (size_t z = 0; z < neutral_.transforms.size() && z < stream_scale_to_.size(); ++z)
    neutral_.transforms[z].scale = stream_scale_from_[z] * std::pow(stream_scale_to_[z] / stream_scale_from_[z], a);
  fast_.set_model_offset(identity_);
  if (stream_blend_ == 0) update_actor_neutral();
}

void Session::stream_fit() {
  // (T11) The window in time order, then the model (T7-T8) and its filter's metric (T10).
  const int n = space_.slider_count, w = stream_window_count_;
  Eigen::MatrixXd measured(n, w);
  std::vector<double> share(w);
  const int oldest = w < kStreamWindow ? 0 : stream_window_next_;
  for (int c = 0; c < w; ++c) {
    const int slot = (oldest + c) % kStreamWindow;
    measured.col(c) = stream_window_.col(slot);
    share[c] = stream_share_[slot];
  }
  const DirectionalModel model =
      fit_directional_model(measured, share, stream_hessian_sum_ / stream_hessian_frames_, identity_report_.jitter);
  stream_metric_ = model.filter_metric();
  fast_.set_temporal_metric(stream_metric_);
  ++stream_fits_;
  stream_since_fit_ = 0;
}

Status Session::stream_frame(const float* positions, double* sliders, double* head, StreamFrame* info) {
  if (!streaming_) return Status::Error(StatusCode::kNotReady, "stream: call stream_begin first");
  prepare_fast();  // a no-op unless the options changed since stream_begin
  const int k = space_.point_count, n = space_.slider_count;
  StreamFrame out;
  if (stream_blend_ > 0) stream_blend_step();  // the rolling identity's estimate, blended in (stream_begin)
  // The frame's target, as set_performance and estimate_neutral build a take's (targets.h).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Similarity& whole = neutral_.transforms[0];
  int valid = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < k; ++i) {
    const float* x = positions + 3 * i;
    const bool ok = std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
    stream_valid_[i] = ok ? 1 : 0;
    if (!ok) {
      stream_target_.segment<3>(3 * i).setConstant(nan);
      continue;
    }
    ++valid;
    const Eigen::Vector3d p(x[0], x[1], x[2]);
    centroid += p;
    if (neutral_method_ == NeutralMethod::kActor) {
      stream_target_.segment<3>(3 * i) = whole.scale * whole.rotation * p + whole.translation;
    } else {
      const Similarity& tz = neutral_.transforms[zones_.point_zone[i]];
      stream_target_.segment<3>(3 * i) =
          tz.scale * tz.rotation * (p - neutral_.track_neutral.segment<3>(3 * i)) + space_.neutral.segment<3>(3 * i);
    }
  }
  ++stream_frames_;
  if (stream_rolling_ && valid >= 3) {
    // (The rolling identity, stream_begin.) This frame joins the sample; the estimate it may start is blended in
    // from the next frame on.
    for (int i = 0; i < 3 * k; ++i) stream_positions_[i] = stream_valid_[i / 3] ? positions[i] : 0.0;
    stream_sample_.offer(stream_positions_.data(), stream_valid_.data());
    if (stream_sample_.seen() >= stream_identity_next_ && !stream_request_pending_) {
      if (stream_options_.identity_off_path) {
        // Requested only: the sample as it is now, estimated off the frame path and handed back.
        stream_sample_.take(&stream_request_track_, &stream_request_valid_, &stream_request_count_);
        stream_request_pending_ = true;
        out.identity_requested = true;
      } else {
        stream_reestimate_identity();
      }
      stream_identity_next_ = stream_sample_.seen() + std::min(stream_sample_.seen(), kStreamIdentityMaxGap);
    }
  }
  if (valid == 0) {
    // Held, as a take's empty frame is (solve_range).
    out.held = true;
    std::copy(stream_sliders_.data(), stream_sliders_.data() + n, sliders);
    std::copy(stream_head_.data(), stream_head_.data() + 4, head);
    if (info) *info = out;
    return Status::Ok();
  }
  const double* axis = nullptr;
  if (camera_ && centroid.norm() > 0.0) {
    stream_axis_ = whole.rotation * centroid.normalized();
    axis = stream_axis_.data();
  }
  const bool directional = directional_active();
  const bool anchored = stream_previous_ && smoothness() > 0.0;
  if (directional) {
    // (T6) The frame alone: its measurement y_t for the model's fit (T11).
    stream_measure_ = stream_sliders_;
    const FrameResult alone = fast_.solve_frame(stream_target_.data(), stream_valid_.data(), nullptr,
                                                stream_measure_.data(), 1.0, axis);
    out.iterations += alone.iterations;
    const int slot = stream_window_next_;
    fast_.unbounded_estimate(stream_window_.col(slot).data());
    stream_share_[slot] = static_cast<double>(valid) / k;
    stream_window_next_ = (slot + 1) % kStreamWindow;
    stream_window_count_ = std::min(kStreamWindow, stream_window_count_ + 1);
    stream_hessian_sum_ += fast_.frame_hessian();
    ++stream_hessian_frames_;
    ++stream_since_fit_;
    if (!anchored) {
      out.energy = alone.energy_realigned;
      out.rejected_points = alone.rejected_points;
      stream_sliders_ = stream_measure_;
    }
  }
  if (anchored || !directional) {
    // (T10) against the frame before in the filter's metric, or (T3) in the global one before the first fit; a
    // frame with no frame before is solved alone.
    Eigen::VectorXd previous = stream_sliders_;
    if (directional) {
      stream_sliders_ = stream_measure_;  // the warm start: this frame's own solution alone, its pose (the solver's)
      if (options_.warm_resolve) fast_.warm_start_weights();  // and its robust weights (SolveOptions::warm_resolve)
    }
    const FrameResult r = fast_.solve_frame(stream_target_.data(), stream_valid_.data(),
                                            anchored ? previous.data() : nullptr, stream_sliders_.data(), 1.0, axis);
    out.iterations += r.iterations;
    out.energy = r.energy_realigned;
    out.rejected_points = r.rejected_points;
  }
  out.filtered = anchored && directional && stream_metric_.size() > 0;
  stream_previous_ = true;
  if (directional && stream_window_count_ >= kStreamMinFrames && (stream_fits_ == 0 || stream_since_fit_ >= kStreamRefit))
    stream_fit();
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::Matrix3d(fast_.pose_rotation().transpose())).normalized();
  stream_head_ << q.x(), q.y(), q.z(), q.w();
  std::copy(stream_sliders_.data(), stream_sliders_.data() + n, sliders);
  std::copy(stream_head_.data(), stream_head_.data() + 4, head);
  out.model_fits = stream_fits_;
  out.identity_updates = stream_identity_updates_;
  if (info) *info = out;
  return Status::Ok();
}

Status Session::reference_begin(int first, int count) {
  Status st = need(true, true);
  if (!st.ok()) return st;
  drop_teaching();
  const int p = frame_count();
  if (first < 0 || count < 1 || first + count > p)
    return Status::Error(StatusCode::kInvalidArgument, "reference: frames [" + std::to_string(first) + ", " +
                                                           std::to_string(first + count) + ") are outside the take (" +
                                                           std::to_string(p) + " frames)");
  const int k = space_.point_count;
  reference_first_ = first;
  reference_count_ = count;
  reference_targets_ = targets_.middleCols(first, count);
  // The actor's identity offset, on the target side: Target - delta = f(S) (no whole-face pose in the reference).
  if (identity_.size() == reference_targets_.rows()) reference_targets_.colwise() -= identity_;
  reference_valid_.assign(valid_.begin() + static_cast<size_t>(first) * k,
                          valid_.begin() + static_cast<size_t>(first + count) * k);
  ReferenceOptions ro;
  ro.epsilon = options_.reference_epsilon;
  ro.gamma = options_.reference_gamma;
  ro.realign_every = options_.realign_every;
  ro.realign = options_.realign;
  ro.max_iterations = options_.reference_max_iterations;
  ro.monotone = options_.reference_monotone;
  // The thesis starts from the rest pose.
  Eigen::MatrixXd start(space_.slider_count, count);
  for (int t = 0; t < count; ++t) start.col(t) = space_.rest_values;
  reference_.begin(space_, zones_, reference_targets_, reference_valid_, start, ro);
  return Status::Ok();
}

Status Session::reference_iterate(int n, bool* done) {
  if (reference_count_ == 0) return Status::Error(StatusCode::kNotReady, "reference: call reference_begin first");
  const int before = reference_.iterations();
  *done = reference_.iterate(n);
  iterations_ += reference_.iterations() - before;
  curves_.middleCols(reference_first_, reference_count_) = reference_.sliders();
  {
    // Per-frame energies of the block, for the summary.
    const int k = space_.point_count;
    Eigen::VectorXd f(3 * k);
    for (int c = 0; c < reference_count_; ++c) {
      const int t = reference_first_ + c;
      evaluate_rig(space_, curves_.col(t).data(), f.data());
      double e = 0.0;
      for (int r = 0; r < 3 * k; ++r)
        if (valid_[static_cast<size_t>(t) * k + r / 3])
          e += (reference_targets_(r, c) - f[r]) * (reference_targets_(r, c) - f[r]);
      frame_energy_(0, t) = e;
      solved_[t] = 1;
    }
    // The realigned energy is only known for the block as a whole: spread it by the fixed energies' shares.
    const double fixed_total = frame_energy_.row(0).segment(reference_first_, reference_count_).sum();
    const double realigned_total = reference_.energy_realigned();
    for (int c = 0; c < reference_count_; ++c) {
      const int t = reference_first_ + c;
      frame_energy_(1, t) = fixed_total > 0.0 ? frame_energy_(0, t) * realigned_total / fixed_total : 0.0;
    }
  }
  if (*done) evaluations_ += reference_.energy_evaluations();
  return Status::Ok();
}

Status Session::set_correction_options(const CorrectionOptions& options) {
  if (!(options.threshold > 0.0 && options.threshold <= 1.0) || !(options.width_frames >= 0.0) ||
      !(options.radius_scale > 0.0) ||
      (options.mode != CorrectionMode::kBlend && options.mode != CorrectionMode::kOffset))
    return Status::Error(StatusCode::kInvalidArgument,
                         "corrections: threshold must be in (0, 1], width >= 0 frames, radius scale > 0, mode blend "
                         "(0) or offset (1)");
  corrections_.set_options(options);
  return Status::Ok();
}

Status Session::set_correction(int frame, const double* values) {
  Status st = need(true, true);
  if (!st.ok()) return st;
  return corrections_.set_key(frame, values);
}

Status Session::remove_correction(int frame) {
  if (!corrections_.remove_key(frame))
    return Status::Error(StatusCode::kInvalidArgument, "corrections: no correction at frame " + std::to_string(frame));
  return Status::Ok();
}

Status Session::correction_reach(int index, int* frame, unsigned char* reached) const {
  if (index < 0 || index >= corrections_.key_count())
    return Status::Error(StatusCode::kInvalidArgument, "corrections: no correction number " + std::to_string(index) +
                                                           " (there are " + std::to_string(corrections_.key_count()) + ")");
  const CorrectionKey& key = corrections_.keys()[static_cast<size_t>(index)];
  *frame = key.frame;
  for (Eigen::Index t = 0; t < key.activation.size(); ++t)
    reached[t] = key.activation[t] >= corrections_.options().threshold ? 1 : 0;
  return Status::Ok();
}

void Session::blended_curves(Eigen::MatrixXd* out, Eigen::VectorXd* mask) const {
  out->resize(curves_.rows(), curves_.cols());
  blended_curves(Eigen::Ref<Eigen::MatrixXd>(*out), mask);
}

void Session::blended_curves(Eigen::Ref<Eigen::MatrixXd> out, Eigen::VectorXd* mask) const {
  // Every frame clamped to the sliders' ranges in the blend's own pass (RigSpace::clamp, column by column).
  corrections_.blend(curves_, out, mask, &space_.range_min, &space_.range_max, true);
}

SolveSummary Session::summary() const {
  SolveSummary s;
  for (int t = 0; t < frame_count(); ++t) {
    if (!solved_[t]) continue;
    ++s.frames_solved;
    s.held_frames += held_[t];
    s.energy_fixed += frame_energy_(0, t);
    s.energy_realigned += frame_energy_(1, t);
    s.rejected_points += rejected_[t];
    s.rejected_frames += rejected_[t] > 0 ? 1 : 0;
  }
  s.iterations = iterations_;
  s.energy_evaluations = evaluations_;
  return s;
}

}  // namespace glissoir
