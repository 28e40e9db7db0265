// The actor's identity (core/identity.h) on a small made-up rig where the answer is known: the actor's neutral is
// the rig's plus an offset that lies partly along a slider (read as expression without the estimate) and partly
// where no slider reaches; the take moves the head and is in other units. Also the observability prior
// (core/observability.h) and the bad-input messages.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "core/fast_solver.h"
#include "core/identity.h"
#include "core/observability.h"
#include "core/session.h"
#include "core/similarity.h"
#include "test_rigs.h"

namespace glissoir {
namespace {

struct ActorTake {
  testing_rigs::FlatRig flat = testing_rigs::make_rig(30, 6, 5);
  Session session;
  Eigen::MatrixXd truth;  // N by P
  std::vector<float> positions;

  // identity_along: the offset's part along slider 0's delta; identity_free: a smooth field no slider makes.
  // noise: Gaussian tracking noise per coordinate, in the take's units (2.5 x the rig's); smooth_motion: sliders
  // that move smoothly over time (as a face does) instead of anew each frame.
  void make(int frames, double identity_along, double identity_free, bool marked_neutral_first = false, double noise = 0.0,
            bool smooth_motion = false, int rest_run = 0) {
    ASSERT_TRUE(session.set_rig_space(flat.k, flat.n, flat.offsets.data(), flat.values.data(), flat.positions.data(),
                                      flat.neutral.data(), flat.rest.data()).ok());
    const RigSpace& sp = session.rig_space();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    truth = Eigen::MatrixXd::Zero(flat.n, frames);
    for (int t = 0; t < frames; ++t)
      for (int j = 0; j < flat.n; j += 2)  // the one-sided sliders; each relaxes to 0 on some frames
        truth(j, t) = smooth_motion ? std::max(0.0, std::sin(0.05 * t + j)) : (t + j) % 7 == 0 ? 0.0 : u(rng);
    if (marked_neutral_first) truth.col(0).setZero();
    // A rest run: the first frames at rest, and slider 0 held (never relaxed) over every other frame.
    for (int t = 0; t < frames && rest_run > 0; ++t) {
      if (t < rest_run) truth.col(t).setZero();
      else truth(0, t) = 0.5 + 0.5 * u(rng);
    }
    Eigen::VectorXd identity = identity_along * sp.segment_slopes.col(sp.segment_of(0, 0.0));
    for (int i = 0; i < flat.k; ++i)
      identity.segment<3>(3 * i) += identity_free * Eigen::Vector3d(sp.neutral[3 * i + 1], 0.5, -sp.neutral[3 * i]);
    positions.assign(static_cast<size_t>(3) * flat.k * frames, 0.0f);
    Eigen::VectorXd f(3 * flat.k);
    for (int t = 0; t < frames; ++t) {
      evaluate_rig(sp, truth.col(t).data(), f.data());
      f += identity;
      // Head motion (up to ~6 degrees, a translation) and other units (x 2.5).
      const Eigen::Matrix3d r = Eigen::AngleAxisd(0.1 * std::sin(0.3 * t), Eigen::Vector3d(0.3, 1.0, 0.2).normalized()).toRotationMatrix();
      const Eigen::Vector3d tr(0.2 * std::cos(0.2 * t), 0.1, -0.3);
      for (int i = 0; i < flat.k; ++i) {
        const Eigen::Vector3d x = 2.5 * (r * f.segment<3>(3 * i) + tr);
        for (int a = 0; a < 3; ++a)
          positions[(static_cast<size_t>(t) * flat.k + i) * 3 + a] = static_cast<float>(x[a] + noise * gauss(rng));
      }
    }
    ASSERT_TRUE(session.set_performance(flat.k, frames, positions.data()).ok());
    ASSERT_TRUE(session.estimate_neutral(NeutralMethod::kActor).ok());
    SolveOptions o;
    o.min_visibility = 0.0;
    ASSERT_TRUE(session.set_solve_options(o).ok());
  }

  double solve_mae(IdentityMode mode, int neutral_first = -1, int neutral_last = -1) {
    IdentityOptions io;
    io.mode = mode;
    io.neutral_first = neutral_first;
    io.neutral_last = neutral_last;
    IdentityReport rep;
    EXPECT_TRUE(session.estimate_identity(io, &rep).ok());
    EXPECT_TRUE(session.solve_range(0, session.frame_count()).ok());
    return (session.automatic_curves() - truth).cwiseAbs().mean();
  }
};

TEST(Identity, TheRigsOwnFaceComesBackExactlyAndAutoKeepsIt) {
  ActorTake take;
  take.make(120, 0.0, 0.0);
  EXPECT_LT(take.solve_mae(IdentityMode::kAuto), 1e-4);
  EXPECT_EQ(take.session.identity_report().mode, IdentityMode::kNone);
}

TEST(Identity, AnotherActorNeedsTheIdentityEstimate) {
  ActorTake off, on;
  off.make(120, 0.25, 0.05);
  on.make(120, 0.25, 0.05);
  const double without = off.solve_mae(IdentityMode::kNone);
  const double with = on.solve_mae(IdentityMode::kAuto);
  std::printf("identity off: MAE %.4f, auto (%s): %.4f\n", without, identity_mode_name(on.session.identity_report().mode), with);
  EXPECT_EQ(on.session.identity_report().mode, IdentityMode::kEnvelope);
  EXPECT_GT(without, 0.02);  // the offset along slider 0 is read as expression, the rest pushes the others
  EXPECT_LT(with, 0.25 * without);
  EXPECT_LT(with, 0.01);
}

TEST(Identity, AMarkedNeutralFrameGivesTheIdentity) {
  ActorTake take;
  take.make(120, 0.25, 0.05, /*marked_neutral_first=*/true);
  EXPECT_LT(take.solve_mae(IdentityMode::kAuto, 0, 0), 5e-3);
}

TEST(Identity, TheRestIsFoundInTheTakeWhenTheActorHoldsAnExpressionMostOfIt) {
  // The actor rests over the first quarter and holds slider 0 over the rest (the envelope's 2% quantile of slider 0
  // falls in the held part): kRest finds the rest run and solves about as the marked neutral does.
  // kAuto asks the take whether it holds a rest (rest_against_envelope) and takes it: the same solve as kRest.
  ActorTake rest, marked, envelope, automatic;
  rest.make(120, 0.25, 0.05, false, 0.0, false, 30);
  marked.make(120, 0.25, 0.05, false, 0.0, false, 30);
  envelope.make(120, 0.25, 0.05, false, 0.0, false, 30);
  automatic.make(120, 0.25, 0.05, false, 0.0, false, 30);
  const double found = rest.solve_mae(IdentityMode::kRest);
  const double known = marked.solve_mae(IdentityMode::kAuto, 0, 29);
  const double env = envelope.solve_mae(IdentityMode::kEnvelope);
  const double chosen = automatic.solve_mae(IdentityMode::kAuto);
  std::printf("rest run 0-29, slider 0 held after: MAE rest %.4f, marked 0-29 %.4f, envelope %.4f, auto (%s) %.4f\n", found,
              known, env, identity_mode_name(automatic.session.identity_report().mode), chosen);
  EXPECT_EQ(rest.session.identity_report().mode, IdentityMode::kRest);
  EXPECT_LT(found, known + 5e-3);
  EXPECT_LT(found, 0.5 * env);
  EXPECT_EQ(automatic.session.identity_report().mode, IdentityMode::kRest);
  EXPECT_NEAR(chosen, found, 1e-9);
  // The report says where each zone took its rest (the solve panel's "rest taken at frames …"): inside the rest run;
  // the envelope took none.
  const IdentityReport& r = rest.session.identity_report();
  ASSERT_EQ(r.rest_first.size(), static_cast<size_t>(rest.session.zones().count()));
  ASSERT_EQ(r.rest_last.size(), r.rest_first.size());
  for (size_t z = 0; z < r.rest_first.size(); ++z) {
    std::printf("zone %s: rest frames %d-%d\n", rest.session.zones().name(static_cast<int>(z)).c_str(), r.rest_first[z], r.rest_last[z]);
    EXPECT_GE(r.rest_first[z], 0);
    EXPECT_LT(r.rest_first[z], r.rest_last[z]);
    EXPECT_LE(r.rest_last[z], 29);
  }
  EXPECT_TRUE(envelope.session.identity_report().rest_first.empty());
}

// An eye zone (eyeL, the first `eye_points` points) whose blink (slider 0) moves its points by `lid` and whose
// antagonist (slider 1) by -lid, exactly undoing it, and a mouth zone (the other points) moved by sliders 2..n-1
// (with `mouth_pair`, slider 3 exactly undoes slider 2, as the lids' pair does).
void make_eye_rig(const std::vector<double>& neutral, const std::vector<double>& lid, int k, int n, int eye_points,
                  std::mt19937& rng, Session* session, bool mouth_pair = false) {
  std::normal_distribution<double> g(0.0, 1.0);
  testing_rigs::FlatRig r;
  r.k = k;
  r.n = n;
  r.neutral = neutral;
  r.offsets.push_back(0);
  std::vector<double> mouth(3 * k, 0.0);  // slider 2's move
  for (int j = 0; j < n; ++j) {
    for (double b : {0.0, 1.0}) {
      r.values.push_back(b);
      for (int i = 0; i < 3 * k; ++i) {
        const bool eye = i < 3 * eye_points;
        double move = j == 0 ? lid[i] : j == 1 ? -lid[i] : eye ? 0.0 : 0.4 * g(rng);
        if (j == 2 && b > 0.0) mouth[i] = move;
        if (j == 3 && mouth_pair) move = -mouth[i];
        r.positions.push_back(r.neutral[i] + b * move);
      }
    }
    r.offsets.push_back(static_cast<int>(r.values.size()));
    r.rest.push_back(0.0);
  }
  ASSERT_TRUE(session->set_rig_space(k, n, r.offsets.data(), r.values.data(), r.positions.data(), r.neutral.data(), r.rest.data()).ok());
  std::vector<int> zone(k);
  for (int i = 0; i < k; ++i) zone[i] = i < eye_points ? 0 : 1;
  ASSERT_TRUE(session->set_zones(2, zone.data(), {"eyeL", "mouth"}, nullptr).ok());
}

// The rig posed by `rig` (N by frames) with 0.01 of noise, solved with kRest and neither prior threshold nor
// smoothing (the rest alone decides the blinks): the automatic curves.
Eigen::MatrixXd solve_eye_take(Session* session, const Eigen::MatrixXd& rig, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const RigSpace& sp = session->rig_space();
  const int k = sp.point_count, frames = static_cast<int>(rig.cols());
  std::vector<float> positions(static_cast<size_t>(3) * k * frames);
  Eigen::VectorXd f(3 * k);
  for (int t = 0; t < frames; ++t) {
    evaluate_rig(sp, rig.col(t).data(), f.data());
    for (int i = 0; i < 3 * k; ++i) positions[static_cast<size_t>(t) * 3 * k + i] = static_cast<float>(f[i] + 0.01 * g(rng));
  }
  SolveOptions o;
  o.min_visibility = 0.0;
  o.smoothness = 0.0;
  IdentityOptions io;
  io.mode = IdentityMode::kRest;
  IdentityReport rep;
  const bool ok = session->set_performance(k, frames, positions.data()).ok() && session->estimate_neutral(NeutralMethod::kActor).ok() &&
                  session->set_solve_options(o).ok() && session->estimate_identity(io, &rep).ok() && session->solve_range(0, frames).ok();
  EXPECT_TRUE(ok);
  return session->automatic_curves();
}

// An eye zone of `eye_points` lid points, the upper half 2 above the lower, whose blink (`lid`) brings them together,
// and the other points far from it in a random cloud: the neutral and the blink's move (3K each).
void make_lids(int k, int eye_points, std::mt19937& rng, std::vector<double>* neutral, std::vector<double>* lid) {
  std::normal_distribution<double> g(0.0, 1.0);
  neutral->assign(3 * k, 0.0);
  lid->assign(3 * k, 0.0);
  for (int i = 0; i < k; ++i) {
    const bool eye = i < eye_points, upper = i < eye_points / 2;
    (*neutral)[3 * i + 0] = eye ? 10.0 + 0.5 * (i % 3) : -10.0 + g(rng);
    (*neutral)[3 * i + 1] = eye ? (upper ? 1.0 : -1.0) : g(rng);
    (*neutral)[3 * i + 2] = eye ? 0.0 : g(rng);
    if (eye) (*lid)[3 * i + 1] = upper ? -0.9 : 0.9;  // the blink brings the lids together
  }
}

TEST(Identity, TheRestOfTheEyesIsARunWithTheEyesOpenThoughTheAntagonistOpensAShutOne) {
  // An eye zone (eyeL) whose blink (slider 0) is undone exactly by its antagonist (slider 1, widening): from a shut
  // rest every open frame is widening at 1, from an open rest every shut frame a blink at 1, so the residual ties the
  // two. The take's eyes are shut over its first half; the lids the rig reads on its own neutral break the tie, so
  // kRest takes the open half as the eyes' rest (docs/tracking.md "Rest frames found from the take").
  const int k = 16, n = 4, frames = 120, eye_points = 6;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> neutral(3 * k);
  for (int i = 0; i < k; ++i)  // the eye's points and the mouth's far apart: each zone judged on its own points
    for (int a = 0; a < 3; ++a) neutral[3 * i + a] = (a == 0 ? (i < eye_points ? 10.0 : -10.0) : 0.0) + g(rng);
  std::vector<double> lid(3 * k, 0.0);
  for (int i = 0; i < 3 * eye_points; ++i) lid[i] = 0.5 * g(rng);
  Session session;
  make_eye_rig(neutral, lid, k, n, eye_points, rng, &session);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd truth = Eigen::MatrixXd::Zero(n, frames);
  for (int t = 0; t < frames; ++t) {
    truth(0, t) = t < frames / 2 ? 1.0 : 0.0;
    for (int j = 2; j < n; ++j) truth(j, t) = (t + j) % 5 == 0 ? 0.0 : u(rng);
  }
  const Eigen::MatrixXd solved = solve_eye_take(&session, truth, rng);
  const double blink_mae = (solved.row(0) - truth.row(0)).cwiseAbs().mean();
  const double widen_mae = solved.row(1).cwiseAbs().mean();
  std::printf("eyes shut over the first half: rest blink MAE %.4f, widening MAE %.4f\n", blink_mae, widen_mae);
  EXPECT_LT(blink_mae, 0.05);
  EXPECT_LT(widen_mae, 0.05);
}

TEST(Identity, TheRestOfAnEyeWiderThanTheRigsIsItsOpenRunNotItsSquint) {
  // An eye zone (eyeL: three upper-lid points above three lower ones) whose blink (slider 0) closes the lids
  // vertically and whose antagonist (slider 1) opens them as far again. The actor's open eye is wider than the rig's
  // (the rig's neutral widened by 0.6), and the take holds it shut (blink 1 from her rest), then squinting (0.5),
  // then open. The residual ties the three runs (each explains the others within the sliders' ranges). What the rig
  // reads of the lids on its own neutral prefers the squint (widening 0.1 from the rig's, against 0.4 of blink shut
  // and 0.6 of widening open): her squint taken as her rest, her shut eye a half blink. Only open runs (kRestOpenShare
  // of the widest lids' spread) are rests, so her open run is (docs/tracking.md "Rest frames found from the take").
  const int k = 14, n = 4, frames = 120, eye_points = 6;
  std::mt19937 rng(11);
  std::vector<double> neutral, lid;
  make_lids(k, eye_points, rng, &neutral, &lid);
  Session session;
  make_eye_rig(neutral, lid, k, n, eye_points, rng, &session);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd truth = Eigen::MatrixXd::Zero(n, frames);  // her blink, from her own rest
  Eigen::MatrixXd rig = Eigen::MatrixXd::Zero(n, frames);    // what poses the rig as her face
  for (int t = 0; t < frames; ++t) {
    truth(0, t) = t < frames / 3 ? 1.0 : t < 2 * frames / 3 ? 0.5 : 0.0;
    const double on_rig = truth(0, t) - 0.6;  // her open eye is the rig's widened by 0.6
    rig(0, t) = std::max(0.0, on_rig);
    rig(1, t) = std::max(0.0, -on_rig);
    for (int j = 2; j < n; ++j) truth(j, t) = rig(j, t) = (t + j) % 5 == 0 ? 0.0 : u(rng);
  }
  const Eigen::MatrixXd solved = solve_eye_take(&session, rig, rng);
  double shut = 0.0;
  for (int t = 0; t < frames / 3; ++t) shut += solved(0, t) / (frames / 3);
  const double blink_mae = (solved.row(0) - truth.row(0)).cwiseAbs().mean();
  std::printf("her eye wider than the rig's, shut / squinting / open: shut blink %.3f, blink MAE %.4f\n", shut, blink_mae);
  EXPECT_GT(shut, 0.9);
  EXPECT_LT(blink_mae, 0.05);
}

TEST(Identity, TheMouthRestsWhereTheEyesAreOpenThoughItsAntagonistsUndoAnyRest) {
  // The Pexels clip on Rocketbox, made small: her eyes shut and her mouth pulled (slider 2 at 1) over the first
  // third, then her face at rest, then a laugh that pulls her mouth twice as far (beyond slider 2's range). A mouth
  // whose antagonist (slider 3) undoes slider 2 exactly cannot refute the pulled mouth as its rest: from it the rest
  // frames are slider 3 at 1 and the laugh is reached, where the true rest leaves the laugh's second half unexplained.
  // So the residual prefers the pulled mouth; a run with the eyes shut is no rest (rest_frames), so the mouth takes
  // its rest in the open run: the rest frames read no antagonist and the pulled third slider 2 at 1.
  const int k = 18, n = 4, frames = 120, eye_points = 6;
  std::mt19937 rng(17);
  std::vector<double> neutral, lid;
  make_lids(k, eye_points, rng, &neutral, &lid);
  Session session;
  make_eye_rig(neutral, lid, k, n, eye_points, rng, &session, /*mouth_pair=*/true);
  std::normal_distribution<double> g(0.0, 1.0);
  const RigSpace& sp = session.rig_space();
  // The take's shapes: the rig posed with slider 2 up to 2 (its move is linear: twice the move at 1).
  Eigen::MatrixXd pose = Eigen::MatrixXd::Zero(n, frames);
  for (int t = 0; t < frames; ++t) {
    const int third = 3 * t / frames;
    pose(0, t) = third == 0 ? 1.0 : 0.0;
    pose(2, t) = third == 0 ? 1.0 : third == 1 ? 0.0 : 2.0;
  }
  std::vector<float> positions(static_cast<size_t>(3) * k * frames);
  Eigen::VectorXd f(3 * k), once(3 * k);
  Eigen::VectorXd at_one = Eigen::VectorXd::Zero(n);
  at_one[2] = 1.0;
  evaluate_rig(sp, at_one.data(), once.data());
  for (int t = 0; t < frames; ++t) {
    Eigen::VectorXd s = pose.col(t);
    s[2] = 0.0;
    evaluate_rig(sp, s.data(), f.data());
    f += pose(2, t) * (once - sp.neutral);
    for (int i = 0; i < 3 * k; ++i) positions[static_cast<size_t>(t) * 3 * k + i] = static_cast<float>(f[i] + 0.01 * g(rng));
  }
  SolveOptions o;
  o.min_visibility = 0.0;
  o.smoothness = 0.0;
  IdentityOptions io;
  io.mode = IdentityMode::kRest;
  IdentityReport rep;
  ASSERT_TRUE(session.set_performance(k, frames, positions.data()).ok());
  ASSERT_TRUE(session.estimate_neutral(NeutralMethod::kActor).ok());
  ASSERT_TRUE(session.set_solve_options(o).ok());
  ASSERT_TRUE(session.estimate_identity(io, &rep).ok());
  ASSERT_TRUE(session.solve_range(0, frames).ok());
  const Eigen::MatrixXd solved = session.automatic_curves();
  const IdentityReport& r = session.identity_report();
  ASSERT_EQ(r.rest_first.size(), 2u);
  double antagonist = 0.0, pulled = 0.0;
  for (int t = frames / 3; t < 2 * frames / 3; ++t) antagonist += solved(3, t) / (frames / 3);
  for (int t = 0; t < frames / 3; ++t) pulled += solved(2, t) / (frames / 3);
  std::printf("mouth's rest frames %d-%d (eyes' %d-%d): at rest antagonist %.3f, pulled third slider 2 %.3f\n", r.rest_first[1],
              r.rest_last[1], r.rest_first[0], r.rest_last[0], antagonist, pulled);
  EXPECT_GE(r.rest_first[1], frames / 3);
  EXPECT_LT(r.rest_last[1], frames);
  EXPECT_LT(antagonist, 0.05);
  EXPECT_GT(pulled, 0.9);
}

TEST(Identity, TheTrackingNoiseNotTheMissedIdentitySetsTheSmoothing) {
  // A face the sliders cannot reach (kNone keeps it unexplained): a large residual, but the same on every frame, so
  // no jitter and no smoothing.
  ActorTake missed;
  missed.make(120, 0.0, 0.05, false, 0.0, true);
  missed.solve_mae(IdentityMode::kNone);
  const IdentityReport& a = missed.session.identity_report();
  EXPECT_GT(a.noise, 1e-3);
  EXPECT_LT(a.jitter, 0.1 * a.noise);
  EXPECT_EQ(a.smoothness, 0.0);
  SolveOptions automatic;
  automatic.smoothness = -1.0;
  automatic.min_visibility = 0.0;
  ASSERT_TRUE(missed.session.set_solve_options(automatic).ok());
  EXPECT_EQ(missed.session.smoothness(), 0.0);
  // Tracking noise (sigma 0.01 in the take's units, 0.004 in the rig's): the jitter measures it (less the share the
  // fit absorbs) and an automatic smoothness follows it; a fixed one is kept as set.
  ActorTake noisy;
  noisy.make(120, 0.0, 0.0, false, 0.01, true);
  ASSERT_TRUE(noisy.session.set_solve_options(automatic).ok());
  noisy.solve_mae(IdentityMode::kAuto);
  const IdentityReport& b = noisy.session.identity_report();
  EXPECT_GT(b.jitter, 0.6 * 0.004);
  EXPECT_LT(b.jitter, 1.05 * 0.004);
  EXPECT_GT(b.smoothness, 0.0);
  EXPECT_EQ(noisy.session.smoothness(), b.smoothness);
  EXPECT_EQ(b.smoothness, smoothness_for_noise(b.jitter, face_size(noisy.session.rig_space().neutral)));
  SolveOptions fixed = automatic;
  fixed.smoothness = 0.25;
  ASSERT_TRUE(noisy.session.set_solve_options(fixed).ok());
  EXPECT_EQ(noisy.session.smoothness(), 0.25);
  // The rule: none under the floor, growing with the noise, capped.
  EXPECT_EQ(smoothness_for_noise(0.1 * kPriorNoiseLevel, 1.0), 0.0);
  EXPECT_LT(smoothness_for_noise(1.0 * kPriorNoiseLevel, 1.0), smoothness_for_noise(2.0 * kPriorNoiseLevel, 1.0));
  EXPECT_EQ(smoothness_for_noise(100.0 * kPriorNoiseLevel, 1.0), kMaxAutoSmoothness);
  EXPECT_EQ(smoothness_for_noise(std::nan(""), 1.0), 0.0);
}

// Keys that teach (core/teach.h): a key with the true values tells the actor's face, along the slider too, where the
// take alone reads it as expression; the re-solved take comes back right, and the same keys give the same curves.
TEST(Teach, AKeyTeachesTheActorsFaceAndTheWholeTakeComesBackRight) {
  ActorTake take;
  take.make(120, 0.25, 0.05, false, 0.0, /*smooth_motion=*/true);
  IdentityOptions io;
  IdentityReport rep;
  TeachReport taught;
  bool resolve = false;
  // Before the take is solved there is nothing to teach from.
  take.session.set_correction(10, take.truth.col(10).data());
  const Status early = take.session.teach(TeachOptions(), &taught, &resolve);
  EXPECT_EQ(early.code, StatusCode::kNotReady);
  EXPECT_NE(early.message.find("solve the whole take first"), std::string::npos) << early.message;
  take.session.clear_corrections();

  ASSERT_TRUE(take.session.estimate_identity(io, &rep).ok());
  ASSERT_TRUE(take.session.solve_range(0, take.session.frame_count()).ok());
  const Eigen::MatrixXd base = take.session.automatic_curves();
  const double before = (base - take.truth).cwiseAbs().mean();

  ASSERT_TRUE(take.session.set_correction(10, take.truth.col(10).data()).ok());
  TeachOptions options;
  options.mode = TeachMode::kPoints;  // the face at every frame from one frame (the reach method: the test below)
  ASSERT_TRUE(take.session.teach(options, &taught, &resolve).ok());
  ASSERT_TRUE(resolve);
  ASSERT_TRUE(take.session.resolve_range(0, take.session.frame_count()).ok());
  const Eigen::MatrixXd first = take.session.automatic_curves();
  const double after = (first - take.truth).cwiseAbs().mean();
  std::printf("teach: MAE %.5f -> %.5f with one key; key fit %.2e -> %.2e\n", before, after, taught.key_fit_before, taught.key_fit_after);
  EXPECT_EQ(taught.keys, 1);
  EXPECT_LT(taught.key_fit_after, 0.1 * taught.key_fit_before);
  EXPECT_LT(after, 0.5 * before);

  // The same keys teach the same curves, bit for bit (each teach starts from the base); no key restores the base.
  ASSERT_TRUE(take.session.set_correction(60, take.truth.col(60).data()).ok());
  ASSERT_TRUE(take.session.teach(options, &taught, &resolve).ok());
  ASSERT_TRUE(take.session.resolve_range(0, take.session.frame_count()).ok());
  ASSERT_TRUE(take.session.remove_correction(60).ok());
  ASSERT_TRUE(take.session.teach(options, &taught, &resolve).ok());
  ASSERT_TRUE(take.session.resolve_range(0, take.session.frame_count()).ok());
  EXPECT_EQ((take.session.automatic_curves() - first).cwiseAbs().maxCoeff(), 0.0);
  take.session.clear_corrections();
  ASSERT_TRUE(take.session.teach(options, &taught, &resolve).ok());
  EXPECT_FALSE(resolve);
  EXPECT_EQ((take.session.automatic_curves() - base).cwiseAbs().maxCoeff(), 0.0);

  // A new solve starts from the untaught face again (up to the solver's tolerance: its first frame is warm-started
  // from the sliders it finds there).
  ASSERT_TRUE(take.session.set_correction(10, take.truth.col(10).data()).ok());
  ASSERT_TRUE(take.session.teach(options, &taught, &resolve).ok());
  ASSERT_TRUE(take.session.resolve_range(0, take.session.frame_count()).ok());
  ASSERT_TRUE(take.session.solve_range(0, take.session.frame_count()).ok());
  EXPECT_LT((take.session.automatic_curves() - base).cwiseAbs().maxCoeff(), 1e-8);
}

// The split method (teach.h kSplit) on an actor whose face differs from the rig's everywhere: a key at a frame the
// take holds near rest says the face, and split teaches it at every frame as points does, where reach keeps the part
// at the points the edit moved for the frames that look like the key.
TEST(Teach, SplitTeachesAnIdentityAtEveryFrameAsPointsDoes) {
  double mae[4] = {0, 0, 0, 0};
  const TeachMode modes[3] = {TeachMode::kPoints, TeachMode::kReach, TeachMode::kSplit};
  for (int m = 0; m < 3; ++m) {
    ActorTake take;
    take.make(120, 0.25, 0.05, false, 0.0, /*smooth_motion=*/true);
    IdentityOptions io;
    IdentityReport rep;
    ASSERT_TRUE(take.session.estimate_identity(io, &rep).ok());
    ASSERT_TRUE(take.session.solve_range(0, take.session.frame_count()).ok());
    mae[0] = (take.session.automatic_curves() - take.truth).cwiseAbs().mean();
    ASSERT_TRUE(take.session.set_correction(10, take.truth.col(10).data()).ok());
    TeachOptions options;
    options.mode = modes[m];
    TeachReport taught;
    bool resolve = false;
    ASSERT_TRUE(take.session.teach(options, &taught, &resolve).ok());
    ASSERT_TRUE(take.session.resolve_range(0, take.session.frame_count()).ok());
    mae[m + 1] = (take.session.automatic_curves() - take.truth).cwiseAbs().mean();
  }
  std::printf("one key on another actor: MAE untaught %.5f, points %.5f, reach %.5f, split %.5f\n", mae[0], mae[1], mae[2], mae[3]);
  EXPECT_LT(mae[3], 0.5 * mae[0]);
  EXPECT_LE(mae[3], mae[2] + 1e-9);
  EXPECT_LT(mae[3], 1.05 * mae[1]);  // as points (2026-12-24: 0.00231 against 0.00227; reach 0.00343)
}

// Teaching that stays with its expression (teach.h kReach). Slider 0 is a blink: it moves only the first 6 points
// (the lids). The actor's lids travel 0.6 of the rig's, so her shut eyes solve to 0.6; a key says 1 at a shut frame.
// Taught at every frame ('points'), the lids' offset lifts the model's open lids and the open eyes solve to ~0.4;
// taught with its reach, the offset stays with the frames whose lids look like the key's: shut eyes read 1, open 0.
struct BlinkTake {
  testing_rigs::FlatRig flat = testing_rigs::make_rig(30, 6, 5);
  Session session;
  Eigen::MatrixXd truth;
  static constexpr int kFrames = 120, kShut = 40, kLids = 6;

  void make() {
    // The blink slider moves the lids only, and the other sliders (the mouth, the brows) everything but the lids.
    for (int j = 0; j < flat.n; ++j)
      for (int s = flat.offsets[j]; s < flat.offsets[j + 1]; ++s)
        for (int i = j == 0 ? kLids : 0; i < (j == 0 ? flat.k : kLids); ++i)
          for (int a = 0; a < 3; ++a) flat.positions[static_cast<size_t>(s) * 3 * flat.k + 3 * i + a] = flat.neutral[3 * i + a];
    ASSERT_TRUE(session.set_rig_space(flat.k, flat.n, flat.offsets.data(), flat.values.data(), flat.positions.data(),
                                      flat.neutral.data(), flat.rest.data()).ok());
    const RigSpace& sp = session.rig_space();
    truth = Eigen::MatrixXd::Zero(flat.n, kFrames);
    for (int t = 0; t < kFrames; ++t) {
      truth(0, t) = t < kShut ? 1.0 : 0.0;
      for (int j = 2; j < flat.n; j += 2) truth(j, t) = std::max(0.0, std::sin(0.05 * t + j));
    }
    std::vector<float> positions(static_cast<size_t>(3) * flat.k * kFrames);
    Eigen::VectorXd f(3 * flat.k), s(flat.n);
    for (int t = 0; t < kFrames; ++t) {
      s = truth.col(t);
      s[0] *= 0.6;  // her lids travel 0.6 of the rig's
      evaluate_rig(sp, s.data(), f.data());
      for (int i = 0; i < 3 * flat.k; ++i) positions[static_cast<size_t>(t) * 3 * flat.k + i] = static_cast<float>(f[i]);
    }
    ASSERT_TRUE(session.set_performance(flat.k, kFrames, positions.data()).ok());
    ASSERT_TRUE(session.estimate_neutral(NeutralMethod::kActor).ok());
    SolveOptions o;
    o.min_visibility = 0.0;
    ASSERT_TRUE(session.set_solve_options(o).ok());
    IdentityOptions io;
    io.mode = IdentityMode::kNone;
    IdentityReport rep;
    ASSERT_TRUE(session.estimate_identity(io, &rep).ok());
    ASSERT_TRUE(session.solve_range(0, kFrames).ok());
  }
  // Mean of the blink over [first, last).
  double blink(int first, int last) const { return session.automatic_curves().row(0).segment(first, last - first).mean(); }
};

TEST(Teach, ABlinkKeyClosesTheShutEyesAndLeavesTheOpenEyesOpen) {
  BlinkTake take;
  take.make();
  if (::testing::Test::HasFatalFailure()) return;
  const double shut0 = take.blink(0, BlinkTake::kShut), open0 = take.blink(BlinkTake::kShut, BlinkTake::kFrames);
  Eigen::VectorXd key = take.session.automatic_curves().col(10);
  key[0] = 1.0;
  ASSERT_TRUE(take.session.set_correction(10, key.data()).ok());
  double shut[3], open[3];
  const TeachMode modes[3] = {TeachMode::kPoints, TeachMode::kReach, TeachMode::kSplit};
  for (int m = 0; m < 3; ++m) {
    TeachOptions options;
    options.mode = modes[m];
    TeachReport taught;
    bool resolve = false;
    ASSERT_TRUE(take.session.teach(options, &taught, &resolve).ok());
    ASSERT_TRUE(resolve);
    ASSERT_TRUE(take.session.resolve_range(0, BlinkTake::kFrames).ok());
    if (modes[m] == TeachMode::kReach) {
      const TaughtReach& r = take.session.taught_reach();
      std::printf("reach rows %d: g(0..%d) mean %.3f min %.3f, g(open) max %.3f; |e| %.4f, |face - 0| %.4f\n", static_cast<int>(r.reach.rows()),
                  BlinkTake::kShut, r.reach.row(0).head(BlinkTake::kShut).mean(), r.reach.row(0).head(BlinkTake::kShut).minCoeff(),
                  r.reach.row(0).tail(BlinkTake::kFrames - BlinkTake::kShut - 10).maxCoeff(), r.local.norm(), r.face.norm());
    }
    shut[m] = take.blink(0, BlinkTake::kShut);
    open[m] = take.blink(BlinkTake::kShut + 10, BlinkTake::kFrames);  // past the mask's Gaussian tail
  }
  std::printf("blink key: untaught shut %.3f open %.3f; points shut %.3f open %.3f; reach shut %.3f open %.3f; split shut %.3f open %.3f\n", shut0,
              open0, shut[0], open[0], shut[1], open[1], shut[2], open[2]);
  EXPECT_NEAR(shut0, 0.6, 0.05);
  EXPECT_LT(open0, 0.02);
  EXPECT_GT(open[0], 0.2);   // taught at every frame, the open eyes close
  EXPECT_GT(shut[1], 0.95);  // with its reach: every shut frame reads shut ...
  EXPECT_LT(open[1], 0.02);  // ... and the open eyes stay open
  // split: the key frame expresses the blink (0.6 over the take's rest, 0), so its edit is the expression's: as reach.
  EXPECT_GT(shut[2], 0.95);
  EXPECT_LT(open[2], 0.02);
  // The tracked lids close 0.6 of the rig's blink: the shortfall lies along the edit, so split reads it as the key's
  // expression (its variance off the key's residual, teach.h) and teaches none of it as her face: the open eyes stay
  // as open as with reach (before: split 0.008 against reach 0.005).
  EXPECT_LE(open[2], open[1] + 1e-3);
  // The reach is exact to undo too: no key restores the untaught solve.
  take.session.clear_corrections();
  TeachReport taught;
  bool resolve = true;
  ASSERT_TRUE(take.session.teach(TeachOptions(), &taught, &resolve).ok());
  EXPECT_FALSE(resolve);
  EXPECT_EQ(take.blink(0, BlinkTake::kShut), shut0);
}

// With no edit (the key keeps the solve's values) and no neighbours, the reach method teaches the face what one
// frame's residual says, as 'points' does (teach.h: sigma_f^2 / tau^2 is points' lambda).
TEST(Teach, WithoutAnEditTheReachMethodTeachesWhatPointsTeaches) {
  ActorTake take;
  take.make(60, 0.0, 0.05);
  IdentityOptions io;
  io.mode = IdentityMode::kNone;
  IdentityReport rep;
  ASSERT_TRUE(take.session.estimate_identity(io, &rep).ok());
  ASSERT_TRUE(take.session.solve_range(0, 60).ok());
  const Eigen::VectorXd same = take.session.automatic_curves().col(20);
  ASSERT_TRUE(take.session.set_correction(20, same.data()).ok());
  std::vector<TeachKey> keys = {{20, same.data()}};
  TeachOptions points;
  points.mode = TeachMode::kPoints;
  points.noise = 0.001;
  TeachOptions reach = points;
  reach.mode = TeachMode::kReach;
  reach.neighbours = 0;
  std::vector<unsigned char> valid(static_cast<size_t>(take.flat.k) * 60, 1);
  const Eigen::VectorXd prior = Eigen::VectorXd::Zero(3 * take.flat.k);
  const Eigen::VectorXd a = taught_offset(take.session.rig_space(), take.session.targets(), valid, keys, prior, points, nullptr);
  Eigen::MatrixXd poses = Eigen::MatrixXd::Zero(12, 60);
  TeachReachInputs in;
  const Eigen::MatrixXd curves = take.session.automatic_curves();
  in.base_curves = &curves;
  in.base_poses = &poses;
  const TaughtReach b = taught_reach(take.session.rig_space(), take.session.targets(), valid, keys, prior, reach, in, nullptr);
  // Up to the rigid move the reach method takes off (a rigid move of the face is no change of it).
  const RigSpace& sp = take.session.rig_space();
  Eigen::VectorXd src = sp.neutral + a, dst = sp.neutral;
  std::vector<int> all(take.flat.k);
  for (int i = 0; i < take.flat.k; ++i) all[i] = i;
  SimilarityOptions rigid;
  rigid.allow_scale = false;
  Similarity move;
  ASSERT_EQ(fit_similarity_subset(src.data(), dst.data(), all.data(), take.flat.k, nullptr, rigid, &move), SimilarityStatus::kOk);
  apply_similarity_subset(move, src.data(), all.data(), take.flat.k, src.data());
  EXPECT_GT(a.norm(), 1e-3);
  std::printf("points vs reach without an edit: the face differs by %.2e of %.2e (the key frame's pose refitted in each pass)\n", (src - sp.neutral - b.face).cwiseAbs().maxCoeff(), a.cwiseAbs().maxCoeff());
  EXPECT_LT((src - sp.neutral - b.face).cwiseAbs().maxCoeff(), 0.1 * a.cwiseAbs().maxCoeff());
  EXPECT_EQ(b.local.cwiseAbs().maxCoeff(), 0.0);
}

// Bad settings are refused by name.
TEST(Teach, TheReachSettingsAreChecked) {
  BlinkTake take;
  take.make();
  if (::testing::Test::HasFatalFailure()) return;
  ASSERT_TRUE(take.session.set_correction(10, take.truth.col(10).data()).ok());
  TeachOptions options;
  options.neighbours = -1;
  TeachReport taught;
  bool resolve = false;
  const Status st = take.session.teach(options, &taught, &resolve);
  EXPECT_EQ(st.code, StatusCode::kInvalidArgument);
  EXPECT_NE(st.message.find("neighbours"), std::string::npos) << st.message;
}

// The re-solve after teach in parts (session.h set_resolve_part): the worker re-solves one part while its helper
// session re-solves the other and hands it back (frame_state / set_frame_state); both must give what one session gives
// part by part, bit for bit. Without the part rule, the second part would read the first part's new frames at the seam.
TEST(Teach, PartsReSolvedBySeparateSessionsAreWhatOneSessionGivesPartByPart) {
  constexpr int kFrames = 90, kHalf = 45;
  ActorTake one, first_half, second_half, seamless;
  for (ActorTake* take : {&one, &first_half, &second_half, &seamless}) {
    take->make(kFrames, 0.25, 0.05, false, 0.002, /*smooth_motion=*/true);
    SolveOptions o;
    o.min_visibility = 0.0;
    o.smoothness = 0.2;
    ASSERT_TRUE(take->session.set_solve_options(o).ok());
    IdentityOptions io;
    IdentityReport rep;
    ASSERT_TRUE(take->session.estimate_identity(io, &rep).ok());
    ASSERT_TRUE(take->session.solve_range(0, kFrames).ok());
    ASSERT_TRUE(take->session.smooth_sweep(0, kFrames, true, 1.0).ok());
    ASSERT_TRUE(take->session.set_correction(20, take->truth.col(20).data()).ok());
    ASSERT_TRUE(take->session.set_correction(70, take->truth.col(70).data()).ok());
    TeachReport taught;
    bool resolve = false;
    ASSERT_TRUE(take->session.teach(TeachOptions(), &taught, &resolve).ok());
    ASSERT_TRUE(resolve);
  }
  const auto sweep_part = [](Session& s, int first, int count) {
    ASSERT_TRUE(s.set_resolve_part(first, count).ok());
    ASSERT_TRUE(s.smooth_sweep(first, count, true, 1.8).ok());
    ASSERT_TRUE(s.smooth_sweep(first, count, false, 1.0).ok());
  };
  // One session, part after part.
  sweep_part(one.session, 0, kHalf);
  sweep_part(one.session, kHalf, kFrames - kHalf);
  ASSERT_TRUE(one.session.set_resolve_part(0, 0).ok());
  // Two sessions at once, the second part handed back to the first.
  sweep_part(first_half.session, 0, kHalf);
  sweep_part(second_half.session, kHalf, kFrames - kHalf);
  const int size = second_half.session.frame_state_size();
  ASSERT_EQ(size, second_half.session.slider_count() + Session::kFrameStateExtra);
  std::vector<double> state(static_cast<size_t>(size) * (kFrames - kHalf));
  ASSERT_TRUE(second_half.session.frame_state(kHalf, kFrames - kHalf, state.data()).ok());
  ASSERT_TRUE(first_half.session.set_frame_state(kHalf, kFrames - kHalf, state.data(), 7).ok());
  EXPECT_EQ((first_half.session.automatic_curves() - one.session.automatic_curves()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((first_half.session.frame_energies() - one.session.frame_energies()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((first_half.session.head_rotations() - one.session.head_rotations()).cwiseAbs().maxCoeff(), 0.0);
  // Without parts the second half sees the first half's new frames at the seam: not what the sessions give apart.
  ASSERT_TRUE(seamless.session.smooth_sweep(0, kHalf, true, 1.8).ok());
  ASSERT_TRUE(seamless.session.smooth_sweep(0, kHalf, false, 1.0).ok());
  ASSERT_TRUE(seamless.session.smooth_sweep(kHalf, kFrames - kHalf, true, 1.8).ok());
  ASSERT_TRUE(seamless.session.smooth_sweep(kHalf, kFrames - kHalf, false, 1.0).ok());
  const double seam = (seamless.session.automatic_curves() - one.session.automatic_curves()).cwiseAbs().maxCoeff();
  std::printf("parts: the seam rule moves the curves by at most %.2e\n", seam);
  EXPECT_GT(seam, 0.0);
  EXPECT_LT(seam, 0.05);

  // What is wrong is named, and changes nothing.
  const Eigen::MatrixXd before = first_half.session.automatic_curves();
  state[3] = std::numeric_limits<double>::quiet_NaN();
  const Status nan = first_half.session.set_frame_state(kHalf, kFrames - kHalf, state.data(), 0);
  EXPECT_EQ(nan.code, StatusCode::kInvalidArgument);
  EXPECT_NE(nan.message.find("frame 45, value 3 is not a finite number"), std::string::npos) << nan.message;
  EXPECT_EQ((first_half.session.automatic_curves() - before).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(first_half.session.frame_state(80, 20, state.data()).code, StatusCode::kInvalidArgument);
  EXPECT_EQ(first_half.session.set_resolve_part(-1, 5).code, StatusCode::kInvalidArgument);
  ActorTake untaught;
  untaught.make(kFrames, 0.25, 0.05);
  ASSERT_TRUE(untaught.session.solve_range(0, kFrames).ok());
  const Status early = untaught.session.set_frame_state(kHalf, 1, state.data() + size, 0);
  EXPECT_EQ(early.code, StatusCode::kNotReady);
  EXPECT_NE(early.message.find("only after teach"), std::string::npos) << early.message;
}

TEST(Identity, NamesWhatIsWrong) {
  ActorTake take;
  take.make(20, 0.0, 0.0);
  IdentityOptions io;
  io.neutral_first = 5;
  io.neutral_last = 40;
  const Status st = take.session.estimate_identity(io, nullptr);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("5-40"), std::string::npos) << st.message;
  ASSERT_TRUE(take.session.estimate_neutral(NeutralMethod::kMean).ok());
  const Status thesis = take.session.estimate_identity(IdentityOptions(), nullptr);
  EXPECT_FALSE(thesis.ok());
  EXPECT_NE(thesis.message.find("\"mean\""), std::string::npos) << thesis.message;
}

TEST(Observability, ASliderThatMovesNoPointIsUnseenAndHeldAtRest) {
  testing_rigs::FlatRig flat = testing_rigs::make_rig(20, 4, 3);
  // Slider 2 (states 0, 1) moves one point by a hair: barely seen.
  const int first_state_of_2 = flat.offsets[2];
  for (int i = 0; i < 3 * flat.k; ++i)
    flat.positions[static_cast<size_t>(first_state_of_2 + 1) * 3 * flat.k + i] = flat.neutral[i] + (i == 0 ? 1e-5 : 0.0);
  RigSpace space;
  ASSERT_TRUE(testing_rigs::build(flat, &space).ok());
  Observability o;
  slider_observability(space, single_zone(flat.k), kDefaultMinVisibility, &o);
  ASSERT_EQ(o.unseen.size(), 1u);
  EXPECT_EQ(o.unseen[0], 2);
  EXPECT_GT(o.prior(2, 2), 0.0);
  EXPECT_LT(std::abs(o.prior(0, 0)), 1e-9 * o.prior(2, 2));
  EXPECT_GT(o.visibility[0], 100 * o.visibility[2]);
}

// Two sliders that move the points the same way: each alone is unseen (the other reproduces it), their sum is well
// seen. The prior holds their difference at rest and leaves the sum exact; the same strength slider by slider (the
// diagonal) would shrink the sum. A high threshold, so that the shrinkage shows.
TEST(Observability, TwoSlidersDoingTheSameThingKeepTheirSumExact) {
  testing_rigs::FlatRig flat = testing_rigs::make_rig(20, 4, 3);
  const size_t stride = 3 * static_cast<size_t>(flat.k);
  const size_t on0 = static_cast<size_t>(flat.offsets[0]) + 1, on2 = static_cast<size_t>(flat.offsets[2]) + 1;
  std::copy(flat.positions.begin() + on0 * stride, flat.positions.begin() + (on0 + 1) * stride,
            flat.positions.begin() + on2 * stride);
  RigSpace space;
  ASSERT_TRUE(testing_rigs::build(flat, &space).ok());
  const Zones zones = single_zone(flat.k);
  Observability o;
  slider_observability(space, zones, 0.05, &o);
  // Neither alone is seen (the other reproduces it), yet neither is held: each moves, the prior only splits the sum.
  EXPECT_LT(std::max(o.visibility[0], o.visibility[2]), 0.05);
  EXPECT_TRUE(o.unseen.empty());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(flat.n), difference = sum;
  sum[0] = sum[2] = 1.0;
  difference[0] = 1.0;
  difference[2] = -1.0;
  EXPECT_LT((o.prior * sum).norm(), 1e-9 * o.prior.norm());
  EXPECT_GT(difference.dot(o.prior * difference), 0.0);

  Eigen::VectorXd truth = space.rest_values;
  truth[0] = 0.8;
  truth[1] = 0.3;
  Eigen::VectorXd target(3 * flat.k);
  evaluate_rig(space, truth.data(), target.data());
  const std::vector<unsigned char> valid(flat.k, 1);
  auto solve = [&](const auto& prior) {
    FastSolver solver;
    solver.set_slider_prior(prior);
    FastSolverOptions options;
    options.realign_every = 0;
    solver.precompute(space, zones, options);
    Eigen::VectorXd s = space.rest_values;
    solver.solve_frame(target.data(), valid.data(), nullptr, s.data());
    return s;
  };
  const Eigen::VectorXd s = solve(o.prior);
  EXPECT_NEAR(s[0] + s[2], 0.8, 1e-6);
  EXPECT_NEAR(s[0], s[2], 1e-6);
  EXPECT_NEAR(s[1], 0.3, 1e-6);
  const Eigen::VectorXd per_slider = solve(Eigen::VectorXd(o.prior.diagonal()));
  std::printf("same-motion pair: sum %.6f with the prior on combinations, %.6f slider by slider (truth 0.8)\n",
              s[0] + s[2], per_slider[0] + per_slider[2]);
  EXPECT_LT(per_slider[0] + per_slider[2], 0.8 - 1e-3);
}

// What the model misses of an actor (here a field no slider makes, left in with the identity estimate off) raises
// the threshold to the mismatch; a clean take keeps the default threshold. The raised threshold holds only what the
// points cannot tell apart (observability.h kAmbiguousShare): a weak slider that nothing else mimics stays free.
TEST(Identity, WhatTheModelMissesOfTheActorRaisesTheVisibilityThreshold) {
  auto take_with = [](double identity_free, ActorTake* take) {
    // Slider 2 moves the points 50 times less than the others: seen (about 0.5% of the face), but weakly.
    const size_t stride = 3 * static_cast<size_t>(take->flat.k), on2 = static_cast<size_t>(take->flat.offsets[2]) + 1;
    for (size_t i = 0; i < stride; ++i) {
      double& v = take->flat.positions[on2 * stride + i];
      v = take->flat.neutral[i] + 0.02 * (v - take->flat.neutral[i]);
    }
    take->make(80, 0.0, identity_free);
    ASSERT_TRUE(take->session.set_solve_options(SolveOptions()).ok());  // the default threshold
    IdentityOptions io;
    io.mode = IdentityMode::kNone;
    ASSERT_TRUE(take->session.estimate_identity(io, nullptr).ok());
  };
  ActorTake clean, other;
  take_with(0.0, &clean);
  take_with(0.05, &other);
  const IdentityReport& a = clean.session.identity_report();
  const IdentityReport& b = other.session.identity_report();
  const double weak = clean.session.observability().visibility[2];
  std::printf("weak slider visibility %.4f; threshold: clean take %.4f (mismatch %.2e), another actor %.4f (mismatch %.2e)\n",
              weak, a.min_visibility, a.mismatch, b.min_visibility, b.mismatch);
  EXPECT_GT(weak, kDefaultMinVisibility);
  EXPECT_EQ(a.min_visibility, kDefaultMinVisibility);
  const std::vector<int>& seen_clean = clean.session.observability().unseen;
  EXPECT_EQ(std::count(seen_clean.begin(), seen_clean.end(), 2), 0);
  EXPECT_GT(b.min_visibility, weak);
  const std::vector<int>& seen_other = other.session.observability().unseen;
  EXPECT_EQ(std::count(seen_other.begin(), seen_other.end(), 2), 0);
}

// The mismatch threshold holds a combination the points cannot tell from another — two sliders that almost do the
// same thing, whose difference moves the points little — and never a slider as weak that nothing else mimics.
TEST(Observability, TheMismatchHoldsWhatThePointsCannotTellApartNotWhatIsWeak) {
  testing_rigs::FlatRig flat = testing_rigs::make_rig(30, 6, 5);
  const size_t stride = 3 * static_cast<size_t>(flat.k);
  const size_t on0 = static_cast<size_t>(flat.offsets[0]) + 1, on2 = static_cast<size_t>(flat.offsets[2]) + 1,
               on4 = static_cast<size_t>(flat.offsets[4]) + 1;
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  for (size_t i = 0; i < stride; ++i) {
    // Slider 2 is slider 0 plus a little of its own; slider 4 moves a little more, its own way (the pair's
    // difference and the weak slider are eigen-directions apart: far apart in size, they do not mix).
    flat.positions[on2 * stride + i] = flat.positions[on0 * stride + i] + 0.002 * g(rng);
    flat.positions[on4 * stride + i] = flat.neutral[i] + 0.01 * g(rng);
  }
  RigSpace space;
  ASSERT_TRUE(testing_rigs::build(flat, &space).ok());
  const Zones zones = single_zone(flat.k);
  Observability base, raised;
  slider_observability(space, zones, kDefaultMinVisibility, &base);
  slider_observability(space, zones, kDefaultMinVisibility, &raised, 10.0 * base.visibility[4]);
  std::printf("weak slider visibility %.4f, the pair's %.4f / %.4f; held at the default threshold: %zu, raised: %zu\n",
              base.visibility[4], base.visibility[0], base.visibility[2], base.unseen.size(), raised.unseen.size());
  EXPECT_TRUE(base.unseen.empty());
  Eigen::VectorXd difference = Eigen::VectorXd::Zero(flat.n);
  difference[0] = 1.0;
  difference[2] = -1.0;
  // The raised threshold lifts the pair's difference and leaves the weak slider's own axis as the points see it.
  EXPECT_GT(difference.dot(raised.prior * difference), 100.0 * std::abs(raised.prior(4, 4)) + 1e-300);
  EXPECT_EQ(std::count(raised.unseen.begin(), raised.unseen.end(), 4), 0);
}


// SolveOptions::warm_resolve: a sweep re-solves each frame from its own pose and the robust weights of its own
// residual, instead of the frame before's pose and weights 1 (the path before). A noisy take with glitches (a point
// thrown 30x the noise off for a frame), the defaults' solve (identity auto, automatic smoothing, the directional
// model, its smoother, then 4 sweeps over-relaxed but the last): the same solve to the IRLS tolerance in fewer
// Gauss-Newton iterations.
TEST(Identity, ASweepResolvedFromItsOwnPoseAndWeightsIsTheSameSolveInFewerIterations) {
  struct Run {
    Eigen::MatrixXd curves;
    double energy = 0.0;
    long long iterations = 0, rejected = 0;
  };
  const auto solve = [](bool warm) {
    ActorTake take;
    take.make(120, 0.0, 0.0, false, 0.01, true);
    std::mt19937 rng(3);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (int t = 5; t < 120; t += 7) {
      const int i = (3 * t) % take.flat.k;
      for (int a = 0; a < 3; ++a) take.positions[(static_cast<size_t>(t) * take.flat.k + i) * 3 + a] += static_cast<float>(0.3 * gauss(rng));
    }
    EXPECT_TRUE(take.session.set_performance(take.flat.k, 120, take.positions.data()).ok());
    EXPECT_TRUE(take.session.estimate_neutral(NeutralMethod::kActor).ok());
    SolveOptions o;
    o.min_visibility = 0.0;
    o.smoothness = -1.0;
    o.temporal = TemporalModel::kDirectional;
    o.warm_resolve = warm;
    EXPECT_TRUE(take.session.set_solve_options(o).ok());
    IdentityOptions io;
    io.mode = IdentityMode::kAuto;
    IdentityReport rep;
    EXPECT_TRUE(take.session.estimate_identity(io, &rep).ok());
    EXPECT_GT(take.session.robust_scale(), 0.0);
    EXPECT_TRUE(take.session.directional_active());
    EXPECT_TRUE(take.session.solve_range(0, 120).ok());
    EXPECT_TRUE(take.session.smooth_take().ok());
    const long long before_sweeps = take.session.summary().iterations;
    for (int sweep = 0; sweep < 4; ++sweep)
      EXPECT_TRUE(take.session.smooth_sweep(0, 120, sweep % 2 == 0, sweep < 3 ? 1.8 : 1.0).ok());
    const SolveSummary sum = take.session.summary();
    return Run{take.session.automatic_curves(), sum.energy_realigned, sum.iterations - before_sweeps, sum.rejected_points};
  };
  const Run cold = solve(false), warm = solve(true);
  const double curve_change = (warm.curves - cold.curves).cwiseAbs().maxCoeff();
  std::printf("sweeps re-solved warm: %lld Gauss-Newton iterations against %lld from the frame before's pose and "
              "weights 1; energy %.9g against %.9g; rejected %lld against %lld; curves within %.2e\n",
              warm.iterations, cold.iterations, warm.energy, cold.energy, warm.rejected, cold.rejected, curve_change);
  EXPECT_GT(cold.rejected, 0);  // the glitches are rejected: the robust rounds run
  EXPECT_EQ(warm.rejected, cold.rejected);
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.energy, cold.energy, 1e-3 * cold.energy);
  EXPECT_LT(curve_change, 1e-2);
}

}  // namespace
}  // namespace glissoir
