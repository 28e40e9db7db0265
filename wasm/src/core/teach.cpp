#include "core/teach.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "core/corrections.h"
#include "core/identity.h"
#include "core/realign.h"
#include "core/similarity.h"

namespace glissoir {

const char* teach_mode_name(TeachMode mode) {
  switch (mode) {
    case TeachMode::kOff: return "off";
    case TeachMode::kPoints: return "points";
    case TeachMode::kSliders: return "sliders";
    case TeachMode::kReach: return "reach";
    case TeachMode::kSplit: return "split";
  }
  return "?";
}

namespace {

// RMS per coordinate of Pose(Target) - (model + delta) at one key, the pose refitted; -1 when the frame has < 3 points.
double key_residual(const Eigen::MatrixXd& targets, const unsigned char* valid, int t, const Eigen::VectorXd& model,
                    const Eigen::VectorXd& delta, const std::vector<int>& all, Eigen::VectorXd* r) {
  const int k = static_cast<int>(all.size());
  const Eigen::VectorXd dst = model + delta;
  Similarity pose;
  SimilarityOptions rigid;
  rigid.allow_scale = false;  // the take's one scale is in the targets already (identity.h)
  if (fit_similarity_subset(targets.col(t).data(), dst.data(), all.data(), k, valid, rigid, &pose) != SimilarityStatus::kOk)
    return -1.0;
  r->setZero(3 * k);
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < k; ++i) {
    if (!valid[i]) continue;
    const Eigen::Vector3d y = pose.rotation * targets.block<3, 1>(3 * i, t) + pose.translation;
    r->segment<3>(3 * i) = y - model.segment<3>(3 * i);
    sum += (y - dst.segment<3>(3 * i)).squaredNorm();
    ++count;
  }
  return std::sqrt(sum / (3.0 * count));
}

}  // namespace

Eigen::VectorXd taught_offset(const RigSpace& space, const Eigen::MatrixXd& targets, const std::vector<unsigned char>& valid,
                              std::vector<TeachKey> keys, const Eigen::VectorXd& prior, const TeachOptions& options,
                              TeachReport* report) {
  const int k = space.point_count, n = space.slider_count;
  TeachReport rep;
  std::sort(keys.begin(), keys.end(), [](const TeachKey& a, const TeachKey& b) { return a.frame < b.frame; });
  std::vector<int> all(k);
  for (int i = 0; i < k; ++i) all[i] = i;
  std::vector<Eigen::VectorXd> models;
  std::vector<int> frames;
  for (const TeachKey& key : keys) {
    int seen = 0;
    const unsigned char* v = valid.data() + static_cast<size_t>(key.frame) * k;
    for (int i = 0; i < k; ++i) seen += v[i];
    if (seen < 3) continue;
    Eigen::VectorXd model(3 * k);
    evaluate_rig(space, key.values, model.data());
    models.push_back(model);
    frames.push_back(key.frame);
  }
  rep.keys = static_cast<int>(frames.size());
  Eigen::VectorXd delta = prior;
  if (options.mode == TeachMode::kOff || frames.empty()) {
    if (report) *report = rep;
    return delta;
  }
  Eigen::VectorXd r;
  double before = 0.0;
  for (size_t c = 0; c < frames.size(); ++c)
    before += std::pow(std::max(0.0, key_residual(targets, valid.data() + static_cast<size_t>(frames[c]) * k, frames[c], models[c], prior, all, &r)), 2);
  rep.key_fit_before = std::sqrt(before / frames.size());

  Eigen::MatrixXd jac;
  Eigen::LDLT<Eigen::MatrixXd> normal;
  if (options.mode == TeachMode::kSliders) {
    jac.resize(3 * k, n);
    for (int j = 0; j < n; ++j) jac.col(j) = space.segment_slopes.col(space.segment_of(j, space.rest_values[j]));
    Eigen::MatrixXd jtj = jac.transpose() * jac;
    // A small ridge (1e-6 of the mean diagonal) keeps sliders that move no point (or move the same ones) defined.
    const double ridge = 1e-6 * std::max(1e-300, jtj.diagonal().mean());
    jtj.diagonal().array() += ridge;
    normal.compute(jtj);
  }
  const double noise_units = options.noise / (kPriorNoiseLevel * face_size(space.neutral));
  const double lambda = options.prior_weight + kTeachNoiseWeight * noise_units * noise_units;
  // The pose of each key depends on delta and delta on the poses: a few alternations settle both.
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::VectorXd sum = lambda * prior;
    Eigen::VectorXd weight = Eigen::VectorXd::Constant(k, lambda);
    for (size_t c = 0; c < frames.size(); ++c) {
      const unsigned char* v = valid.data() + static_cast<size_t>(frames[c]) * k;
      if (key_residual(targets, v, frames[c], models[c], delta, all, &r) < 0.0) continue;
      for (int i = 0; i < k; ++i)
        if (v[i]) {
          sum.segment<3>(3 * i) += r.segment<3>(3 * i);
          weight[i] += 1.0;
        }
    }
    Eigen::VectorXd points = prior;
    for (int i = 0; i < k; ++i)
      if (weight[i] > 0.0) points.segment<3>(3 * i) = sum.segment<3>(3 * i) / weight[i];
    if (options.mode == TeachMode::kPoints) {
      delta = points;
    } else {
      const Eigen::VectorXd m = normal.solve(jac.transpose() * (points - prior));
      delta = prior + jac * m;
    }
  }
  double after = 0.0;
  for (size_t c = 0; c < frames.size(); ++c)
    after += std::pow(std::max(0.0, key_residual(targets, valid.data() + static_cast<size_t>(frames[c]) * k, frames[c], models[c], delta, all, &r)), 2);
  rep.key_fit_after = std::sqrt(after / frames.size());
  rep.offset_change = std::sqrt((delta - prior).squaredNorm() / k);
  if (report) *report = rep;
  return delta;
}

}  // namespace glissoir

namespace glissoir {

void TaughtReach::offset_at(int t, Eigen::VectorXd* out) const {
  *out = face;
  if (reach.rows() == 0) return;
  for (Eigen::Index a = 0; a < reach.rows(); ++a)
    if (reach(a, t) != 0.0) *out += reach(a, t) * local.col(a);
}

namespace {

// The thesis' reach (corrections.h) of one key on the points its edit moved: per frame, the RBF activation of the
// E^2-weighted RMS distance between the frames' posed targets, past the threshold, then the Gaussian mask.
Eigen::VectorXd edit_reach(const Eigen::MatrixXd& targets, const std::vector<unsigned char>& valid, const Eigen::MatrixXd& poses,
                           int frame, const Eigen::VectorXd& edit, const TeachReachInputs& in) {
  const int k = static_cast<int>(targets.rows() / 3), p = static_cast<int>(targets.cols());
  auto posed = [&](int t, int i) -> Eigen::Vector3d {
    const Eigen::Vector3d x = targets.block<3, 1>(3 * i, t);
    const Eigen::Map<const Eigen::Matrix3d> r(poses.col(t).data());
    if (r.squaredNorm() == 0.0) return x;  // unposed (held): as it is
    return r * x + poses.col(t).tail<3>();
  };
  std::vector<Eigen::Vector3d> key(k);
  for (int i = 0; i < k; ++i) key[i] = posed(frame, i);
  const unsigned char* vk = valid.data() + static_cast<size_t>(frame) * k;
  std::vector<double> d(p, -1.0);
  for (int t = 0; t < p; ++t) {
    const unsigned char* vt = valid.data() + static_cast<size_t>(t) * k;
    // Along the edit only: the frame's points minus the key frame's, projected on each point's edit u_i, so that
    // what else the face does (the mouth, a lid moved by a squint across the blink's direction) does not count.
    double sum = 0.0, w = 0.0;
    for (int i = 0; i < k; ++i) {
      const Eigen::Vector3d u = edit.segment<3>(3 * i);
      const double uu = u.squaredNorm();
      if (!vk[i] || !vt[i] || uu <= 0.0) continue;
      const double along = (posed(t, i) - key[i]).dot(u);
      sum += along * along;
      w += uu;
    }
    if (w > 0.0) d[t] = std::sqrt(sum / w);
  }
  const double sigma = rbf_width(d, in.radius_scale);
  Eigen::VectorXd raw = Eigen::VectorXd::Zero(p);
  for (int t = 0; t < p; ++t) {
    if (d[t] < 0.0) continue;
    const double x = d[t] / sigma;
    raw[t] = std::exp(-0.5 * x * x) >= in.threshold ? 1.0 : 0.0;
  }
  raw[frame] = 1.0;
  // The mask's Gaussian (FWHM width_frames, 3 sigma), as Corrections::blend smooths its reach.
  const double s = std::max(1e-6, in.width_frames / 2.354820045);
  const int radius = static_cast<int>(std::ceil(3.0 * s));
  std::vector<double> kernel(2 * radius + 1);
  double ksum = 0.0;
  for (int o = -radius; o <= radius; ++o) ksum += kernel[o + radius] = std::exp(-0.5 * (o / s) * (o / s));
  Eigen::VectorXd out(p);
  for (int t = 0; t < p; ++t) {
    double acc = 0.0;
    for (int o = -radius; o <= radius; ++o) acc += kernel[o + radius] * raw[std::min(std::max(t + o, 0), p - 1)];
    out[t] = acc / ksum;
  }
  out[frame] = 1.0;
  return out;
}

// The take's rest per slider (teach.h kSplit): the frames the solve holds nearest the rig's rest (kSplitRestShare of
// the take, at least one), each slider's mean there with what their fit residual says along its slope (so a rest
// the slider's bound holds is read where the points put it, past the bound).
Eigen::VectorXd take_rest(const RigSpace& space, const Eigen::MatrixXd& targets, const std::vector<unsigned char>& valid,
                          const Eigen::MatrixXd& base, const Eigen::VectorXd& prior) {
  const int k = space.point_count, n = space.slider_count, p = static_cast<int>(base.cols());
  std::vector<int> all(k);
  for (int i = 0; i < k; ++i) all[i] = i;
  std::vector<std::pair<double, int>> order(p);
  for (int t = 0; t < p; ++t) order[t] = {(base.col(t) - space.rest_values).cwiseAbs().sum(), t};
  const int count = std::max(1, static_cast<int>(std::lround(kSplitRestShare * p)));
  std::partial_sort(order.begin(), order.begin() + std::min(count, p), order.end());
  Eigen::MatrixXd slopes(3 * k, n);
  for (int j = 0; j < n; ++j) slopes.col(j) = space.segment_slopes.col(space.segment_of(j, space.rest_values[j]));
  Eigen::VectorXd level = Eigen::VectorXd::Zero(n), f(3 * k), r(3 * k);
  Eigen::VectorXd along = Eigen::VectorXd::Zero(n), weight = Eigen::VectorXd::Zero(n);
  for (int c = 0; c < std::min(count, p); ++c) {
    const int t = order[c].second;
    level += base.col(t);
    evaluate_rig(space, base.col(t).data(), f.data());
    // The frame's target rigidly fitted onto its model, as at a key (key_residual): r = Pose(Target) - f(S_t) - delta_0.
    if (key_residual(targets, valid.data() + static_cast<size_t>(t) * k, t, f, prior, all, &r) < 0.0) continue;
    r -= prior;
    for (int i = 0; i < k; ++i)
      if (!valid[static_cast<size_t>(t) * k + i]) r.segment<3>(3 * i).setZero();
    for (int j = 0; j < n; ++j) {
      const double ss = slopes.col(j).squaredNorm();
      if (ss <= 0.0) continue;
      along[j] += slopes.col(j).dot(r) / ss;
      weight[j] += 1.0;
    }
  }
  level /= std::min(count, p);
  for (int j = 0; j < n; ++j)
    if (weight[j] > 0.0) level[j] += along[j] / weight[j];
  return level;
}

}  // namespace

TaughtReach taught_reach(const RigSpace& space, const Eigen::MatrixXd& targets, const std::vector<unsigned char>& valid,
                         std::vector<TeachKey> keys, const Eigen::VectorXd& prior, const TeachOptions& options,
                         const TeachReachInputs& in, TeachReport* report) {
  const int k = space.point_count, n = space.slider_count, p = static_cast<int>(targets.cols());
  const Eigen::MatrixXd& base = *in.base_curves;
  TeachReport rep;
  TaughtReach out;
  out.face = prior;
  std::sort(keys.begin(), keys.end(), [](const TeachKey& a, const TeachKey& b) { return a.frame < b.frame; });
  std::vector<int> all(k);
  for (int i = 0; i < k; ++i) all[i] = i;
  std::vector<unsigned char> is_key(p, 0);
  for (const TeachKey& key : keys) is_key[key.frame] = 1;
  auto seen = [&](int t) {
    int c = 0;
    const unsigned char* v = valid.data() + static_cast<size_t>(t) * k;
    for (int i = 0; i < k; ++i) c += v[i];
    return c;
  };
  // kSplit: the take's rest per slider (teach.h), what the solve believes the actor's rest is.
  const bool split = options.mode == TeachMode::kSplit;
  const Eigen::VectorXd rest_level = split ? take_rest(space, targets, valid, base, prior) : Eigen::VectorXd();
  // Per usable key: its frames (the key frame and its neighbours), their models, and the edit per point.
  struct Taught {
    int frame;
    std::vector<int> frames;
    std::vector<Eigen::VectorXd> models;
    Eigen::VectorXd edit;          // K: E_a,i
    Eigen::VectorXd edit_vectors;  // 3K: f(S_key) - f(S_base,k)
  };
  std::vector<Taught> taught;
  Eigen::VectorXd f_key(3 * k), f_base(3 * k), s(n);
  for (const TeachKey& key : keys) {
    if (seen(key.frame) < 3) continue;
    Taught a;
    a.frame = key.frame;
    const Eigen::Map<const Eigen::VectorXd> values(key.values, n);
    evaluate_rig(space, values.data(), f_key.data());
    evaluate_rig(space, base.col(key.frame).data(), f_base.data());
    if (split) {
      // The expression part of the edit (teach.h kSplit): each slider's correction by how much the key frame expresses it.
      for (int j = 0; j < n; ++j) {
        const double c = values[j] - base(j, key.frame), rest = space.rest_values[j];
        // Taught as the face, the correction would move the take's rest by c too: the part of it that takes the rest
        // further from the slider's rest than it is (past kSplitRestSlack) contradicts the neutral: the expression's.
        const double now = std::max(std::abs(rest_level[j] - rest), kSplitRestSlack);
        const double away = std::min(std::abs(c), std::max(0.0, std::abs(rest_level[j] + c - rest) - now));
        s[j] = space.clamp(j, base(j, key.frame) + std::copysign(away, c));
      }
      evaluate_rig(space, s.data(), f_key.data());
    }
    a.edit_vectors = f_key - f_base;
    a.edit.resize(k);
    for (int i = 0; i < k; ++i) a.edit[i] = a.edit_vectors.segment<3>(3 * i).norm();
    const int h = std::max(0, options.neighbours);
    for (int u = std::max(0, key.frame - h); u <= std::min(p - 1, key.frame + h); ++u) {
      if (u != key.frame && (is_key[u] || seen(u) < 3)) continue;
      for (int j = 0; j < n; ++j) s[j] = space.clamp(j, values[j] + base(j, u) - base(j, key.frame));
      Eigen::VectorXd model(3 * k);
      evaluate_rig(space, s.data(), model.data());
      a.frames.push_back(u);
      a.models.push_back(std::move(model));
    }
    taught.push_back(std::move(a));
  }
  const int m = static_cast<int>(taught.size());
  rep.keys = m;
  out.local.setZero(3 * k, m);
  if (m == 0) {
    if (report) *report = rep;
    return out;
  }
  const double unit = kPriorNoiseLevel * face_size(space.neutral);
  const double noise_units = options.noise / unit;
  const double sigma_f2 = unit * unit * (noise_units * noise_units + options.prior_weight / kTeachNoiseWeight);
  const double tau2 = unit * unit / kTeachNoiseWeight;
  const double alpha2 = options.expression_share * options.expression_share;
  Eigen::VectorXd r, delta(3 * k);
  Eigen::MatrixXd mean(3 * k, m);
  Eigen::MatrixXd count(k, m);
  // The expression part's covariance at point i of key a (teach.h step 2): (alpha E)^2 I; with kSplit, along the
  // edit's direction u_i the key's own gain g_a as well (teach.h): between (alpha E)^2 and E^2, her version of the
  // edited motion may fall short of the whole edit (tracked lids that do not close as far as the rig's) or pass it,
  // never by more than the edit; what the residual says across the edit stays the face's.
  std::vector<double> gain(m, 0.0);
  auto expression_cov = [&](int i, int a) -> Eigen::Matrix3d {
    const double e = taught[a].edit[i], floor = alpha2 * e * e;
    Eigen::Matrix3d c = floor * Eigen::Matrix3d::Identity();
    if (!split || e <= 0.0) return c;
    const Eigen::Vector3d dir = taught[a].edit_vectors.segment<3>(3 * i) / e;
    c += (std::min(std::max(gain[a] * gain[a], alpha2), 1.0) - alpha2) * e * e * dir * dir.transpose();
    return c;
  };
  double before = 0.0;
  for (const Taught& a : taught) {
    const size_t c = std::find(a.frames.begin(), a.frames.end(), a.frame) - a.frames.begin();
    before += std::pow(std::max(0.0, key_residual(targets, valid.data() + static_cast<size_t>(a.frame) * k, a.frame, a.models[c], prior, all, &r)), 2);
  }
  rep.key_fit_before = std::sqrt(before / m);
  // The poses of the key's frames depend on the offset and the offset on the poses: a few alternations settle both.
  for (int pass = 0; pass < 3; ++pass) {
    mean.setZero();
    count.setZero();
    for (int a = 0; a < m; ++a) {
      delta = out.face + out.local.col(a);
      for (size_t c = 0; c < taught[a].frames.size(); ++c) {
        const int u = taught[a].frames[c];
        const unsigned char* v = valid.data() + static_cast<size_t>(u) * k;
        if (key_residual(targets, v, u, taught[a].models[c], delta, all, &r) < 0.0) continue;
        for (int i = 0; i < k; ++i)
          if (v[i]) {
            mean.block<3, 1>(3 * i, a) += r.segment<3>(3 * i);
            count(i, a) += 1.0;
          }
      }
    }
    // Each key's gain along its edit (teach.h kSplit): g_a = sum_i (r_a,i - delta_0,i) . u_i / sum_i |u_i|^2, the
    // least-squares share of the edit by which the key frame's residual falls short of it (< 0) or passes it.
    for (int a = 0; a < m; ++a) {
      double num = 0.0, den = 0.0;
      for (int i = 0; i < k; ++i) {
        if (count(i, a) <= 0.0) continue;
        mean.block<3, 1>(3 * i, a) /= count(i, a);
        const Eigen::Vector3d u = taught[a].edit_vectors.segment<3>(3 * i);
        num += (mean.block<3, 1>(3 * i, a) - prior.segment<3>(3 * i)).dot(u);
        den += u.squaredNorm();
      }
      gain[a] = den > 0.0 ? num / den : 0.0;
    }
    for (int i = 0; i < k; ++i) {
      // Posterior means (teach.h step 2) with the covariances per point: d = (sum_a V_a^-1 r_a + delta_0 / tau^2) /
      // (sum_a V_a^-1 + I / tau^2), V_a = sigma_f^2 / n I + C_a; e_a = C_a V_a^-1 (r_a - d).
      Eigen::Vector3d num = prior.segment<3>(3 * i) / tau2;
      Eigen::Matrix3d den = Eigen::Matrix3d::Identity() / tau2;
      for (int a = 0; a < m; ++a) {
        if (count(i, a) <= 0.0) continue;
        const Eigen::Matrix3d vinv = (expression_cov(i, a) + sigma_f2 / count(i, a) * Eigen::Matrix3d::Identity()).inverse();
        num += vinv * mean.block<3, 1>(3 * i, a);
        den += vinv;
      }
      out.face.segment<3>(3 * i) = den.ldlt().solve(num);
      for (int a = 0; a < m; ++a) {
        if (count(i, a) <= 0.0) {
          out.local.block<3, 1>(3 * i, a).setZero();
          continue;
        }
        const Eigen::Matrix3d c = expression_cov(i, a);
        const Eigen::Matrix3d vinv = (c + sigma_f2 / count(i, a) * Eigen::Matrix3d::Identity()).inverse();
        out.local.block<3, 1>(3 * i, a) = c * vinv * (mean.block<3, 1>(3 * i, a) - out.face.segment<3>(3 * i));
      }
    }
    // A rigid move of the whole face is no change of the actor's face (every frame's pose takes it), but the key
    // frames' poses leave one in d where the edit did not move points and in e where it did: a lid's e would then
    // be measured against a face that moved under it, and the open eyes would read shut. The gauge: d's rigid part
    // against delta_0 taken off d and every e (the face the frames see at the key, d + e, moves with it).
    Eigen::VectorXd src = space.neutral + out.face, dst = space.neutral + prior;
    SimilarityOptions rigid;
    rigid.allow_scale = false;
    Similarity move;
    if (fit_similarity_subset(src.data(), dst.data(), all.data(), k, nullptr, rigid, &move) == SimilarityStatus::kOk) {
      for (int a = 0; a < m; ++a) {
        Eigen::VectorXd keyed = src + out.local.col(a);
        apply_similarity_subset(move, keyed.data(), all.data(), k, keyed.data());
        out.local.col(a) = keyed;  // the key frame's face, moved; its local part once d is moved too
      }
      apply_similarity_subset(move, src.data(), all.data(), k, src.data());
      out.face = src - space.neutral;
      for (int a = 0; a < m; ++a) out.local.col(a) -= src;
    }
  }
  // The reach of each key's expression part, normalised where several keys reach one frame.
  out.reach.setZero(m, p);
  for (int a = 0; a < m; ++a) {
    if (out.local.col(a).squaredNorm() == 0.0) continue;
    TeachReachInputs wide = in;
    if (split) wide.radius_scale *= kSplitReachScale;
    out.reach.row(a) = edit_reach(targets, valid, *in.base_poses, taught[a].frame, taught[a].edit_vectors, wide).transpose();
  }
  for (int t = 0; t < p; ++t) {
    const double total = out.reach.col(t).sum();
    if (total > 1.0) out.reach.col(t) /= total;
  }
  double after = 0.0;
  for (int a = 0; a < m; ++a) {
    const Taught& ta = taught[a];
    const size_t c = std::find(ta.frames.begin(), ta.frames.end(), ta.frame) - ta.frames.begin();
    out.offset_at(ta.frame, &delta);
    after += std::pow(std::max(0.0, key_residual(targets, valid.data() + static_cast<size_t>(ta.frame) * k, ta.frame, ta.models[c], delta, all, &r)), 2);
  }
  rep.key_fit_after = std::sqrt(after / m);
  rep.offset_change = std::sqrt((out.face - prior).squaredNorm() / k);
  if (report) *report = rep;
  return out;
}

}  // namespace glissoir
