// The thesis' optimiser, kept as the reference method: Algorithms 1 and 2 (§3.1.4) exactly, over a block of frames
// solved together (one energy, one step λ for the whole block, as in the thesis).
//   Algorithm 2: while Δdist > γ: f(S) (eq. 3.5); every `realign` iterations the per-frame, per-zone realignment
//   (eq. 3.30); dist = E(S) (eq. 3.7); Δdist = |dist_prev - dist|; ∇S (eq. 3.14); λ = search(λ, λ, dist);
//   S -= λ ∇S; λ *= 2.   γ = 10 / Z, Z = number of frames.
//   Algorithm 1: recursive halving: μ /= 2, try λ - μ and λ + μ, move to the better if it lowers dist, until μ < ε
//   (ε = 0.005).
// Stopping: Δdist <= γ, or max_iterations (a cap the thesis does not have: see `monotone` below for why it is
// needed), or a non-finite λ.
// One change, from METHOD.md: S is clamped to each slider's range after every step and in every trial (projected
// gradient); the thesis lets sliders drift where g is flat.
// Notes: λ is in the units of S per unit of gradient, so ε = 0.005 and γ = 10/Z carry the thesis' units (its
// tracker's, about centimetres); both are options. The loop is resumable (iterate(n)) so the worker can report
// progress and honour cancel between chunks of iterations. It allocates only in begin().
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/realign.h"
#include "core/rig_space.h"
#include "core/zones.h"

namespace glissoir {

struct ReferenceOptions {
  double epsilon = 0.005;  // Algorithm 1
  double gamma = 0.0;      // Algorithm 2; <= 0 means 10 / Z
  int realign_every = 1;   // 0: never
  RealignOptions realign;
  int max_iterations = 2000;
  // Not in the thesis: when Algorithm 1 finds no step that lowers the energy, Algorithm 2 as written still takes
  // the step λ (then doubles λ). On facecap that makes the energy jump between ~20 and ~230 forever, so Δdist never
  // falls below γ. monotone = true skips such a step and quarters λ instead (net halving after the doubling).
  bool monotone = false;
};

class ReferenceSolver {
 public:
  // targets: 3K by count (NaN where missing), valid: K*count flags, sliders: N by count (initial values, e.g. rest).
  void begin(const RigSpace& space, const Zones& zones, const Eigen::MatrixXd& targets,
             const std::vector<unsigned char>& valid, const Eigen::MatrixXd& sliders, const ReferenceOptions& options);
  // Runs up to `iterations` iterations of Algorithm 2; true once the stopping rule held.
  bool iterate(int iterations);

  const Eigen::MatrixXd& sliders() const { return s_; }
  int iterations() const { return iter_; }
  int energy_evaluations() const { return evaluations_; }
  bool done() const { return done_; }
  // Energies of the current S against the realigned and the fixed targets (unweighted eq. 3.7).
  double energy_realigned() const;
  double energy_fixed() const;

 private:
  double energy(const Eigen::MatrixXd& s, const Eigen::MatrixXd& targets, bool weighted) const;
  void fit_all(const Eigen::MatrixXd& s, Eigen::MatrixXd* fits) const;
  void gradient();
  double search(double lambda, double mu, double dist, bool* improved);

  const RigSpace* space_ = nullptr;
  const Zones* zones_ = nullptr;
  const Eigen::MatrixXd* fixed_ = nullptr;
  const std::vector<unsigned char>* valid_ = nullptr;
  ReferenceOptions options_;
  int k_ = 0, n_ = 0, z_ = 0;
  double gamma_ = 0.0;
  Eigen::MatrixXd s_, grad_, trial_, targets_r_, fits_;
  Eigen::VectorXd w3_;
  std::vector<int> all_points_;
  double face_size_ = 1.0;
  double lambda_ = 1.0, dist_ = 0.0, delta_ = 0.0;
  bool first_ = true, done_ = false, skipped_ = false;
  int iter_ = 0, evaluations_ = 0;
};

}  // namespace glissoir
