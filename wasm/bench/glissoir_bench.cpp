// The native side of `glissoir bench` (web/src/cli/bench-command.ts): reads the case the TypeScript side wrote
// (rig space, zones, performance, settings; layout in read_case below), runs the same C ABI as the WASM module —
// fast on every frame, the reference on the first `reference_frames` — and prints one JSON object of figures.
// With --default, only the CLI's default solve (run_default). Figures, not a timed test: nothing here passes or fails.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "api/glissoir_api.h"

namespace {

struct Case {
  int32_t k = 0, n = 0, p = 0, zones = 0, states = 0;
  std::vector<int32_t> state_offsets, point_zone;
  std::vector<double> state_values, state_positions, neutral, rest, zone_weights;
  std::vector<float> positions;
  int32_t neutral_method = 0, realign = 1, realign_mode = 0, reference_frames = 0;
  double reference_gamma = 0.0;
  int32_t monotone = 0;
};

template <typename T>
bool read_into(std::ifstream& in, std::vector<T>* v, size_t count) {
  v->resize(count);
  in.read(reinterpret_cast<char*>(v->data()), static_cast<std::streamsize>(count * sizeof(T)));
  return static_cast<bool>(in);
}

// Little-endian: int32 k, n, p, zones, states; int32 state_offsets[n+1]; f64 state_values[states];
// f64 state_positions[states*3k]; f64 neutral[3k]; f64 rest[n]; int32 point_zone[k]; f64 zone_weights[zones];
// f32 positions[3kp]; int32 neutral_method, realign, realign_mode, reference_frames; f64 reference_gamma;
// int32 monotone.
bool read_case(const char* path, Case* c) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  int32_t head[5];
  in.read(reinterpret_cast<char*>(head), sizeof head);
  c->k = head[0];
  c->n = head[1];
  c->p = head[2];
  c->zones = head[3];
  c->states = head[4];
  const size_t k3 = 3 * static_cast<size_t>(c->k);
  if (!in || !read_into(in, &c->state_offsets, c->n + 1) || !read_into(in, &c->state_values, c->states) ||
      !read_into(in, &c->state_positions, c->states * k3) || !read_into(in, &c->neutral, k3) ||
      !read_into(in, &c->rest, c->n) || !read_into(in, &c->point_zone, c->k) ||
      !read_into(in, &c->zone_weights, c->zones) || !read_into(in, &c->positions, k3 * c->p))
    return false;
  int32_t tail[4];
  in.read(reinterpret_cast<char*>(tail), sizeof tail);
  in.read(reinterpret_cast<char*>(&c->reference_gamma), sizeof c->reference_gamma);
  in.read(reinterpret_cast<char*>(&c->monotone), sizeof c->monotone);
  c->neutral_method = tail[0];
  c->realign = tail[1];
  c->realign_mode = tail[2];
  c->reference_frames = tail[3];
  return static_cast<bool>(in);
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The process' CPU time: on a shared, loaded machine the wall time is mostly waiting; this is what the solve costs.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

gl_session* open_session(const Case& c, int method) {
  gl_session* s = gl_session_create();
  if (gl_session_set_rig_space(s, c.k, c.n, c.state_offsets.data(), c.state_values.data(), c.state_positions.data(),
                               c.neutral.data(), c.rest.data()) ||
      gl_session_set_zones(s, c.zones, c.point_zone.data(), nullptr, c.zone_weights.data()) ||
      gl_session_set_performance(s, c.k, c.p, c.positions.data()) ||
      gl_session_estimate_neutral(s, c.neutral_method) ||
      gl_session_set_solve_options(s, method, c.realign, 0.0, 0.0, c.realign_mode, 1.02, 3.0, 0.01, 20) ||
      gl_session_set_reference_options(s, 0.005, c.reference_gamma, 2000, c.monotone)) {
    std::fprintf(stderr, "glissoir_bench: %s\n", gl_session_error(s));
    gl_session_destroy(s);
    return nullptr;
  }
  return s;
}

// --default (web/src/cli/bench-tracked.ts): the CLI's default solve alone — actor neutral, identity auto, the
// automatic smoothness and the directional temporal model (the CLI's --temporal default), the first pass, the
// model's smoother (smooth_take), then the sweeps as web/src/solver/fast-solve-steps.ts cuts them (backward first,
// over-relaxed by 1.8 but the last), chunks of 500 — the best of three fresh sessions, identity included. Beside it,
// in the same runs (alternating), the path before warm re-solves (gl_session_set_warm_resolve 0: each sweep's solve
// from the frame before's pose and weights 1): "before", and the largest slider difference between the two.
struct DefaultRun {
  double best = 1e300, identity = 0.0, smooth = 0.0, summary[6] = {0};
  double best_cpu = 1e300;  // the least CPU time of the runs
  std::vector<double> curves;
};

int run_default(const Case& c) {
  constexpr int kChunk = 500, kSweeps = 4;
  constexpr double kRelaxation = 1.8;
  DefaultRun runs[2];  // [0] warm re-solves (the default), [1] the path before
  for (int run = 0; run < 3; ++run)
    for (int path = 0; path < 2; ++path) {
      DefaultRun& r = runs[path];
      gl_session* s = open_session(c, 0);
      if (!s) return 1;
      const double t0 = now(), cpu0 = cpu_now();
      if (gl_session_estimate_neutral(s, 4) ||
          gl_session_set_solve_options(s, 0, 1, -1.0, 0.0, 0, 1.02, 3.0, 0.01, 20) || gl_session_set_temporal(s, 1) ||
          gl_session_set_warm_resolve(s, path == 0 ? 1 : 0) ||
          gl_session_estimate_identity(s, 4, -1, -1, -1.0, -1.0, -1, -1, nullptr)) {
        std::fprintf(stderr, "glissoir_bench: %s\n", gl_session_error(s));
        gl_session_destroy(s);
        return 1;
      }
      const double identity_end = now();
      for (int first = 0; first < c.p; first += kChunk) gl_session_solve_range(s, first, std::min(kChunk, c.p - first));
      const double smooth = gl_session_smoothness(s);
      if (smooth > 0.0) gl_session_smooth_take(s);
      const int chunks = (c.p + kChunk - 1) / kChunk;
      for (int sweep = 0; smooth > 0.0 && sweep < kSweeps; ++sweep) {
        const bool backward = sweep % 2 == 0;
        const double relaxation = sweep == kSweeps - 1 ? 1.0 : kRelaxation;
        for (int i = 0; i < chunks; ++i) {
          const int first = (backward ? chunks - 1 - i : i) * kChunk;
          gl_session_smooth_sweep(s, first, std::min(kChunk, c.p - first), backward ? 1 : 0, relaxation);
        }
      }
      const double seconds = now() - t0;
      r.best_cpu = std::min(r.best_cpu, cpu_now() - cpu0);
      if (seconds < r.best) {
        r.best = seconds;
        r.identity = identity_end - t0;
        r.smooth = smooth;
        gl_session_summary(s, r.summary);
      }
      if (run == 0) {
        r.curves.resize(static_cast<size_t>(c.n) * c.p);
        gl_session_curves(s, r.curves.data(), 1);
      }
      gl_session_destroy(s);
    }
  double curve_change = 0.0;
  for (size_t i = 0; i < runs[0].curves.size(); ++i)
    curve_change = std::max(curve_change, std::abs(runs[0].curves[i] - runs[1].curves[i]));
  const auto figures = [&](const DefaultRun& r) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "{\"frames\":%d,\"seconds\":%.6f,\"msPerFrame\":%.4f,\"cpuMsPerFrame\":%.4f,\"identitySeconds\":%.6f,"
                  "\"iterationsPerFrame\":%.4f,\"energyRealigned\":%.9g,\"smoothness\":%.4f}",
                  c.p, r.best, 1000.0 * r.best / c.p, 1000.0 * r.best_cpu / c.p, r.identity, r.summary[4] / c.p, r.summary[1], r.smooth);
    return std::string(text);
  };
  std::printf("{\"build\":\"%s\",\"default\":%s,\"before\":%s,\"maxSliderChange\":%.3g}\n", gl_build_info(),
              figures(runs[0]).c_str(), figures(runs[1]).c_str(), curve_change);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: glissoir_bench CASE.bin [--default]   (written by `glissoir bench`)\n");
    return 2;
  }
  Case c;
  if (!read_case(argv[1], &c)) {
    std::fprintf(stderr, "glissoir_bench: %s: cannot read the case (truncated or missing)\n", argv[1]);
    return 1;
  }
  if (argc > 2 && std::string(argv[2]) == "--default") return run_default(c);
  double summary[6];
  // Fast, every frame, in chunks of 500 as the worker does; the best of three runs on fresh sessions (the WASM
  // side measures the same way).
  gl_session* fast = nullptr;
  double fast_seconds = 1e300;
  for (int run = 0; run < 3; ++run) {
    if (fast) gl_session_destroy(fast);
    fast = open_session(c, 0);
    if (!fast) return 1;
    const double t0 = now();
    for (int first = 0; first < c.p; first += 500) gl_session_solve_range(fast, first, std::min(500, c.p - first));
    fast_seconds = std::min(fast_seconds, now() - t0);
  }
  gl_session_summary(fast, summary);
  const double fast_fixed = summary[0], fast_realigned = summary[1];
  std::vector<double> energies(2 * static_cast<size_t>(c.p));
  gl_session_frame_energies(fast, energies.data());
  const int rf = std::max(1, std::min(c.reference_frames, c.p));
  double fast_subset_fixed = 0.0, fast_subset_realigned = 0.0;
  for (int t = 0; t < rf; ++t) {
    fast_subset_fixed += energies[t];
    fast_subset_realigned += energies[c.p + t];
  }
  gl_session_destroy(fast);

  // The default of the app and the CLI (docs/solver.md): the actor neutral, its identity estimated on a sample of
  // the take (auto), then the whole take; the identity estimation is inside the timed span.
  Case actor_case = c;
  actor_case.neutral_method = 4;
  double actor_seconds = 1e300, actor_identity_seconds = 1e300, actor_summary[6] = {0};
  for (int run = 0; run < 3; ++run) {
    gl_session* a = open_session(actor_case, 0);
    if (!a) return 1;
    const double t0 = now();
    if (gl_session_estimate_identity(a, 4, -1, -1, -1.0, -1.0, -1, -1, nullptr)) {
      std::fprintf(stderr, "glissoir_bench: %s\n", gl_session_error(a));
      return 1;
    }
    const double identity_end = now();
    for (int first = 0; first < c.p; first += 500) gl_session_solve_range(a, first, std::min(500, c.p - first));
    if (now() - t0 < actor_seconds) {
      actor_seconds = now() - t0;
      actor_identity_seconds = identity_end - t0;
    }
    gl_session_summary(a, actor_summary);
    gl_session_destroy(a);
  }

  gl_session* ref = open_session(c, 1);
  if (!ref) return 1;
  const double t1 = now();
  gl_session_reference_begin(ref, 0, rf);
  int done = 0;
  while (!done) gl_session_reference_iterate(ref, 10, &done);
  const double ref_seconds = now() - t1;
  gl_session_summary(ref, summary);
  gl_session_destroy(ref);

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf(
      "{\"build\":\"%s\",\"fast\":{\"frames\":%d,\"seconds\":%.6f,\"framesPerSecond\":%.1f,\"energyFixed\":%.9g,"
      "\"energyRealigned\":%.9g,\"subsetEnergyFixed\":%.9g,\"subsetEnergyRealigned\":%.9g},"
      "\"actor\":{\"frames\":%d,\"seconds\":%.6f,\"identitySeconds\":%.6f,\"framesPerSecond\":%.1f,\"energyRealigned\":%.9g},"
      "\"reference\":{\"frames\":%d,\"seconds\":%.6f,\"framesPerSecond\":%.3f,\"iterations\":%.0f,"
      "\"energyEvaluations\":%.0f,\"energyFixed\":%.9g,\"energyRealigned\":%.9g},\"peakRssMB\":%.1f}\n",
      gl_build_info(), c.p, fast_seconds, c.p / fast_seconds, fast_fixed, fast_realigned, fast_subset_fixed,
      fast_subset_realigned, c.p, actor_seconds, actor_identity_seconds, c.p / actor_seconds, actor_summary[1], rf, ref_seconds, rf / ref_seconds, summary[4], summary[5], summary[0], summary[1],
      usage.ru_maxrss / 1024.0);
  return 0;
}
