#include "api/glissoir_api.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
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

struct gl_session {
  glissoir::Session session;
  std::string error;
};

namespace {

int report(gl_session* s, const Status& st) {
  s->error = st.ok() ? std::string() : st.message;
  return static_cast<int>(st.code);
}

bool ready(const gl_session* s) { return s->session.frame_count() > 0 && s->session.slider_count() > 0; }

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
  const Eigen::Map<const Eigen::Matrix3Xd> src_m(src, 3, k);
  const Eigen::Map<const Eigen::Matrix3Xd> dst_m(dst, 3, k);
  Eigen::VectorXd w = weights ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(weights, k)) : Eigen::VectorXd();
  SimilarityOptions options;
  options.allow_scale = allow_scale != 0;
  Similarity fit;
  const SimilarityStatus status = glissoir::fit_similarity(src_m, dst_m, w, options, &fit);
  if (status != SimilarityStatus::kOk) return static_cast<int>(status);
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
  return report(s, s->session.set_rig_space(k, n, state_offsets, state_values, state_positions, neutral,
                                            rest_values));
}

int gl_session_set_zones(gl_session* s, int zone_count, const int* point_zone, const char* names,
                         const double* weights) {
  std::vector<std::string> list;
  if (names) {
    std::istringstream in(names);
    std::string line;
    while (std::getline(in, line)) list.push_back(line);
  }
  return report(s, s->session.set_zones(zone_count, point_zone, list, weights));
}

int gl_session_set_performance(gl_session* s, int k, int p, const float* positions) {
  return report(s, s->session.set_performance(k, p, positions));
}

int gl_session_estimate_neutral(gl_session* s, int method) {
  if (method < 0 || method > 4)
    return report(s, Status::Error(glissoir::StatusCode::kInvalidArgument,
                                   "neutral: method " + std::to_string(method) + " is not 0..4"));
  return report(s, s->session.estimate_neutral(static_cast<glissoir::NeutralMethod>(method)));
}

int gl_session_neutral(const gl_session* s, double* track_neutral, double* transforms, double* info) {
  const glissoir::NeutralEstimate& n = s->session.neutral();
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
  return 0;
}

int gl_session_set_solve_options(gl_session* s, int method, int realign_every, double smoothness, double sparsity,
                                 int realign_mode, double zone_max_scale, double zone_max_degrees,
                                 double zone_max_shift, int max_iterations) {
  glissoir::SolveOptions o = s->session.solve_options();
  if (method != 0 && method != 1)
    return report(s, Status::Error(glissoir::StatusCode::kInvalidArgument, "solve options: method must be 0 or 1"));
  if (realign_mode < 0 || realign_mode > 2)
    return report(s, Status::Error(glissoir::StatusCode::kInvalidArgument,
                                   "solve options: realign mode must be 0 (global), 1 (zones) or 2 (global then zones)"));
  if (!(zone_max_scale >= 1.0) || !(zone_max_degrees >= 0.0) || !(zone_max_shift >= 0.0))
    return report(s, Status::Error(glissoir::StatusCode::kInvalidArgument,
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
    return report(s, Status::Error(glissoir::StatusCode::kInvalidArgument,
                                   "reference options: epsilon must be > 0 and max iterations >= 1"));
  glissoir::SolveOptions o = s->session.solve_options();
  o.reference_epsilon = epsilon;
  o.reference_gamma = gamma;
  o.reference_max_iterations = max_iterations;
  o.reference_monotone = monotone != 0;
  return report(s, s->session.set_solve_options(o));
}

int gl_session_solve_range(gl_session* s, int first, int count) {
  return report(s, s->session.solve_range(first, count));
}

int gl_session_smooth_sweep(gl_session* s, int first, int count, int backward, double relaxation) {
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
  if (mode < 0 || mode > 4)
    return report(s, Status::Error(glissoir::StatusCode::kInvalidArgument,
                                   "identity: mode " + std::to_string(mode) + " is not 0..4"));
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
  }
  return code;
}

int gl_session_identity_offset(const gl_session* s, double* out) {
  const Eigen::VectorXd& d = s->session.identity_offset();
  for (Eigen::Index i = 0; i < d.size(); ++i) out[i] = d[i];
  for (Eigen::Index i = d.size(); i < 3 * s->session.point_count(); ++i) out[i] = 0.0;
  return 0;
}

int gl_session_set_prior_options(gl_session* s, double min_visibility) {
  if (!(min_visibility >= 0.0 && min_visibility < 1.0))
    return report(s, Status::Error(glissoir::StatusCode::kInvalidArgument,
                                   "prior options: the visibility threshold must be in [0, 1) (0 turns the prior off)"));
  glissoir::SolveOptions o = s->session.solve_options();
  o.min_visibility = min_visibility;
  return report(s, s->session.set_solve_options(o));
}

int gl_session_slider_visibility(gl_session* s, double* out) {
  if (s->session.slider_count() == 0)
    return report(s, Status::Error(glissoir::StatusCode::kNotReady, "visibility: set the rig space first"));
  const glissoir::Observability& o = s->session.observability();
  const int n = s->session.slider_count();
  for (int j = 0; j < n; ++j) out[j] = o.visibility[j];
  for (int j = 0; j < n; ++j) out[n + 1 + j] = o.peak[j];
  out[n] = s->session.solve_options().min_visibility;
  return 0;
}

int gl_session_reference_begin(gl_session* s, int first, int count) {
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
  if (!ready(s)) return static_cast<int>(glissoir::StatusCode::kNotReady);
  write_curves(s->session.automatic_curves(), out, frame_major);
  return 0;
}

int gl_session_blended_curves(const gl_session* s, double* out, double* mask, int frame_major) {
  if (!ready(s)) return static_cast<int>(glissoir::StatusCode::kNotReady);
  Eigen::MatrixXd c;
  Eigen::VectorXd m;
  s->session.blended_curves(&c, &m);
  write_curves(c, out, frame_major);
  if (mask) Eigen::Map<Eigen::VectorXd>(mask, m.size()) = m;
  return 0;
}

int gl_session_head_rotations(const gl_session* s, double* out) {
  if (!ready(s)) return static_cast<int>(glissoir::StatusCode::kNotReady);
  const Eigen::MatrixXd q = s->session.head_rotations();
  Eigen::Map<Eigen::MatrixXd>(out, 4, q.cols()) = q;
  return 0;
}

int gl_session_frame_energies(const gl_session* s, double* out) {
  if (!ready(s)) return static_cast<int>(glissoir::StatusCode::kNotReady);
  const Eigen::MatrixXd& e = s->session.frame_energies();
  Eigen::Map<Eigen::MatrixXd>(out, e.cols(), 2) = e.transpose();
  return 0;
}

int gl_session_summary(const gl_session* s, double* out) {
  const glissoir::SolveSummary m = s->session.summary();
  out[0] = m.energy_fixed;
  out[1] = m.energy_realigned;
  out[2] = m.frames_solved;
  out[3] = m.held_frames;
  out[4] = static_cast<double>(m.iterations);
  out[5] = static_cast<double>(m.energy_evaluations);
  return 0;
}

int gl_session_targets(const gl_session* s, int frame, double* out) {
  const Eigen::MatrixXd& t = s->session.targets();
  if (frame < 0 || frame >= t.cols()) return static_cast<int>(glissoir::StatusCode::kInvalidArgument);
  Eigen::Map<Eigen::VectorXd>(out, t.rows()) = t.col(frame);
  return 0;
}

int gl_session_evaluate(const gl_session* s, const double* sliders, double* out) {
  if (s->session.slider_count() == 0) return static_cast<int>(glissoir::StatusCode::kNotReady);
  glissoir::evaluate_rig(s->session.rig_space(), sliders, out);
  return 0;
}

int gl_session_set_correction_options(gl_session* s, double threshold, double width_frames, double radius_scale) {
  glissoir::CorrectionOptions o;
  o.threshold = threshold;
  o.width_frames = width_frames;
  o.radius_scale = radius_scale;
  return report(s, s->session.set_correction_options(o));
}

int gl_session_set_correction(gl_session* s, int frame, const double* values) {
  return report(s, s->session.set_correction(frame, values));
}

int gl_session_remove_correction(gl_session* s, int frame) {
  return report(s, s->session.remove_correction(frame));
}

int gl_session_clear_corrections(gl_session* s) {
  s->session.clear_corrections();
  return 0;
}

int gl_session_correction_count(const gl_session* s) { return s->session.correction_count(); }

int gl_session_correction_reach(gl_session* s, int index, int* frame, unsigned char* reached) {
  return report(s, s->session.correction_reach(index, frame, reached));
}

}  // extern "C"
