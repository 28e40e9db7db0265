// The actor's identity (beyond the thesis; METHOD.md "The actor is not the rig"). The model of frame t is
//   Pose_t(Track_t) = Neutral_rig + delta + sum_j (g(A[j], B[j], S_tj) - Neutral_rig)
// with Pose_t the whole-face rigid pose the fast solve estimates jointly with the sliders (fast_solver.h), one
// similarity for the whole take mapping the track into rig units (the rig's neutral mapped into the track's
// space, neutral kActor), and delta (3K, rig units) the actor's identity offset: how the actor's neutral face
// differs from the rig's. Every thesis neutral averages frames of the take and so carries the take's average
// expression; here no neutral frame is needed. delta is estimated on a sample of the take, iterating with the solve:
//  - the residual part: the mean over frames of what the solve leaves unexplained (brought back through each
//    frame's pose), which no slider can explain (residual_share < 1: over the sample's least expressive frames
//    only; at an expressive frame the residual also holds what the rig's expression cannot make of the actor's);

//  - the part along the sliders: a constant expression and a different face look the same from the points, so a
//    prior decides. kEnvelope (METHOD.md's lower envelope) assumes the actor relaxes every slider at some frame:
//    each slider's low quantile over the take moves into delta. kSmooth uses what faces are: identity
//    differences are smooth and large-scale, expression deltas local. Of the shifts m (one per slider, within
//    what keeps every frame's sliders in range) it takes the one that makes delta + J m smoothest over the face:
//    min ||(I - G)(delta + J m)||^2, G a Gaussian smoother over the rig's neutral points (smooth_width x the
//    face's RMS radius), a small box QP. Where the actor is the rig, delta = 0 is already smoothest and stays.
//  - kRest finds the actor's rest in the take instead: runs of consecutive sample frames are tried as the neutral,
//    and each zone takes the run from which the other frames are best explained by the rig's expressions within
//    their ranges (identity.cpp rest_frames); their shape is the offset, taken as marked neutral frames are.
//  - kAuto (default) decides from the take alone: after the take's scale and one residual round, an unexplained
//    offset under kAutoOffsetThreshold of the face's radius means the actor is the rig (kNone: the rig's own
//    neutral, exact on a clean take); otherwise kRest where a run of the take is a rest as good as the envelope on
//    every zone (kRestExistsRatio), else kEnvelope. With neutral frames marked by the user, delta is their
//    mean shape instead, and residual rounds refine the rest.
// docs/solver.md gives the figures each mode measured.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/fast_solver.h"
#include "core/rig_space.h"
#include "core/similarity.h"
#include "core/status.h"
#include "core/zones.h"

namespace glissoir {

// kNeutralFrames is reported, never asked: kAuto with neutral frames marked, their shape taken as it is.
// kRest: the actor's rest found in the take, zone by zone (identity.cpp rest_frames): a named option, and kAuto's
// choice where the take holds a rest (kRestExistsRatio; docs/tracking.md "Rest frames found from the take").
enum class IdentityMode { kNone = 0, kResidual = 1, kEnvelope = 2, kSmooth = 3, kAuto = 4, kNeutralFrames = 5, kRest = 6 };

struct IdentityOptions {
  IdentityMode mode = IdentityMode::kAuto;
  int rounds = 8;                 // solve / update rounds on the sample, at most (they stop once converged)
  int max_sample_frames = 250;    // frames the estimation solves per round (evenly spread over the take)
  double envelope_quantile = 0.02;  // kEnvelope: the "minimum" of a slider over the take, robust to noise
  double smooth_width = 0.35;     // kSmooth: Gaussian width, x the face's RMS radius
  // The residual part from the sample's least expressive frames: the share of the sample, ranked once (on the
  // offset the rounds start from) by how far the solve moved the points from the model's neutral, whose residual is
  // averaged. 1 (the default): every frame. Measured at 0.25 on issue 27's clips and not taken (docs/tracking.md
  // "Why a smile reads as a pucker").
  double residual_share = 1.0;
  // kRest: the runs of consecutive sample frames tried as each zone's rest (identity.cpp rest_frames).
  int rest_windows = 8;
  double rest_radius = 0.5;       // kRest: a zone is judged on the points within this radius of its centre, x the face's RMS radius
  // kAuto: ask the take whether it holds a rest and take it (kRestExistsRatio); false keeps the envelope (the live
  // stream's rolling re-estimates, session.cpp stream_identity_on).
  bool find_rest = true;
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
  // kRest: per zone (Zones order), the first and last frame of the take in the run taken as its rest (the sample's
  // frames in that run); empty in the other modes. What the solve took as the actor's face, shown to the user, who
  // may mark a neutral instead (docs/solver.md "Rest frames").
  std::vector<int> rest_first, rest_last;
};

// The rounds stop once the take's scale moves by less than this (relative) and the offset by less than this
// fraction of the face's RMS radius in a round.
constexpr double kIdentityTolerance = 1e-4;
// kAuto: an unexplained offset below this fraction of the face's RMS radius means the actor is the rig.
constexpr double kAutoOffsetThreshold = 0.01;
// kRest (identity.cpp rest_frames): a candidate rest is judged by this quantile of the per-frame residual it leaves
// on a zone (a tenth of the take refutes it), plus its own frames' spread about their mean, times this weight.
constexpr double kRestRefuteQuantile = 0.9;
constexpr double kRestSpreadWeight = 1.0;
// kRest: the eyes' zones take, among the runs whose cost is within this factor of the best, the one whose lids the rig
// reads least moved on its own neutral (the mean squared move of the zone's points from the neutral): a run with the
// eyes shut is no rest, though the residual cannot refute it (the antagonist that widens the eye opens a shut rest).
// docs/tracking.md "Rest frames found from the take" gives the figures.
constexpr double kRestLidTie = 1.5;
// kRest: and among those, only the runs whose eye is open: the zone's tracked points (the run's mean shape, posed on
// the rig's neutral) at least this share as far apart vertically (their RMS spread along the rig's up axis) as in the
// widest of them. What the rig reads on its own neutral is the actor's identity too: an actor's open eye narrower or
// wider than the rig's reads as moved, and a squint's as less moved (Pexels: her right eye's rest in her laughing
// squint, its blink then 0.36 while shut). A zone with no vertical extent (one lid point) keeps every run.
constexpr double kRestOpenShare = 0.8;
// kRest: the zones other than the eyes take their rest only in runs where neither eye is shut: each eye zone's points
// at least this share as far apart vertically (kRestOpenShare's measure) as in its widest run. Pexels: her eyes shut
// crying or laughing 0.22-0.52, her laughing squint 0.67-0.87; single_face's smiling squint 0.61-0.88. A squint is
// not shut: a take whose actor squints over every run keeps them all (the recorded facecap performances: no change).
constexpr double kRestEyesShutShare = 0.6;
// kAuto, where the actor is not the rig: kRest where the take holds a rest, i.e. the chosen run's cost on every zone is
// within this factor of the envelope offset's (identity.cpp rest_against_envelope); kEnvelope otherwise.
constexpr double kRestExistsRatio = 10.0;
// kAuto's rest test needs runs of at least this many sample frames (a third of a second at 24 fps): a live recording
// of 40 frames (runs of 5) solved offline read its barely moving jaw differently from the live solve (r 0.54).
constexpr int kRestMinRunFrames = 8;
// kAuto's first choice where the actor is not the rig; the rest test (kRestExistsRatio) may then take kRest.
constexpr IdentityMode kAutoChoice = IdentityMode::kEnvelope;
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
// (tracking_jitter in identity.cpp: the residual's frame-to-frame change), in units of kPriorNoiseLevel x the face's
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

// What the estimate reads of the session's take, all borrowed for the call (Session::estimate_identity fills it).
struct IdentityInputs {
  const RigSpace* space = nullptr;
  const Zones* zones = nullptr;
  const Eigen::MatrixXd* track = nullptr;               // 3K by P, the take in track space
  const std::vector<unsigned char>* valid = nullptr;    // K * P flags (valid[t K + i])
  const std::vector<int>* valid_count = nullptr;        // P: valid points per frame
  bool camera = false;                                  // one camera at the track's origin (Session::set_camera)
  const Eigen::MatrixXd* depth_axes = nullptr;          // 3 by P viewing directions in the targets' space (camera)
  const Eigen::MatrixXd* prior = nullptr;               // N by N observability prior (observability.h), unscaled
  FastSolverOptions fast;                               // the session's fast settings (the probe's start from them)
  double min_visibility = 0.0;                          // SolveOptions::min_visibility
};

// What the session keeps of the estimate.
struct IdentityEstimate {
  Eigen::VectorXd offset;         // 3K: delta, rig units
  IdentityReport report;
  double prior_scale = 1.0;       // share of the observability prior the solve applies (= report.prior_scale)
  double visibility_floor = 0.0;  // the visibility threshold's floor from the take's mismatch, x the face's radius
  double smoothness = 0.0;        // the automatic smoothness (= report.smoothness)
};

// The options and the marked neutral frames against a take of `frames` frames; a status naming the bad option.
Status check_identity_options(const IdentityOptions& options, int frames);

// The estimate (the header's model): the sample solved in rounds by a probe fast solver (no smoothing, the
// whole-face pose); the take's one scale refitted first (Aitken's extrapolation of the refits), each transform's
// scale multiplied and `targets` rebuilt (build_actor_targets, from transforms[0]); then the residual, envelope or
// smooth update of delta, kAuto's decision after the first residual round, until the scale and delta stop moving.
// Then the noise, the tracking jitter, the mismatch, and what they set (prior scale, visibility floor, smoothness).
// transforms: the actor neutral's (one per zone, all the take's similarity); targets: 3K by P, built from them.
Status estimate_identity(const IdentityInputs& in, const IdentityOptions& options, std::vector<Similarity>* transforms,
                         Eigen::MatrixXd* targets, IdentityEstimate* out);

// Adds frame t's residual in rig space, R Target + t - (f(S) + delta), to sum for each valid point (seen counts
// them) and, if asked, to the sums whose ratio is the take's scale correction (x: sum y.f, y: sum |y|^2, centred).
// targets: 3K by P; valid: K * P flags; sliders: N.
void accumulate_residual(const RigSpace& space, const Eigen::MatrixXd& targets, const std::vector<unsigned char>& valid,
                         int t, const double* sliders, const Eigen::Matrix3d& rot, const Eigen::Vector3d& tr,
                         const Eigen::VectorXd& delta, Eigen::VectorXd* sum, std::vector<int>* seen,
                         Eigen::Vector2d* scale_fit);

}  // namespace glissoir
