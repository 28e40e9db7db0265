#include "core/fast_solver.h"

#include <algorithm>
#include <cmath>

namespace glissoir {

void FastSolver::precompute(const RigSpace& space, const Zones& zones, const FastSolverOptions& options) {
  space_ = &space;
  zones_ = &zones;
  options_ = options;
  k_ = space.point_count;
  n_ = space.slider_count;
  point_weight_.resize(k_);
  for (int i = 0; i < k_; ++i) point_weight_[i] = zones.weights[zones.point_zone[i]];
  Eigen::VectorXd w3(3 * k_);
  for (int i = 0; i < k_; ++i) w3.segment<3>(3 * i).setConstant(point_weight_[i]);
  gram_.noalias() = space.segment_slopes.transpose() * w3.asDiagonal() * space.segment_slopes;
  gram_scale_ = std::max(1e-300, gram_.diagonal().mean());
  ridge_ = 1e-9 * gram_scale_;
  smooth_ = options.smoothness * gram_scale_;
  sparse_ = options.sparsity * gram_scale_;
  all_points_.resize(k_);
  face_size_ = face_size(space.neutral);
  for (int i = 0; i < k_; ++i) all_points_[i] = i;
  seg_.assign(n_, -1);
  jac_.setZero(3 * k_, n_);
  f0_ = space.neutral;
  for (int j = 0; j < n_; ++j) set_segment(j, space.segment_of(j, space.rest_values[j]));
  hess_data_.resize(n_, n_);
  hess_.resize(n_, n_);
  hess_full_valid_ = false;
  last_valid_.assign(k_, 1);
  w3_.resize(3 * k_);
  delta_.resize(3 * k_);
  target_r_.resize(3 * k_);
  fit_.resize(3 * k_);
  resid_.resize(3 * k_);
  c_.resize(n_);
  s_.resize(n_);
  lo_.resize(n_);
  hi_.resize(n_);
  sign_.resize(n_);
  qp_.resize(n_);
}

void FastSolver::set_segment(int j, int seg) {
  if (seg_[j] == seg) return;
  if (seg_[j] >= 0) f0_ -= space_->segment_bases.col(seg_[j]);
  f0_ += space_->segment_bases.col(seg);
  jac_.col(j) = space_->segment_slopes.col(seg);
  seg_[j] = seg;
  hess_full_valid_ = false;
}

void FastSolver::rebuild_hessian(const unsigned char* valid) {
  bool all_valid = true;
  for (int i = 0; i < k_ && all_valid; ++i) all_valid = valid[i] != 0;
  if (all_valid && hess_full_valid_) return;
  // Gather of the precomputed Gram matrix for the current segments (eq. 3.12 columns).
  for (int a = 0; a < n_; ++a)
    for (int b = 0; b < n_; ++b) hess_data_(a, b) = gram_(seg_[a], seg_[b]);
  // Minus the rank-3 contribution of each missing point.
  for (int i = 0; i < k_; ++i) {
    if (valid[i]) continue;
    hess_data_.noalias() -= point_weight_[i] * jac_.middleRows<3>(3 * i).transpose() * jac_.middleRows<3>(3 * i);
  }
  hess_full_valid_ = all_valid;
}

bool FastSolver::try_escape() {
  // resid_ holds W (target - fit) for the current solution.
  const RigSpace& sp = *space_;
  double best_gain = 0.0;
  int best_j = -1, best_seg = -1;
  double best_value = 0.0;
  for (int j = 0; j < n_; ++j) {
    const int first = sp.segment_offsets[j], last = sp.segment_offsets[j + 1];
    if (last - first < 2) continue;
    const int s = seg_[j];
    for (int s2 = first; s2 < last; ++s2) {
      if (s2 == s) continue;
      // Moving S_j from x in segment s to y in s2 changes f by d0 + y a2, d0 = base2 - base - x a.
      delta_ = sp.segment_bases.col(s2) - sp.segment_bases.col(s) - s_[j] * sp.segment_slopes.col(s);
      const auto a2 = sp.segment_slopes.col(s2);
      const double ra = resid_.dot(a2), rd = resid_.dot(delta_);
      const double aa = a2.dot(a2.cwiseProduct(w3_)), da = delta_.dot(a2.cwiseProduct(w3_));
      const double dd = delta_.dot(delta_.cwiseProduct(w3_));
      double y = aa > 0.0 ? (ra - da) / aa : sp.segment_lower[s2];
      y = std::min(std::max(y, sp.segment_lower[s2]), sp.segment_upper[s2]);
      // Energy change: -2 r.(d0 + y a2) + |d0 + y a2|^2_W.
      const double change = -2.0 * (rd + y * ra) + dd + 2.0 * y * da + y * y * aa;
      if (change < best_gain) {
        best_gain = change;
        best_j = j;
        best_seg = s2;
        best_value = y;
      }
    }
  }
  const double energy = resid_.dot(resid_.cwiseQuotient(w3_.cwiseMax(1e-300)));
  if (best_j < 0 || -best_gain <= 1e-9 * energy) return false;
  set_segment(best_j, best_seg);
  s_[best_j] = best_value;
  return true;
}

FrameResult FastSolver::solve_frame(const double* target, const unsigned char* valid, const double* previous,
                                    double* sliders) {
  FrameResult result;
  const RigSpace& sp = *space_;
  for (int i = 0; i < k_; ++i) {
    const double w = valid[i] ? point_weight_[i] : 0.0;
    w3_.segment<3>(3 * i).setConstant(w);
    result.valid_points += valid[i] ? 1 : 0;
  }
  // Missing points carry weight 0; give them a finite target so that 0 * NaN never appears.
  const Eigen::Map<const Eigen::VectorXd> fixed(target, 3 * k_);
  for (int r = 0; r < 3 * k_; ++r) target_r_[r] = valid[r / 3] ? fixed[r] : 0.0;
  for (int j = 0; j < n_; ++j) {
    s_[j] = sp.clamp(j, sliders[j]);
    set_segment(j, sp.segment_of(j, s_[j]));
  }
  bool hess_dirty = true;
  double previous_energy = -1.0;
  const bool realign = options_.realign_every > 0;
  for (int it = 0; it < options_.max_iterations; ++it) {
    result.iterations = it + 1;
    if (realign && it % options_.realign_every == 0) {
      fit_.noalias() = jac_ * s_;
      fit_ += f0_;
      realign_frame(target, fit_.data(), valid, *zones_, all_points_, options_.realign, face_size_, target_r_.data());
      for (int r = 0; r < 3 * k_; ++r)
        if (!valid[r / 3]) target_r_[r] = 0.0;
    }
    // Escapes: the piecewise-linear model is not convex across segments, so a local solve can stop in the wrong
    // segment of a multi-state slider (its -1 state is not the mirror of its +1 state). After each local solve,
    // each such slider's best value in each other segment, with the others fixed, is found in closed form; if
    // one lowers the energy the slider jumps there and the local solve runs again.
    for (int escape = 0; escape <= n_; ++escape) {
      // Bounded solve inside the current segments; move across inner states while that lowers the energy.
      for (int round = 0; round < 4 * n_ + 4; ++round) {
        if (hess_dirty) {
          rebuild_hessian(valid);
          hess_ = hess_data_;
          hess_.diagonal().array() += ridge_ + smooth_ * (previous ? 1.0 : 0.0);
          hess_dirty = false;
        }
        resid_ = (target_r_ - f0_).cwiseProduct(w3_);
        c_.noalias() = jac_.transpose() * resid_;
        for (int j = 0; j < n_; ++j) {
          const int s = seg_[j];
          lo_[j] = sp.segment_lower[s];
          hi_[j] = sp.segment_upper[s];
          sign_[j] = sp.segment_lower[s] >= sp.rest_values[j] ? 1.0 : -1.0;
          c_[j] += ridge_ * sp.rest_values[j] - 0.5 * sparse_ * sign_[j];
          if (previous) c_[j] += smooth_ * previous[j];
        }
        solve_box_qp(hess_, c_, lo_, hi_, &s_, &qp_);
        // Segment moves: a slider on an inner state whose neighbouring segment still descends.
        bool moved = false;
        fit_.noalias() = jac_ * s_;
        fit_ += f0_;
        resid_ = (target_r_ - fit_).cwiseProduct(w3_);
        for (int j = 0; j < n_; ++j) {
          const int s = seg_[j];
          const double reg = ridge_ * (s_[j] - sp.rest_values[j]) + (previous ? smooth_ * (s_[j] - previous[j]) : 0.0);
          if (s_[j] >= hi_[j] && s + 1 < sp.segment_offsets[j + 1]) {
            const double slope = -sp.segment_slopes.col(s + 1).dot(resid_) + reg +
                                 0.5 * sparse_ * (sp.segment_lower[s + 1] >= sp.rest_values[j] ? 1.0 : -1.0);
            if (slope < 0.0) {
              set_segment(j, s + 1);
              moved = true;
            }
          } else if (s_[j] <= lo_[j] && s > sp.segment_offsets[j]) {
            const double slope = sp.segment_slopes.col(s - 1).dot(resid_) - reg -
                                 0.5 * sparse_ * (sp.segment_lower[s - 1] >= sp.rest_values[j] ? 1.0 : -1.0);
            if (slope < 0.0) {
              set_segment(j, s - 1);
              moved = true;
            }
          }
        }
        if (!moved) break;
        hess_dirty = true;
      }
      if (!try_escape()) break;
      hess_dirty = true;
    }
    resid_ = target_r_ - fit_;
    double energy = 0.0;
    for (int r = 0; r < 3 * k_; ++r)
      if (valid[r / 3]) energy += resid_[r] * resid_[r];
    result.energy_realigned = energy;
    if (!realign) break;  // without realignment one bounded solve is the exact minimiser
    if (previous_energy >= 0.0 && std::abs(previous_energy - energy) <= options_.relative_tolerance * previous_energy)
      break;
    previous_energy = energy;
  }
  double fixed_energy = 0.0;
  for (int r = 0; r < 3 * k_; ++r)
    if (valid[r / 3]) fixed_energy += (fixed[r] - fit_[r]) * (fixed[r] - fit_[r]);
  result.energy_fixed = fixed_energy;
  for (int j = 0; j < n_; ++j) sliders[j] = s_[j];
  return result;
}

}  // namespace glissoir
