// One retargeting session: owns the precomputed rig space, the zones, the performance, the neutral and targets,
// the solvers and every buffer; the C ABI (api/glissoir_api.h) is a thin shell over it.
// Order of use: set_rig_space -> [set_zones] -> set_performance -> estimate_neutral -> set_solve_options ->
// solve_range (fast, in chunks) or reference_begin + reference_iterate (reference) -> curves / summary;
// corrections at any time after the neutral. Every data error is a Status whose message names the input.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/corrections.h"
#include "core/fast_solver.h"
#include "core/identity.h"
#include "core/neutral.h"
#include "core/observability.h"
#include "core/reference_solver.h"
#include "core/rig_space.h"
#include "core/status.h"
#include "core/stream_sample.h"
#include "core/targets.h"
#include "core/teach.h"
#include "core/temporal.h"
#include "core/zones.h"

namespace glissoir {

enum class SolveMethod { kFast = 0, kReference = 1 };

// The default weight of the depth component of a camera take's residuals: 1, isotropic. A monocular tracker's depth
// is less precise than its position across the picture, but on Face Mesh's takes a lower weight measured worse
// (docs/tracking.md, "Depth"): the option stays for trackers whose depth is noise.
constexpr double kDefaultDepthWeight = 1.0;

// Robust points (fast_solver.h, docs/solver.md "Robust points"): with the actor neutral, a point whose residual norm
// exceeds kRobustScalePerNoise x sqrt(3) x the tracking noise per coordinate (IdentityReport::jitter) is
// down-weighted; off on a take whose noise is under kSmoothNoiseFloor noise units (identity.h: a clean take keeps its
// exact solve) and with the thesis' neutrals.
constexpr double kRobustScalePerNoise = 3.0;
// The live solve's rolling identity (stream_begin): the sample's size (a re-estimate solves it in up to
// IdentityOptions::rounds rounds, about a second of the worker's time for 468 points on this loaded machine: the
// smaller the sample, the shorter the stall), the first re-estimate, the longest gap between two (30 s at 30 fps: the
// identity is a constant of the actor, its sample only needs to reach the expressions not seen yet), and the frames
// a new estimate is blended in over (a quarter second at 30 fps). docs/tracking.md "Live" gives the figures.
constexpr int kStreamIdentitySample = 40;
constexpr int kStreamIdentityFirst = 10;
constexpr int kStreamIdentityMaxGap = 900;
constexpr int kStreamIdentityBlend = 8;

// Session::stream_begin's options (the rolling identity is described there).
struct StreamOptions {
  bool rolling_identity = true;  // false: the capture's identity throughout (the first-frames identity)
  // true: a re-estimate is not run inside the frame that triggers it; that frame only requests it (its sample kept,
  // StreamFrame::identity_requested), the caller estimates it off the frame path — on another session begun on the
  // same capture (stream_estimate_identity), in another thread — and hands the estimate back
  // (stream_apply_identity), which is blended in from the next frame on. false: estimated inside the frame (the
  // method before, which stalls that frame for the estimate's duration).
  bool identity_off_path = false;
};

struct SolveOptions {
  SolveMethod method = SolveMethod::kFast;
  int realign_every = 1;
  // The temporal smoothness W_s (fast_solver.h); < 0: automatic, from the tracking noise the actor's identity
  // estimation measures (identity.h smoothness_for_noise), 0 with the thesis' neutrals.
  double smoothness = 0.0;
  double sparsity = 0.0;
  RealignOptions realign;
  int max_iterations = 20;         // fast: per frame
  double reference_epsilon = 0.005;
  double reference_gamma = 0.0;    // <= 0: 10 / Z
  int reference_max_iterations = 2000;
  bool reference_monotone = false;
  // Sliders the map barely sees get a prior toward rest (observability.h); <= 0 turns it off.
  double min_visibility = kDefaultMinVisibility;
  // A take seen by one camera (set_camera): the weight of each residual's component along the camera's viewing
  // direction, against 1 across it (fast_solver.h depth_weight). 1: isotropic. Ignored for takes without a camera.
  double depth_weight = kDefaultDepthWeight;
  // Robust points (above); false: the thesis' least squares on every point.
  bool robust = true;
  // How the smoothness weighs the change between frames (temporal.h): one weight for every slider, or per direction,
  // measured from the take (T6-T9). The directional model needs the tracking noise the actor's identity measures.
  TemporalModel temporal = TemporalModel::kGlobal;
  // A re-solve of a frame from its own solution — each frame of a smoothing sweep, the live stream's anchored solve
  // after the frame alone — starts from that solution's pose and robust weights (FastSolver::warm_start_pose,
  // warm_start_weights): true, the default. false: from the pose of the frame solved before and weights 1, as a first
  // solve (the path before, kept to measure against; docs/solver.md "The dense-points regression").
  bool warm_resolve = true;
};

struct SolveSummary {
  double energy_fixed = 0.0;       // sum over solved frames, against the fixed target (eq. 3.17)
  double energy_realigned = 0.0;   // against the realigned target (eq. 3.30)
  int frames_solved = 0;
  int held_frames = 0;             // frames with no valid point: sliders held from the previous frame
  long long iterations = 0;        // fast: bounded solves; reference: Algorithm 2 iterations
  long long energy_evaluations = 0;  // reference only
  long long rejected_points = 0;   // fast: point-frames whose robust weight ended under kRejectedWeight
  int rejected_frames = 0;         // solved frames with at least one
};

class Session {
 public:
  Status set_rig_space(int k, int n, const int* state_offsets, const double* state_values,
                       const double* state_positions, const double* neutral, const double* rest_values);
  Status set_zones(int zone_count, const int* point_zone, const std::vector<std::string>& names,
                   const double* weights);
  // positions: frame-major 3K x P floats (frame t, point i, axis a at (t K + i) 3 + a); NaN = missing.
  Status set_performance(int k, int p, const float* positions);
  // The take's points are in the frame of one camera at the origin (a video tracker's): the fast solve weighs
  // their depth by SolveOptions::depth_weight. Reset by set_performance.
  Status set_camera(bool present);
  bool has_camera() const { return camera_; }
  Status estimate_neutral(NeutralMethod method, const NeutralOptions& options = NeutralOptions());
  Status set_solve_options(const SolveOptions& options);
  const SolveOptions& solve_options() const { return options_; }
  // The smoothness the fast solve uses: the option, or the automatic one when the option is < 0.
  double smoothness() const;
  // The per-point residual norm beyond which the fast solve down-weights a point (rig units; 0: off).
  double robust_scale() const;
  // Per frame, the points the fast solve rejected (robust weight under kRejectedWeight; 0 unsolved).
  const std::vector<int>& rejected_points() const { return rejected_; }
  Status solve_range(int first, int count);
  // Two-sided smoothing (beyond the thesis; fast method, smoothness > 0, after solve_range has solved the range):
  // re-solves frames [first, first + count), in order or backward, each against the mean of both its neighbours
  // (temporal.h, T4) — a block Gauss-Seidel sweep over the whole take's problem — so the curves stop lagging behind
  // the motion the way the causal first pass makes them. relaxation > 1 over-relaxes each frame's move (projected
  // onto the sliders' ranges); the energies and pose kept are those of the plain solve, so end with a sweep at 1.
  // A no-op without smoothness.
  Status smooth_sweep(int first, int count, bool backward, double relaxation = 1.0);
  // The directional model's step (temporal.h T7-T9), after solve_range has solved the whole take and before the
  // sweeps: fits the model to the first pass's measurements, puts the smoother's curves (clamped) on the take and
  // the model's metric on the sweeps. A no-op unless directional_active().
  Status smooth_take();
  // The directional model applies: chosen, the fast method, smoothing on and a measured tracking noise.
  bool directional_active() const;
  // The model smooth_take fitted (empty basis before one ran).
  const DirectionalModel& directional_model() const { return directional_; }
  // Neutral refinement (beyond the thesis): after a fast solve of every frame, moves the actor's neutral by the
  // mean residual of the solve (brought back through each frame's whole-face pose), so that what the sliders did
  // not explain on average stops being "expression"; then the targets are rebuilt and the curves must be solved
  // again. Returns the RMS size of the move (rig units) in *shift.
  Status refine_neutral(double* shift);
  // The actor's identity offset (identity.h), after estimate_neutral(kActor) and set_solve_options: solves a sample
  // of the take in rounds with the fast method and the whole-face pose, and sets the offset every later solve uses
  // (fast: in the model; reference: taken off the targets). The curves must be solved again afterwards.
  Status estimate_identity(const IdentityOptions& options, IdentityReport* report);
  const Eigen::VectorXd& identity_offset() const { return identity_; }
  const IdentityReport& identity_report() const { return identity_report_; }
  // Live (issue 29, temporal.h T10-T11): a streaming solve, one frame in, sliders out, causal. After the neutral
  // (and, with the actor neutral, the identity) estimated on the frames set as the performance (the actor's neutral
  // capture) and set_solve_options: stream_begin starts the stream, stream_frame solves each new frame as it
  // arrives, with the offline defaults made causal: the same robust points and, with the directional model, its
  // Kalman filter (T10) in place of the smoother, fitted on the stream's own past (T11); the global model's causal
  // anchor (T3) until the first fit. The take's arrays (curves, energies) are not touched.
  //
  // The rolling identity (docs/tracking.md "Live"): the capture's identity absorbs whatever the actor's face did over
  // its frames (an open jaw becomes the rest), so the stream re-estimates the identity on its own frames as they come,
  // with the offline estimate itself (identity.h estimate_identity, on a sample of the take): the sample is
  // StreamSample's, evenly spread over every frame with a face seen so far (the capture's first), at most
  // kStreamIdentitySample frames; re-estimated once kStreamIdentityFirst frames were seen, then each time the frames
  // seen double, at most kStreamIdentityMaxGap frames apart; each estimate (the offset delta and the take's one scale)
  // is blended in linearly over kStreamIdentityBlend frames from the one in use, so the rig does not jump. The
  // capture's noise figures (jitter, smoothness, robust scale) stay: they need consecutive frames, which a sample
  // spread over the stream is not. A neutral the user captured (marked neutral frames) is the identity throughout.
  // With StreamOptions::identity_off_path the frame that triggers a re-estimate only requests it; while one is
  // requested and not applied, no other is (the next one is requested on the first frame due after it is applied).
  Status stream_begin(const StreamOptions& options = StreamOptions());
  struct StreamFrame {
    bool held = false;      // no valid point: the sliders held from the frame before
    bool filtered = false;  // solved with the directional model's filter (T10); false: the causal anchor (T3) or none
    double energy = 0.0;    // the realigned energy of the frame's solve
    int rejected_points = 0;
    int iterations = 0;
    int model_fits = 0;     // the directional model's fits so far (T11)
    int identity_updates = 0;  // the rolling identity's re-estimates so far (applied ones, off the frame path)
    bool identity_requested = false;  // off the frame path: this frame requested a re-estimate (its sample is kept)
  };
  // positions: 3K floats, this frame's points in the performance's space (NaN = missing); sliders: N out; head: 4
  // out, the head rotation as head_rotations() gives it (x, y, z, w).
  Status stream_frame(const float* positions, double* sliders, double* head, StreamFrame* info);
  int stream_frame_count() const { return stream_frames_; }
  // The rolling identity off the frame path (StreamOptions::identity_off_path). The requested sample: its frames (0
  // when none is pending) and 3K x frames positions, frame-major, NaN for a missing point.
  int stream_identity_request_frames() const { return stream_request_pending_ ? static_cast<int>(stream_request_count_.size()) : 0; }
  Status stream_identity_request(double* out) const;
  // An estimate's size: the offset (3K), then each neutral transform's scale.
  int stream_identity_estimate_size() const { return 3 * space_.point_count + static_cast<int>(neutral_.transforms.size()); }
  // The estimate on a sample (as stream_identity_request gives it), from this stream's capture: the same on every
  // session begun on the same capture with the same settings, so another session (the helper worker's) runs it.
  // Does not change the stream. out: stream_identity_estimate_size() doubles.
  Status stream_estimate_identity(const double* sample, int frames, double* out);
  // Hands an estimate back: blended in from the next frame on, as an estimate made inside a frame is; the request
  // is done.
  Status stream_apply_identity(const double* estimate);
  // The filter's metric in use (N by N; empty before the first fit), for the tests.
  const Eigen::MatrixXd& stream_filter_metric() const { return stream_metric_; }
  // Per slider, how well the map sees it (observability.h), with the current zones' weights.
  const Observability& observability();
  Status reference_begin(int first, int count);
  // Runs up to n iterations; *done = the stopping rule held. Writes the block's sliders into the curves.
  Status reference_iterate(int n, bool* done);

  // Corrections (§3.4).
  Status set_correction_options(const CorrectionOptions& options);
  const CorrectionOptions& correction_options() const { return corrections_.options(); }
  Status set_correction(int frame, const double* values);
  Status remove_correction(int frame);
  void clear_corrections() { corrections_.clear(); }
  int correction_count() const { return corrections_.key_count(); }
  double correction_checksum() const { return corrections_.checksum(); }
  // Keys that teach (teach.h), after a fast solve of the whole take. The first call after a solve keeps that solve
  // (curves, energies, poses, delta) as the base, and every call starts from the base, so the same keys always give
  // the same curves, bit for bit (an undo is exact). With no key or mode kOff it restores the base exactly and sets
  // *resolve = false; otherwise it sets the taught delta, puts the base curves back as the warm start and sets
  // *resolve = true: the caller re-solves the take with resolve_range (and the smoothing sweeps, as after
  // solve_range). The keys' reach (their RBF rows) does not change: it depends on the targets only.
  Status teach(const TeachOptions& options, TeachReport* report, bool* resolve);
  // The fast solve of frames [first, first + count) again, each frame warm-started from its own current sliders
  // (after teach: the base solve, close to the answer), the causal smoothing anchor as solve_range's.
  Status resolve_range(int first, int count);
  bool taught() const { return has_base_ && taught_; }
  // What the reach method taught (teach.h kReach): the face, each key's expression part and its reach per frame.
  const TaughtReach& taught_reach() const { return reach_; }
  // Parts of a re-solve after teach (beyond the thesis): the take re-solved in independent parts, each by its own
  // session at the same time (the worker and its helper worker) or one after another in one session, with the same
  // result bit for bit: while a part is set, a frame's neighbour outside it is read from the solve the keys teach
  // from (the base), never from a part re-solved before, and the fast solver starts afresh, as a session that
  // re-solves only this part would. count 0: no part (the whole take, one seam-free re-solve).
  Status set_resolve_part(int first, int count);
  // Per frame of [first, first + count): its sliders (N), whole-face pose (12: the rotation column-major, then the
  // translation), energies
  // (after teach) puts a part another session re-solved into this one and adds its iterations to the summary.
  // (2: fixed, realigned target) and its rejected points (1), frame_state_size() doubles per frame; set_frame_state
  static constexpr int kFrameStateExtra = 15;
  int frame_state_size() const { return slider_count() + kFrameStateExtra; }
  Status frame_state(int first, int count, double* out) const;
  Status set_frame_state(int first, int count, const double* in, long long iterations);
  // Per frame, how far the model at `curves` (N by P: the automatic or the blended curves) is from the tracked
  // points: the RMS distance per valid point after the rigid fit of the frame's target onto f(S_t) + delta, rig
  // units; NaN for a frame with fewer than 3 points. What the error strip shows, for the curves the artist sees.
  void fit_residuals(const Eigen::MatrixXd& curves, Eigen::VectorXd* out) const;
  // Key `index` (0 <= index < correction_count(), in the order set) as it is blended: its frame, and per frame
  // (P flags) whether the key reaches it (phi_k(t) >= threshold), so that the UI shows the blend's own reach.
  Status correction_reach(int index, int* frame, unsigned char* reached) const;

  int point_count() const { return space_.point_count; }
  int slider_count() const { return space_.slider_count; }
  int frame_count() const { return static_cast<int>(track_.cols()); }
  const RigSpace& rig_space() const { return space_; }
  const Zones& zones() const { return zones_; }
  const NeutralEstimate& neutral() const { return neutral_; }
  const Eigen::MatrixXd& targets() const { return targets_; }
  // N by P automatic curves (the solve), and the curves with the corrections blended in (clamped to ranges).
  const Eigen::MatrixXd& automatic_curves() const { return curves_; }
  void blended_curves(Eigen::MatrixXd* out, Eigen::VectorXd* mask) const;
  // The same into a caller's N x P buffer (the C ABI's frame-major curves), written once.
  void blended_curves(Eigen::Ref<Eigen::MatrixXd> out, Eigen::VectorXd* mask) const;
  const Eigen::MatrixXd& frame_energies() const { return frame_energy_; }  // 2 by P: fixed, realigned
  // 4 by P: per frame, the actor's head rotation relative to the neutral as a unit quaternion (x, y, z, w) in rig
  // space: the inverse of the whole-face pose the fast solve aligned the target with (realigned y = R x + t, so the
  // head turned by R^T). Identity where the frame has no pose (held, unsolved, reference or per-zone realignment).
  Eigen::MatrixXd head_rotations() const;
  SolveSummary summary() const;
  const std::string& warnings() const { return warnings_; }

 private:
  Status need(bool performance, bool neutral) const;
  // need(true, true), and frames [first, first + count) inside the take; `what` starts the message.
  Status need_frames(const char* what, int first, int count) const;
  void note_held_frame(int t);
  // Solves frame t with the fast method (anchor: see FastSolver::solve_frame) and records its energies and pose.
  void solve_fast_frame(int t, const double* anchor, double anchor_weight);
  void prepare_fast();
  FastSolverOptions fast_solver_options() const;
  void update_actor_neutral();
  // The camera's viewing direction of frame t in the targets' space (3, unit), or null without a camera.
  const double* depth_axis(int t) const;
  void build_depth_axes();
  // A new solve, neutral or identity starts from the untaught delta: puts the base's delta back and forgets the base.
  void drop_teaching();

  RigSpace space_;
  double auto_smoothness_ = 0.0;        // set by estimate_identity, reset by estimate_neutral
  bool has_space_ = false;
  Zones zones_;
  bool zones_explicit_ = false;
  Eigen::MatrixXd track_;                // 3K by P
  bool camera_ = false;                  // set_camera
  Eigen::MatrixXd depth_axes_;           // 3 by P: each frame's viewing direction in the targets' space
  std::vector<unsigned char> valid_;     // K * P
  std::vector<int> valid_count_;         // P
  NeutralEstimate neutral_;
  NeutralMethod neutral_method_ = NeutralMethod::kMean;
  bool has_neutral_ = false;
  Eigen::VectorXd identity_;             // 3K: the actor's identity offset (kActor), rig units
  IdentityReport identity_report_;
  double prior_scale_ = 1.0;             // how much of the observability prior applies (estimate_identity)
  Observability observability_;
  double visibility_floor_ = 0.0;        // the visibility threshold's floor from the take's residual (estimate_identity)
  void set_visibility_floor(double floor);
  bool observability_ready_ = false;
  Eigen::MatrixXd targets_;              // 3K by P
  Eigen::MatrixXd curves_;               // N by P
  Eigen::MatrixXd frame_energy_;         // 2 by P
  Eigen::MatrixXd poses_;                // 12 by P: R (column-major), t of each frame's whole-face pose
  std::vector<unsigned char> solved_;    // P
  std::vector<unsigned char> held_;      // P
  std::vector<int> rejected_;            // P: FrameResult::rejected_points
  SolveOptions options_;
  FastSolver fast_;
  bool fast_ready_ = false;
  SmoothingSweep sweep_;                 // smooth_sweep's (temporal.h)
  // The directional model (temporal.h T6-T9): the first pass's measurements y_t (N by P), each frame's share of
  // valid points (0: none measured), the sum of the frames' Gauss-Newton matrices; the model smooth_take fitted.
  Eigen::MatrixXd measured_;
  std::vector<double> measured_share_;
  Eigen::MatrixXd hessian_sum_;
  int hessian_frames_ = 0;
  DirectionalModel directional_;
  void record_measurement(int t);
  ReferenceSolver reference_;
  int reference_first_ = 0, reference_count_ = 0;
  Eigen::MatrixXd reference_targets_;
  std::vector<unsigned char> reference_valid_;
  long long iterations_ = 0, evaluations_ = 0;
  Corrections corrections_;
  bool has_base_ = false, taught_ = false;  // teach(): the solve the keys teach from, and whether delta is taught
  Eigen::VectorXd base_identity_;
  // The reach method's teaching (teach.h kReach): the expression parts and their reach, applied per frame on top of
  // identity_ (the taught face); empty otherwise. solver_local_: the fast solver holds a frame's local offset.
  TaughtReach reach_;
  bool solver_local_ = false;
  Eigen::VectorXd frame_offset_;
  // The model offset of frame t: identity_, plus the taught expression parts that reach it.
  void offset_at(int t, Eigen::VectorXd* out) const;
  void apply_frame_offset(int t);
  Eigen::MatrixXd base_curves_, base_energy_, base_poses_;
  double base_prior_scale_ = 1.0;
  int part_first_ = 0, part_count_ = 0;  // set_resolve_part (count 0: none)
  // Frame u's sliders as a neighbour in a re-solve: the base's when u lies outside the part being re-solved.
  const double* neighbour_sliders(int u) const;
  // The stream (stream_begin, stream_frame).
  bool streaming_ = false;
  int stream_frames_ = 0;
  bool stream_previous_ = false;         // a frame solved before this one (the anchor)
  Eigen::VectorXd stream_target_;        // 3K: this frame's target (eq. 3.17, or the actor's)
  std::vector<unsigned char> stream_valid_;  // K
  Eigen::VectorXd stream_sliders_;       // N: the last frame's sliders (the anchor and the warm start)
  Eigen::VectorXd stream_measure_;       // N: this frame solved alone, its bounded solution
  Eigen::Vector4d stream_head_ = Eigen::Vector4d(0, 0, 0, 1);
  Eigen::Vector3d stream_axis_;
  Eigen::MatrixXd stream_window_;        // N by kStreamWindow: the last frames' measurements y_t (T6), a ring
  std::vector<double> stream_share_;     // kStreamWindow: their shares of valid points
  int stream_window_count_ = 0, stream_window_next_ = 0, stream_since_fit_ = 0, stream_fits_ = 0;
  Eigen::MatrixXd stream_hessian_sum_;   // N by N: over every measured frame of the stream (H_bar, T7)
  int stream_hessian_frames_ = 0;
  Eigen::MatrixXd stream_metric_;        // N by N: the filter's metric (T10), empty before the first fit
  void stream_fit();
  // The rolling identity (stream_begin).
  StreamOptions stream_options_;
  bool stream_rolling_ = false;          // on for this stream (the options, the actor neutral, no marked neutral)
  StreamSample stream_sample_;
  int stream_identity_next_ = 0;         // re-estimate once the sample has seen this many frames
  int stream_identity_updates_ = 0;
  std::vector<Similarity> stream_transforms_;  // the capture's neutral transforms: each estimate starts from them
  Eigen::MatrixXd stream_prior_;         // the observability prior without the capture's floor (as offline)
  Eigen::VectorXd stream_identity_from_, stream_identity_to_;  // the blend: from the offset in use to the estimate
  std::vector<double> stream_scale_from_, stream_scale_to_;    // the same for each neutral transform's scale
  int stream_blend_ = 0;                 // blend steps still to apply
  Eigen::VectorXd stream_positions_;     // 3K: this frame's points as doubles (the sample's copy)
  void stream_reestimate_identity();
  // The estimate on a sample (stream_reestimate_identity, stream_estimate_identity): the offset and the scales.
  bool stream_identity_on(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                          const std::vector<int>& count, Eigen::VectorXd* offset, std::vector<double>* scales);
  void stream_start_blend(Eigen::VectorXd offset, const std::vector<double>& scales);
  bool stream_request_pending_ = false;  // off the frame path: a re-estimate requested, not yet applied
  Eigen::MatrixXd stream_request_track_;  // its sample, as StreamSample::take gives it
  std::vector<unsigned char> stream_request_valid_;
  std::vector<int> stream_request_count_;
  // What the identity estimate reads (identity.h), on this session's space, zones and settings; all borrowed.
  IdentityInputs identity_inputs(const Eigen::MatrixXd& track, const std::vector<unsigned char>& valid,
                                 const std::vector<int>& valid_count, const Eigen::MatrixXd& depth_axes,
                                 const Eigen::MatrixXd& prior) const;
  void stream_blend_step();
  IdentityOptions identity_options_;     // the last estimate_identity's options
  std::string warnings_;
  int held_reported_ = 0;
};

}  // namespace glissoir
