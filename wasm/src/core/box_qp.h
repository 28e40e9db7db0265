// Bounded convex quadratic program, small and dense:  min q(x) = 1/2 x^T H x - c^T x  subject to lo <= x <= hi.
// The per-frame problem of the fast solver (one frame of eq. 3.7 inside one segment of every slider).
//
// Method: projected Newton with an active set (Bertsekas 1982). At x, a variable is held when it sits on a bound
// and the gradient pushes outward; the Newton step is solved on the free variables by a Cholesky of H_FF, then
// projected onto the box with a backtracking (Armijo) line search. On a quadratic the full step is exact on its
// face, so with a warm start from the previous frame it usually ends in 1–3 iterations.
// Tried first: cyclic coordinate descent on the same H (cheaper per sweep, N^2). On facecap's 52 ARKit shapes,
// whose columns are strongly correlated (blink / squint, smile / dimple), it needed hundreds of sweeps to reach the
// same energy; projected Newton reached it in a few iterations. All storage is in the workspace: nothing allocates.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace glissoir {

struct BoxQpWorkspace {
  Eigen::MatrixXd chol;   // n by n, the Cholesky factor of H_FF in its top-left corner
  Eigen::VectorXd g, d, trial, step, hstep;
  std::vector<int> free_set;
  std::vector<int> factored_set;  // the free set chol holds the factor of
  void resize(int n);
};

struct BoxQpResult {
  int iterations = 0;
  bool converged = false;
};

// H: n by n symmetric positive definite (the caller adds a ridge); x: in = start (clamped here), out = solution.
// Stops when the Newton step on the free set is below step_tolerance (in units of x) or after max_iterations.
BoxQpResult solve_box_qp(const Eigen::MatrixXd& h, const Eigen::VectorXd& c, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, Eigen::VectorXd* x, BoxQpWorkspace* ws,
                         int max_iterations = 50, double step_tolerance = 1e-10);

}  // namespace glissoir
