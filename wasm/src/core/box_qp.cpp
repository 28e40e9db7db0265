#include "core/box_qp.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace glissoir {

void BoxQpWorkspace::resize(int n) {
  chol.resize(n, n);
  g.resize(n);
  d.resize(n);
  trial.resize(n);
  step.resize(n);
  hstep.resize(n);
  free_set.reserve(n);
}

BoxQpResult solve_box_qp(const Eigen::MatrixXd& h, const Eigen::VectorXd& c, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, Eigen::VectorXd* x_io, BoxQpWorkspace* ws, int max_iterations,
                         double step_tolerance) {
  Eigen::VectorXd& x = *x_io;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i) x[i] = std::min(std::max(x[i], lo[i]), hi[i]);
  BoxQpResult result;
  for (int it = 0; it < max_iterations; ++it) {
    result.iterations = it + 1;
    ws->g.noalias() = h * x;
    ws->g -= c;
    // Free set: not on a bound with the gradient pushing out of the box.
    ws->free_set.clear();
    for (int i = 0; i < n; ++i) {
      const bool at_lo = x[i] <= lo[i] && ws->g[i] > 0.0;
      const bool at_hi = x[i] >= hi[i] && ws->g[i] < 0.0;
      if (!at_lo && !at_hi) ws->free_set.push_back(i);
    }
    const int f = static_cast<int>(ws->free_set.size());
    if (f == 0) {
      result.converged = true;
      break;
    }
    // Cholesky of H_FF in place (Eigen's blocked LLT on a block of the workspace: no allocation), then
    // d_F = -H_FF^-1 g_F.
    for (int b = 0; b < f; ++b)
      for (int a = 0; a < f; ++a) ws->chol(a, b) = h(ws->free_set[a], ws->free_set[b]);
    for (int a = 0; a < f; ++a) ws->d[a] = -ws->g[ws->free_set[a]];
    {
      Eigen::Ref<Eigen::MatrixXd> block(ws->chol.topLeftCorner(f, f));
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(block);
      if (llt.info() != Eigen::Success) {
        result.converged = false;
        break;
      }
      Eigen::Ref<Eigen::VectorXd> rhs(ws->d.head(f));
      llt.solveInPlace(rhs);
    }
    double max_step = 0.0;
    for (int a = 0; a < f; ++a) max_step = std::max(max_step, std::abs(ws->d[a]));
    if (max_step < step_tolerance) {
      result.converged = true;
      break;
    }
    // Projected backtracking line search on q (Armijo, sufficient decrease 1e-4).
    double alpha = 1.0;
    bool moved = false;
    for (int ls = 0; ls < 30; ++ls) {
      ws->trial = x;
      for (int a = 0; a < f; ++a) {
        const int i = ws->free_set[a];
        ws->trial[i] = std::min(std::max(x[i] + alpha * ws->d[a], lo[i]), hi[i]);
      }
      ws->step = ws->trial - x;
      ws->hstep.noalias() = h * ws->step;
      const double decrease = ws->g.dot(ws->step) + 0.5 * ws->step.dot(ws->hstep);
      if (decrease <= 1e-4 * ws->g.dot(ws->step)) {
        x = ws->trial;
        moved = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!moved) {
      result.converged = true;  // no descent left at machine precision
      break;
    }
  }
  return result;
}

}  // namespace glissoir
