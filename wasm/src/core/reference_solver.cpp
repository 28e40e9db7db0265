#include "core/reference_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace glissoir {

void ReferenceSolver::begin(const RigSpace& space, const Zones& zones, const Eigen::MatrixXd& targets,
                            const std::vector<unsigned char>& valid, const Eigen::MatrixXd& sliders,
                            const ReferenceOptions& options) {
  space_ = &space;
  zones_ = &zones;
  fixed_ = &targets;
  valid_ = &valid;
  options_ = options;
  k_ = space.point_count;
  n_ = space.slider_count;
  z_ = static_cast<int>(targets.cols());
  gamma_ = options.gamma > 0.0 ? options.gamma : 10.0 / std::max(1, z_);
  s_ = sliders;
  for (int t = 0; t < z_; ++t)
    for (int j = 0; j < n_; ++j) s_(j, t) = space.clamp(j, s_(j, t));
  grad_.setZero(n_, z_);
  trial_.resize(n_, z_);
  fits_.resize(3 * k_, z_);
  targets_r_ = targets;
  for (int t = 0; t < z_; ++t)
    for (int r = 0; r < 3 * k_; ++r)
      if (!valid[static_cast<size_t>(t) * k_ + r / 3]) targets_r_(r, t) = 0.0;
  w3_.resize(3 * k_);
  for (int i = 0; i < k_; ++i) w3_.segment<3>(3 * i).setConstant(zones.weights[zones.point_zone[i]]);
  all_points_.resize(k_);
  face_size_ = face_size(space.neutral);
  for (int i = 0; i < k_; ++i) all_points_[i] = i;
  lambda_ = 1.0;
  dist_ = std::numeric_limits<double>::infinity();
  delta_ = std::numeric_limits<double>::infinity();
  first_ = true;
  skipped_ = false;
  done_ = false;
  iter_ = 0;
  evaluations_ = 0;
}

void ReferenceSolver::fit_all(const Eigen::MatrixXd& s, Eigen::MatrixXd* fits) const {
  for (int t = 0; t < z_; ++t) evaluate_rig(*space_, s.col(t).data(), fits->col(t).data());  // eq. 3.5
}

// CALCULDISTANCE (eq. 3.7), over valid points; zone-weighted when optimising, plain when reporting.
double ReferenceSolver::energy(const Eigen::MatrixXd& s, const Eigen::MatrixXd& targets, bool weighted) const {
  const RigSpace& sp = *space_;
  double total = 0.0;
  Eigen::VectorXd f(3 * k_);  // one buffer per call (the trial loop is not the hot allocation path)
  for (int t = 0; t < z_; ++t) {
    evaluate_rig(sp, s.col(t).data(), f.data());
    const unsigned char* v = valid_->data() + static_cast<size_t>(t) * k_;
    for (int r = 0; r < 3 * k_; ++r) {
      if (!v[r / 3]) continue;
      const double d = targets(r, t) - f[r];
      total += (weighted ? w3_[r] : 1.0) * d * d;
    }
  }
  return total;
}

// CALCULGRADIENT (eq. 3.14): dE/dS_jt = -2 sum_i w_i (Target - f)_i . slope_j(S_jt).
void ReferenceSolver::gradient() {
  const RigSpace& sp = *space_;
  Eigen::VectorXd resid(3 * k_);
  for (int t = 0; t < z_; ++t) {
    const unsigned char* v = valid_->data() + static_cast<size_t>(t) * k_;
    for (int r = 0; r < 3 * k_; ++r) resid[r] = v[r / 3] ? w3_[r] * (targets_r_(r, t) - fits_(r, t)) : 0.0;
    for (int j = 0; j < n_; ++j) grad_(j, t) = -2.0 * sp.segment_slopes.col(sp.segment_of(j, s_(j, t))).dot(resid);
  }
}

// RECHERCHELINEAIRE (Algorithm 1), written as the loop its tail recursion is.
double ReferenceSolver::search(double lambda, double mu, double dist, bool* improved) {
  const double start = dist;
  auto trial_energy = [&](double step) {
    trial_ = s_ - step * grad_;
    for (int t = 0; t < z_; ++t)
      for (int j = 0; j < n_; ++j) trial_(j, t) = space_->clamp(j, trial_(j, t));
    ++evaluations_;
    return energy(trial_, targets_r_, true);
  };
  // A guard the thesis does not need to state: a non-finite or absurd step ends the search (mu would never fall
  // below epsilon).
  for (int depth = 0; depth < 200 && std::isfinite(mu) && !(mu < options_.epsilon); ++depth) {
    mu /= 2.0;
    const double left = trial_energy(lambda - mu);
    const double right = trial_energy(lambda + mu);
    if (left < right && left < dist) {
      dist = left;
      lambda -= mu;
    } else if (right < left && right < dist) {
      dist = right;
      lambda += mu;
    }
  }
  *improved = dist < start;
  return lambda;
}

bool ReferenceSolver::iterate(int iterations) {
  for (int n = 0; n < iterations && !done_; ++n) {
    if (!(delta_ > gamma_) || iter_ >= options_.max_iterations) {
      done_ = true;
      break;
    }
    fit_all(s_, &fits_);  // MAJPOSE
    ++iter_;
    if (options_.realign_every > 0 && iter_ % options_.realign_every == 0) {
      Eigen::VectorXd out(3 * k_);
      for (int t = 0; t < z_; ++t) {
        const unsigned char* v = valid_->data() + static_cast<size_t>(t) * k_;
        realign_frame(fixed_->col(t).data(), fits_.col(t).data(), v, *zones_, all_points_, options_.realign,
                      face_size_, out.data());
        for (int r = 0; r < 3 * k_; ++r) targets_r_(r, t) = v[r / 3] ? out[r] : 0.0;
      }
    }
    const double previous = dist_;
    dist_ = energy(s_, targets_r_, true);
    ++evaluations_;
    // After a skipped step (monotone) S did not move, so |Δdist| says nothing about convergence: keep the last one.
    if (!skipped_) delta_ = first_ ? std::numeric_limits<double>::infinity() : std::abs(previous - dist_);
    skipped_ = false;
    first_ = false;
    gradient();
    bool improved = false;
    lambda_ = search(lambda_, lambda_, dist_, &improved);
    if (options_.monotone && !improved) {
      lambda_ *= 0.25;
      skipped_ = true;
      // Give up when even the smallest step Algorithm 1 tries no longer helps.
      if (lambda_ < options_.epsilon * 1e-6) done_ = true;
      continue;
    }
    s_ -= lambda_ * grad_;
    for (int t = 0; t < z_; ++t)
      for (int j = 0; j < n_; ++j) s_(j, t) = space_->clamp(j, s_(j, t));
    lambda_ *= 2.0;
    if (!std::isfinite(lambda_) || !std::isfinite(dist_)) {
      done_ = true;
      break;
    }
  }
  if (!(delta_ > gamma_)) done_ = true;
  return done_;
}

double ReferenceSolver::energy_realigned() const { return energy(s_, targets_r_, false); }

double ReferenceSolver::energy_fixed() const {
  // Missing entries of the fixed targets are NaN, but energy() skips them through valid_.
  return energy(s_, *fixed_, false);
}

}  // namespace glissoir
