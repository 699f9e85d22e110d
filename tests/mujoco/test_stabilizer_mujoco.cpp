// The stabilizer wired into the full robot (issue 14, docs/stabilizer.md "Wired into the full
// robot"): scenarios/stabilizer_walk.yaml (fused estimate, half the measured state fed back,
// gains S2) walks without falling, with the measured ZMP in the support polygon and the
// commanded stride velocity; the same run without the stabilizer falls; off, its columns are 0.
// scenarios/measured_walk.yaml (the whole measured state fed back, L = 1) walks with touch-down
// from measured contact and falls without it. push_forward at those settings survives with the
// swing clearance and falls without it. Stepping in place at L = 1 the swing landing speed
// lands every step on time (no early contact switch, the capture point over the new stance
// sole at the switch) and survives a sideways push that falls without it; with it, the shipped
// push to the stance side falls unless the step timing adaptation lets the pushed step end later.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "../scenario/run_checks.hpp"
#include "candidate_settings.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"
#include "cpwalk/sim/log_columns.hpp"
#include "cpwalk/stabilizer/stabilizer.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

Scenario shipped(const char* name, double duration) {
  Scenario sc = load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  sc.duration = duration;
  return sc;
}

Scenario stabilizer_walk(double duration) { return shipped("stabilizer_walk", duration); }

// Worst distance (m) of the measured ZMP outside the support polygon over the cycles where it is
// valid (the soles carry load, > 1 N: the plant's bound for the row's ZMP).
double worst_zmp_outside(const RunLog& log, int* valid) {
  double worst = 0.0;
  *valid = 0;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    if (value(log, k, "lfoot_fz") + value(log, k, "rfoot_fz") <= 1.0) continue;
    ++*valid;
    const Polygon2 lp = place_polygon(log.sole_polygon, foot(log, k, true));
    const Polygon2 rp = place_polygon(log.sole_polygon, foot(log, k, false));
    const int sup = static_cast<int>(value(log, k, "support"));
    const Polygon2 poly = sup == 0 ? lp : sup == 1 ? rp : hull_of(lp, rp);
    worst =
        std::max(worst, distance_to(poly, Vec2(value(log, k, "zmp_x"), value(log, k, "zmp_y"))));
  }
  return worst;
}

std::vector<std::string> stabilizer_columns() {
  std::vector<std::string> names;
  auto add = [&](const char* name, double) { names.emplace_back(name); };
  visit_log_values(add, StabilizerResult{});
  return names;
}

TEST(MujocoStabilizer, EveryStabilizerValueHasAFullRobotLogColumn) {
  for (const std::string& n : stabilizer_columns()) {
    bool found = false;
    for (const LogColumn& c : kLogColumns)
      if (n == c.name) found = c.plants == ColumnPlants::kMujoco;
    EXPECT_TRUE(found) << n << " is not a kMujoco column of include/cpwalk/sim/log_columns.hpp";
  }
}

TEST(MujocoStabilizer, ShippedScenarioWalksWithTheStabilizer) {
  const Scenario sc = stabilizer_walk(8.0);
  ASSERT_TRUE(sc.stabilizer.enabled);
  ASSERT_TRUE(sc.mujoco.estimation.fused);
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  int valid = 0;
  const double outside = worst_zmp_outside(log, &valid);
  EXPECT_GE(valid, static_cast<int>(0.95 * log.rows()));
  EXPECT_LT(outside, 0.005) << "measured ZMP outside the support polygon (m)";
  const SegmentError e = tracking_error(log, 0.0, sc.duration, sc.commands[0].vx, 0, 0);
  EXPECT_GT(e.samples, 0);
  EXPECT_LT(std::abs(e.vx), 0.03) << "stride-averaged vx error (m/s)";
  EXPECT_LT(std::abs(e.vy), 0.03);
  // The stabilizer ran (status 0 ok) and its outputs are logged.
  int ok = 0;
  double ankle = 0.0;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    ok += value(log, k, "stab_status") == 0.0;
    ankle = std::max(ankle, std::abs(value(log, k, "stab_l_pitch")));
  }
  EXPECT_GE(ok, static_cast<int>(0.95 * log.rows()));
  EXPECT_GT(ankle, 0.0) << "the ankle admittance acted";
}

TEST(MujocoStabilizer, WithoutItTheSameRunFalls) {
  // The shipped 20 s: since the fused estimate anchors a landing sole from the base of the same
  // instant (docs/stabilizer.md, "The velocity integral") the run without the stabilizer falls
  // at 8.5 s (2.7 s before); on the Euler integrator at 17.7 s (docs/mujoco.md, "The physics
  // decision").
  Scenario sc = stabilizer_walk(20.0);
  sc.stabilizer.enabled = false;
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  EXPECT_TRUE(log.fallen) << "state_feedback_gain 0.5 with the fused estimate, no stabilizer";
  for (const std::string& n : stabilizer_columns())
    for (std::size_t k = 0; k < log.rows(); ++k) ASSERT_EQ(value(log, k, n), 0.0) << n;
}

TEST(MujocoStabilizer, TheMeasuredStateWalksWithTouchdownFromContact) {
  const Scenario sc = shipped("measured_walk", 8.0);
  ASSERT_EQ(sc.mujoco.state_feedback_gain, 1.0) << "no blend with the plan";
  ASSERT_GT(sc.controller.contact_switch_window, 0.0);
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  int valid = 0;
  EXPECT_LT(worst_zmp_outside(log, &valid), 0.005) << "measured ZMP outside the polygon (m)";
  EXPECT_GE(valid, static_cast<int>(0.95 * log.rows()));
  EXPECT_EQ(overlapping_cycles(log), 0);
  const SegmentError e = tracking_error(log, 0.0, sc.duration, sc.commands[0].vx, 0, 0);
  EXPECT_LT(std::abs(e.vx), 0.02) << "stride-averaged vx error (m/s)";
  EXPECT_LT(std::abs(e.vy), 0.02);
  // The support followed measured touch-downs: each one a step start, before the planned end.
  int switches = 0;
  for (std::size_t k = 1; k < log.rows(); ++k) {
    if (value(log, k, "contact_switch") == 0.0) continue;
    ++switches;
    EXPECT_EQ(value(log, k, "step"), value(log, k - 1, "step") + 1) << k;
    // The new step starts whole, or as short as the step timing adaptation may make it (it
    // shortened some on the Euler integrator: docs/mujoco.md, "The physics decision").
    const double shortest = 1.0 - sc.controller.step_time_min / sc.controller.step_duration;
    EXPECT_LE(value(log, k, "phase"), shortest + 1e-9) << k;
    const double ns = sc.controller.samples_per_step();
    EXPECT_LT(value(log, k - 1, "phase"), (ns - 1.0) / ns - 1e-9) << "before the planned end";
  }
  EXPECT_GE(switches, 3);
}

TEST(MujocoStabilizer, TheMeasuredStateFallsWithTimeDrivenTouchdown) {
  Scenario sc = shipped("measured_walk", 8.0);
  sc.controller.contact_switch_window = 0.0;
  // At fixed timing, on purpose: the fall this documents (with the step timing adaptation, the
  // default, the robot walks on; measured 21 December 2026).
  sc.controller.step_timing_adaptation = false;
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  EXPECT_TRUE(log.fallen) << "L = 1, stabilizer S3, the support switching on time";
  for (std::size_t k = 0; k < log.rows(); ++k) ASSERT_EQ(value(log, k, "contact_switch"), 0.0);
}

// A shipped scenario with measured_walk.yaml's settings (L = 1, the fused estimate, gains S3,
// touch-down from measured contact).
Scenario measured(const char* name, double duration) {
  Scenario sc = shipped(name, duration);
  const Scenario m = shipped("measured_walk", duration);
  sc.controller.contact_switch_window = m.controller.contact_switch_window;
  sc.mujoco.state_feedback_gain = m.mujoco.state_feedback_gain;
  sc.mujoco.estimation = m.mujoco.estimation;
  sc.stabilizer = m.stabilizer;
  return sc;
}

// How far (m) the first foot to land after `t_push` landed from the landing the controller
// planned in the cycle before (the soles' true poses at the next cycle); NaN if none.
double landing_shortfall(const RunLog& log, double t_push) {
  for (std::size_t k = 1; k + 1 < log.rows(); ++k) {
    if (value(log, k, "t") <= t_push || value(log, k, "step") == value(log, k - 1, "step"))
      continue;
    const bool left = value(log, k - 1, "planned_support") == 1.0;  // right stance: left swung
    const Pose2 f = foot(log, k + 1, left);
    return std::hypot(f.x - value(log, k - 1, "next_x"), f.y - value(log, k - 1, "next_y"));
  }
  return kNaN;
}

// mujoco.swing_clearance_slope (docs/stabilizer.md, "Early landings after a push"): pushed
// forward at L = 1, the swing foot whose landing is re-planned late keeps its height until it
// is near the new landing; without it the foot comes down short and the robot falls.
TEST(MujocoStabilizer, SwingClearanceLandsThePushedStepWhereItWasPlanned) {
  Scenario sc = measured("push_forward", 6.0);
  ASSERT_EQ(sc.mujoco.swing_clearance_slope, 0.0) << "off by default";
  // At fixed timing, on purpose: the fall without the clearance is the reference (with the step
  // timing adaptation, the default, that run survives too; measured 21 December 2026).
  sc.controller.step_timing_adaptation = false;
  const double t_push = sc.pushes.at(0).t;
  const RunLog without = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.swing_clearance_slope = 0.3;
  const RunLog with = mujoco::run_scenario_mujoco(sc);
  EXPECT_TRUE(without.fallen) << "L = 1, S3, no swing clearance";
  ASSERT_FALSE(with.fallen) << "fell at " << with.fall_time;
  const double short_without = landing_shortfall(without, t_push);
  const double short_with = landing_shortfall(with, t_push);
  EXPECT_GT(short_without, 0.05) << "the foot lands short of the re-planned landing (m)";
  EXPECT_LT(short_with, 0.05) << "m";
  int valid = 0;
  EXPECT_LT(worst_zmp_outside(with, &valid), 0.005) << "measured ZMP outside the polygon (m)";
  EXPECT_EQ(overlapping_cycles(with), 0);
}

// Over the steps that start before `t_end`, after the first (whose capture point offset is the
// start from standing: it lands on time with and without the landing speed, 1.7 cm from the sole
// on the implicit integrator, 2.1 cm on Euler): the number switched at a measured contact (early)
// and the largest lateral distance (m) of the true capture point from the new stance sole's centre
// in the first cycle of a single-support step.
struct StepStarts {
  int contact_switches = 0;
  double worst_cp_offset = 0.0;
};

StepStarts step_starts(const RunLog& log, double t_end) {
  StepStarts s;
  bool first = true;
  for (std::size_t k = 1; k < log.rows() && value(log, k, "t") < t_end; ++k) {
    if (value(log, k, "step") == value(log, k - 1, "step")) continue;
    if (std::exchange(first, false)) continue;  // the start-up's, the same with and without
    if (value(log, k, "contact_switch") == 1.0) ++s.contact_switches;
    const double sup = value(log, k, "planned_support");
    if (sup == 2.0) continue;
    const Pose2 f = foot(log, k, sup == 0.0);
    s.worst_cp_offset = std::max(s.worst_cp_offset, std::abs(value(log, k, "cp_y") - f.y));
  }
  return s;
}

// mujoco.swing_landing_speed (docs/stabilizer.md, "Sideways pushes at L = 1"): stepping in place
// at L = 1 (S4), the swing sole skims the floor for the last tenth of its profile and lands early;
// the support then switches at the contact with the capture point short of the new stance sole,
// and a 3.5 N·s push to the swing side falls. With the landing speed each step lasts its planned
// duration, the capture point is over the new stance sole at the switch, and the push is survived.
TEST(MujocoStabilizer, SwingLandingSpeedLandsEachStepOnTime) {
  Scenario sc = measured("push_left", 8.0);
  ASSERT_EQ(sc.mujoco.swing_landing_speed, 0.0) << "off by default";
  // At fixed timing, on purpose: the fall without the landing speed is the reference (with the
  // step timing adaptation, the default, that run survives too; measured 21 December 2026).
  sc.controller.step_timing_adaptation = false;
  sc.mujoco.swing_clearance_slope = 0.32;  // S4
  sc.pushes.at(0).t = 4.0;
  sc.pushes.at(0).impulse = {0.0, 3.5, 0.0};
  const RunLog without = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.swing_landing_speed = 0.1;
  const RunLog with = mujoco::run_scenario_mujoco(sc);
  const StepStarts s_without = step_starts(without, 3.9), s_with = step_starts(with, 3.9);
  EXPECT_GT(s_without.contact_switches, 0) << "early landings before the push";
  EXPECT_GT(s_without.worst_cp_offset, 0.025) << "m, the CP short of the new stance sole";
  EXPECT_EQ(s_with.contact_switches, 0) << "every step lasts its planned duration";
  EXPECT_LT(s_with.worst_cp_offset, 0.02) << "m";
  EXPECT_TRUE(without.fallen) << "the 3.5 N·s push to the swing side, without";
  ASSERT_FALSE(with.fallen) << "fell at " << with.fall_time;
  int valid = 0;
  EXPECT_LT(worst_zmp_outside(with, &valid), 0.005) << "measured ZMP outside the polygon (m)";
  EXPECT_EQ(overlapping_cycles(with), 0);
}

}  // namespace

namespace {

// The longest step (s) that starts after `t_from`: from one step start to the next.
double longest_step_after(const RunLog& log, double t_from) {
  double last = kNaN, longest = 0.0;
  for (std::size_t k = 1; k < log.rows(); ++k) {
    if (value(log, k, "step") == value(log, k - 1, "step")) continue;
    const double t = value(log, k, "t");
    if (!std::isnan(last) && last > t_from) longest = std::max(longest, t - last);
    last = t;
  }
  return longest;
}

}  // namespace

// controller.step_timing_adaptation at L = 1 (docs/stabilizer.md, "The measured state with step
// timing adaptation"): with every step landing on time (S4 + the landing speed), the shipped 3 N·s
// push to the stance side (push_right) leaves the capture point short of the next stance sole at
// the planned touch-down and the robot falls; with the adaptation the pushed step ends later, once
// the capture point has come back, and the push is survived.
TEST(MujocoStabilizer, StepTimingAdaptationSavesTheStanceSidePushAtTheMeasuredState) {
  Scenario sc = measured("push_right", 8.0);
  sc.mujoco.swing_clearance_slope = 0.32;
  sc.mujoco.swing_landing_speed = 0.1;
  sc.controller.step_timing_adaptation = false;
  const RunLog without = mujoco::run_scenario_mujoco(sc);
  sc.controller.step_timing_adaptation = true;
  const RunLog with = mujoco::run_scenario_mujoco(sc);
  EXPECT_TRUE(without.fallen) << "fixed timing";
  ASSERT_FALSE(with.fallen) << "fell at " << with.fall_time;
  const double t_push = sc.pushes.at(0).t;
  EXPECT_GT(longest_step_after(with, t_push - sc.controller.step_duration),
            sc.controller.step_duration + 0.5 * sc.controller.sampling_time)
      << "the pushed step ends later than planned";
  int valid = 0;
  EXPECT_LT(worst_zmp_outside(with, &valid), 0.005) << "measured ZMP outside the polygon (m)";
  EXPECT_EQ(overlapping_cycles(with), 0);
}

namespace {

// S6 + integral (docs/stabilizer.md, "The velocity integral") with the settling anchors and the
// push trigger relative to the measured state's normal deviation (k = `gain`; 0: the fixed
// trigger), as measured there.
Scenario s6_integral(const char* name, double duration, double gain) {
  Scenario sc = measured(name, duration);
  sc.mujoco.swing_clearance_slope = 0.32;
  sc.mujoco.swing_landing_speed = 0.1;
  sc.mujoco.velocity_integral.gain = 1.0;
  sc.mujoco.estimation.settle_speed = 0.02;
  sc.mujoco.push_trigger.deviation_gain = gain;
  return sc;
}

// Share of the stepping cycles from `t_from` in push recovery.
double recovery_share(const RunLog& log, double t_from) {
  int on = 0, n = 0;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    if (value(log, k, "t") < t_from || value(log, k, "mode") != 1.0) continue;
    ++n;
    on += value(log, k, "push_recovery") != 0.0 ? 1 : 0;
  }
  return n > 0 ? static_cast<double>(on) / n : 0.0;
}

// Whether the CP error exceeded the trigger while the scenario's first push acted (and, with
// `quiet_before`, push recovery was off until 1 s before it).
bool push_detected(const Scenario& sc, const RunLog& log, bool quiet_before) {
  const double t_push = sc.pushes.at(0).t, t_end = t_push + sc.pushes.at(0).duration;
  bool detected = false;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    const double t = value(log, k, "t");
    if (quiet_before && t < t_push - 1.0) EXPECT_EQ(value(log, k, "push_recovery"), 0.0) << t;
    if (t > t_push && t <= t_end + sc.controller.sampling_time)
      detected = detected || value(log, k, "cp_error") > value(log, k, "cp_trigger");
  }
  return detected;
}

}  // namespace

// mujoco.push_trigger (docs/stabilizer.md, "A push trigger relative to the measured state's
// normal deviation"): walking at 0.22 m/s fed the measured state, the fixed 1 cm trigger keeps
// push recovery on in most cycles (the touch-down transient of every step); with the allowance
// of 3 RMS deviations of each cycle of the step it is off once the deviations are learnt, and the
// shipped 8 N·s forward push is still detected in the cycle it acts (its trigger there is the
// fixed one plus a few millimetres).
TEST(MujocoStabilizer, PushTriggerRelativeToTheNormalDeviationIgnoresWalkingAndSeesThePush) {
  const RunLog fixed = mujoco::run_scenario_mujoco(s6_integral("walk_forward", 8.0, 0.0));
  const RunLog relative = mujoco::run_scenario_mujoco(s6_integral("walk_forward", 8.0, 3.0));
  ASSERT_FALSE(fixed.fallen) << "fell at " << fixed.fall_time;
  ASSERT_FALSE(relative.fallen) << "fell at " << relative.fall_time;
  EXPECT_GT(recovery_share(fixed, 4.0), 0.5) << "the fixed trigger fires while walking";
  EXPECT_LT(recovery_share(relative, 4.0), 0.05) << "the relative trigger does not";
  const Scenario push = s6_integral("push_forward", 6.0, 3.0);
  const RunLog pushed = mujoco::run_scenario_mujoco(push);
  ASSERT_FALSE(pushed.fallen) << "fell at " << pushed.fall_time;
  EXPECT_TRUE(push_detected(push, pushed, true)) << "the push is detected while it acts";
}

// mujoco.push_trigger.dead_zone (docs/stabilizer.md, "A dead zone in the push trigger"): the
// shipped 3 N·s push to the swing side gives 9-12 mm of CP error in the middle of the step, under
// the relative trigger there (1 cm + 3 sigma, sigma a few mm) but above the fixed 1 cm; with a
// dead zone of 3 mm the middle of the step keeps the fixed trigger and the push is detected while
// it acts, and walking still stays out of push recovery once the deviations are learnt.
TEST(MujocoStabilizer, PushTriggerDeadZoneSeesTheSmallSwingSidePush) {
  Scenario plain = s6_integral("push_left", 6.0, 3.0);
  Scenario dead = plain;
  dead.mujoco.push_trigger.dead_zone = 0.003;
  const RunLog a = mujoco::run_scenario_mujoco(plain);
  const RunLog b = mujoco::run_scenario_mujoco(dead);
  ASSERT_FALSE(a.fallen) << "fell at " << a.fall_time;
  ASSERT_FALSE(b.fallen) << "fell at " << b.fall_time;
  EXPECT_FALSE(push_detected(plain, a, false)) << "k sigma everywhere: under the trigger";
  EXPECT_TRUE(push_detected(dead, b, true)) << "with the dead zone: detected while it acts";
  Scenario walk = s6_integral("walk_forward", 8.0, 3.0);
  walk.mujoco.push_trigger.dead_zone = 0.003;
  const RunLog w = mujoco::run_scenario_mujoco(walk);
  ASSERT_FALSE(w.fallen) << "fell at " << w.fall_time;
  EXPECT_LT(recovery_share(w, 4.0), 0.05) << "walking stays out of push recovery";
}

namespace {

// The full robot's candidate default of issue 14 (docs/stabilizer.md, "The guided walk's sideways
// pull at the candidate"): the measured state, the stabilizer, S6, the velocity integral, the
// settling and trusted anchors, the step accelerometer and the relative push trigger with its
// dead zone and initial deviation.
Scenario candidate(const char* name, double duration) {
  Scenario sc = shipped(name, duration);
  apply_candidate(sc);
  apply_trusted_anchors(sc);
  sc.mujoco.push_trigger.initial_deviation = 0.01;
  return sc;
}

}  // namespace

// controller.timing_search_active_constraints (docs/stabilizer.md, "The guided walk's sideways
// pull at the candidate"): in guidance_mujoco's sideways pull (from 20 s) the candidate walks at
// the lateral limit; a landing leaves the CP 1 cm outwards, under the learnt trigger of that
// cycle, so push recovery stays off and the timing search does not run while the plan keeps the
// ZMP on the sole's outer edge for the whole stance; at the step's end the saturated QP plans an
// 11 cm backward landing, the swing leg is flung back and the robot falls (at 24.24 s, measured
// on main b1f437d: a premise). With the search also after a saturated plan (more than 5 active
// constraints: walking has at most 5) the step is retimed and the pull is walked.
TEST(MujocoStabilizer, TimingSearchAfterASaturatedPlanWalksTheGuidedSidewaysPull) {
  Scenario off = candidate("guidance_mujoco", 25.0);
  Scenario on = off;
  on.controller.timing_search_active_constraints = 5;
  const RunLog a = mujoco::run_scenario_mujoco(off);
  const RunLog b = mujoco::run_scenario_mujoco(on);
  EXPECT_TRUE(a.fallen) << "premise: without the search after a saturated plan it falls";
  ASSERT_FALSE(b.fallen) << "fell at " << b.fall_time;
  int valid = 0;
  EXPECT_LT(worst_zmp_outside(b, &valid), 0.01);
  EXPECT_GT(valid, 0);
  double most_active = 0.0;
  for (std::size_t k = 0; k < b.rows(); ++k)
    if (value(b, k, "t") >= 20.0)
      most_active = std::max(most_active, value(b, k, "active_constraints"));
  EXPECT_LT(most_active, 50.0) << "no saturated plan of the kind that fell";
}
