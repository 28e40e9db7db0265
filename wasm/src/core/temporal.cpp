#include "core/temporal.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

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

namespace {

// One direction's local-level model (T8): observations z (P), their variances r (P; infinite where a frame measured
// nothing), process variance q. The Kalman filter's forward pass; with `filtered`, the filtered means and variances
// kept for the smoother. Returns the log-likelihood of the innovations after the first measured frame (the
// prediction-error decomposition; the first frame only starts the filter).
double local_level_filter(const std::vector<double>& z, const std::vector<double>& r, int first, double q,
                          std::vector<double>* mean, std::vector<double>* var) {
  const int p = static_cast<int>(z.size());
  double x = z[first], v = r[first], loglik = 0.0;
  if (mean) {
    (*mean)[first] = x;
    (*var)[first] = v;
  }
  for (int t = first + 1; t < p; ++t) {
    const double predicted = v + q;
    if (std::isfinite(r[t])) {
      const double f = predicted + r[t], innovation = z[t] - x;
      loglik -= 0.5 * (std::log(f) + innovation * innovation / f);
      const double gain = predicted / f;
      x += gain * innovation;
      v = (1.0 - gain) * predicted;
    } else {
      v = predicted;
    }
    if (mean) {
      (*mean)[t] = x;
      (*var)[t] = v;
    }
  }
  return loglik;
}

struct DirectionSeries {
  std::vector<double> z, r;
  int first = -1;  // the first frame that measured something
};

// Direction k's observations z_t = u_k . y_t and variances sigma^2 / (mu_k rho_t) (T7).
void direction_series(const DirectionalModel& model, const Eigen::MatrixXd& measured, const std::vector<double>& share,
                      int k, DirectionSeries* out) {
  const int p = static_cast<int>(measured.cols());
  out->z.assign(p, 0.0);
  out->r.assign(p, std::numeric_limits<double>::infinity());
  out->first = -1;
  const auto u = model.basis.col(k);
  for (int t = 0; t < p; ++t) {
    if (!(share[t] > 0.0)) continue;
    out->z[t] = u.dot(measured.col(t));
    out->r[t] = 1.0 / (model.info[k] * share[t]);
    if (out->first < 0) out->first = t;
  }
}

}  // namespace

Eigen::MatrixXd DirectionalModel::metric() const {
  const double s2 = noise * noise;
  return basis * (s2 * process.cwiseInverse()).asDiagonal() * basis.transpose();
}

Eigen::MatrixXd DirectionalModel::filter_metric() const {
  const double s2 = noise * noise;
  const int n = static_cast<int>(process.size());
  Eigen::VectorXd weight(n);
  for (int k = 0; k < n; ++k) {
    // (T10) The steady predicted variance of a local level, q the process and r the measurement variance.
    const double q = process[k], r = 1.0 / info[k];
    const double predicted = 0.5 * (q + std::sqrt(q * q + 4.0 * q * r));
    weight[k] = s2 / predicted;
  }
  return basis * weight.asDiagonal() * basis.transpose();
}

double DirectionalModel::reach(int k) const { return std::sqrt(1.0 / (info[k] * process[k])); }

DirectionalModel fit_directional_model(const Eigen::MatrixXd& measured, const std::vector<double>& share,
                                       const Eigen::MatrixXd& mean_hessian, double noise) {
  const int n = static_cast<int>(measured.rows());
  DirectionalModel model;
  model.noise = noise;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (mean_hessian + mean_hessian.transpose()));
  model.basis = eig.eigenvectors();
  // mu_k / sigma^2; a direction the points do not see at all keeps the ridge's tiny information (fast_solver.h).
  const double floor = 1e-12 * std::max(1e-300, eig.eigenvalues().cwiseAbs().maxCoeff());
  model.info = eig.eigenvalues().cwiseMax(floor) / (noise * noise);
  model.process.resize(n);
  DirectionSeries series;
  for (int k = 0; k < n; ++k) {
    direction_series(model, measured, share, k, &series);
    // (T8) q between the bound of the reach and a change per frame far above the measured one: maximise the
    // innovations' likelihood over log q by golden section (the likelihood is smooth and, for a local level,
    // single-peaked in log q).
    const double q_min = 1.0 / (model.info[k] * kMaxSmoothingFrames * kMaxSmoothingFrames);
    double change = 0.0;
    int pairs = 0;
    for (int t = std::max(1, series.first + 1); series.first >= 0 && t < static_cast<int>(series.z.size()); ++t)
      if (std::isfinite(series.r[t]) && std::isfinite(series.r[t - 1])) {
        change += std::pow(series.z[t] - series.z[t - 1], 2);
        ++pairs;
      }
    if (pairs < 2) {
      model.process[k] = q_min;
      continue;
    }
    const double q_max = std::max(q_min * 10.0, 10.0 * change / pairs);
    const auto loglik = [&](double log_q) {
      return local_level_filter(series.z, series.r, series.first, std::exp(log_q), nullptr, nullptr);
    };
    const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = std::log(q_min), b = std::log(q_max);
    double c = b - golden * (b - a), d = a + golden * (b - a);
    double fc = loglik(c), fd = loglik(d);
    for (int it = 0; it < 40 && b - a > 1e-3; ++it) {
      if (fc > fd) {
        b = d;
        d = c;
        fd = fc;
        c = b - golden * (b - a);
        fc = loglik(c);
      } else {
        a = c;
        c = d;
        fc = fd;
        d = a + golden * (b - a);
        fd = loglik(d);
      }
    }
    // The bounds themselves compete too: a direction that never moves has its peak at q_min.
    double best = 0.5 * (a + b), best_ll = loglik(best);
    for (const double edge : {std::log(q_min), std::log(q_max)}) {
      const double ll = loglik(edge);
      if (ll > best_ll) {
        best_ll = ll;
        best = edge;
      }
    }
    model.process[k] = std::exp(best);
  }
  return model;
}

void smooth_directions(const DirectionalModel& model, const Eigen::MatrixXd& measured, const std::vector<double>& share,
                       Eigen::MatrixXd* smoothed) {
  const int n = static_cast<int>(measured.rows()), p = static_cast<int>(measured.cols());
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, p);  // the directions' smoothed curves
  DirectionSeries series;
  std::vector<double> mean(p), var(p);
  for (int k = 0; k < n; ++k) {
    direction_series(model, measured, share, k, &series);
    if (series.first < 0) continue;
    const double q = model.process[k];
    local_level_filter(series.z, series.r, series.first, q, &mean, &var);
    // Rauch-Tung-Striebel, backward: x_t = m_t + J_t (x_t+1 - m_t), J_t = v_t / (v_t + q).
    x(k, p - 1) = mean[p - 1];
    for (int t = p - 2; t >= series.first; --t) {
      const double gain = var[t] / (var[t] + q);
      x(k, t) = mean[t] + gain * (x(k, t + 1) - mean[t]);
    }
    for (int t = 0; t < series.first; ++t) x(k, t) = x(k, series.first);
  }
  smoothed->noalias() = model.basis * x;
}

}  // namespace glissoir
