// Small synthetic rigs with known answers, shared by the solver tests.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "core/rig_space.h"

namespace glissoir {
namespace testing_rigs {

struct FlatRig {
  int k = 0, n = 0;
  std::vector<int> offsets;
  std::vector<double> values, positions, neutral, rest;
};

// K random points; n sliders: even ones are morph-like {0, 1}, odd ones three states {-1, 0, 1} (a bone-like
// non-linear path: the -1 state is not the mirror of the +1 state).
inline FlatRig make_rig(int k, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  FlatRig r;
  r.k = k;
  r.n = n;
  r.neutral.resize(3 * k);
  for (double& v : r.neutral) v = g(rng);
  r.offsets.push_back(0);
  for (int j = 0; j < n; ++j) {
    const bool three = j % 2 == 1;
    std::vector<double> states = three ? std::vector<double>{-1.0, 0.0, 1.0} : std::vector<double>{0.0, 1.0};
    for (double b : states) {
      r.values.push_back(b);
      for (int i = 0; i < 3 * k; ++i) r.positions.push_back(b == 0.0 ? r.neutral[i] : r.neutral[i] + 0.3 * g(rng));
    }
    r.offsets.push_back(static_cast<int>(r.values.size()));
    r.rest.push_back(0.0);
  }
  return r;
}

inline Status build(const FlatRig& r, RigSpace* out) {
  return build_rig_space(r.k, r.n, r.offsets.data(), r.values.data(), r.positions.data(), r.neutral.data(),
                         r.rest.data(), out);
}

}  // namespace testing_rigs
}  // namespace glissoir
