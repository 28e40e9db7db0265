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

}  // namespace glissoir
