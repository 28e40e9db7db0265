// Randomized calls through the C ABI (api/glissoir_api.h), the surface the app and the CLI drive: seeded cases of
// random sizes, NaN / Inf / 1e300 / denormal points, zero-area and one-point zones, one-state sliders, counts that
// overflow the ABI's int sizes, calls out of order and null arrays. The property of every call: it returns a status
// (0..6) and a failure has a message (gl_session_error); nothing crashes or trips a sanitizer (build/asan runs this
// file too); curves returned on success are finite. Outputs are sized exactly as the header says, so a write past
// one is an AddressSanitizer report. The defects these cases found keep a named test each (CAbiRegression.*) and a
// row in docs/bad-inputs.md.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "api/glissoir_api.h"
#include "test_rigs.h"

namespace {

constexpr int kCases = 400;
constexpr unsigned kSeed = 20261217;

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
const double kDenormal = std::numeric_limits<double>::denorm_min();

// The status every gl_session_* call returns: a code of core/status.h, with a message when it is not 0.
::testing::AssertionResult is_status(gl_session* s, int code, const std::string& call) {
  if (code < 0 || code > 6) return ::testing::AssertionFailure() << call << ": returned " << code << ", not a status";
  if (code != 0 && std::string(gl_session_error(s)).empty())
    return ::testing::AssertionFailure() << call << ": failed with code " << code << " but no message";
  return ::testing::AssertionSuccess();
}

bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// One case: a random rig, zones, take and call sequence, driven by its own seed.
class Case {
 public:
  explicit Case(unsigned seed) : rng_(seed), seed_(seed) { s_ = gl_session_create(); }
  ~Case() { gl_session_destroy(s_); }

  void run() {
    const int steps = uniform(8, 40);
    for (int step = 0; step < steps && !::testing::Test::HasFailure(); ++step) {
      // Early steps favour the set-up calls, so that most cases reach a solve; any call may come at any time.
      const int op = step < 3 && chance(0.7) ? step : uniform(0, 33);
      // GLISSOIR_TRACE=1 prints each case's seed and calls, to find the one a crash or a report stopped at.
      if (trace_) std::fprintf(stderr, "case %u step %d: call %d\n", seed_, step, op);
      call(op);
    }
  }

 private:
  std::mt19937 rng_;
  unsigned seed_;
  const bool trace_ = std::getenv("GLISSOIR_TRACE") != nullptr;
  gl_session* s_ = nullptr;
  // What the case last handed over (the session's own counts decide the output sizes).
  std::vector<int> offsets_;
  std::vector<double> values_, positions_, neutral_, rest_;
  std::vector<float> take_;
  int zones_ = 1;             // the zone count the session holds (1 until set_zones succeeds)
  bool zones_explicit_ = false;

  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double real(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }
  template <class T>
  const T* maybe_null(const std::vector<T>& v) {
    return chance(0.04) ? nullptr : v.data();
  }
  template <class T>
  T* maybe_null(std::vector<T>& v) {
    return chance(0.04) ? nullptr : v.data();
  }

  int k() const { return gl_session_point_count(s_); }
  int n() const { return gl_session_slider_count(s_); }
  int p() const { return gl_session_frame_count(s_); }

  // A count: usually small, sometimes 0, negative or big enough to overflow 3 x count in an int.
  int count(int lo, int hi) {
    const double r = real(0.0, 1.0);
    if (r < 0.03) return 0;
    if (r < 0.05) return -uniform(1, 5);
    if (r < 0.07) return INT_MAX - uniform(0, 3);
    if (r < 0.08) return INT_MAX / 3 + uniform(1, 1000);
    return uniform(lo, hi);
  }

  // A frame index or count for the take: usually inside it, sometimes off either end or near INT_MAX.
  int frame_arg() {
    const double r = real(0.0, 1.0);
    const int frames = std::max(1, p());
    if (r < 0.05) return -uniform(1, 3);
    if (r < 0.1) return INT_MAX - uniform(0, 2);
    if (r < 0.15) return frames + uniform(0, 2);
    return uniform(0, frames - 1);
  }

  // A coordinate: mostly ordinary, sometimes NaN, infinite, huge, denormal or zero.
  double coordinate(double scale) {
    const double r = real(0.0, 1.0);
    if (r < 0.01) return kNan;
    if (r < 0.015) return chance(0.5) ? kInf : -kInf;
    return scale * std::normal_distribution<double>(0.0, 1.0)(rng_);
  }

  double scale() {
    const double r = real(0.0, 1.0);
    if (r < 0.05) return 1e300;
    if (r < 0.1) return kDenormal;
    if (r < 0.13) return 0.0;  // every point in one place: zero area
    if (r < 0.16) return 1e150;
    return real(0.01, 10.0);
  }

  void set_rig_space() {
    const int kk = chance(0.9) ? uniform(1, 12) : count(1, 12);
    const int nn = chance(0.9) ? uniform(1, 5) : count(1, 5);
    const int k3 = kk >= 1 && kk <= 12 ? 3 * kk : 3;
    const int slider_rows = nn >= 1 && nn <= 5 ? nn : 1;
    const double sc = scale();
    neutral_.assign(k3, 0.0);
    for (double& v : neutral_) v = chance(0.98) ? sc * std::normal_distribution<double>(0.0, 1.0)(rng_) : coordinate(sc);
    if (chance(0.05))  // collinear points: x along a line
      for (int i = 0; i < k3 / 3; ++i) neutral_[3 * i + 1] = neutral_[3 * i + 2] = 0.0;
    offsets_.assign(1, chance(0.98) ? 0 : 1);
    values_.clear();
    positions_.clear();
    rest_.clear();
    for (int j = 0; j < slider_rows; ++j) {
      const int states = chance(0.08) ? 1 : uniform(2, 4);  // a slider with one state is refused
      std::vector<double> v;
      double x = chance(0.5) ? 0.0 : -real(0.1, 2.0) * (states - 1);
      for (int q = 0; q < states; ++q, x += real(0.1, 2.0)) v.push_back(x);
      if (chance(0.04) && states > 1) v[1] = v[0];   // duplicate states
      if (chance(0.03)) v[0] = chance(0.5) ? kNan : kInf;
      if (chance(0.03)) v.back() = 1e300;
      // The rest value: the state nearest 0 (its positions are the neutral), rarely not a state at all.
      int rest = 0;
      for (int q = 0; q < states; ++q)
        if (std::abs(v[q]) < std::abs(v[rest])) rest = q;
      rest_.push_back(chance(0.97) ? v[rest] : v[rest] + 0.5);
      for (int q = 0; q < states; ++q) {
        values_.push_back(v[q]);
        const double amp = chance(0.1) ? 0.0 : sc * real(0.05, 0.5);  // 0: a slider that moves no point
        for (int r = 0; r < k3; ++r)
          positions_.push_back(q == rest ? neutral_[r] : (chance(0.995) ? neutral_[r] + amp * real(-1.0, 1.0) : coordinate(sc)));
      }
      offsets_.push_back(static_cast<int>(values_.size()));
    }
    const int code = gl_session_set_rig_space(s_, kk, nn, maybe_null(offsets_), maybe_null(values_),
                                              maybe_null(positions_), maybe_null(neutral_), maybe_null(rest_));
    EXPECT_TRUE(is_status(s_, code, "set_rig_space"));
    // The session keeps explicit zones across a new rig space of the same point count (core/session.cpp).
    if (code == 0 && (!zones_explicit_ || kk != zones_k_)) {
      zones_ = 1;
      zones_explicit_ = false;
    }
  }
  int zones_k_ = 0;

  void set_zones() {
    const int kk = k();
    const int zones = chance(0.9) ? uniform(1, 4) : count(1, 4);
    std::vector<int> point_zone(std::max(1, kk));
    const int used = std::max(1, std::min(zones, 4));
    for (int& z : point_zone) z = chance(0.97) ? uniform(0, used - 1) : uniform(-1, used);
    if (chance(0.2)) point_zone.assign(point_zone.size(), 0);
    if (chance(0.1) && kk > 1) point_zone[0] = used - 1;  // often a one-point zone
    std::string names;
    for (int z = 0; z < used; ++z) names += (chance(0.1) ? "" : "zone" + std::to_string(z)) + "\n";
    std::vector<double> weights(used, 1.0);
    for (double& w : weights) w = chance(0.9) ? real(0.0, 2.0) : (chance(0.5) ? kNan : -1.0);
    const int code = gl_session_set_zones(s_, zones, maybe_null(point_zone), chance(0.5) ? names.c_str() : nullptr,
                                          chance(0.5) ? weights.data() : nullptr);
    EXPECT_TRUE(is_status(s_, code, "set_zones"));
    if (code == 0) {
      zones_ = zones;
      zones_explicit_ = true;
      zones_k_ = kk;
    }
  }

  void set_performance() {
    const int kk = k() > 0 && chance(0.9) ? k() : count(1, 12);
    int frames = chance(0.9) ? uniform(1, 40) : count(1, 40);
    // A huge count must be refused before anything is read: the array below is small.
    const int stored_k = kk >= 1 && kk <= 12 ? kk : 1;
    const int stored_p = frames >= 1 && frames <= 40 ? frames : 1;
    const double sc = neutral_.empty() || !std::isfinite(neutral_[0]) ? 1.0 : std::max(1e-3, std::abs(neutral_[0]));
    take_.assign(static_cast<size_t>(3) * stored_k * stored_p, 0.0f);
    const double r = real(0.0, 1.0);
    for (int t = 0; t < stored_p; ++t) {
      const bool empty_frame = chance(0.05);
      for (int i = 0; i < stored_k; ++i)
        for (int a = 0; a < 3; ++a) {
          const size_t at = (static_cast<size_t>(t) * stored_k + i) * 3 + a;
          const bool rig_like = i < static_cast<int>(neutral_.size() / 3) && std::isfinite(neutral_[3 * i + a]);
          double x = rig_like ? neutral_[3 * i + a] * 1.7 + 0.3 + 0.05 * sc * real(-1.0, 1.0) : real(-1.0, 1.0);
          if (r < 0.05) x = 1e300;                     // float overflow: infinite
          else if (r < 0.1) x = 1e-40;                 // float denormals
          if (empty_frame || chance(0.02)) x = kNan;  // missing points, whole frames missing
          take_[at] = static_cast<float>(x);
        }
    }
    if (chance(0.05) && stored_k > 0)  // one point missing in every frame
      for (int t = 0; t < stored_p; ++t) take_[static_cast<size_t>(t) * stored_k * 3] = std::nanf("");
    const int code = gl_session_set_performance(s_, kk, frames, maybe_null(take_));
    EXPECT_TRUE(is_status(s_, code, "set_performance"));
  }

  void check_curves(int code, const std::vector<double>& out, const char* what) {
    EXPECT_TRUE(is_status(s_, code, what));
    if (code == 0) {
          EXPECT_TRUE(all_finite(out)) << what << ": a non-finite value in curves returned on success";
        }
  }

  void call(int op) {
    const int kk = k(), nn = n(), pp = p();
    std::vector<double> out;
    int code = 0;
    switch (op) {
      case 0: set_rig_space(); return;
      case 1: if (chance(0.3)) set_zones(); else set_performance(); return;
      case 2: code = gl_session_estimate_neutral(s_, chance(0.9) ? uniform(0, 4) : uniform(-2, 6)); break;
      case 3:
        code = gl_session_set_solve_options(s_, chance(0.9) ? 0 : uniform(-1, 2), uniform(-1, 3),
                                            chance(0.8) ? real(0.0, 1.0) : (chance(0.5) ? kNan : -1.0),
                                            chance(0.8) ? real(0.0, 0.5) : kInf, uniform(0, 2) + (chance(0.05) ? 3 : 0),
                                            chance(0.9) ? real(1.0, 2.0) : 0.5, real(0.0, 30.0), real(0.0, 0.5),
                                            chance(0.95) ? uniform(1, 20) : uniform(-1, 0));
        break;
      case 4:
        code = gl_session_set_reference_options(s_, chance(0.9) ? real(0.001, 0.1) : 0.0, real(-1.0, 1.0),
                                                chance(0.9) ? uniform(1, 30) : 0, uniform(0, 1));
        break;
      case 5: code = gl_session_solve_range(s_, frame_arg(), frame_arg()); break;
      case 6: code = gl_session_solve_range(s_, 0, pp); break;
      case 7: code = gl_session_smooth_sweep(s_, frame_arg(), frame_arg(), uniform(0, 1), real(-0.5, 2.5)); break;
      case 8: {
        double shift = 0.0;
        code = gl_session_refine_neutral(s_, chance(0.1) ? nullptr : &shift);
        if (code == 0) {
          EXPECT_TRUE(std::isfinite(shift)) << "refine_neutral: a non-finite shift";
        }
        break;
      }
      case 9: {
        std::vector<double> report(16);  // more than the header's count (8, and more as fields are added)
        const bool marked = chance(0.2);
        code = gl_session_estimate_identity(s_, chance(0.9) ? uniform(0, 4) : uniform(-1, 5), uniform(-1, 3),
                                            chance(0.9) ? uniform(1, 12) : uniform(-1, 0), real(-0.1, 0.6),
                                            real(-0.1, 1.0), marked ? frame_arg() : -1, marked ? frame_arg() : -1,
                                            chance(0.2) ? nullptr : report.data());
        break;
      }
      case 10: out.assign(3 * kk, 0.0); code = gl_session_identity_offset(s_, maybe_null(out)); break;
      case 11: code = gl_session_set_prior_options(s_, chance(0.9) ? real(0.0, 0.02) : real(-1.0, 2.0)); break;
      case 12: out.assign(3 * nn + 1, 0.0); code = gl_session_slider_visibility(s_, maybe_null(out)); break;
      case 13: code = gl_session_reference_begin(s_, frame_arg(), chance(0.5) ? frame_arg() : std::min(pp, 8)); break;
      case 14: {
        int done = 0;
        code = gl_session_reference_iterate(s_, uniform(-1, 15), chance(0.1) ? nullptr : &done);
        break;
      }
      case 15:
        out.assign(static_cast<size_t>(nn) * pp, 0.0);
        check_curves(gl_session_curves(s_, maybe_null(out), uniform(0, 1)), out, "curves");
        return;
      case 16: {
        out.assign(static_cast<size_t>(nn) * pp, 0.0);
        std::vector<double> mask(pp);
        code = gl_session_blended_curves(s_, maybe_null(out), chance(0.3) ? nullptr : mask.data(), uniform(0, 1));
        check_curves(code, out, "blended_curves");
        if (code == 0) {
          EXPECT_TRUE(all_finite(mask)) << "blended_curves: a non-finite mask";
        }
        return;
      }
      case 17:
        out.assign(4 * static_cast<size_t>(pp), 0.0);
        code = gl_session_head_rotations(s_, maybe_null(out));
        if (code == 0) {
          EXPECT_TRUE(all_finite(out)) << "head_rotations: a non-finite quaternion";
        }
        break;
      case 18: out.assign(2 * static_cast<size_t>(pp), 0.0); code = gl_session_frame_energies(s_, maybe_null(out)); break;
      case 19: out.assign(6, 0.0); code = gl_session_summary(s_, maybe_null(out)); break;
      case 20: out.assign(3 * kk, 0.0); code = gl_session_targets(s_, frame_arg(), maybe_null(out)); break;
      case 21: {
        std::vector<double> sliders(nn);
        for (double& x : sliders) x = chance(0.95) ? real(-2.0, 2.0) : (chance(0.5) ? kNan : 1e300);
        out.assign(3 * kk, 0.0);
        code = gl_session_evaluate(s_, maybe_null(sliders), maybe_null(out));
        break;
      }
      case 22:
        code = gl_session_set_correction_options(s_, chance(0.9) ? real(0.01, 1.0) : real(-1.0, 2.0),
                                                 chance(0.9) ? real(0.0, 10.0) : -1.0,
                                                 chance(0.9) ? real(0.1, 3.0) : (chance(0.5) ? 0.0 : 1e300));
        break;
      case 23: {
        std::vector<double> values(nn);
        for (double& x : values) x = chance(0.97) ? real(-1.0, 2.0) : kNan;
        code = gl_session_set_correction(s_, frame_arg(), maybe_null(values));
        break;
      }
      case 24:
        code = chance(0.8) ? gl_session_remove_correction(s_, frame_arg()) : gl_session_clear_corrections(s_);
        break;
      case 26: {
        std::vector<double> track_neutral(3 * kk), transforms(13 * static_cast<size_t>(zones_)), info(4);
        code = gl_session_neutral(s_, chance(0.3) ? nullptr : track_neutral.data(),
                                  chance(0.3) ? nullptr : transforms.data(), chance(0.3) ? nullptr : info.data());
        break;
      }
      case 25: {
        const int keys = gl_session_correction_count(s_);
        EXPECT_GE(keys, 0);
        const double checksum = gl_session_correction_checksum(s_);
        EXPECT_TRUE(checksum >= 0.0 && checksum < 9007199254740992.0) << checksum;
        if (keys == 0) EXPECT_EQ(checksum, 0.0);
        int frame = -1;
        std::vector<unsigned char> reached(pp);
        code = gl_session_correction_reach(s_, uniform(-1, keys), chance(0.05) ? nullptr : &frame,
                                           maybe_null(reached));
        break;
      }
      case 27: {  // keys that teach, then a re-solve of some frames (out of order as often as not)
        std::vector<double> report(5, 0.0);
        code = gl_session_teach(s_, chance(0.9) ? uniform(0, 2) : uniform(-1, 5), chance(0.9) ? -1.0 : real(-1.0, 2.0),
                                chance(0.1) ? nullptr : report.data());
        if (code == 0 && chance(0.7)) {
          EXPECT_TRUE(is_status(s_, code, "teach"));
          code = gl_session_resolve_range(s_, frame_arg(), frame_arg());
        }
        break;
      }
      case 28: code = gl_session_set_resolve_part(s_, frame_arg(), chance(0.2) ? 0 : frame_arg()); break;
      case 29: {  // a part's frame state out, perhaps damaged, and back in
        const int size = gl_session_frame_state_size(s_);
        EXPECT_GE(size, 0);
        const int first = frame_arg(), count = chance(0.9) ? uniform(0, std::max(pp, 1)) : frame_arg();
        std::vector<double> state(static_cast<size_t>(std::max(size, 1)) * std::max(0, std::min(count, pp + 1)) + 1, 0.0);
        if (count <= pp + 1) {
          code = gl_session_frame_state(s_, first, count, maybe_null(state));
          if (chance(0.2)) state[uniform(0, static_cast<int>(state.size()) - 1)] = chance(0.5) ? kNan : 1e308;
          if (code == 0 || chance(0.5)) {
            EXPECT_TRUE(is_status(s_, code, "frame_state"));
            code = gl_session_set_frame_state(s_, first, count, maybe_null(state), chance(0.9) ? uniform(0, 100) : -1.0);
          }
        }
        break;
      }
      case 30:  // a camera take: depth weighed, in range or not
        code = gl_session_set_camera(s_, uniform(0, 1), chance(0.9) ? real(0.01, 1.0) : real(-1.0, 2.0));
        break;
      case 32:  // robust points on or off, or a value that is neither; warm re-solves alike
        code = gl_session_set_robust(s_, chance(0.9) ? uniform(0, 1) : uniform(-3, 5));
        EXPECT_TRUE(std::isfinite(gl_session_robust_scale(s_)) && gl_session_robust_scale(s_) >= 0.0) << "robust scale";
        if (chance(0.5)) {
          EXPECT_TRUE(is_status(s_, code, "set_robust"));
          code = gl_session_set_warm_resolve(s_, chance(0.9) ? uniform(0, 1) : uniform(-3, 5));
        }
        break;
      case 33: {  // the rejected points per frame: a count of the frame's points each
        std::vector<int> rejected(static_cast<size_t>(std::max(pp, 1)), -1);
        code = gl_session_rejected_points(s_, maybe_null(rejected));
        if (code == 0)
          for (int t = 0; t < pp; ++t) EXPECT_TRUE(rejected[t] >= 0 && rejected[t] <= kk) << "rejected points: frame " << t;
        break;
      }
      default: {
        std::vector<double> out13(13, 0.0);
        std::vector<double> src(3 * std::max(kk, 1)), dst(src.size()), w(src.size() / 3);
        const double sc = scale();
        for (double& x : src) x = coordinate(sc);
        for (double& x : dst) x = coordinate(sc);
        for (double& x : w) x = chance(0.9) ? real(0.0, 1.0) : (chance(0.5) ? kNan : -1.0);
        const int r = gl_fit_similarity(maybe_null(src), maybe_null(dst), chance(0.5) ? nullptr : w.data(),
                                        static_cast<int>(w.size()), uniform(0, 1), maybe_null(out13));
        EXPECT_TRUE((r >= 0 && r <= 2) || r == 5 || r == 6) << "fit_similarity: returned " << r;
        if (r == 0) {
          EXPECT_TRUE(all_finite(out13)) << "fit_similarity: a non-finite fit returned as a success";
        }
        return;
      }
    }
    EXPECT_TRUE(is_status(s_, code, "call " + std::to_string(op)));
  }
};

TEST(CAbiRandom, EveryCallReturnsAStatusWithAMessageAndFiniteCurves) {
  for (int c = 0; c < kCases && !HasFailure(); ++c) {
    SCOPED_TRACE("case seed " + std::to_string(kSeed + c));
    Case(kSeed + c).run();
  }
}

// ---- The defects the random cases found, one named case each (docs/bad-inputs.md, "The C ABI").

// A valid session: rig space (k points, n sliders), a take the rig makes, and a neutral.
struct Ready {
  glissoir::testing_rigs::FlatRig rig;
  std::vector<float> take;
  gl_session* s = gl_session_create();
  Ready(int k, int n, int frames) : rig(glissoir::testing_rigs::make_rig(k, n, 3)) {
    EXPECT_EQ(gl_session_set_rig_space(s, rig.k, rig.n, rig.offsets.data(), rig.values.data(), rig.positions.data(),
                                       rig.neutral.data(), rig.rest.data()), 0);
    take.resize(static_cast<size_t>(3) * k * frames);
    for (size_t i = 0; i < take.size(); ++i) take[i] = static_cast<float>(rig.neutral[i % (3 * k)] + 0.01 * (i % 7));
    EXPECT_EQ(gl_session_set_performance(s, k, frames, take.data()), 0);
    EXPECT_EQ(gl_session_estimate_neutral(s, 0), 0);
  }
  ~Ready() { gl_session_destroy(s); }
  std::string error() const { return gl_session_error(s); }
};

TEST(CAbiRegression, NullArraysAreRefusedByName) {
  Ready r(6, 2, 5);
  EXPECT_EQ(gl_session_set_rig_space(r.s, r.rig.k, r.rig.n, r.rig.offsets.data(), nullptr, r.rig.positions.data(),
                                     r.rig.neutral.data(), r.rig.rest.data()), 5);
  EXPECT_EQ(r.error(), "rig space: state_values is null");
  EXPECT_EQ(gl_session_set_performance(r.s, 6, 5, nullptr), 2);
  EXPECT_EQ(r.error(), "performance: positions is null");
  EXPECT_EQ(gl_session_set_zones(r.s, 1, nullptr, nullptr, nullptr), 5);
  EXPECT_EQ(r.error(), "zones: point_zone is null");
  EXPECT_EQ(gl_session_curves(r.s, nullptr, 0), 5);
  EXPECT_EQ(r.error(), "curves: out is null");
  std::vector<double> out(3 * 6);
  EXPECT_EQ(gl_session_evaluate(r.s, nullptr, out.data()), 5);
  EXPECT_EQ(r.error(), "evaluate: sliders is null");
  EXPECT_EQ(gl_session_set_correction(r.s, 0, nullptr), 5);
  EXPECT_EQ(r.error(), "corrections: values is null");
  EXPECT_EQ(gl_fit_similarity(nullptr, nullptr, nullptr, 3, 1, nullptr), 5);
  // Nothing was lost: the rig space and the take are still the ones set.
  EXPECT_EQ(gl_session_frame_count(r.s), 5);
  std::vector<double> curves(2 * 5);
  EXPECT_EQ(gl_session_curves(r.s, curves.data(), 0), 0);
}

TEST(CAbiRegression, TheRollingIdentityOffTheFramePathRefusesCallsOutOfOrderByName) {
  // (core/session.h StreamOptions::identity_off_path) No stream begun: nothing requested, nothing to estimate on or
  // hand back; a bad mode and null arrays are named.
  Ready r(6, 2, 5);
  EXPECT_EQ(gl_session_stream_identity_request_frames(r.s), 0);
  std::vector<double> out(3 * 6 * 5 + 4, 0.0), sample(3 * 6, 0.0);
  EXPECT_EQ(gl_session_stream_identity_request(r.s, out.data()), 4);
  EXPECT_EQ(r.error(), "stream: no identity re-estimate requested");
  EXPECT_EQ(gl_session_stream_estimate_identity(r.s, sample.data(), 1, out.data()), 4);
  EXPECT_EQ(r.error(), "stream: no rolling identity (stream_begin with it first)");
  EXPECT_EQ(gl_session_stream_apply_identity(r.s, out.data()), 4);
  EXPECT_EQ(gl_session_stream_apply_identity(r.s, nullptr), 5);
  EXPECT_EQ(r.error(), "stream: the identity estimate is null");
  EXPECT_EQ(gl_session_stream_estimate_identity(r.s, nullptr, 1, out.data()), 5);
  EXPECT_EQ(r.error(), "stream: the identity sample is null");
  EXPECT_EQ(gl_session_stream_begin(r.s, 3), 5);
  EXPECT_EQ(r.error(), "stream: rolling identity must be 0, 1 or 2 (got 3)");
  EXPECT_EQ(gl_session_frame_count(r.s), 5);  // the take stays
}

TEST(CAbiRegression, CountsThatOverflowAnIntAreRefusedBeforeAnyRead) {
  Ready r(6, 2, 5);
  // The arrays are the small ones of the valid rig and take: a read past them would be a sanitizer report.
  EXPECT_EQ(gl_session_set_rig_space(r.s, INT_MAX / 2, r.rig.n, r.rig.offsets.data(), r.rig.values.data(),
                                     r.rig.positions.data(), r.rig.neutral.data(), r.rig.rest.data()), 1);
  EXPECT_NE(r.error().find("rig space: K = 1073741823 points x N = 2 sliders need more than"), std::string::npos) << r.error();
  EXPECT_EQ(gl_session_set_rig_space(r.s, r.rig.k, INT_MAX, r.rig.offsets.data(), r.rig.values.data(),
                                     r.rig.positions.data(), r.rig.neutral.data(), r.rig.rest.data()), 1);
  EXPECT_EQ(gl_session_set_performance(r.s, 6, INT_MAX / 10, r.take.data()), 2);
  EXPECT_EQ(r.error(), "performance: 6 points x 214748364 frames = 3865470552 values, more than the 2147483647 an array can hold");
  std::vector<int> zone(6, 0);
  EXPECT_EQ(gl_session_set_zones(r.s, INT_MAX, zone.data(), nullptr, nullptr), 3);
  EXPECT_EQ(r.error(), "zones: 2147483647 zones for 6 points; each zone needs at least 3 points for its alignment");
  EXPECT_EQ(gl_session_frame_count(r.s), 5);  // the take stays
}

TEST(CAbiRegression, AFrameRangeWhoseEndOverflowsIsRefused) {
  Ready r(6, 2, 5);
  EXPECT_EQ(gl_session_solve_range(r.s, INT_MAX - 1, 10), 5);
  EXPECT_EQ(r.error(), "solve: frames [2147483646, 2147483656) are outside the take");
  EXPECT_EQ(gl_session_smooth_sweep(r.s, 3, INT_MAX, 0, 1.0), 5);
  EXPECT_EQ(gl_session_reference_begin(r.s, INT_MAX, INT_MAX), 5);
  EXPECT_EQ(gl_session_solve_range(r.s, 0, 5), 0);
}

TEST(CAbiRegression, QueriesCalledOutOfOrderSayWhatIsMissing) {
  gl_session* s = gl_session_create();
  std::vector<double> out(64);
  EXPECT_EQ(gl_session_curves(s, out.data(), 0), 4);
  EXPECT_STREQ(gl_session_error(s), "curves: set the rig space first");
  EXPECT_EQ(gl_session_evaluate(s, out.data(), out.data()), 4);
  EXPECT_STREQ(gl_session_error(s), "evaluate: set the rig space first");
  EXPECT_EQ(gl_session_neutral(s, out.data(), out.data(), out.data()), 4);
  EXPECT_STREQ(gl_session_error(s), "neutral: estimate the neutral first (none for this rig space and zones)");
  gl_session_destroy(s);
  Ready r(6, 2, 5);
  EXPECT_EQ(gl_session_set_rig_space(r.s, r.rig.k, r.rig.n, r.rig.offsets.data(), r.rig.values.data(),
                                     r.rig.positions.data(), r.rig.neutral.data(), r.rig.rest.data()), 0);
  EXPECT_EQ(gl_session_blended_curves(r.s, out.data(), nullptr, 0), 4);
  EXPECT_EQ(r.error(), "blended curves: set the performance first");
  EXPECT_EQ(gl_session_head_rotations(r.s, out.data()), 4);
  EXPECT_EQ(gl_session_frame_energies(r.s, out.data()), 4);
  EXPECT_EQ(gl_session_targets(r.s, 0, out.data()), 4);
  EXPECT_EQ(r.error(), "targets: set the performance first");
}

TEST(CAbiRegression, ResultsOfAnEarlierRigSpaceAreNotWrittenInTheNewSizes) {
  // 12 points, a solve, then a rig space of 6 points: the old neutral, targets and identity offset (36 values) must
  // not be written into the new 18-value outputs (they were: a heap overflow of 18 doubles).
  Ready r(12, 2, 5);
  ASSERT_EQ(gl_session_solve_range(r.s, 0, 5), 0);
  const glissoir::testing_rigs::FlatRig small = glissoir::testing_rigs::make_rig(6, 2, 4);
  ASSERT_EQ(gl_session_set_rig_space(r.s, small.k, small.n, small.offsets.data(), small.values.data(),
                                     small.positions.data(), small.neutral.data(), small.rest.data()), 0);
  std::vector<double> offset(3 * 6, 1.0), neutral(3 * 6), transforms(13), targets(3 * 6);
  EXPECT_EQ(gl_session_identity_offset(r.s, offset.data()), 0);
  EXPECT_EQ(offset, std::vector<double>(3 * 6, 0.0));
  EXPECT_EQ(gl_session_neutral(r.s, neutral.data(), transforms.data(), nullptr), 4);
  std::vector<float> take(3 * 6 * 5, 0.5f);
  for (size_t i = 0; i < take.size(); ++i) take[i] = static_cast<float>(small.neutral[i % 18]);
  ASSERT_EQ(gl_session_set_performance(r.s, 6, 5, take.data()), 0);
  EXPECT_EQ(gl_session_targets(r.s, 0, targets.data()), 4);
  EXPECT_EQ(r.error(), "targets: estimate the neutral of this take first");
  ASSERT_EQ(gl_session_estimate_neutral(r.s, 0), 0);
  EXPECT_EQ(gl_session_targets(r.s, 0, targets.data()), 0);
  EXPECT_EQ(gl_session_neutral(r.s, neutral.data(), transforms.data(), nullptr), 0);
}

TEST(CAbiRegression, AnAllNanTakeLeavesThePreviousTakeWhole) {
  // A take of 5 frames, then a refused one of 2 all-NaN frames: the refusal used to come after the new frame count
  // was set, with the old 5-frame curves kept, so the curves (2 frames asked for) overflowed the caller's array.
  Ready r(6, 2, 5);
  std::vector<float> empty(3 * 6 * 2, std::nanf(""));
  EXPECT_EQ(gl_session_set_performance(r.s, 6, 2, empty.data()), 2);
  EXPECT_EQ(r.error(), "performance: every frame is empty (all points NaN)");
  EXPECT_EQ(gl_session_frame_count(r.s), 5);
  std::vector<double> curves(2 * 5);
  EXPECT_EQ(gl_session_blended_curves(r.s, curves.data(), nullptr, 0), 0);
  EXPECT_EQ(gl_session_solve_range(r.s, 0, 5), 0);  // the neutral and the take are still there
}

TEST(CAbiRegression, AReferenceBlockOfAnEarlierTakeIsNotIteratedOnANewOne) {
  // The reference block [0, 8) of an 8-frame take, then a 3-frame take: reference_iterate wrote the old block's 8
  // frames into the new take's 3 (a heap overflow; found by CAbiRandom once teach and the frame state joined it).
  Ready r(6, 2, 8);
  EXPECT_EQ(gl_session_reference_begin(r.s, 0, 8), 0);
  std::vector<float> shorter(r.take.begin(), r.take.begin() + 3 * 6 * 3);
  EXPECT_EQ(gl_session_set_performance(r.s, 6, 3, shorter.data()), 0);
  int done = 0;
  EXPECT_EQ(gl_session_reference_iterate(r.s, 5, &done), 4);
  EXPECT_EQ(r.error(), "reference: call reference_begin first");
  // Begun again on the new take, it runs.
  EXPECT_EQ(gl_session_estimate_neutral(r.s, 0), 0);
  EXPECT_EQ(gl_session_reference_begin(r.s, 0, 3), 0);
  EXPECT_EQ(gl_session_reference_iterate(r.s, 5, &done), 0);
}

}  // namespace
