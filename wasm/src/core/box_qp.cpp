#include "core/box_qp.h"

#include <algorithm>
#include <cmath>

#include "core/dense_kernels.h"

namespace glissoir {

void BoxQpWorkspace::resize(int n) {
  chol.resize(n, n);
  g.resize(n);
  d.resize(n);
  trial.resize(n);
  step.resize(n);
  hstep.resize(n);
  free_set.reserve(n);
  factored_set.reserve(n);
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
    // g = H x - c; after a step it is updated as g + H step (H step is the line search's), one product fewer.
    if (it == 0) {
      kernels::gemv(n, n, h.data(), n, x.data(), ws->g.data());
      ws->g -= c;
    }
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
    // Cholesky of H_FF in place (the lower triangle of the workspace's top-left block: no allocation), then
    // d_F = -H_FF^-1 g_F. dense_kernels.h: Eigen's LLT would run scalar in WASM.
    // H is fixed within the call: when the free set is the one factored last, its factor is still valid.
    if (it == 0 || ws->free_set != ws->factored_set) {
      for (int b = 0; b < f; ++b) {
        const double* hb = h.data() + static_cast<Eigen::Index>(ws->free_set[b]) * n;
        double* cb = ws->chol.data() + static_cast<Eigen::Index>(b) * n;
        for (int a = b; a < f; ++a) cb[a] = hb[ws->free_set[a]];
      }
      if (!kernels::cholesky(f, ws->chol.data(), n)) {
        result.converged = false;
        ws->factored_set.clear();
        break;
      }
      ws->factored_set = ws->free_set;  // capacity reserved in resize: no allocation
    }
    for (int a = 0; a < f; ++a) ws->d[a] = -ws->g[ws->free_set[a]];
    kernels::cholesky_solve(f, ws->chol.data(), n, ws->d.data());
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
      // The projection can leave nothing of the Newton step (a free variable at its bound, pushed outward by a
      // round-off gradient): then x is the solution, and iterating on would repeat the same zero step.
      if (alpha == 1.0 && ws->step.cwiseAbs().maxCoeff() < step_tolerance) break;
      kernels::gemv(n, n, h.data(), n, ws->step.data(), ws->hstep.data());
      const double gs = kernels::dot(n, ws->g.data(), ws->step.data());
      const double decrease = gs + 0.5 * kernels::dot(n, ws->step.data(), ws->hstep.data());
      if (decrease <= 1e-4 * gs) {
        x = ws->trial;
        ws->g += ws->hstep;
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
