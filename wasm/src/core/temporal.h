// The temporal model (beyond the thesis, which solves each frame alone): the smoothness term of the fast solve
// (fast_solver.h, option smoothness W_s) couples the frames of the take, and this file says how the solve honours
// it. With E_t(S_t) the frame's data term of eq. 3.7 (and its sparsity and prior terms), the take's problem is
//   (T1)  min over S_0..S_{P-1} in the sliders' boxes of  sum_t E_t(S_t) + W_s g sum_t ||S_t - S_{t-1}||^2,
// g the mean diagonal of the Gram matrix (fast_solver.h: W_s is dimensionless). With its neighbours held, frame t's
// share of the smoothness term is, up to a constant,
//   (T2)  W_s g sum_{u in N(t)} ||S_t - S_u||^2 = W_s g m ||S_t - a_t||^2,   a_t = (1/m) sum_{u in N(t)} S_u,
// N(t) the solved neighbours among t-1 and t+1 (a held frame, with no valid point, is none), m = |N(t)|: the frame
// is solved against the "anchor" a_t with weight m (FastSolver::solve_frame's anchor and anchor_weight).
//  - (T3) The first pass (Session::solve_range, resolve_range) is causal: N(t) = {t-1} once t-1 is solved, so
//    a_t = S_{t-1}, m = 1 (causal_anchor). It lags behind fast motion (a blink closes late).
//  - (T4) The two-sided sweeps (Session::smooth_sweep): block Gauss-Seidel on (T1), frame by frame in order or
//    backward, S_t <- argmin over the box of E_t(S) + W_s g m ||S - a_t||^2 with the neighbours' newest sliders
//    (m = 2 inside the take). Each frame's solve lowers (T1) (a block coordinate descent step), so the sweeps
//    converge to the take's solve, without the causal lag.
//  - (T5) Over-relaxation: S_t <- clamp(S_t^old + omega (S_t^T4 - S_t^old)), omega in (0, 2), projected onto the
//    sliders' ranges (the box). omega > 1 speeds up the slow, smooth components Gauss-Seidel damps least; the
//    energies and pose a frame keeps are those of its plain (T4) solve, so the last sweep runs at omega = 1.
// A re-solve in parts (Session::set_resolve_part) reads a neighbour outside its part from the base solve: the
// neighbour's sliders come through a callable, so the session decides where they live.
//
// The measured model (TemporalModel::kDirectional, beyond the thesis): (T1)'s one weight W_s treats every slider
// alike, so a weight that calms a barely seen slider (eyeWide) makes the well-seen ones (the jaw) lag. Read (T1) as
// the MAP of a Gaussian model instead, and let the take say how fast each direction moves:
//  - (T6) A frame's measurement: its unbounded minimiser y_t = H_t^-1 c_t (FastSolver::unbounded_estimate; H_t the
//    frame's Gauss-Newton matrix with the head pose eliminated, its prior included), an estimate of S_t with
//    covariance sigma^2 H_t^-1, sigma the tracking noise per coordinate (IdentityReport::jitter). The first pass
//    solves each frame alone (no anchor) to read it.
//  - (T7) Directions: H_bar = mean_t H_t = U diag(mu) U^T. In U's basis z_t = U^T y_t has components of variance
//    sigma^2 / (mu_k rho_t), rho_t the frame's share of valid points (0: a held frame measures nothing); the
//    frames' H_t differ from H_bar by their missing points and their segments, which the sweeps below honour.
//  - (T8) Per direction a local level: x_t = x_{t-1} + w_t, w_t ~ N(0, q_k). q_k maximises the likelihood of the
//    take's innovations (the Kalman filter's prediction-error decomposition; a golden-section search over log q_k):
//    no hand-set constant, a well-seen, fast direction keeps its motion and a barely seen one is averaged over
//    many frames. q_k >= sigma^2 / (mu_k kMaxSmoothingFrames^2): a direction is never averaged over more than that
//    many frames (its Kalman gain's reach), which also bounds (T9)'s conditioning. The Rauch-Tung-Striebel smoother
//    gives the directions' curves, S_t = U x_t, clamped into the sliders' boxes.
//  - (T9) The same model as (T1): A = sigma^2 U diag(1 / q_k) U^T in place of W_s g I (FastSolver::
//    set_temporal_metric), so sum_t E_t + sum_t (S_t - S_t-1)^T A (S_t - S_t-1) is the model's MAP, and the sweeps
//    (T4) solve it within the boxes and the rig's non-linearity, starting from the smoother's curves.
//
// Live (Session::stream_frame): the same model, causal. A frame's estimate may use only the frames before it.
//  - (T10) The forward filter: per direction, the local level's Kalman filter (T8) without the smoother. At a frame
//    with every point the filter's predicted variance settles (Riccati) at P_k = (q_k + sqrt(q_k^2 + 4 q_k r_k)) / 2,
//    r_k = 1 / info_k the measurement's variance; so the frame's update is the MAP of its data term against the
//    previous estimate with the metric A_f = sigma^2 U diag(1 / P_k) U^T (P_k >= q_k: the filter trusts its past
//    less than the smoother (T9) trusts both neighbours). Solved within the boxes and the rig's non-linearity as
//    (T3)'s anchored solve: S_t = argmin E_t(S) + (S - S_t-1)^T A_f (S - S_t-1).
//  - (T11) The model (T7-T8) is fitted on the stream's own past: the last kStreamWindow frames' measurements y_t
//    (each frame is solved alone first, T6), refitted every kStreamRefit frames once kStreamMinFrames are in;
//    before the first fit the global model's causal anchor (T3) runs, as the offline global model's first pass.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "core/rig_space.h"

namespace glissoir {

// Frame u's sliders as a neighbour (N doubles, alive for the call).
using NeighbourSliders = std::function<const double*(int u)>;
// Solves frame t in place (its sliders in the curves, warm start in, solution out) against the anchor a_t (N) with
// weight m (T2).
using AnchoredSolve = std::function<void(int t, const double* anchor, double anchor_weight)>;

// (T3) The first pass's anchor of frame t: frame t-1's sliders (m = 1) when t > 0, frame t-1 is solved and
// smoothness > 0; null (no anchor) otherwise. solved: P flags.
const double* causal_anchor(int t, const std::vector<unsigned char>& solved, double smoothness,
                            const NeighbourSliders& neighbour);

// One sweep of (T4) with (T5) over frames [first, first + count) of the take, forward or backward; the scratch
// vectors are kept between sweeps.
class SmoothingSweep {
 public:
  // solved, held: P flags (a held frame is neither solved again nor an anchor); relaxation: omega (T5), 1 for none;
  // curves: N by P, the sliders solve writes into and the relaxation moves. Frames with no solved neighbour stay.
  void run(const RigSpace& space, const std::vector<unsigned char>& solved, const std::vector<unsigned char>& held,
           int first, int count, bool backward, double relaxation, const NeighbourSliders& neighbour,
           const AnchoredSolve& solve, Eigen::MatrixXd* curves);

 private:
  Eigen::VectorXd anchor_;  // N: a_t, the mean of the frame's neighbours (T2)
  Eigen::VectorXd before_;  // N: the frame's sliders before its solve (T5)
};

// How (T1) weighs the change between frames.
enum class TemporalModel {
  kGlobal = 0,       // one weight W_s for every slider (T1-T5)
  kDirectional = 1,  // per direction, measured from the take (T6-T9)
  kCoupled = 2,      // one full process covariance of the sliders, measured from the take by EM (T12)
};

// (T8) No direction is averaged over more frames than this. Measured (2026-12-23, actor-identity.test.ts): 100 gave
// facecap's noisy take 0.0390 (4: 0.0397, against 0.0415 with the global model), but on facecap's take onto Rocketbox the
// sum of an antagonist pair (mouthCornerUp_L + Down_L: both on cancel, barely seen) was averaged over the take and
// held mouthCornerDown_L on its bound in more than 10% of the frames, as at 6 and 10; at 4 it follows the frames.
constexpr double kMaxSmoothingFrames = 4.0;

// (T11) The stream's window, its first fit and its refit period, in frames. 300 frames is 10 s at 30 fps (50 s at
// the 6 frames/s Face Mesh tracks on this machine): long enough for the likelihood to see each direction move, short
// enough to follow a change of actor or light.
constexpr int kStreamWindow = 300;
constexpr int kStreamMinFrames = 30;
constexpr int kStreamRefit = 30;

// The measured model of a take (T7-T8).
struct DirectionalModel {
  Eigen::MatrixXd basis;    // N by N: U, one direction per column
  Eigen::VectorXd info;     // N: mu_k / sigma^2, a direction's information at a frame with every point
  Eigen::VectorXd process;  // N: q_k, the variance of a direction's change per frame
  double noise = 0.0;       // sigma
  // N by N, or empty (then the basis): the sliders from the directions' values, S = F x (T12's directions are not
  // orthonormal; the basis reads a direction's value, a_k = basis_k . y, and this writes it back).
  Eigen::MatrixXd synthesis;

  // (T9) sigma^2 U diag(1 / q_k) U^T, in Hessian units (FastSolver::set_temporal_metric).
  Eigen::MatrixXd metric() const;
  // A direction's smoothing reach in frames, sqrt(1 / (info_k q_k)): how many frames its estimate averages.
  double reach(int k) const;
  // (T10) The forward filter's metric at a frame with every point, sigma^2 U diag(1 / P_k) U^T.
  Eigen::MatrixXd filter_metric() const;
};

// (T7-T8) The model from the first pass's measurements. measured: N by P (y_t, T6); share: P (rho_t, 0 for a frame
// that measured nothing); mean_hessian: H_bar; noise: sigma (> 0).
DirectionalModel fit_directional_model(const Eigen::MatrixXd& measured, const std::vector<double>& share,
                                       const Eigen::MatrixXd& mean_hessian, double noise);

// (T12) The coupled model: the same local level, with one full process covariance Q of the sliders in place of
// T8's independent directions of H_bar. With each frame's measurement covariance taken as sigma^2 (rho_t H_bar)^-1
// (T7), the whitened coordinates w = T^T y, T = U diag(sqrt(mu) / sigma), have the covariance I / rho_t, so any
// Q decouples exactly in the eigenvectors V of its whitened form T^T Q T = V diag(lambda) V^T: direction k reads
// a_k = (T v_k) . y with information 1 per frame and process lambda_k, and writes back S = T^-T V a. Q is fitted by
// EM (Shumway & Stoffer 1982): E-step, each direction's RTS smoother with its lag-one covariance; M-step, the
// whitened Q = mean_t E[(w_t - w_t-1)(w_t - w_t-1)^T] (the directions' smoothed changes, their outer products
// plus each direction's posterior variance of the change), re-diagonalised; started from T8's model and run
// kCoupledIterations times. The slider motions the take shows together (eyeWide with the brows, a gaze's two
// eyes) are then smoothed together, where T8 smooths H_bar's directions apart. lambda_k >= 1 / max_frames^2, the
// reach bound of T8 in whitened units.
constexpr int kCoupledIterations = 30;
DirectionalModel fit_coupled_model(const Eigen::MatrixXd& measured, const std::vector<double>& share,
                                   const Eigen::MatrixXd& mean_hessian, double noise,
                                   double max_frames = kMaxSmoothingFrames);

// (T12) The reach bound of the coupled model. The bound of T8 guards against what the model misses of the actor
// (identity.h IdentityReport::mismatch): a misfit that changes with the expression is not white noise, and a barely
// seen direction averaged over the take integrates it (facecap's take onto Rocketbox, mismatch 8.4x the jitter:
// mouthCornerDown_L on its bound, T8's comment). Where the mismatch is under the tracking noise
// (kMismatchPerNoiseForReach; facecap's noisy own face and other actors measure 0.03-0.08x) the residual is the
// noise the model describes, and a direction is averaged over as many frames as its measured process says
// (kUncappedSmoothingFrames, beyond any take's reach in practice).
constexpr double kMismatchPerNoiseForReach = 1.0;
constexpr double kUncappedSmoothingFrames = 1000.0;
double coupled_reach_bound(double mismatch, double jitter);

// (T8) The Rauch-Tung-Striebel smoother of every direction: *smoothed (N by P) = U x_hat, unclamped.
void smooth_directions(const DirectionalModel& model, const Eigen::MatrixXd& measured, const std::vector<double>& share,
                       Eigen::MatrixXd* smoothed);

}  // namespace glissoir
