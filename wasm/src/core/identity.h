// The actor's identity (beyond the thesis; METHOD.md "The actor is not the rig"). The model of frame t is
//   Pose_t(Track_t) = Neutral_rig + delta + sum_j (g(A[j], B[j], S_tj) - Neutral_rig)
// with Pose_t the whole-face rigid pose the fast solve estimates jointly with the sliders (fast_solver.h), one
// similarity for the whole take mapping the track into rig units (the rig's neutral mapped into the track's
// space, neutral kActor), and delta (3K, rig units) the actor's identity offset: how the actor's neutral face
// differs from the rig's. Every thesis neutral averages frames of the take and so carries the take's average
// expression; here no neutral frame is needed. delta is estimated on a sample of the take, iterating with the solve:
//  - the residual part: the mean over frames of what the solve leaves unexplained (brought back through each
//    frame's pose), which no slider can explain;
//  - the part along the sliders: a constant expression and a different face look the same from the points, so a
//    prior decides. kEnvelope (METHOD.md's lower envelope) assumes the actor relaxes every slider at some frame:
//    each slider's low quantile over the take moves into delta. kSmooth uses what faces are: identity
//    differences are smooth and large-scale, expression deltas local. Of the shifts m (one per slider, within
//    what keeps every frame's sliders in range) it takes the one that makes delta + J m smoothest over the face:
//    min ||(I - G)(delta + J m)||^2, G a Gaussian smoother over the rig's neutral points (smooth_width x the
//    face's RMS radius), a small box QP. Where the actor is the rig, delta = 0 is already smoothest and stays.
//  - kAuto (default) decides from the take alone: after the take's scale and one residual round, an unexplained
//    offset under kAutoOffsetThreshold of the face's radius means the actor is the rig (kNone: the rig's own
//    neutral, exact on a clean take); otherwise kEnvelope. With neutral frames marked by the user, delta is their
//    mean shape instead, and residual rounds refine the rest.
// docs/solver.md gives the figures each mode measured.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rig_space.h"

namespace glissoir {

enum class IdentityMode { kNone = 0, kResidual = 1, kEnvelope = 2, kSmooth = 3, kAuto = 4 };

struct IdentityOptions {
  IdentityMode mode = IdentityMode::kAuto;
  int rounds = 8;                 // solve / update rounds on the sample, at most (they stop once converged)
  int max_sample_frames = 250;    // frames the estimation solves per round (evenly spread over the take)
  double envelope_quantile = 0.02;  // kEnvelope: the "minimum" of a slider over the take, robust to noise
  double smooth_width = 0.35;     // kSmooth: Gaussian width, x the face's RMS radius
  int neutral_first = -1;         // frames [first, last] the user marked as the actor's neutral (-1: none)
  int neutral_last = -1;
};

struct IdentityReport {
  IdentityMode mode = IdentityMode::kNone;  // what ran (kAuto resolved)
  int sample_frames = 0;
  int rounds = 0;
  double offset_rms = 0.0;        // RMS of delta over the points, rig units
  double energy_start = 0.0;      // fixed-target energy of the sample on the rig's own neutral
  double energy_end = 0.0;        // and with delta
  double noise = 0.0;             // RMS residual per coordinate after the estimate, rig units
  double prior_scale = 1.0;       // share of the observability prior the solve applies
  double jitter = 0.0;            // the residual's frame-to-frame change per coordinate, rig units: the tracking noise
  double smoothness = 0.0;        // smoothness_for_noise(jitter): what an automatic smoothness solves with
  double mismatch = 0.0;          // what the model misses of the actor: sqrt(noise^2 - jitter^2), rig units
  double min_visibility = 0.0;    // the observability threshold the solve applies after this estimate
};

// The rounds stop once the take's scale moves by less than this (relative) and the offset by less than this
// fraction of the face's RMS radius in a round.
constexpr double kIdentityTolerance = 1e-4;
// kAuto: an unexplained offset below this fraction of the face's RMS radius means the actor is the rig.
constexpr double kAutoOffsetThreshold = 0.01;
// The observability prior applies in full once the residual noise (or the identity offset) reaches this fraction
// of the face's RMS radius, and as its square below it.
constexpr double kPriorNoiseLevel = 0.005;
// The visibility threshold after the identity estimate: at least the RMS of what the model still misses of the
// actor (the residual less its white part), as a fraction of the face's RMS radius, times this. 1: a combination
// whose full-range move is smaller than the mismatch is not measured (docs/solver.md gives the figures).
constexpr double kVisibilityPerMismatch = 1.0;

// Smoothing from the tracking noise (beyond the thesis; SolveOptions::smoothness < 0, the app's and the CLI's
// default). Noise on the points comes back as jitter on the sliders the map sees least; the temporal prior
// (fast_solver.h, W_s) removes it but lags fast motion (a blink), so its weight follows the tracking noise
// (Session::tracking_jitter: the residual's frame-to-frame change), in units of kPriorNoiseLevel x the face's
// radius: none below kSmoothNoiseFloor (a clean take keeps its exact solve), then kSmoothPerNoiseLevel per unit, at
// most kMaxAutoSmoothness. docs/solver.md ("Smoothing") gives the figures it was chosen on: facecap's take with
// 0.15-0.7% of the face's width of noise, and the cases where the actor is not the rig.
constexpr double kSmoothNoiseFloor = 0.2;
constexpr double kSmoothPerNoiseLevel = 0.08;
constexpr double kMaxAutoSmoothness = 0.3;
double smoothness_for_noise(double noise, double face);

const char* identity_mode_name(IdentityMode mode);

// Row-normalised Gaussian smoother over the rig's neutral points (K by K), width sigma in rig units.
Eigen::MatrixXd face_smoother(const Eigen::VectorXd& neutral, double sigma);

// The shift m (N) along the sliders that makes delta + J m smoothest: min ||(I - G)(delta + J m)||^2 +
// ridge ||J m||^2 subject to lo <= m <= hi. jac: 3K by N slopes; smoother: K by K (face_smoother).
Eigen::VectorXd smoothest_shift(const Eigen::VectorXd& delta, const Eigen::MatrixXd& jac, const Eigen::MatrixXd& smoother,
                                const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);

}  // namespace glissoir
