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
  smoothed->noalias() = (model.synthesis.size() ? model.synthesis : model.basis) * x;
}

namespace {

// One direction's RTS smoother with its variances (T12's E-step): smoothed means (P), and the sum over t > first of
// E[(x_t - x_t-1)^2] - (mean_t - mean_t-1)^2, the posterior variance of the changes (Var x_t + Var x_t-1 -
// 2 Cov(x_t, x_t-1), Cov(x_t, x_t-1) = J_t-1 Var x_t).
double smooth_with_variance(const DirectionSeries& series, double q, std::vector<double>* mean, std::vector<double>* var,
                            std::vector<double>* smoothed) {
  const int p = static_cast<int>(series.z.size());
  local_level_filter(series.z, series.r, series.first, q, mean, var);
  smoothed->assign(p, 0.0);
  std::vector<double>& x = *smoothed;
  x[p - 1] = (*mean)[p - 1];
  double vs = (*var)[p - 1], change_var = 0.0;
  for (int t = p - 2; t >= series.first; --t) {
    const double gain = (*var)[t] / ((*var)[t] + q);
    x[t] = (*mean)[t] + gain * (x[t + 1] - (*mean)[t]);
    const double vt = (*var)[t] + gain * gain * (vs - ((*var)[t] + q));
    change_var += vs + vt - 2.0 * gain * vs;
    vs = vt;
  }
  for (int t = 0; t < series.first; ++t) x[t] = x[series.first];
  return change_var;
}

}  // namespace

double coupled_reach_bound(double mismatch, double jitter) {
  return mismatch < kMismatchPerNoiseForReach * jitter ? kUncappedSmoothingFrames : kMaxSmoothingFrames;
}

DirectionalModel fit_coupled_model(const Eigen::MatrixXd& measured, const std::vector<double>& share,
                                   const Eigen::MatrixXd& mean_hessian, double noise, double max_frames) {
  const int n = static_cast<int>(measured.rows()), p = static_cast<int>(measured.cols());
  const DirectionalModel start = fit_directional_model(measured, share, mean_hessian, noise);
  // Whitening T = U diag(sqrt(info)) (info = mu / sigma^2): the whitened measurement has covariance I / rho_t.
  const Eigen::VectorXd root = start.info.cwiseSqrt();
  const Eigen::MatrixXd whiten = start.basis * root.asDiagonal();                  // T
  const Eigen::MatrixXd unwhiten = start.basis * root.cwiseInverse().asDiagonal();  // T^-T
  const Eigen::MatrixXd w = whiten.transpose() * measured;                          // N by P
  // T8's model in whitened units: V = I, lambda_k = q_k info_k.
  Eigen::MatrixXd v = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd lambda = start.process.cwiseProduct(start.info);
  const double floor = 1.0 / (max_frames * max_frames);
  lambda = lambda.cwiseMax(floor);
  DirectionalModel unit;  // direction series in the current V: basis V, info 1
  unit.info = Eigen::VectorXd::Ones(n);
  DirectionSeries series;
  std::vector<double> mean(p), var(p), smoothed(p);
  Eigen::MatrixXd x(n, p);
  for (int it = 0; it < kCoupledIterations; ++it) {
    unit.basis = v;
    Eigen::VectorXd change_var = Eigen::VectorXd::Zero(n);
    int pairs = 0;
    for (int k = 0; k < n; ++k) {
      direction_series(unit, w, share, k, &series);
      if (series.first < 0) return start;
      change_var[k] = smooth_with_variance(series, lambda[k], &mean, &var, &smoothed);
      x.row(k) = Eigen::Map<const Eigen::RowVectorXd>(smoothed.data(), p);
      pairs = p - 1 - series.first;
    }
    if (pairs < 2) return start;
    // M-step in V's basis, then back to whitened coordinates: Q_w = V (D D^T + diag(change_var)) V^T / pairs.
    const Eigen::MatrixXd d = x.rightCols(p - 1) - x.leftCols(p - 1);
    Eigen::MatrixXd m = d * d.transpose();
    m.diagonal() += change_var;
    const Eigen::MatrixXd q = v * (m / pairs) * v.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (q + q.transpose()));
    v = eig.eigenvectors();
    lambda = eig.eigenvalues().cwiseMax(floor);
  }
  DirectionalModel model;
  model.noise = noise;
  model.basis = whiten * v;        // analysis: a_k = (T v_k) . y
  model.synthesis = unwhiten * v;  // S = T^-T V a
  model.info = Eigen::VectorXd::Ones(n);
  model.process = lambda;
  return model;
}

}  // namespace glissoir
