// The fast optimiser: each frame of eq. 3.7 solved as a bounded least-squares problem, exploiting the
// piecewise-constant Jacobian (eq. 3.12–3.13).
//
// Inside one segment of every slider the rig is linear, f(S) = f0 + J S, so the frame's energy is a quadratic in S
// with Hessian J^T W J. The Gram matrix G = Slopes^T W Slopes of *all* segments is precomputed once (M by M), and
// each frame's Hessian is a gather of G for the sliders' current segments, minus the rank-3 terms of the points
// missing in that frame. The bounded problem inside the segments is solved by projected Newton (box_qp.h); a slider
// that stops at an inner state with the energy still decreasing beyond it moves to the next segment and the
// problem is solved again (the energy cannot rise: the old solution is feasible in the new box).
// Warm start: each frame starts from the previous frame's sliders and segments.
// Options:
//  - smoothness W_s: + W_s * g * sum_t ||S_t - S_{t-1}||^2 over the take. A frame's own share is
//    W_s * g * m * ||S_t - a||^2 up to a constant, with a the mean of its m solved neighbours (the "anchor"): in
//    the first pass only the frame before (m = 1, causal, which lags behind fast motion); Session::smooth_sweep
//    (temporal.h) then re-solves frames against both neighbours (m = 2), block Gauss-Seidel on the whole take;
//  - sparsity W_l: + W_l * g * sum_j |S_j - rest_j| (L1; linear inside a segment, since no segment straddles the
//    rest value, which is a state);
//    with g = mean diagonal of G (the average squared slope), so both weights are dimensionless;
//  - per-zone weights (Zones::weights) scale each zone's residuals: raise the jaw's, which the thesis' solver
//    underestimates;
//  - realignment (realign.h), in two stages. The whole-face rigid pose (the head motion in every frame) is solved
//    *jointly* with the sliders by Gauss-Newton: at each iteration the pose increment (rotation about the target's
//    centroid, translation) is eliminated from the bounded problem in closed form (H - B^T C^-1 B, a rank-6
//    update), the bounded solve runs, the pose moves; 2–4 iterations, warm-started from the previous frame's pose.
//    Then every N iterations the per-zone realignment (eq. 3.30–3.31, tightly bounded) alternates with bounded
//    solves until the energy changes by less than relative_tolerance or after max_iterations.
//    Tried first: alternating a Procrustes of the whole face with bounded solves (the thesis' way, applied to the
//    head pose). On facecap's take it needed ~36 solves per frame (0.8 s for 335 frames in WASM); the joint
//    Gauss-Newton needs 3–5, at the same energy.
// Robust points (beyond the thesis; docs/solver.md "Robust points"): a glitch (one point thrown off for a frame or
// two) must not move the sliders. M-estimation by iteratively reweighted least squares: after the frame's solve, each
// valid point whose residual norm r_i (realigned target minus fit, depth-weighted as the solve weighs it) exceeds
// options.robust_scale gets a weight w_i < 1 (RobustLoss) and the frame is solved again with w3_ = zone weight x w_i,
// its Hessian the Gram gather minus (1 - w_i) of each down-weighted point's rank-3 term (as a missing point's all of
// it), at most robust_rounds times, until no weight changes by more than 0.01. A frame with every point under the
// scale costs one pass over the points. robust_scale 0: off, the thesis' least squares.
// A tiny ridge (1e-9 g) toward the rest value keeps H positive definite for sliders with no effect on the points
// (facecap's tongueOut): they stay at rest instead of drifting.
// Measured figures are in README.md ("Benchmark"); the energy reported is the unweighted data term of eq. 3.7.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "core/box_qp.h"
#include "core/realign.h"
#include "core/rig_space.h"
#include "core/zones.h"

namespace glissoir {

// Weight of a point whose residual norm r exceeds the scale c (1 under it, so a clean frame is plain least squares):
enum class RobustLoss {
  kHuber = 0,   // w = c / r: rho = r^2 / 2 under c, c r - c^2 / 2 over it (influence bounded, never zero)
  kCauchy = 1,  // w = (c / r)^2: rho = c^2 / 2 (1 + 2 ln(r / c)) over c, the Cauchy loss' log tail on a quadratic
                // core (influence c^2 / r, falling: a point far off stops pulling)
};
// A point whose robust weight is under this counts as rejected (FrameResult::rejected_points).
constexpr double kRejectedWeight = 0.5;

struct FastSolverOptions {
  double smoothness = 0.0;
  double sparsity = 0.0;
  int realign_every = 1;  // 0: never realign
  RealignOptions realign;
  int max_iterations = 20;
  double relative_tolerance = 1e-6;
  // Monocular takes (a video tracker's points: precise across the picture, poor in depth): the weight of each
  // residual's component along the camera's axis, against 1 across it — W = I - (1 - depth_weight) d d^T per
  // point, d the frame's viewing direction (solve_frame's depth_axis). 1: isotropic, as the thesis.
  double depth_weight = 1.0;
  // Robust points (above): the residual norm per point (rig units) beyond which a point is down-weighted; 0: off.
  double robust_scale = 0.0;
  RobustLoss robust_loss = RobustLoss::kCauchy;
  int robust_rounds = 3;  // re-solves per frame at most
};

struct FrameResult {
  double energy_fixed = 0.0;      // sum over valid points of ||Target - f(S)||^2, fixed target (eq. 3.17)
  double energy_realigned = 0.0;  // same against the realigned target (eq. 3.30)
  double energy_weighted = 0.0;   // the realigned one with the depth weight: sum r^T W r (= energy_realigned without)
  int iterations = 0;
  int valid_points = 0;
  int rejected_points = 0;        // valid points whose robust weight ended under kRejectedWeight
  int robust_rounds = 0;          // re-solves with robust weights (0: every point under the scale, or robust off)
};

class FastSolver {
 public:
  // Precomputes G and allocates every buffer. The rig space and zones must outlive the solver.
  void precompute(const RigSpace& space, const Zones& zones, const FastSolverOptions& options);

  // One frame. target: 3K (NaN where missing), valid: K flags, anchor: N sliders the smoothness pulls toward with
  // weight anchor_weight (the mean of the frame's solved neighbours and their number; null for none), sliders:
  // in = warm start, out = solution (N). depth_axis: the camera's viewing direction in the target's space (3, unit;
  // null: none, isotropic), weighted by options().depth_weight. Needs >= 1 valid point. Allocation-free.
  FrameResult solve_frame(const double* target, const unsigned char* valid, const double* anchor, double* sliders,
                          double anchor_weight = 1.0, const double* depth_axis = nullptr);

  const FastSolverOptions& options() const { return options_; }
  // Caps the iterations of the next solve_frame calls below options().max_iterations (0: no cap): a re-solve whose
  // warm start is its own solution needs a step, not a search (Session::resolve_range, smooth_sweep after teach).
  void set_iteration_cap(int cap) { iteration_cap_ = cap; }
  // The actor's identity offset (3K, rig units): the model becomes f(S) + offset, the actor's neutral being the
  // rig's plus this field (session.h, estimate_identity). Kept across precompute(); zero by default.
  void set_model_offset(const Eigen::VectorXd& offset);
  // Per-slider prior weights (N, in Hessian units: added to H's diagonal), pulling each slider toward its rest
  // value: the regularisation of sliders the map barely sees (observability.h). Kept across precompute().
  void set_slider_prior(const Eigen::VectorXd& weights);
  // The same as an N by N matrix (symmetric, positive semi-definite): a prior on combinations of sliders, such as
  // two antagonists pulling at once, which the map cannot tell from rest (observability.h).
  void set_slider_prior(const Eigen::MatrixXd& weights);
  // The smoothness term as a metric (temporal.h T9): m (S - a)^T A (S - a) in place of W_s g m ||S - a||^2, A N by N
  // in Hessian units (symmetric, positive semi-definite); an empty matrix goes back to options().smoothness. Kept
  // across precompute().
  void set_temporal_metric(const Eigen::MatrixXd& metric);
  // The last frame's unbounded minimiser (temporal.h T6): y = H^-1 c of its last bounded solve (the head pose
  // eliminated, the prior, ridge and anchor included), written to y (N). The frame's measurement, before the box.
  void unbounded_estimate(double* y);
  // That solve's Gauss-Newton matrix H (N by N).
  const Eigen::MatrixXd& frame_hessian() const { return hess_; }
  // The whole-face pose of the last frame solved (realigned target y = R x + t; identity without a pose stage).
  const Eigen::Matrix3d& pose_rotation() const { return pose_r_; }
  // The next solve_frame starts its pose from this one (a re-solve from a frame's own earlier solution).
  void warm_start_pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
    pose_r_ = rotation;
    pose_t_ = translation;
    pose_valid_ = true;
  }
  const Eigen::Vector3d& pose_translation() const { return pose_t_; }
  // The next solve_frame starts its robust weights from the residual of its warm start (the sliders it is given, at
  // the pose it starts from: warm_start_pose's, or the last frame's) instead of 1. For a re-solve of a frame from its
  // own earlier solution (the sweeps, the live stream's anchored solve): IRLS continues from the weights it had
  // converged to (reweigh's 0.01) rather than finding them again, a round or two a frame (docs/solver.md "The
  // dense-points regression"). No memory: the weights are remade from the frame's own residual. A no-op without
  // robust points.
  void warm_start_weights() { weights_from_start_ = true; }

 private:
  void set_segment(int j, int seg);
  void rebuild_hessian(const unsigned char* valid);
  // The robust weights from the residual of the current solution (robust_w_, w3_); true if one changed by > 0.01.
  bool reweigh(const unsigned char* valid);
  // pose_moments' per-frame products (V, V^T J_a, J^T W f0, the depth terms) with point i's weight moved by dw.
  void shift_point_moments(int i, double dw);
  // anchor, smooth: the isotropic smoothness; metric_weight m > 0: the metric's (metric_a_ = m A a, set by solve_sliders).
  bool try_escape(const double* anchor, double smooth, double metric_weight);
  void pose_moments();
  void update_fit();  // fit_ = f0 + J S
  void solve_sliders(const unsigned char* valid, const double* anchor, double anchor_weight, bool joint_pose,
                     bool* hess_dirty);
  double target_energy(const double* target, const unsigned char* valid) const;
  void apply_pose(const double* target, const unsigned char* valid);
  // The depth weight (options_.depth_weight, depth_d_): r <- W r per point, and D = sum_a d_a J_a (K by N).
  void weigh_depth(Eigen::VectorXd* r) const;
  void update_depth_jacobian();
  void set_depth_axis(const double* axis, const Eigen::Matrix3d& rotation);

  const RigSpace* space_ = nullptr;
  const Zones* zones_ = nullptr;
  FastSolverOptions options_;
  int k_ = 0, n_ = 0;
  int iteration_cap_ = 0;
  double gram_scale_ = 1.0, ridge_ = 0.0, smooth_ = 0.0, sparse_ = 0.0;
  Eigen::MatrixXd gram_;           // M by M, zone-weighted
  Eigen::VectorXd point_weight_;   // K zone weights
  std::vector<int> all_points_;
  // Current linearisation (persists across frames: the warm start).
  std::vector<int> seg_;
  Eigen::MatrixXd jac_;            // 3K by N
  Eigen::MatrixXd jac_axis_[3];    // K by N: the x, y, z rows of jac_
  Eigen::VectorXd f0_;             // 3K
  Eigen::MatrixXd hess_data_;      // N by N: J^T W J + P for the current segments and missing points
  Eigen::MatrixXd hess_;           // with ridge and smoothness
  bool hess_full_valid_ = false;   // hess_data_ holds the all-points-valid Hessian for seg_
  std::vector<unsigned char> last_valid_;
  Eigen::VectorXd robust_w_;       // K robust weights of the frame (1: full weight)
  bool robust_active_ = false;     // some weight < 1 this frame: hess_data_ holds the reweighted Hessian
  bool weights_from_start_ = false;  // warm_start_weights(), for the next solve_frame
  // Scratch.
  Eigen::VectorXd w3_, delta_, target_r_, fit_, resid_, c_, s_, lo_, hi_, sign_;
  BoxQpWorkspace qp_;
  // Whole-face pose of the current frame (warm start for the next): realigned target y = R x + t.
  Eigen::Matrix3d pose_r_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pose_t_ = Eigen::Vector3d::Zero();
  bool pose_valid_ = false;
  Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
  // The pose block of the joint problem: B^T (N by 6, B = sum w Q^T J, one contiguous column per pose unknown),
  // C = L L^T (6 by 6) and Z^T = (L^-1 B)^T (N by 6), so that B^T C^-1 B = Z^T Z (dense_kernels.h sub_outer).
  Eigen::Matrix<double, Eigen::Dynamic, 6> pose_bt_, pose_zt_;
  Eigen::Matrix<double, 6, 6> pose_l_;
  Eigen::Matrix<double, Eigen::Dynamic, 4> pose_v_;
  Eigen::Matrix<double, 4, Eigen::Dynamic> pose_p0_[3];
  bool pose_base_dirty_ = true;
  bool multi_segment_ = false;    // some slider has inner states (segment moves and escapes apply)
  Eigen::VectorXd jtwf0_;         // J^T W f0 for the current frame and segments
  const double* raw_target_ = nullptr;
  Eigen::Matrix<double, 6, 1> pose_g_, pose_gz_, pose_step_ = Eigen::Matrix<double, 6, 1>::Zero();  // gz = L^-1 g
  Eigen::VectorXd base_target_;
  double face_size_ = 1.0;
  Eigen::VectorXd offset_;         // 3K identity offset in f0_
  Eigen::MatrixXd prior_;          // N by N prior toward rest: energy (S - rest)^T P (S - rest)
  Eigen::VectorXd prior_rest_;     // P rest
  Eigen::VectorXd prior_s_;        // scratch: P (S - rest)
  Eigen::MatrixXd metric_;         // N by N temporal metric A (T9), or empty: the smoothness option
  Eigen::VectorXd metric_a_;       // scratch: m A a, the anchor's pull
  Eigen::VectorXd metric_s_;       // scratch: m A S
  Eigen::LLT<Eigen::MatrixXd> llt_;  // unbounded_estimate's factor
  // The depth weight of this frame: W = I - depth_drop_ d d^T, d = depth_d_ in rig space (the posed target's).
  bool depth_on_ = false;
  bool depth_in_hessian_ = false;  // hess_data_ holds a depth term
  double depth_drop_ = 0.0;        // 1 - depth_weight
  Eigen::Vector3d depth_d_ = Eigen::Vector3d::UnitZ();
  Eigen::MatrixXd depth_jac_;      // K by N: d^T J_i per point
  Eigen::MatrixXd depth_scaled_;   // K by N scratch: w_i d^T J_i
  Eigen::Matrix<double, 4, Eigen::Dynamic> depth_p0_;  // V^T D, as pose_p0_
  Eigen::VectorXd depth_q_;        // D^T (w (d . f0)) for the current segments
  Eigen::VectorXd depth_f0_;       // K scratch: w (d . f0)
};

}  // namespace glissoir
