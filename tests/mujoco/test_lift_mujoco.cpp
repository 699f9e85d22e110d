// Contact loss on the full robot (issue 14, docs/stabilizer.md "Contact loss"):
// scenarios/lift.yaml lifts the robot stepping in place 5 cm by the pelvis for 2 s and puts it
// down. Both soles off the ground: no new step and no swing (the soles stay level, fixed under
// the pelvis), no fall; put down: stepping again within 2 s. With the default settings and with
// the stabilizer on (stabilizer_walk.yaml's settings, standing still). The lift's harness raises
// the pelvis by its height. And stepping in place for 60 s with the default settings, the true
// pelvis drifts at most 2 cm (issue 14). The same lift with the candidate's settings, and a flight
// phase between quick steps that must not be taken for a lift (contact_hold.carried_acceleration).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "../scenario/run_checks.hpp"
#include "candidate_settings.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_plant.hpp"
#include "cpwalk/sim/closed_loop.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

Scenario load(const std::string& name) {
  return load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// Per cycle, what the test reads of the simulation itself (the soles relative to the pelvis).
struct Soles {
  Vec3 left_rel, right_rel;  // sole sites minus the pelvis, world frame
};

struct LiftRun {
  RunLog log;
  std::vector<Soles> soles;
};

LiftRun run(const Scenario& sc) {
  auto plant = mujoco::make_mujoco_plant(sc);
  const auto* mp = static_cast<const mujoco::MujocoPlant*>(plant.get());
  const mjModel* m = mp->model();
  const int ls = mj_name2id(m, mjOBJ_SITE, "l_sole"), rs = mj_name2id(m, mjOBJ_SITE, "r_sole");
  const int pelvis = mj_name2id(m, mjOBJ_BODY, "pelvis");
  ClosedLoop loop(sc, std::move(plant));
  LiftRun r;
  while (loop.step()) {
    const mjData* d = mp->data();
    const Vec3 p(d->xpos[3 * pelvis], d->xpos[3 * pelvis + 1], d->xpos[3 * pelvis + 2]);
    r.soles.push_back({Vec3(d->site_xpos + 3 * ls) - p, Vec3(d->site_xpos + 3 * rs) - p});
  }
  r.log = loop.finish();
  return r;
}

// The cycles with both soles off the ground (true contact forces below 1 N), first and last.
std::pair<std::size_t, std::size_t> airborne(const RunLog& log) {
  std::size_t a = log.rows(), b = 0;
  for (std::size_t k = 0; k < log.rows(); ++k)
    if (value(log, k, "lfoot_fz") + value(log, k, "rfoot_fz") < 1.0) {
      a = std::min(a, k);
      b = k;
    }
  return {a, b};
}

void expect_holds_and_resumes(const Scenario& sc) {
  const LiftRun r = run(sc);
  const RunLog& log = r.log;
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  const auto [a, b] = airborne(log);
  ASSERT_LT(a, b) << "the robot never left the ground";
  const double T = sc.controller.sampling_time;
  EXPECT_GT((b - a) * T, 1.5) << "in the air from " << a * T << " to " << b * T << " s";
  // The harness raised the pelvis by the lift's height.
  double top = 0.0;
  for (std::size_t k = a; k <= b; ++k) top = std::max(top, value(log, k, "pelvis_z"));
  EXPECT_NEAR(top - value(log, a - 5, "pelvis_z"), sc.lifts[0].height, 0.01);
  // Detected within loss_time and two cycles; from then on no new footstep until put down.
  const std::size_t held =
      a + static_cast<std::size_t>(std::ceil(sc.stabilizer.contact.loss_time / T) + 2);
  EXPECT_EQ(value(log, held, "contact_hold"), 1.0);
  for (std::size_t k = held; k <= b; ++k) {
    EXPECT_EQ(value(log, k, "step"), value(log, held, "step")) << "a step in the air at " << k * T;
    EXPECT_EQ(value(log, k, "mode"), 0.0) << "stepping in the air at " << k * T;
    EXPECT_NE(value(log, k, "contact_hold"), 0.0) << k * T;
  }
  // No swing: the soles under the pelvis do not rise, and move little, while held (one cycle
  // later: the held posture starts at a cycle's start).
  const Soles s0 = r.soles[held];
  const double level0 = std::abs(s0.left_rel.z() - s0.right_rel.z());
  for (std::size_t k = held; k <= b; ++k) {
    const Soles& s = r.soles[k];
    EXPECT_LE(std::abs(s.left_rel.z() - s.right_rel.z()), level0 + 0.003) << k * T;
    EXPECT_LT((s.left_rel - s0.left_rel).head<2>().norm(), 0.03) << k * T;
    EXPECT_LT((s.right_rel - s0.right_rel).head<2>().norm(), 0.03) << k * T;
  }
  EXPECT_LT(std::abs(r.soles[b].left_rel.z() - r.soles[b].right_rel.z()), 0.005)
      << "the soles are level when put down";
  // Put down (b + 1: a sole carries load again): single support again within 2 s.
  std::size_t again = log.rows();
  for (std::size_t k = b + 1; k < log.rows() && again == log.rows(); ++k)
    if (value(log, k, "mode") == 1.0 && value(log, k, "planned_support") != 2.0) again = k;
  ASSERT_LT(again, log.rows()) << "never stepped again";
  EXPECT_LT((again - (b + 1)) * T, 2.0) << "stepped again at " << again * T << " s";
  EXPECT_EQ(value(log, log.rows() - 1, "contact_hold"), 0.0);
  EXPECT_GE(value(log, log.rows() - 1, "step") - value(log, again, "step"), 2.0)
      << "steps on after the first one";
  const auto losses = std::find_if(log.extra.begin(), log.extra.end(),
                                   [](const auto& e) { return e.first == "contact_losses"; });
  ASSERT_NE(losses, log.extra.end());
  EXPECT_EQ(losses->second, 1.0);
}

TEST(MujocoLift, HeightProfileIsContinuousWithItsRate) {
  const Lift l{1.0, 0.05, 2.0, 0.5};
  EXPECT_EQ(mujoco::PelvisLift::profile(l, 0.999), Vec2::Zero());
  EXPECT_EQ(mujoco::PelvisLift::profile(l, l.end()), Vec2::Zero());
  EXPECT_NEAR(mujoco::PelvisLift::profile(l, 2.0)(0), l.height, 1e-15);
  const double h = 1e-6;
  for (double t = l.t + 1e-3; t < l.end() - 1e-3; t += 0.01) {
    const Vec2 p = mujoco::PelvisLift::profile(l, t);
    EXPECT_GE(p(0), 0.0);
    EXPECT_LE(p(0), l.height + 1e-15);
    const double rate =
        (mujoco::PelvisLift::profile(l, t + h)(0) - mujoco::PelvisLift::profile(l, t - h)(0)) /
        (2 * h);
    EXPECT_NEAR(p(1), rate, 1e-6) << t;
  }
}

TEST(MujocoLift, LiftedRobotStopsSteppingAndStepsAgainOncePutDown) {
  const Scenario sc = load("lift");
  ASSERT_EQ(sc.lifts.size(), 1u);
  ASSERT_FALSE(sc.stabilizer.enabled);
  expect_holds_and_resumes(sc);
}

TEST(MujocoLift, TheSameWithTheStabilizerAndTheFusedEstimate) {
  Scenario sc = load("stabilizer_walk");
  ASSERT_TRUE(sc.stabilizer.enabled);
  const Scenario lift = load("lift");
  sc.commands = lift.commands;
  sc.lifts = lift.lifts;
  sc.duration = lift.duration;
  expect_holds_and_resumes(sc);
}

// The candidate of issue 14 as /work/candidate14.yaml has it (the sweep's file,
// scenarios/sweep/mujoco_candidate.yaml, without `tilt`): apply_candidate with the trusted
// anchors, the timing search after active constraints, the period-mean foot wrenches and the
// push trigger's initial deviation; `tilt`: the soles' tilt and the velocity integral beyond the
// limits too.
Scenario candidate(Scenario sc, bool tilt) {
  apply_candidate(sc);
  apply_trusted_anchors(sc);
  sc.controller.timing_search_active_constraints = 5;
  sc.mujoco.foot_wrench_period_mean = true;
  sc.mujoco.push_trigger.initial_deviation = 0.01;
  sc.mujoco.estimation.tilt_from_soles = tilt;
  sc.mujoco.velocity_integral.beyond_limits = tilt;
  return sc;
}

TEST(MujocoLift, TheSameWithTheCandidate) {
  Scenario sc = candidate(load("lift"), true);
  sc.mujoco.contact_hold.carried_acceleration = 4.9;  // the carried test on: a lift is still held
  expect_holds_and_resumes(sc);
}

double extra(const RunLog& log, const std::string& key) {
  for (const auto& [k, v] : log.extra)
    if (k == key) return v;
  return kNaN;
}

// The misfire of docs/sweep.md ("Which cells are worst, and why"): stepping in place with the
// sweep's candidate settings, pushed forward 9.25 N·s late in a step (0° at phase 0.917, its
// fell impulse), the robot steps fast and at 5.40 s hops off its stance sole while the swing
// sole is still up: both soles below off_force for 0.06 s. Force-only (carried_acceleration 0)
// that is a lift: the hold stops stepping at 5.48 s and the robot falls over its held feet
// (6.56 s). The IMU reads the flight as ballistic (its upward specific force −4.0 to +2.5 m/s²
// against ≈ g carried): with the carried test the robot steps on. Run to 5.6 s.
Scenario flight_between_steps(double carried) {
  Scenario sc;
  sc.name = "flight_between_steps";
  sc.duration = 5.6;
  sc.commands = {CommandSegment{0.0, 0.0, 0.0, 0.0}};
  sc.pushes = {Push{4.427, {9.25, 0.0, 0.0}, 0.05}};
  sc = candidate(sc, false);
  sc.mujoco.contact_hold.carried_acceleration = carried;
  return sc;
}

TEST(MujocoLift, AFlightBetweenQuickStepsIsNoLift) {
  const RunLog off = mujoco::run_scenario_mujoco(flight_between_steps(0.0));
  EXPECT_GE(extra(off, "contact_losses"), 1.0)
      << "force-only, the flight is taken for a lift (if not, the cell no longer has its flight: "
         "choose another)";
  const RunLog on = mujoco::run_scenario_mujoco(flight_between_steps(4.9));
  ASSERT_FALSE(on.fallen) << "fell at " << on.fall_time;
  EXPECT_EQ(extra(on, "contact_losses"), 0.0);
  EXPECT_GE(extra(on, "contact_flights"), 1.0) << "the flight, unloaded for loss_time";
  for (std::size_t k = 0; k < on.rows(); ++k)
    ASSERT_EQ(value(on, k, "contact_hold"), 0.0) << "held at " << value(on, k, "t");
  EXPECT_EQ(value(on, on.rows() - 1, "mode"), 1.0) << "still stepping";
  EXPECT_GT(value(on, on.rows() - 1, "step"), value(off, off.rows() - 1, "step"))
      << "it stepped on";
}

// The mean of the true pelvis position over one stride (2 T_sp) from row k.
Vec2 stride_mean_pelvis(const RunLog& log, std::size_t k, std::size_t n) {
  Vec2 m = Vec2::Zero();
  for (std::size_t i = k; i < k + n; ++i)
    m += Vec2(value(log, i, "pelvis_x"), value(log, i, "pelvis_y"));
  return m / static_cast<double>(n);
}

// The largest drift (m) of the true pelvis's stride mean from the first whole stride of
// single-support steps (after the double-support start step), every half stride.
double largest_drift(const Scenario& sc, const RunLog& log) {
  const std::size_t n = static_cast<std::size_t>(
      std::lround(2.0 * sc.controller.step_duration / sc.controller.sampling_time));
  const Vec2 start = stride_mean_pelvis(log, n, n);
  double worst = 0.0;
  for (std::size_t k = n; k + n <= log.rows(); k += n / 2)
    worst = std::max(worst, (stride_mean_pelvis(log, k, n) - start).norm());
  return worst;
}

Scenario stepping_60s() {
  Scenario sc;
  sc.name = "stepping_60s";
  sc.duration = 60.0;
  sc.commands = {CommandSegment{0.0, 0.0, 0.0, 0.0}};
  return sc;
}

TEST(MujocoDrift, SteppingInPlaceSixtySecondsThePelvisDriftsAtMostTwoCentimetres) {
  const Scenario sc = stepping_60s();
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_LE(largest_drift(sc, log), 0.02) << "the pelvis's stride mean drifted (m)";
  EXPECT_GE(log.steps, 80);
}

// The measured state fed back with the stabilizer, S6, the velocity integral (acting from the
// second stride: its reference is then a stride of stepping), settling anchors and the relative
// push trigger with its dead zone (docs/stabilizer.md, "The stance sole's motion under its
// anchor"); `fixed`: with the trusted anchors and the accelerometer read over each step.
Scenario candidate_stepping(bool fixed) {
  Scenario sc = stepping_60s();
  apply_candidate(sc);
  if (fixed) apply_trusted_anchors(sc);
  return sc;
}

// The estimated minus the true CoM over the last stride, against the first stride (m).
double estimate_loss(const Scenario& sc, const RunLog& log) {
  const std::size_t n = static_cast<std::size_t>(
      std::lround(2.0 * sc.controller.step_duration / sc.controller.sampling_time));
  auto mean = [&](std::size_t k0) {
    Vec2 e = Vec2::Zero();
    for (std::size_t k = k0; k < k0 + n; ++k)
      e += Vec2(value(log, k, "com_est_x") - value(log, k, "com_x"),
                value(log, k, "com_est_y") - value(log, k, "com_y"));
    return Vec2(e / static_cast<double>(n));
  };
  return (mean(log.rows() - n) - mean(n)).norm();
}

// A landing sole bounces and slides back under its first load; anchored at once it carries the
// odometry back with it (the estimate loses ~0.45 mm a step and the robot walks back 4 cm in
// 60 s); trusted only after 0.04 s of unbroken load, dead-reckoned meanwhile on an accelerometer
// that integrates to the simulated velocity, the estimate keeps up and the pelvis stays within
// the 2 cm.
TEST(MujocoDrift, TheCandidateStaysWithinTwoCentimetresWithTrustedAnchors) {
  const Scenario off = candidate_stepping(false), on = candidate_stepping(true);
  const RunLog before = mujoco::run_scenario_mujoco(off), after = mujoco::run_scenario_mujoco(on);
  ASSERT_FALSE(before.fallen) << "fell at " << before.fall_time;
  ASSERT_FALSE(after.fallen) << "fell at " << after.fall_time;
  EXPECT_GT(largest_drift(off, before), 0.03) << "without: the odometry's loss";
  EXPECT_GT(estimate_loss(off, before), 0.02) << "without";
  EXPECT_LE(largest_drift(on, after), 0.02) << "the pelvis's stride mean drifted (m)";
  EXPECT_LT(estimate_loss(on, after), 0.01) << "the estimate's loss against the true CoM (m)";
  EXPECT_GE(after.steps, 80);
}

// The candidate with the pelvis's tilt from the soles (candidate14, /work's file: `candidate(…,
// true)`) steps in place 60 s within the 2 cm too. The tilt is levelled on trusted soles only
// (loaded for trust_time, not settling): on every loaded sole, a landing sole that still rocks
// tilted the estimate and the pelvis drifted 39 mm (measured 2026-12-22, docs/stabilizer.md
// "The switch tried again").
TEST(MujocoDrift, TheCandidateWithTheTiltFromTheSolesStaysWithinTwoCentimetres) {
  const Scenario sc = candidate(stepping_60s(), true);
  ASSERT_TRUE(sc.mujoco.estimation.tilt_from_soles);
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_LE(largest_drift(sc, log), 0.02) << "the pelvis's stride mean drifted (m)";
  EXPECT_GE(log.steps, 80);
}

}  // namespace
