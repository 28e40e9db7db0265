#include "api/glissoir_api.h"

#include <Eigen/Core>
#include <algorithm>
#include <climits>
#include <cmath>
#include <initializer_list>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "core/session.h"
#include "core/similarity.h"

using glissoir::Similarity;
using glissoir::SimilarityOptions;
using glissoir::SimilarityStatus;
using glissoir::Status;
using glissoir::StatusCode;

struct gl_session {
  glissoir::Session session;
  // The reach method's settings (gl_session_set_teach_reach), used by every gl_session_teach after.
  int teach_neighbours = glissoir::kTeachNeighbours;
  double teach_expression_share = glissoir::kTeachExpressionShare;
  mutable std::string error;  // the queries (const) report their refusals too
};

namespace {

int report(const gl_session* s, const Status& st) {
  s->error = st.ok() ? std::string() : st.message;
  return static_cast<int>(st.code);
}

int refuse(const gl_session* s, StatusCode code, const std::string& message) {
  return report(s, Status::Error(code, message));
}

// The first of the named arrays that is null, as an argument error naming it ("curves: out is null"); Ok if none.
Status nonnull(const char* call, std::initializer_list<std::pair<const char*, const void*>> arrays) {
  for (const auto& a : arrays)
    if (!a.second) return Status::Error(StatusCode::kInvalidArgument, std::string(call) + ": " + a.first + " is null");
  return Status::Ok();
}

// A frame range [first, first + count) whose end overflows an int: refused here, before the core adds them up.
Status range_fits(const char* call, int first, int count) {
  if (static_cast<long long>(first) + count <= INT_MAX) return Status::Ok();
  return Status::Error(StatusCode::kInvalidArgument, std::string(call) + ": frames [" + std::to_string(first) + ", " +
                                                         std::to_string(static_cast<long long>(first) + count) +
                                                         ") are outside the take");
}

// The queries of per-frame results need a rig space and a take; otherwise a kNotReady naming the call.
Status ready(const gl_session* s, const char* call) {
  if (s->session.slider_count() == 0) return Status::Error(StatusCode::kNotReady, std::string(call) + ": set the rig space first");
  if (s->session.frame_count() == 0) return Status::Error(StatusCode::kNotReady, std::string(call) + ": set the performance first");
  return Status::Ok();
}

// c is n by p (column t = frame t): copied as is for frame-major, transposed for slider-major.
void write_curves(const Eigen::MatrixXd& c, double* out, int frame_major) {
  if (frame_major)
    Eigen::Map<Eigen::MatrixXd>(out, c.rows(), c.cols()) = c;
  else
    Eigen::Map<Eigen::MatrixXd>(out, c.cols(), c.rows()) = c.transpose();
}

}  // namespace

extern "C" {

const char* gl_version(void) { return GLISSOIR_VERSION; }

#define GL_STR2(x) #x
#define GL_STR(x) GL_STR2(x)
const char* gl_build_info(void) {
  return GLISSOIR_BUILD " eigen-" GL_STR(EIGEN_WORLD_VERSION) "." GL_STR(EIGEN_MAJOR_VERSION) "." GL_STR(
      EIGEN_MINOR_VERSION);
}

int gl_fit_similarity(const double* src, const double* dst, const double* weights, int k, int allow_scale,
                      double* out) {
  if (k < 0) return 1;
  if (!src || !dst || !out) return 5;
  const Eigen::Map<const Eigen::Matrix3Xd> src_m(src, 3, k);
  const Eigen::Map<const Eigen::Matrix3Xd> dst_m(dst, 3, k);
  Eigen::VectorXd w = weights ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(weights, k)) : Eigen::VectorXd();
  SimilarityOptions options;
  options.allow_scale = allow_scale != 0;
  Similarity fit;
  const SimilarityStatus status = glissoir::fit_similarity(src_m, dst_m, w, options, &fit);
  if (status != SimilarityStatus::kOk) return static_cast<int>(status);
  // NaN / Inf points, or coordinates whose squares overflow (1e300): no fit, rather than a NaN one.
  if (!fit.rotation.allFinite() || !std::isfinite(fit.scale) || !fit.translation.allFinite()) return 6;
  Eigen::Map<Eigen::Matrix3d> rotation_out(out);
  rotation_out = fit.rotation;
  out[9] = fit.scale;
  Eigen::Map<Eigen::Vector3d> translation_out(out + 10);
  translation_out = fit.translation;
  return 0;
}

gl_session* gl_session_create(void) { return new (std::nothrow) gl_session(); }

void gl_session_destroy(gl_session* s) { delete s; }

const char* gl_session_error(const gl_session* s) { return s->error.c_str(); }

const char* gl_session_warnings(const gl_session* s) { return s->session.warnings().c_str(); }

int gl_session_set_rig_space(gl_session* s, int k, int n, const int* state_offsets, const double* state_values,
                             const double* state_positions, const double* neutral, const double* rest_values) {
  const Status st = nonnull("rig space", {{"state_offsets", state_offsets}, {"state_values", state_values},
                                          {"state_positions", state_positions}, {"neutral", neutral},
                                          {"rest_values", rest_values}});
  if (!st.ok()) return report(s, st);
  return report(s, s->session.set_rig_space(k, n, state_offsets, state_values, state_positions, neutral,
                                            rest_values));
}

int gl_session_set_zones(gl_session* s, int zone_count, const int* point_zone, const char* names,
                         const double* weights) {
  if (!point_zone) return refuse(s, StatusCode::kInvalidArgument, "zones: point_zone is null");
  std::vector<std::string> list;
  if (names) {
    std::istringstream in(names);
    std::string line;
    while (std::getline(in, line)) list.push_back(line);
  }
  return report(s, s->session.set_zones(zone_count, point_zone, list, weights));
}

int gl_session_set_performance(gl_session* s, int k, int p, const float* positions) {
  // An empty take has no array to pass (the core names it as empty); any other needs one.
  if (!positions && k > 0 && p > 0) return refuse(s, StatusCode::kInvalidPerformance, "performance: positions is null");
  // The ABI's arrays are int-sized: 3 k p values past INT_MAX cannot have been passed (refused before any read).
  if (k > 0 && p > 0 && 3LL * k * p > INT_MAX)
    return refuse(s, StatusCode::kInvalidPerformance,
                  "performance: " + std::to_string(k) + " points x " + std::to_string(p) + " frames = " +
                      std::to_string(3LL * k * p) + " values, more than the " + std::to_string(INT_MAX) +
                      " an array can hold");
  return report(s, s->session.set_performance(k, p, positions));
}

int gl_session_estimate_neutral(gl_session* s, int method) {
  if (method < 0 || method > 4)
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "neutral: method " + std::to_string(method) + " is not 0..4"));
  return report(s, s->session.estimate_neutral(static_cast<glissoir::NeutralMethod>(method)));
}

int gl_session_neutral(const gl_session* s, double* track_neutral, double* transforms, double* info) {
  const glissoir::NeutralEstimate& n = s->session.neutral();
  // A neutral of an earlier rig space or zones (kept until the next estimate) has other sizes than the caller's.
  if (n.transforms.empty() || n.track_neutral.size() != 3 * s->session.point_count() ||
      static_cast<int>(n.transforms.size()) != s->session.zones().count())
    return refuse(s, StatusCode::kNotReady, "neutral: estimate the neutral first (none for this rig space and zones)");
  if (track_neutral)
    for (Eigen::Index i = 0; i < n.track_neutral.size(); ++i) track_neutral[i] = n.track_neutral[i];
  if (transforms)
    for (size_t z = 0; z < n.transforms.size(); ++z) {
      Eigen::Map<Eigen::Matrix3d>(transforms + 13 * z) = n.transforms[z].rotation;
      transforms[13 * z + 9] = n.transforms[z].scale;
      Eigen::Map<Eigen::Vector3d>(transforms + 13 * z + 10) = n.transforms[z].translation;
    }
  if (info) {
    info[0] = n.iterations;
    info[1] = n.distance;
    info[2] = n.sigmas.empty() ? 0.0 : n.sigmas[0];
    info[3] = static_cast<double>(n.transforms.size());
  }
  return report(s, Status::Ok());
}

int gl_session_set_solve_options(gl_session* s, int method, int realign_every, double smoothness, double sparsity,
                                 int realign_mode, double zone_max_scale, double zone_max_degrees,
                                 double zone_max_shift, int max_iterations) {
  glissoir::SolveOptions o = s->session.solve_options();
  if (method != 0 && method != 1)
    return report(s, Status::Error(StatusCode::kInvalidArgument, "solve options: method must be 0 or 1"));
  if (realign_mode < 0 || realign_mode > 2)
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "solve options: realign mode must be 0 (global), 1 (zones) or 2 (global then zones)"));
  if (!(zone_max_scale >= 1.0) || !(zone_max_degrees >= 0.0) || !(zone_max_shift >= 0.0))
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "solve options: zone scale bound must be >= 1, rotation and shift bounds >= 0"));
  o.method = static_cast<glissoir::SolveMethod>(method);
  o.realign_every = realign_every;
  o.smoothness = smoothness;
  o.sparsity = sparsity;
  o.realign.mode = static_cast<glissoir::RealignMode>(realign_mode);
  o.realign.zone.min_scale = 1.0 / zone_max_scale;
  o.realign.zone.max_scale = zone_max_scale;
  // A zero bound means "fixed" here (no rotation / no shift), not "unbounded" as in SimilarityOptions.
  o.realign.zone.max_rotation = std::max(1e-12, zone_max_degrees * 3.14159265358979323846 / 180.0);
  o.realign.zone.max_shift = std::max(1e-12, zone_max_shift);
  o.max_iterations = max_iterations;
  return report(s, s->session.set_solve_options(o));
}

int gl_session_set_reference_options(gl_session* s, double epsilon, double gamma, int max_iterations, int monotone) {
  if (!(epsilon > 0.0) || max_iterations < 1)
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "reference options: epsilon must be > 0 and max iterations >= 1"));
  glissoir::SolveOptions o = s->session.solve_options();
  o.reference_epsilon = epsilon;
  o.reference_gamma = gamma;
  o.reference_max_iterations = max_iterations;
  o.reference_monotone = monotone != 0;
  return report(s, s->session.set_solve_options(o));
}

int gl_session_solve_range(gl_session* s, int first, int count) {
  const Status st = range_fits("solve", first, count);
  if (!st.ok()) return report(s, st);
  return report(s, s->session.solve_range(first, count));
}

int gl_session_smooth_sweep(gl_session* s, int first, int count, int backward, double relaxation) {
  const Status st = range_fits("smooth sweep", first, count);
  if (!st.ok()) return report(s, st);
  return report(s, s->session.smooth_sweep(first, count, backward != 0, relaxation));
}

double gl_session_smoothness(const gl_session* s) { return s->session.smoothness(); }

int gl_session_refine_neutral(gl_session* s, double* shift) {
  double moved = 0.0;
  const int code = report(s, s->session.refine_neutral(&moved));
  if (shift) *shift = moved;
  return code;
}

int gl_session_estimate_identity(gl_session* s, int mode, int rounds, int max_sample_frames, double quantile,
                                 double smooth_width, int neutral_first, int neutral_last, double* out) {
  if (mode < 0 || mode > 6 || mode == 5)
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "identity: mode " + std::to_string(mode) + " is not 0..4 or 6"));
  glissoir::IdentityOptions o;  // a negative tuning value keeps the core's default (core/identity.h)
  o.mode = static_cast<glissoir::IdentityMode>(mode);
  if (rounds >= 0) o.rounds = rounds;
  if (max_sample_frames >= 0) o.max_sample_frames = max_sample_frames;
  if (quantile >= 0.0) o.envelope_quantile = quantile;
  if (smooth_width >= 0.0) o.smooth_width = smooth_width;
  o.neutral_first = neutral_first;
  o.neutral_last = neutral_last;
  glissoir::IdentityReport r;
  const int code = report(s, s->session.estimate_identity(o, &r));
  if (code == 0 && out) {
    out[0] = static_cast<double>(r.mode);
    out[1] = r.sample_frames;
    out[2] = r.rounds;
    out[3] = r.offset_rms;
    out[4] = r.energy_start;
    out[5] = r.energy_end;
    out[6] = r.noise;
    out[7] = r.prior_scale;
    out[8] = r.smoothness;
    out[9] = r.jitter;
    out[10] = r.mismatch;
    out[11] = r.min_visibility;
  }
  return code;
}

int gl_session_identity_offset(const gl_session* s, double* out) {
  if (!out) return refuse(s, StatusCode::kInvalidArgument, "identity offset: out is null");
  const Eigen::VectorXd& d = s->session.identity_offset();
  const Eigen::Index size = 3 * static_cast<Eigen::Index>(s->session.point_count());
  // An offset of an earlier rig space (other points) is no offset of this one: zeros.
  for (Eigen::Index i = 0; i < size; ++i) out[i] = d.size() == size ? d[i] : 0.0;
  return report(s, Status::Ok());
}

int gl_session_identity_rest_frames(const gl_session* s, int zones, double* out) {
  if (!out && zones > 0) return refuse(s, StatusCode::kInvalidArgument, "identity rest frames: out is null");
  const glissoir::IdentityReport& r = s->session.identity_report();
  const int z_count = s->session.zones().count();
  if (zones != z_count)
    return refuse(s, StatusCode::kInvalidArgument, "identity rest frames: the session has " + std::to_string(z_count) +
                                                       " zones, not " + std::to_string(zones));
  for (int z = 0; z < z_count; ++z) {
    const bool known = static_cast<size_t>(z) < r.rest_first.size();
    out[2 * z] = known ? r.rest_first[static_cast<size_t>(z)] : -1.0;
    out[2 * z + 1] = known ? r.rest_last[static_cast<size_t>(z)] : -1.0;
  }
  return report(s, Status::Ok());
}

int gl_session_set_prior_options(gl_session* s, double min_visibility) {
  if (!(min_visibility >= 0.0 && min_visibility < 1.0))
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "prior options: the visibility threshold must be in [0, 1) (0 turns the prior off)"));
  glissoir::SolveOptions o = s->session.solve_options();
  o.min_visibility = min_visibility;
  return report(s, s->session.set_solve_options(o));
}

namespace {
// A solve option that is on or off (1 / 0), named in the message for any other value.
int set_solve_flag(gl_session* s, int on, const char* what, bool glissoir::SolveOptions::*flag) {
  if (on != 0 && on != 1)
    return report(s, Status::Error(StatusCode::kInvalidArgument, std::string(what) + ": on must be 0 or 1 (got " + std::to_string(on) + ")"));
  glissoir::SolveOptions o = s->session.solve_options();
  o.*flag = on == 1;
  return report(s, s->session.set_solve_options(o));
}
}  // namespace

int gl_session_set_robust(gl_session* s, int on) { return set_solve_flag(s, on, "robust", &glissoir::SolveOptions::robust); }

int gl_session_set_warm_resolve(gl_session* s, int on) {
  return set_solve_flag(s, on, "warm resolve", &glissoir::SolveOptions::warm_resolve);
}

double gl_session_robust_scale(const gl_session* s) { return s->session.robust_scale(); }

int gl_session_set_temporal(gl_session* s, int model) {
  if (model < 0 || model > 2)
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "temporal: the model must be 0 (global), 1 (directional) or 2 (coupled) (got " +
                                       std::to_string(model) + ")"));
  glissoir::SolveOptions o = s->session.solve_options();
  o.temporal = static_cast<glissoir::TemporalModel>(model);
  return report(s, s->session.set_solve_options(o));
}

int gl_session_stream_begin(gl_session* s, int rolling_identity) {
  if (rolling_identity < 0 || rolling_identity > 2)
    return refuse(s, StatusCode::kInvalidArgument,
                  "stream: rolling identity must be 0, 1 or 2 (got " + std::to_string(rolling_identity) + ")");
  glissoir::StreamOptions o;
  o.rolling_identity = rolling_identity != 0;
  o.identity_off_path = rolling_identity == 2;
  return report(s, s->session.stream_begin(o));
}

int gl_session_stream_identity_request_frames(const gl_session* s) { return s->session.stream_identity_request_frames(); }

int gl_session_stream_identity_request(gl_session* s, double* out) {
  if (!out) return refuse(s, StatusCode::kInvalidArgument, "stream: out is null");
  return report(s, s->session.stream_identity_request(out));
}

int gl_session_stream_identity_estimate_size(const gl_session* s) { return s->session.stream_identity_estimate_size(); }

int gl_session_stream_estimate_identity(gl_session* s, const double* sample, int frames, double* out) {
  if (!sample) return refuse(s, StatusCode::kInvalidArgument, "stream: the identity sample is null");
  if (!out) return refuse(s, StatusCode::kInvalidArgument, "stream: out is null");
  return report(s, s->session.stream_estimate_identity(sample, frames, out));
}

int gl_session_stream_apply_identity(gl_session* s, const double* estimate) {
  if (!estimate) return refuse(s, StatusCode::kInvalidArgument, "stream: the identity estimate is null");
  return report(s, s->session.stream_apply_identity(estimate));
}

int gl_session_stream_frame(gl_session* s, const float* positions, double* out) {
  if (!positions) return refuse(s, StatusCode::kInvalidArgument, "stream: positions is null");
  if (!out) return refuse(s, StatusCode::kInvalidArgument, "stream: out is null");
  const int n = s->session.slider_count();
  glissoir::Session::StreamFrame info;
  std::vector<double> sliders(static_cast<size_t>(n)), head(4);
  const int code = report(s, s->session.stream_frame(positions, sliders.data(), head.data(), &info));
  if (code != 0) return code;
  std::copy(sliders.begin(), sliders.end(), out);
  std::copy(head.begin(), head.end(), out + n);
  double* extra = out + n + 4;
  extra[0] = info.held ? 1.0 : 0.0;
  extra[1] = info.filtered ? 1.0 : 0.0;
  extra[2] = info.energy;
  extra[3] = info.rejected_points;
  extra[4] = info.iterations;
  extra[5] = info.model_fits;
  extra[6] = info.identity_updates;
  extra[7] = info.identity_requested ? 1.0 : 0.0;
  return 0;
}

int gl_session_smooth_take(gl_session* s) { return report(s, s->session.smooth_take()); }

int gl_session_temporal_model(const gl_session* s, double* out) {
  if (!out) return refuse(s, StatusCode::kInvalidArgument, "temporal model: out is null");
  const glissoir::DirectionalModel& m = s->session.directional_model();
  std::fill(out, out + 5, 0.0);
  const int n = static_cast<int>(m.process.size());
  if (n > 0) {
    std::vector<double> reach(n);
    for (int k = 0; k < n; ++k) reach[k] = m.reach(k);
    std::sort(reach.begin(), reach.end());
    out[0] = 1.0;
    out[1] = n;
    out[2] = reach.front();
    out[3] = reach[n / 2];
    out[4] = reach.back();
  }
  return report(s, Status::Ok());
}

int gl_session_rejected_points(const gl_session* s, int* out) {
  Status st = nonnull("rejected points", {{"out", out}});
  if (st.ok()) st = ready(s, "rejected points");
  if (!st.ok()) return report(s, st);
  const std::vector<int>& r = s->session.rejected_points();
  std::copy(r.begin(), r.end(), out);
  return report(s, Status::Ok());
}

int gl_session_set_camera(gl_session* s, int present, double depth_weight) {
  if (!(depth_weight > 0.0 && depth_weight <= 1.0))
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "camera: the depth weight must be in (0, 1] (1: depth weighed as the picture)"));
  glissoir::SolveOptions o = s->session.solve_options();
  o.depth_weight = depth_weight;
  Status st = s->session.set_solve_options(o);
  if (st.ok()) st = s->session.set_camera(present != 0);
  return report(s, st);
}

int gl_session_slider_visibility(gl_session* s, double* out) {
  if (!out) return refuse(s, StatusCode::kInvalidArgument, "visibility: out is null");
  if (s->session.slider_count() == 0)
    return report(s, Status::Error(StatusCode::kNotReady, "visibility: set the rig space first"));
  const glissoir::Observability& o = s->session.observability();
  const int n = s->session.slider_count();
  for (int j = 0; j < n; ++j) out[j] = o.visibility[j];
  for (int j = 0; j < n; ++j) out[n + 1 + j] = o.peak[j];
  for (int j = 0; j < n; ++j) out[2 * n + 1 + j] = 0.0;
  for (int j : o.unseen) out[2 * n + 1 + j] = 1.0;
  out[n] = s->session.solve_options().min_visibility;
  return report(s, Status::Ok());
}

int gl_session_reference_begin(gl_session* s, int first, int count) {
  const Status st = range_fits("reference", first, count);
  if (!st.ok()) return report(s, st);
  return report(s, s->session.reference_begin(first, count));
}

int gl_session_reference_iterate(gl_session* s, int n, int* done) {
  bool d = false;
  const int code = report(s, s->session.reference_iterate(n, &d));
  if (done) *done = d ? 1 : 0;
  return code;
}

int gl_session_point_count(const gl_session* s) { return s->session.point_count(); }
int gl_session_slider_count(const gl_session* s) { return s->session.slider_count(); }
int gl_session_frame_count(const gl_session* s) { return s->session.frame_count(); }

int gl_session_curves(const gl_session* s, double* out, int frame_major) {
  Status st = nonnull("curves", {{"out", out}});
  if (st.ok()) st = ready(s, "curves");
  if (!st.ok()) return report(s, st);
  write_curves(s->session.automatic_curves(), out, frame_major);
  return report(s, Status::Ok());
}

int gl_session_blended_curves(const gl_session* s, double* out, double* mask, int frame_major) {
  Status st = nonnull("blended curves", {{"out", out}});
  if (st.ok()) st = ready(s, "blended curves");
  if (!st.ok()) return report(s, st);
  Eigen::VectorXd m;
  if (frame_major) {
    // Frame-major is the session's own layout (N x P, column-major): blended straight into the caller's buffer.
    s->session.blended_curves(Eigen::Map<Eigen::MatrixXd>(out, s->session.automatic_curves().rows(), s->session.automatic_curves().cols()), &m);
  } else {
    Eigen::MatrixXd c;
    s->session.blended_curves(&c, &m);
    write_curves(c, out, frame_major);
  }
  if (mask) Eigen::Map<Eigen::VectorXd>(mask, m.size()) = m;
  return report(s, Status::Ok());
}

int gl_session_head_rotations(const gl_session* s, double* out) {
  Status st = nonnull("head rotations", {{"out", out}});
  if (st.ok()) st = ready(s, "head rotations");
  if (!st.ok()) return report(s, st);
  const Eigen::MatrixXd q = s->session.head_rotations();
  Eigen::Map<Eigen::MatrixXd>(out, 4, q.cols()) = q;
  return report(s, Status::Ok());
}

int gl_session_frame_energies(const gl_session* s, double* out) {
  Status st = nonnull("frame energies", {{"out", out}});
  if (st.ok()) st = ready(s, "frame energies");
  if (!st.ok()) return report(s, st);
  const Eigen::MatrixXd& e = s->session.frame_energies();
  Eigen::Map<Eigen::MatrixXd>(out, e.cols(), 2) = e.transpose();
  return report(s, Status::Ok());
}

int gl_session_summary(const gl_session* s, double* out) {
  if (!out) return refuse(s, StatusCode::kInvalidArgument, "summary: out is null");
  const glissoir::SolveSummary m = s->session.summary();
  out[0] = m.energy_fixed;
  out[1] = m.energy_realigned;
  out[2] = m.frames_solved;
  out[3] = m.held_frames;
  out[4] = static_cast<double>(m.iterations);
  out[5] = static_cast<double>(m.energy_evaluations);
  return report(s, Status::Ok());
}

int gl_session_targets(const gl_session* s, int frame, double* out) {
  Status st = nonnull("targets", {{"out", out}});
  if (st.ok()) st = ready(s, "targets");
  if (!st.ok()) return report(s, st);
  const Eigen::MatrixXd& t = s->session.targets();
  // Targets of an earlier rig space or take (kept until the next neutral estimate) are not this take's.
  if (t.rows() != 3 * s->session.point_count() || t.cols() != s->session.frame_count())
    return refuse(s, StatusCode::kNotReady, "targets: estimate the neutral of this take first");
  if (frame < 0 || frame >= t.cols())
    return refuse(s, StatusCode::kInvalidArgument, "targets: frame " + std::to_string(frame) +
                                                       " is outside the take (frames 0-" + std::to_string(t.cols() - 1) + ")");
  Eigen::Map<Eigen::VectorXd>(out, t.rows()) = t.col(frame);
  return report(s, Status::Ok());
}

int gl_session_evaluate(const gl_session* s, const double* sliders, double* out) {
  Status st = nonnull("evaluate", {{"sliders", sliders}, {"out", out}});
  if (st.ok() && s->session.slider_count() == 0) st = Status::Error(StatusCode::kNotReady, "evaluate: set the rig space first");
  if (!st.ok()) return report(s, st);
  glissoir::evaluate_rig(s->session.rig_space(), sliders, out);
  return report(s, Status::Ok());
}

int gl_session_set_correction_options(gl_session* s, double threshold, double width_frames, double radius_scale) {
  glissoir::CorrectionOptions o = s->session.correction_options();  // keeps the mode
  o.threshold = threshold;
  o.width_frames = width_frames;
  o.radius_scale = radius_scale;
  return report(s, s->session.set_correction_options(o));
}

int gl_session_set_correction_mode(gl_session* s, int mode) {
  if (mode != 0 && mode != 1)
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "corrections: mode must be 0 (blend) or 1 (offset), got " + std::to_string(mode)));
  glissoir::CorrectionOptions o = s->session.correction_options();
  o.mode = static_cast<glissoir::CorrectionMode>(mode);
  return report(s, s->session.set_correction_options(o));
}

int gl_session_set_correction(gl_session* s, int frame, const double* values) {
  if (!values) return refuse(s, StatusCode::kInvalidArgument, "corrections: values is null");
  return report(s, s->session.set_correction(frame, values));
}

int gl_session_remove_correction(gl_session* s, int frame) {
  return report(s, s->session.remove_correction(frame));
}

int gl_session_clear_corrections(gl_session* s) {
  s->session.clear_corrections();
  return report(s, Status::Ok());
}

int gl_session_correction_count(const gl_session* s) { return s->session.correction_count(); }

double gl_session_correction_checksum(const gl_session* s) { return s->session.correction_checksum(); }

int gl_session_teach(gl_session* s, int mode, double prior_weight, double* out) {
  if (mode < 0 || mode > 4)
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "teach: mode must be 0 (off), 1 (points), 2 (sliders), 3 (reach) or 4 (split), got " + std::to_string(mode)));
  glissoir::TeachOptions o;
  o.mode = static_cast<glissoir::TeachMode>(mode);
  o.neighbours = s->teach_neighbours;
  o.expression_share = s->teach_expression_share;
  if (prior_weight >= 0.0) o.prior_weight = prior_weight;
  else if (!(prior_weight < 0.0))
    return report(s, Status::Error(StatusCode::kInvalidArgument, "teach: the prior weight is not a number"));
  glissoir::TeachReport r;
  bool resolve = false;
  const int code = report(s, s->session.teach(o, &r, &resolve));
  if (code == 0 && out) {
    out[0] = r.keys;
    out[1] = r.offset_change;
    out[2] = r.key_fit_before;
    out[3] = r.key_fit_after;
    out[4] = resolve ? 1.0 : 0.0;
  }
  return code;
}

int gl_session_set_teach_reach(gl_session* s, int neighbours, double expression_share) {
  if (neighbours < 0 || neighbours > 1000 || !(expression_share >= 0.0) || !std::isfinite(expression_share))
    return report(s, Status::Error(StatusCode::kInvalidArgument,
                                   "teach reach: neighbours must be 0..1000 (got " + std::to_string(neighbours) +
                                       ") and the expression share a number >= 0"));
  s->teach_neighbours = neighbours;
  s->teach_expression_share = expression_share;
  return report(s, Status::Ok());
}

int gl_session_resolve_range(gl_session* s, int first, int count) {
  const Status st = range_fits("re-solve", first, count);
  if (!st.ok()) return report(s, st);
  return report(s, s->session.resolve_range(first, count));
}

int gl_session_set_resolve_part(gl_session* s, int first, int count) {
  const Status st = range_fits("re-solve part", first, count);
  if (!st.ok()) return report(s, st);
  return report(s, s->session.set_resolve_part(first, count));
}

int gl_session_frame_state_size(const gl_session* s) { return s ? s->session.frame_state_size() : 0; }

int gl_session_frame_state(gl_session* s, int first, int count, double* out) {
  Status st = nonnull("frame state", {{"out", out}});
  if (st.ok()) st = range_fits("frame state", first, count);
  if (!st.ok()) return report(s, st);
  return report(s, s->session.frame_state(first, count, out));
}

int gl_session_set_frame_state(gl_session* s, int first, int count, const double* in, double iterations) {
  Status st = nonnull("frame state", {{"in", in}});
  if (st.ok()) st = range_fits("frame state", first, count);
  if (st.ok() && !(iterations >= 0.0 && iterations < 9e15))
    st = Status::Error(StatusCode::kInvalidArgument, "frame state: iterations must be a count >= 0");
  if (!st.ok()) return report(s, st);
  return report(s, s->session.set_frame_state(first, count, in, static_cast<long long>(iterations)));
}

int gl_session_fit_residuals(gl_session* s, int blended, double* out) {
  Status st = nonnull("fit residuals", {{"out", out}});
  if (st.ok()) st = ready(s, "fit residuals");
  if (!st.ok()) return report(s, st);
  Eigen::VectorXd residuals;
  if (blended) {
    Eigen::MatrixXd curves;
    s->session.blended_curves(&curves, nullptr);
    s->session.fit_residuals(curves, &residuals);
  } else {
    s->session.fit_residuals(s->session.automatic_curves(), &residuals);
  }
  std::copy(residuals.data(), residuals.data() + residuals.size(), out);
  return report(s, Status::Ok());
}

int gl_session_correction_reach(gl_session* s, int index, int* frame, unsigned char* reached) {
  const Status st = nonnull("corrections", {{"frame", frame}, {"reached", reached}});
  if (!st.ok()) return report(s, st);
  return report(s, s->session.correction_reach(index, frame, reached));
}

}  // extern "C"
