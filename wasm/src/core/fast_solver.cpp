#include "core/fast_solver.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/dense_kernels.h"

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
  for (auto& m : jac_axis_) m.setZero(k_, n_);
  for (auto& m : pose_p0_) m.resize(4, n_);
  jtwf0_.resize(n_);
  multi_segment_ = false;
  for (int j = 0; j < n_; ++j) multi_segment_ |= space.segment_offsets[j + 1] - space.segment_offsets[j] > 1;
  pose_v_.resize(k_, 4);
  depth_jac_.setZero(k_, n_);
  depth_scaled_.setZero(k_, n_);
  depth_p0_.setZero(4, n_);
  depth_q_.setZero(n_);
  depth_f0_.setZero(k_);
  depth_on_ = false;
  if (offset_.size() != 3 * k_) offset_.setZero(3 * k_);
  if (prior_.rows() != n_) prior_.setZero(n_, n_);
  prior_rest_ = prior_ * space.rest_values;
  prior_s_.resize(n_);
  if (metric_.size() > 0 && metric_.rows() != n_) metric_.resize(0, 0);
  metric_a_.setZero(n_);
  metric_s_.setZero(n_);
  f0_ = space.neutral + offset_;
  for (int j = 0; j < n_; ++j) set_segment(j, space.segment_of(j, space.rest_values[j]));
  hess_data_.resize(n_, n_);
  hess_.resize(n_, n_);
  hess_full_valid_ = false;
  last_valid_.assign(k_, 1);
  robust_w_.setOnes(k_);
  robust_active_ = false;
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
  pose_bt_.resize(n_, 6);
  pose_zt_.resize(n_, 6);
  base_target_.resize(3 * k_);
  pose_valid_ = false;
}

void FastSolver::set_model_offset(const Eigen::VectorXd& offset) {
  if (space_ && offset_.size() == offset.size()) f0_ += offset - offset_;
  offset_ = offset;
  pose_base_dirty_ = true;
}

void FastSolver::set_slider_prior(const Eigen::VectorXd& weights) {
  set_slider_prior(Eigen::MatrixXd(weights.asDiagonal()));
}

void FastSolver::set_slider_prior(const Eigen::MatrixXd& weights) {
  prior_ = weights;
  if (space_ && prior_.rows() == n_) prior_rest_ = prior_ * space_->rest_values;
  hess_full_valid_ = false;  // the prior is folded into hess_data_
}

void FastSolver::set_segment(int j, int seg) {
  if (seg_[j] == seg) return;
  if (seg_[j] >= 0) f0_ -= space_->segment_bases.col(seg_[j]);
  f0_ += space_->segment_bases.col(seg);
  jac_.col(j) = space_->segment_slopes.col(seg);
  pose_base_dirty_ = true;
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < k_; ++i) jac_axis_[a](i, j) = space_->segment_slopes(3 * i + a, seg);
  seg_[j] = seg;
  hess_full_valid_ = false;
}

void FastSolver::rebuild_hessian(const unsigned char* valid) {
  bool all_valid = !robust_active_;
  for (int i = 0; i < k_ && all_valid; ++i) all_valid = valid[i] != 0;
  if (all_valid && hess_full_valid_) return;
  // Gather of the precomputed Gram matrix for the current segments (eq. 3.12 columns).
  for (int a = 0; a < n_; ++a)
    for (int b = 0; b < n_; ++b) hess_data_(a, b) = gram_(seg_[a], seg_[b]);
  // Minus the rank-3 contribution of each missing point, and (1 - w) of it for a point the robust weights lower.
  for (int i = 0; i < k_; ++i) {
    const double drop = valid[i] ? 1.0 - robust_w_[i] : 1.0;
    if (drop <= 0.0) continue;
    hess_data_.noalias() -= (drop * point_weight_[i]) * jac_.middleRows<3>(3 * i).transpose() * jac_.middleRows<3>(3 * i);
  }
  // The prior is constant across rounds and frames: added here, once per segment or validity change, not per round.
  hess_data_ += prior_;
  hess_full_valid_ = all_valid;
  depth_in_hessian_ = depth_on_;
  if (depth_on_) {
    // J^T W J with W = I - drop d d^T: minus drop D^T diag(w) D, D = d^T J per point. The direction is the frame's,
    // so the Hessian is rebuilt at the next frame (solve_frame clears hess_full_valid_).
    update_depth_jacobian();
    hess_data_.noalias() -= depth_drop_ * depth_jac_.transpose() * depth_scaled_;
  }
}

void FastSolver::update_depth_jacobian() {
  depth_jac_ = depth_d_.x() * jac_axis_[0] + depth_d_.y() * jac_axis_[1] + depth_d_.z() * jac_axis_[2];
  for (int i = 0; i < k_; ++i) depth_scaled_.row(i) = w3_[3 * i] * depth_jac_.row(i);
}

void FastSolver::set_depth_axis(const double* axis, const Eigen::Matrix3d& rotation) {
  // The axis in the target's space, carried into the rig's by the frame's starting pose (y = R x + t) and kept for
  // the frame: the pose moves it by far less than the depth's uncertainty.
  depth_on_ = axis && options_.depth_weight < 1.0;
  if (!depth_on_) return;
  const Eigen::Vector3d d = rotation * Eigen::Map<const Eigen::Vector3d>(axis);
  if (!(d.norm() > 0.0) || !d.allFinite()) {
    depth_on_ = false;
    return;
  }
  depth_d_ = d.normalized();
  depth_drop_ = 1.0 - std::max(0.0, options_.depth_weight);
  pose_base_dirty_ = true;
}

void FastSolver::weigh_depth(Eigen::VectorXd* r) const {
  if (!depth_on_) return;
  for (int i = 0; i < k_; ++i) {
    auto ri = r->segment<3>(3 * i);
    ri -= (depth_drop_ * depth_d_.dot(ri)) * depth_d_;
  }
}

bool FastSolver::try_escape(const double* anchor, double smooth, double metric_weight) {
  // resid_ holds W (target - fit) for the current solution.
  const RigSpace& sp = *space_;
  double best_gain = 0.0;
  int best_j = -1, best_seg = -1;
  double best_value = 0.0;
  prior_s_.noalias() = prior_ * s_;
  prior_s_ -= prior_rest_;
  // With the metric (T9; metric_weight m > 0), its pull m A (S - a) (metric_a_ holds m A a).
  if (metric_weight > 0.0) metric_s_.noalias() = metric_weight * (metric_ * s_) - metric_a_;
  for (int j = 0; j < n_; ++j) {
    const int first = sp.segment_offsets[j], last = sp.segment_offsets[j + 1];
    if (last - first < 2) continue;
    const int s = seg_[j];
    const double x = s_[j], rest = sp.rest_values[j];
    // The terms the bounded solve minimises besides the data, along S_j with the others fixed: (y - x)^2 q +
    // 2 (y - x) g + sparse |y - rest| (ridge, the prior on combinations, the smoothness anchor, the L1 term).
    // Judged on the data alone, an escape the prior or the anchor undoes was taken again at once: escape, solve,
    // segment move back, escape... up to n + 1 times a solve (README "Benchmark": Rocketbox with 468 points).
    const double q = ridge_ + prior_(j, j) + (anchor ? smooth : 0.0) + (metric_weight > 0.0 ? metric_weight * metric_(j, j) : 0.0);
    const double g = ridge_ * (x - rest) + prior_s_[j] + (anchor ? smooth * (x - anchor[j]) : 0.0) +
                     (metric_weight > 0.0 ? metric_s_[j] : 0.0);
    const double l1_x = sparse_ * std::abs(x - rest);
    for (int s2 = first; s2 < last; ++s2) {
      if (s2 == s) continue;
      // Moving S_j from x in segment s to y in s2 changes f by d0 + y a2, d0 = base2 - base - x a.
      delta_ = sp.segment_bases.col(s2) - sp.segment_bases.col(s) - x * sp.segment_slopes.col(s);
      const auto a2 = sp.segment_slopes.col(s2);
      const double ra = resid_.dot(a2), rd = resid_.dot(delta_);
      const double aa = a2.dot(a2.cwiseProduct(w3_)), da = delta_.dot(a2.cwiseProduct(w3_));
      const double dd = delta_.dot(delta_.cwiseProduct(w3_));
      const double sign2 = sp.segment_lower[s2] >= rest ? 1.0 : -1.0;  // no segment straddles the rest value
      double y = aa + q > 0.0 ? (ra - da - g + x * q - 0.5 * sparse_ * sign2) / (aa + q) : sp.segment_lower[s2];
      y = std::min(std::max(y, sp.segment_lower[s2]), sp.segment_upper[s2]);
      // Energy change: -2 r.(d0 + y a2) + |d0 + y a2|^2_W, plus the other terms'.
      const double change = -2.0 * (rd + y * ra) + dd + 2.0 * y * da + y * y * aa + (y - x) * (y - x) * q +
                            2.0 * (y - x) * g + sparse_ * std::abs(y - rest) - l1_x;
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

void FastSolver::pose_moments() {
  // Centroid of the (posed) target over the weighted points, then C = sum w Q^T Q, B = sum w Q^T J, g = Q^T W r0
  // with Q_i = [-[u_i]x, I], u_i = y_i - centroid. The centroid makes C block-diagonal. B comes from three
  // small products over the per-axis Jacobians: P_a = V^T J_a with V = [w, w u_x, w u_y, w u_z] (K by 4).
  double wsum = 0.0;
  Eigen::Vector3d cent = Eigen::Vector3d::Zero();
  for (int i = 0; i < k_; ++i) {
    cent += w3_[3 * i] * target_r_.segment<3>(3 * i);
    wsum += w3_[3 * i];
  }
  cent /= std::max(wsum, 1e-300);
  centroid_ = cent;
  Eigen::Matrix3d rot_block = Eigen::Matrix3d::Zero();
  pose_g_.setZero();
  for (int i = 0; i < k_; ++i) {
    const double w = w3_[3 * i];
    if (w <= 0.0) continue;
    const Eigen::Vector3d u = target_r_.segment<3>(3 * i) - cent;
    rot_block += w * (u.squaredNorm() * Eigen::Matrix3d::Identity() - u * u.transpose());
    if (depth_on_) {
      // Q^T W Q's rotation block: [u]x^T (I - drop d d^T) [u]x = |u|^2 I - u u^T - drop (u x d)(u x d)^T.
      const Eigen::Vector3d ud = u.cross(depth_d_);
      rot_block -= (w * depth_drop_) * ud * ud.transpose();
    }
    const Eigen::Vector3d r = resid_.segment<3>(3 * i);  // already weighted
    pose_g_.head<3>() += u.cross(r);
    pose_g_.tail<3>() += r;
  }
  // y = R x + t, so V^T J_a = [1 0; (t - c) R] [w, w x]^T J_a: the K by N products are made once per frame (and
  // after a segment change), on the fixed target x; each Gauss-Newton iteration only recombines them (4 by N).
  if (pose_base_dirty_) {
    for (int i = 0; i < k_; ++i) {
      const double w = w3_[3 * i];
      pose_v_(i, 0) = w;
      if (w > 0.0)
        pose_v_.block<1, 3>(i, 1) = w * Eigen::Map<const Eigen::Vector3d>(raw_target_ + 3 * i).transpose();
      else
        pose_v_.block<1, 3>(i, 1).setZero();
    }
    // P0_a(:, j) = V^T J_a(:, j): four dot products over the K points per slider (dense_kernels.h dot4).
    for (int a = 0; a < 3; ++a)
      for (int j = 0; j < n_; ++j)
        kernels::dot4(k_, jac_axis_[a].col(j).data(), pose_v_.col(0).data(), pose_v_.col(1).data(),
                      pose_v_.col(2).data(), pose_v_.col(3).data(), pose_p0_[a].col(j).data());
    delta_ = f0_.cwiseProduct(w3_);
    kernels::gemv_t(3 * k_, n_, jac_.data(), 3 * k_, delta_.data(), jtwf0_.data());
    if (depth_on_) {
      // The same moments of D = d^T J (V^T D, 4 by N) and D^T (w (d . f0)): the depth weight's share of B and c.
      for (int j = 0; j < n_; ++j)
        kernels::dot4(k_, depth_jac_.col(j).data(), pose_v_.col(0).data(), pose_v_.col(1).data(),
                      pose_v_.col(2).data(), pose_v_.col(3).data(), depth_p0_.col(j).data());
      for (int i = 0; i < k_; ++i) depth_f0_[i] = w3_[3 * i] * depth_d_.dot(f0_.segment<3>(3 * i));
      depth_q_.noalias() = depth_jac_.transpose() * depth_f0_;
    }
    pose_base_dirty_ = false;
  }
  // P_a = [1 0; (t - c) R] P0_a (4 by N), one slider at a time, straight into the rows of B:
  // u x J = (u_y J_z - u_z J_y, u_z J_x - u_x J_z, u_x J_y - u_y J_x); the translation rows are w^T J_a.
  const Eigen::Vector3d shift = pose_t_ - cent;
  for (int j = 0; j < n_; ++j) {
    Eigen::Matrix<double, 4, 3> p;  // column a: P_a(:, j)
    for (int a = 0; a < 3; ++a) {
      const auto p0 = pose_p0_[a].col(j);
      p(0, a) = p0[0];
      p.block<3, 1>(1, a) = pose_r_ * p0.tail<3>() + shift * p0[0];
    }
    pose_bt_(j, 0) = p(2, 2) - p(3, 1);
    pose_bt_(j, 1) = p(3, 0) - p(1, 2);
    pose_bt_(j, 2) = p(1, 1) - p(2, 0);
    for (int a = 0; a < 3; ++a) pose_bt_(j, 3 + a) = p(0, a);
    if (depth_on_) {
      // B = sum w Q^T W J: minus drop sum w [u x d; d] D_i, with sum w u D_i = R (V^T D)[1..3] + (t - c) (V^T D)[0].
      const auto p0 = depth_p0_.col(j);
      const Eigen::Vector3d moment = pose_r_ * p0.tail<3>() + shift * p0[0];
      pose_bt_.row(j).head<3>() -= depth_drop_ * moment.cross(depth_d_).transpose();
      pose_bt_.row(j).tail<3>() -= (depth_drop_ * p0[0]) * depth_d_.transpose();
    }
  }
  Eigen::Matrix<double, 6, 6> cm = Eigen::Matrix<double, 6, 6>::Zero();
  cm.topLeftCorner<3, 3>() = rot_block;
  cm.bottomRightCorner<3, 3>() = wsum * Eigen::Matrix3d::Identity();
  if (depth_on_) cm.bottomRightCorner<3, 3>() -= (wsum * depth_drop_) * depth_d_ * depth_d_.transpose();
  cm.diagonal().array() += 1e-12 * std::max(1.0, cm.diagonal().maxCoeff());
  // C = L L^T (lower triangle of pose_l_), then Z^T = B^T L^-T column by column (forward substitution on whole
  // columns of length N) and L^-1 g. C is positive definite (the 1e-12 ridge); were it not, the pose is left out
  // of this round (Z = 0: no elimination, no pose step).
  pose_l_ = cm;
  if (!kernels::cholesky(6, pose_l_.data(), 6)) {
    pose_zt_.setZero();
    pose_gz_.setZero();
    pose_l_.setIdentity();
    return;
  }
  for (int r = 0; r < 6; ++r) {
    pose_zt_.col(r) = pose_bt_.col(r);
    for (int m = 0; m < r; ++m) kernels::axpy(n_, -pose_l_(r, m), pose_zt_.col(m).data(), pose_zt_.col(r).data());
    pose_zt_.col(r) /= pose_l_(r, r);
  }
  pose_gz_ = pose_g_;
  kernels::forward_substitute(6, pose_l_.data(), 6, pose_gz_.data());
}

void FastSolver::update_fit() {
  // Inside the current segments the rig is linear (eq. 3.12–3.13): f(S) = f0 + J S.
  kernels::gemv(3 * k_, n_, jac_.data(), 3 * k_, s_.data(), fit_.data());
  fit_ += f0_;
}

void FastSolver::solve_sliders(const unsigned char* valid, const double* anchor, double anchor_weight, bool joint_pose,
                               bool* hess_dirty) {
  const RigSpace& sp = *space_;
  // The smoothness toward the anchor: W_s g m (the option), or the metric m A (temporal.h T9).
  const bool metric = anchor && metric_.size() > 0;
  const double smooth = anchor && !metric ? smooth_ * anchor_weight : 0.0;
  if (metric) metric_a_.noalias() = anchor_weight * (metric_ * Eigen::Map<const Eigen::VectorXd>(anchor, n_));
  for (int escape = 0; escape <= n_; ++escape) {
    // Bounded solve inside the current segments; move across inner states while that lowers the energy.
    for (int round = 0; round < 4 * n_ + 4; ++round) {
      if (*hess_dirty) {
        rebuild_hessian(valid);
        *hess_dirty = false;
      }
      resid_ = (target_r_ - f0_).cwiseProduct(w3_);
      weigh_depth(&resid_);
      if (joint_pose) {
        pose_moments();
        // J^T W (R x + t - f0) from the per-frame moments: sum_a (sum_b R_ab P0_a[1+b] + t_a P0_a[0]) - J^T W f0,
        // so no 3K by N product per iteration.
        c_ = -jtwf0_;
        for (int a = 0; a < 3; ++a) {
          c_.noalias() += pose_t_[a] * pose_p0_[a].row(0).transpose();
          for (int b = 0; b < 3; ++b) c_.noalias() += pose_r_(a, b) * pose_p0_[a].row(1 + b).transpose();
        }
        if (depth_on_) {
          // Minus drop D^T w (d . (R x + t - f0)) = drop (D^T w (d . f0) - (V^T D)[1..3]^T R^T d - (d . t) (V^T D)[0]).
          const Eigen::Vector3d rd = pose_r_.transpose() * depth_d_;
          c_.noalias() -= depth_drop_ * (depth_p0_.bottomRows<3>().transpose() * rd +
                                         depth_d_.dot(pose_t_) * depth_p0_.row(0).transpose() - depth_q_);
        }
        // The rigid pose increment p = (omega, tau) eliminated in closed form: H - B^T C^-1 B = H - Z^T Z,
        // c - B^T C^-1 g = c - Z^T (L^-1 g).
        kernels::sub_outer<6>(n_, pose_zt_.data(), n_, hess_data_.data(), hess_.data());
        for (int r = 0; r < 6; ++r) kernels::axpy(n_, -pose_gz_[r], pose_zt_.col(r).data(), c_.data());
      } else {
        hess_ = hess_data_;
        kernels::gemv_t(3 * k_, n_, jac_.data(), 3 * k_, resid_.data(), c_.data());
      }
      hess_.diagonal().array() += ridge_ + smooth;
      if (metric) {
        hess_.noalias() += anchor_weight * metric_;
        c_ += metric_a_;
      }
      for (int j = 0; j < n_; ++j) {
        const int s = seg_[j];
        lo_[j] = sp.segment_lower[s];
        hi_[j] = sp.segment_upper[s];
        sign_[j] = sp.segment_lower[s] >= sp.rest_values[j] ? 1.0 : -1.0;
        c_[j] += ridge_ * sp.rest_values[j] + prior_rest_[j] - 0.5 * sparse_ * sign_[j];
        if (anchor && !metric) c_[j] += smooth * anchor[j];
      }
      solve_box_qp(hess_, c_, lo_, hi_, &s_, &qp_);
      if (joint_pose) {
        // p* = -C^-1 (g - B S): the pose step the next iteration applies.
        // C^-1 (g - B S) = L^-T (L^-1 g - Z S).
        Eigen::Matrix<double, 6, 1> zs;
        for (int r = 0; r < 6; ++r) zs[r] = kernels::dot(n_, pose_zt_.col(r).data(), s_.data());
        pose_step_ = zs - pose_gz_;
        kernels::backward_substitute_transposed(6, pose_l_.data(), 6, pose_step_.data());
        // Morph-only rigs have no inner states to cross and no escapes: the fit is not needed until the end.
        if (!multi_segment_) break;
      }
      update_fit();
      resid_ = target_r_ - fit_;
      if (joint_pose) {
        // The residual with the pose moved: r + Q p*.
        const Eigen::Vector3d omega = pose_step_.head<3>(), tau = pose_step_.tail<3>();
        for (int i = 0; i < k_; ++i) {
          const Eigen::Vector3d u = target_r_.segment<3>(3 * i) - centroid_;
          resid_.segment<3>(3 * i) += omega.cross(u) + tau;
        }
      }
      resid_.array() *= w3_.array();
      weigh_depth(&resid_);
      // Segment moves: a slider on an inner state whose neighbouring segment still descends.
      bool moved = false;
      prior_s_.noalias() = prior_ * s_;
      prior_s_ -= prior_rest_;
      if (metric) metric_s_.noalias() = anchor_weight * (metric_ * s_);
      for (int j = 0; j < n_; ++j) {
        const int s = seg_[j];
        const double pull = metric ? metric_s_[j] - metric_a_[j] : (anchor ? smooth * (s_[j] - anchor[j]) : 0.0);
        const double reg = ridge_ * (s_[j] - sp.rest_values[j]) + prior_s_[j] + pull;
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
      *hess_dirty = true;
    }
    // Escapes: the piecewise-linear model is not convex across segments, so a local solve can stop in the wrong
    // segment of a multi-state slider (its -1 state is not the mirror of its +1 state). Each such slider's best
    // value in each other segment, with the others fixed, is found in closed form; if one lowers the energy the
    // slider jumps there and the local solve runs again.
    if (!multi_segment_ || !try_escape(metric ? nullptr : anchor, smooth, metric ? anchor_weight : 0.0)) break;
    *hess_dirty = true;
  }
}

bool FastSolver::reweigh(const unsigned char* valid) {
  // IRLS (fast_solver.h, "Robust points"): w_i = psi(r_i) / r_i of the loss at the current residual.
  const double c = options_.robust_scale;
  bool changed = false, active = false;
  for (int i = 0; i < k_; ++i) {
    double w = 1.0;
    if (valid[i]) {
      Eigen::Vector3d r = target_r_.segment<3>(3 * i) - fit_.segment<3>(3 * i);
      double r2 = r.squaredNorm();
      if (depth_on_) r2 -= depth_drop_ * std::pow(depth_d_.dot(r), 2);
      if (r2 > c * c) {
        const double ratio = c / std::sqrt(r2);
        w = options_.robust_loss == RobustLoss::kHuber ? ratio : ratio * ratio;
      }
    }
    changed |= std::abs(w - robust_w_[i]) > 0.01;
    active |= w < 1.0;
    robust_w_[i] = w;
    const double w3 = valid[i] ? point_weight_[i] * w : 0.0;
    // The pose moments are linear in each point's weight: shifted by the few points whose weight moved, not made
    // again from all K (a K by N product per slider axis, the solve's largest cost on 468 points; docs/solver.md).
    if (!pose_base_dirty_ && w3 != w3_[3 * i]) shift_point_moments(i, w3 - w3_[3 * i]);
    w3_.segment<3>(3 * i).setConstant(w3);
  }
  if (active || robust_active_) hess_full_valid_ = false;
  robust_active_ = active;
  return changed;
}

void FastSolver::shift_point_moments(int i, double dw) {
  // pose_moments' per-frame products with point i's weight moved by dw: V_i += dw [1, x_i], P0_a += dV_i J_a(i, :),
  // J^T W f0 += dw J_i^T f0_i, and the depth weight's V^T D and D^T (w (d . f0)) alike.
  Eigen::Vector4d dv;
  dv << dw, dw * Eigen::Map<const Eigen::Vector3d>(raw_target_ + 3 * i);
  pose_v_.row(i) += dv.transpose();
  for (int a = 0; a < 3; ++a) pose_p0_[a].noalias() += dv * jac_axis_[a].row(i);
  jtwf0_.noalias() += dw * (jac_.middleRows<3>(3 * i).transpose() * f0_.segment<3>(3 * i));
  if (depth_on_) {
    const double df0 = dw * depth_d_.dot(f0_.segment<3>(3 * i));
    depth_p0_.noalias() += dv * depth_jac_.row(i);
    depth_f0_[i] += df0;
    depth_q_.noalias() += df0 * depth_jac_.row(i).transpose();
  }
}

double FastSolver::target_energy(const double* target, const unsigned char* valid) const {
  double e = 0.0;
  for (int r = 0; r < 3 * k_; ++r)
    if (valid[r / 3]) e += (target[r] - fit_[r]) * (target[r] - fit_[r]);
  return e;
}

void FastSolver::apply_pose(const double* target, const unsigned char* valid) {
  for (int i = 0; i < k_; ++i) {
    if (!valid[i]) {
      target_r_.segment<3>(3 * i).setZero();
      continue;
    }
    target_r_.segment<3>(3 * i) = pose_r_ * Eigen::Map<const Eigen::Vector3d>(target + 3 * i) + pose_t_;
  }
}

void FastSolver::set_temporal_metric(const Eigen::MatrixXd& metric) { metric_ = metric; }

void FastSolver::unbounded_estimate(double* y) {
  Eigen::Map<Eigen::VectorXd> out(y, n_);
  llt_.compute(hess_);
  if (llt_.info() != Eigen::Success) {
    out = s_;  // not positive definite (cannot happen with the ridge): the bounded solution stands for it
    return;
  }
  out = c_;
  llt_.solveInPlace(out);
}

FrameResult FastSolver::solve_frame(const double* target, const unsigned char* valid, const double* anchor,
                                    double* sliders, double anchor_weight, const double* depth_axis) {
  FrameResult result;
  const RigSpace& sp = *space_;
  raw_target_ = target;
  pose_base_dirty_ = true;
  if (robust_active_) hess_full_valid_ = false;  // the last frame's robust weights are in hess_data_
  robust_active_ = false;
  robust_w_.setOnes();
  for (int i = 0; i < k_; ++i) {
    const double w = valid[i] ? point_weight_[i] : 0.0;
    w3_.segment<3>(3 * i).setConstant(w);
    result.valid_points += valid[i] ? 1 : 0;
  }
  for (int j = 0; j < n_; ++j) {
    s_[j] = sp.clamp(j, sliders[j]);
    set_segment(j, sp.segment_of(j, s_[j]));
  }
  bool hess_dirty = true;
  depth_on_ = false;  // set below, once the frame's starting pose is known
  // The depth term is the frame's own (its direction): the Hessian is rebuilt for a frame with it, or after one.
  if ((depth_axis && options_.depth_weight < 1.0) || depth_in_hessian_) hess_full_valid_ = false;
  const RealignMode mode = options_.realign.mode;
  const bool realign = options_.realign_every > 0;
  const bool pose_stage = realign && mode != RealignMode::kZones;
  const bool zone_stage = realign && mode != RealignMode::kGlobal;
  const int max_iterations =
      iteration_cap_ > 0 ? std::min(iteration_cap_, options_.max_iterations) : options_.max_iterations;
  const bool robust = options_.robust_scale > 0.0;
  // The warm start's fit: the first pose's Procrustes, or the first zone realignment without a pose stage; a frame
  // warm-started from a pose needs none (the pose stage ends with update_fit), one 3K by N product less a solve.
  const bool fit_needed = !pose_stage || !pose_valid_;
  if (fit_needed) update_fit();
  if (pose_stage) {
    if (!pose_valid_) {
      Similarity start;
      SimilarityOptions rigid;
      rigid.allow_scale = false;
      if (fit_similarity_subset(target, fit_.data(), all_points_.data(), k_, valid, rigid, &start) ==
          SimilarityStatus::kOk) {
        pose_r_ = start.rotation;
        pose_t_ = start.translation;
      }
      pose_valid_ = true;
    }
    set_depth_axis(depth_axis, pose_r_);
  } else {
    pose_r_.setIdentity();
    pose_t_.setZero();
    set_depth_axis(depth_axis, pose_r_);
  }
  if (robust && weights_from_start_) {
    // warm_start_weights: the weights of the warm start's residual at the starting pose (reweigh, before any pose
    // moment is made: pose_base_dirty_), so the first solve is already IRLS' next round.
    if (pose_stage) {
      apply_pose(target, valid);
    } else {
      for (int r = 0; r < 3 * k_; ++r) target_r_[r] = valid[r / 3] ? target[r] : 0.0;
    }
    if (!fit_needed) update_fit();
    reweigh(valid);
  }
  weights_from_start_ = false;

  // The frame's solve; with robust points, again with the weights of its residual (IRLS), warm-started from itself.
  for (int robust_round = 0;; ++robust_round) {
    int it = 0;
    bool pose_converged = false;
    // Stage 1, the whole-face realignment solved jointly with the sliders (Gauss-Newton on the rigid pose, which is
    // eliminated from each bounded solve): warm-started from the previous frame's pose.
    if (pose_stage) {
      apply_pose(target, valid);
      for (; it < max_iterations; ++it) {
        solve_sliders(valid, anchor, anchor_weight, true, &hess_dirty);
        const Eigen::Vector3d omega = pose_step_.head<3>(), tau = pose_step_.tail<3>();
        const double angle = omega.norm();
        const Eigen::Matrix3d step = angle > 0.0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                                 : Eigen::Matrix3d::Identity();
        // The target's centroid in its own space, before the step: the bounded rotation below turns about it.
        const Eigen::Vector3d own_centroid = pose_r_.transpose() * (centroid_ - pose_t_);
        // y -> step (y - c) + c + tau, composed into the pose.
        pose_r_ = step * pose_r_;
        pose_t_ = step * (pose_t_ - centroid_) + centroid_ + tau;
        // Keep the rotation bounded like the Procrustes realignment (options.realign.global), about the target's
        // centroid, which stays where the step put it: bounding R alone turns the face about the rig's origin,
        // and a full-body rig's head is far from it (Rocketbox's 1.6 m up: 3 degrees throw a 0.15 m face 8 cm off).
        const double max_angle = options_.realign.global.max_rotation;
        if (max_angle > 0.0) {
          Eigen::AngleAxisd aa(pose_r_);
          if (aa.angle() > max_angle) {
            const Eigen::Vector3d placed = pose_r_ * own_centroid + pose_t_;
            aa.angle() = max_angle;
            pose_r_ = aa.toRotationMatrix();
            pose_t_ = placed - pose_r_ * own_centroid;
          }
        }
        apply_pose(target, valid);
        if (angle < 1e-6 && tau.norm() < 1e-6 * face_size_) {
          ++it;
          pose_converged = true;
          break;
        }
      }
      update_fit();
    } else {
      for (int r = 0; r < 3 * k_; ++r) target_r_[r] = valid[r / 3] ? target[r] : 0.0;
    }
    base_target_ = target_r_;

    // Stage 2: the per-zone realignment (eq. 3.30–3.31) every `realign_every` iterations, alternating with bounded
    // solves; or, without realignment, the one bounded solve that is the exact minimiser.
    double previous_energy = -1.0;
    const int first_zone_iteration = it;
    RealignOptions zone_options = options_.realign;
    zone_options.mode = RealignMode::kZones;
    // After a converged pose stage the last step moved the pose by < 1e-6: the sliders are optimal for it to second
    // order, and the final bounded solve is skipped unless zones follow (saves one solve in four on facecap).
    const bool skip_final = pose_converged && !zone_stage;
    if (!skip_final) do {
      if (zone_stage && (it - first_zone_iteration) % options_.realign_every == 0) {
        realign_frame(base_target_.data(), fit_.data(), valid, *zones_, all_points_, zone_options, face_size_,
                      target_r_.data());
        for (int r = 0; r < 3 * k_; ++r)
          if (!valid[r / 3]) target_r_[r] = 0.0;
      }
      solve_sliders(valid, anchor, anchor_weight, false, &hess_dirty);
      ++it;
      const double energy = target_energy(target_r_.data(), valid);
      if (!zone_stage) break;
      if (previous_energy >= 0.0 && std::abs(previous_energy - energy) <= options_.relative_tolerance * previous_energy)
        break;
      previous_energy = energy;
    } while (it < max_iterations + first_zone_iteration);
    result.iterations += it;
    if (!robust || robust_round >= options_.robust_rounds || !reweigh(valid)) break;
    // New weights: the Hessian (rebuild_hessian) and the residual follow w3_, the pose moments were shifted by reweigh.
    hess_dirty = true;
    result.robust_rounds = robust_round + 1;
  }
  for (int i = 0; i < k_; ++i) result.rejected_points += valid[i] && robust_w_[i] < kRejectedWeight ? 1 : 0;
  result.energy_realigned = target_energy(target_r_.data(), valid);
  result.energy_fixed = target_energy(target, valid);
  result.energy_weighted = result.energy_realigned;
  if (depth_on_)
    for (int i = 0; i < k_; ++i)
      if (valid[i]) result.energy_weighted -= depth_drop_ * std::pow(depth_d_.dot(target_r_.segment<3>(3 * i) - fit_.segment<3>(3 * i)), 2);
  for (int j = 0; j < n_; ++j) sliders[j] = s_[j];
  return result;
}

}  // namespace glissoir
