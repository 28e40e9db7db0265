#include "core/temporal.h"

namespace glissoir {

const double* causal_anchor(int t, const std::vector<unsigned char>& solved, double smoothness,
                            const NeighbourSliders& neighbour) {
  const bool has_previous = t > 0 && solved[t - 1];
  return has_previous && smoothness > 0.0 ? neighbour(t - 1) : nullptr;
}

void SmoothingSweep::run(const RigSpace& space, const std::vector<unsigned char>& solved,
                         const std::vector<unsigned char>& held, int first, int count, bool backward, double relaxation,
                         const NeighbourSliders& neighbour, const AnchoredSolve& solve, Eigen::MatrixXd* curves) {
  const int p = static_cast<int>(curves->cols());
  anchor_.resize(space.slider_count);
  for (int c = 0; c < count; ++c) {
    const int t = backward ? first + count - 1 - c : first + c;
    if (held[t]) continue;
    // The frame's share of W sum ||S_t - S_t-1||^2: m ||S_t - mean of its m neighbours||^2 (T2).
    anchor_.setZero();
    int m = 0;
    for (const int u : {t - 1, t + 1}) {
      if (u < 0 || u >= p || !solved[u] || held[u]) continue;
      anchor_ += Eigen::Map<const Eigen::VectorXd>(neighbour(u), space.slider_count);
      ++m;
    }
    if (m == 0) continue;
    anchor_ /= m;
    before_ = curves->col(t);
    solve(t, anchor_.data(), m);
    if (relaxation != 1.0) {
      // Projected over-relaxation (T5): S <- clamp(S_old + omega (S_gs - S_old)).
      for (int j = 0; j < space.slider_count; ++j)
        (*curves)(j, t) = space.clamp(j, before_[j] + relaxation * (curves->coeff(j, t) - before_[j]));
    }
  }
}

}  // namespace glissoir
