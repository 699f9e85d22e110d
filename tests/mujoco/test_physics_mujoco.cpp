// The physics decision (issue 15, docs/mujoco.md "The physics decision"): the shipped robots keep
// MuJoCo's implicit integrator at 1 kHz; `mujoco.integrator: Euler` (opt-in) runs any model about
// twice as fast, and `cpwalk robot check` prints the servo damping number that says whether
// Euler's explicit servo damping stays smooth.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "../scenario/run_checks.hpp"
#include "candidate_settings.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/robots.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_plant.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"
#include "cpwalk/mujoco/robot_import.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

Scenario stepping_in_place(double duration) {
  return parse_scenario("duration: " + std::to_string(duration) + "\n", "step.yaml");
}

// Every shipped robot: implicit at 1 kHz (the default: on Euler the opt-in double-support
// transfer falls more often and a negative control walks, docs/mujoco.md); the servo damping number
// is that of the measurements (icub_like 0.91, icub 0.96, h1_2_like 0.59) and robot check prints it
// without a warning for an implicit model.
TEST(PhysicsDecision, ShippedRobotsRunImplicitAtOneKilohertz) {
  for (const ShippedRobot& r : shipped_robots()) {
    char err[1000] = "";
    mjModel* m = mj_loadXML(r.model.c_str(), nullptr, err, sizeof err);
    ASSERT_NE(m, nullptr) << err;
    EXPECT_EQ(m->opt.integrator, mjINT_IMPLICIT) << r.name;
    EXPECT_DOUBLE_EQ(m->opt.timestep, 0.001) << r.name;
    const double number = mujoco::servo_damping_number(m);
    EXPECT_GT(number, 0.5) << r.name;
    EXPECT_LT(number, 1.0) << r.name;
    mj_deleteModel(m);
  }
  const mujoco::RobotCheck c = mujoco::check_robot(std::string(CPWALK_SOURCE_DIR) + "/models/icub");
  EXPECT_FALSE(c.euler);
  EXPECT_NEAR(c.servo_damping_number, 0.96, 0.03);
  for (const std::string& w : c.warnings)
    EXPECT_EQ(w.find("servo damping"), std::string::npos) << w;
}

// The number sees the armature: icub's (0.03 kg·m² on the legs and the torso) gives 0.96, where
// Euler's servo torques spiked; 0.06 gives about 0.60, where they were as smooth as implicit's.
TEST(PhysicsDecision, ServoDampingNumberSeesTheArmature) {
  char err[1000] = "";
  mjModel* m = mj_loadXML((std::string(CPWALK_SOURCE_DIR) + "/models/icub/model.xml").c_str(),
                          nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  EXPECT_GT(mujoco::servo_damping_number(m), 0.9);
  for (int v = 0; v < m->nv; ++v)
    if (std::abs(m->dof_armature[v] - 0.03) < 1e-9) m->dof_armature[v] = 0.06;
  EXPECT_NEAR(mujoco::servo_damping_number(m), 0.60, 0.05);
  mj_deleteModel(m);
}

// `mujoco.integrator`: `model` keeps the MJCF's, `implicit` and `Euler` replace it; anything
// else is a ConfigError naming the field.
TEST(PhysicsDecision, IntegratorSettingReplacesTheModels) {
  Scenario sc = stepping_in_place(0.2);
  {
    const mujoco::MujocoPlant plant(sc, {});
    EXPECT_EQ(plant.model()->opt.integrator, mjINT_IMPLICIT);
  }
  sc.mujoco.integrator = "Euler";
  {
    const mujoco::MujocoPlant plant(sc, {});
    EXPECT_EQ(plant.model()->opt.integrator, mjINT_EULER);
  }
  sc.mujoco.integrator = "RK4";
  try {
    sc.validate();
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("integrator"), std::string::npos) << e.what();
  }
}

// The two integrators walk alike on the shipped model: stepping in place, the true CoM of the
// Euler run stays within 5 mm of the implicit run's (measured 1.3 mm), and both keep the ZMP in
// the polygon.
TEST(PhysicsDecision, ImplicitAndEulerStepAlike) {
  Scenario sc = stepping_in_place(4.0);
  const RunLog implicit = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.integrator = "Euler";
  const RunLog euler = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(euler.fallen);
  ASSERT_FALSE(implicit.fallen);
  ASSERT_EQ(euler.rows(), implicit.rows());
  EXPECT_EQ(euler.steps, implicit.steps);
  double worst = 0.0;
  for (std::size_t k = 0; k < euler.rows(); ++k)
    worst = std::max(worst, std::hypot(value(euler, k, "com_x") - value(implicit, k, "com_x"),
                                       value(euler, k, "com_y") - value(implicit, k, "com_y")));
  EXPECT_LT(worst, 0.005);
  EXPECT_GE(cycles_within(euler, "zmp", 1e-3), 0.95 * euler.rows());
}

// The import option: implicit by default (the shipped robots' import.yaml do not set it), Euler
// accepted, anything else a ConfigError naming the field.
TEST(PhysicsDecision, ImportSettingNamesTheIntegrator) {
  RobotImportSettings s =
      load_robot_import_file(std::string(CPWALK_SOURCE_DIR) + "/models/icub/import.yaml");
  EXPECT_EQ(s.integrator, "implicit");
  s.integrator = "Euler";
  EXPECT_NO_THROW(s.validate());
  s.integrator = "explicit";
  try {
    s.validate();
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("integrator"), std::string::npos) << e.what();
  }
}

}  // namespace

// `mujoco.servo_interpolation`: the setpoint moved at every physics step between two IK solves
// instead of held for the IK period. walk_forward (0.22 m/s, where the held setpoints put a servo
// at its torque limit in 85 % of the cycles, mostly the knees: docs/mujoco.md, "Servo setpoints
// between IK solves"): interpolated, fewer cycles at a limit (measured 42 % over 20 s), no fall,
// the speed tracked.
TEST(ServoSetpoints, InterpolatedSetpointsReachTheTorqueLimitsLessOften) {
  Scenario sc = load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/walk_forward.yaml");
  sc.duration = 8.0;
  auto at_limit = [](const RunLog& log) {
    int n = 0;
    for (std::size_t k = 0; k < log.rows(); ++k) n += value(log, k, "torque_ratio") >= 0.999;
    return static_cast<double>(n) / static_cast<double>(log.rows());
  };
  const RunLog held = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.servo_interpolation = true;
  const RunLog moved = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(held.fallen);
  ASSERT_FALSE(moved.fallen) << "fell at " << moved.fall_time;
  EXPECT_LT(at_limit(moved), 0.8 * at_limit(held));
  const double vx = (value(moved, moved.rows() - 1, "com_x") - value(moved, 0, "com_x")) / 8.0;
  EXPECT_GT(vx, 0.8 * sc.commands[0].vx);
  std::printf("walk_forward 8 s: cycles at a torque limit %.0f %% held, %.0f %% interpolated\n",
              100 * at_limit(held), 100 * at_limit(moved));
}

// summary.json's torque_limit_share and torque_limit_by_joint (docs/log_columns.md): the share
// of cycles with some servo at its limit is the log's torque_ratio at the limit, each joint's
// share is at most it and the largest is the model's force-limited actuators, named; then
// `mujoco.servo_velocity_lead: 0` with the interpolated setpoints (docs/mujoco.md, "Servo
// setpoints between IK solves"): the servos no longer feed the differentiated IK noise of the
// trailing knee near its stretch forward, so at 0.22 m/s every knee is at its limit in under
// 20 % of the cycles (issue 14; measured 1 % over 20 s against 27 % with the whole lead), no
// fall, the speed tracked.
TEST(ServoSetpoints, WithoutTheVelocityLeadTheKneesStayOffTheirTorqueLimits) {
  Scenario sc = load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/walk_forward.yaml");
  sc.duration = 8.0;
  sc.mujoco.servo_interpolation = true;
  const RunLog lead = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.servo_velocity_lead = 0.0;
  const RunLog none = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(lead.fallen);
  ASSERT_FALSE(none.fallen) << "fell at " << none.fall_time;
  int n = 0;
  for (std::size_t k = 0; k < lead.rows(); ++k)
    n += value(lead, k, "torque_ratio") >= kTorqueLimitRatio;
  EXPECT_DOUBLE_EQ(lead.torque_limit_share, static_cast<double>(n) / lead.rows());
  auto knee = [](const RunLog& log) {
    double worst = 0.0;
    int knees = 0;
    for (const ServoLimitShare& j : log.torque_limit_by_joint) {
      EXPECT_LE(j.share, log.torque_limit_share) << j.joint;
      if (j.joint.find("knee") == std::string::npos) continue;
      ++knees;
      worst = std::max(worst, j.share);
    }
    EXPECT_EQ(knees, 2);
    return worst;
  };
  EXPECT_EQ(lead.torque_limit_by_joint.size(), 23u);  // icub_like: every actuator is limited
  EXPECT_LT(knee(none), 0.2);
  EXPECT_LT(knee(none), 0.5 * knee(lead));
  const double vx = (value(none, none.rows() - 1, "com_x") - value(none, 0, "com_x")) / 8.0;
  EXPECT_GT(vx, 0.8 * sc.commands[0].vx);
  std::printf(
      "walk_forward 8 s, interpolated: knee at its limit %.0f %% with the lead, %.0f %% "
      "without\n",
      100 * knee(lead), 100 * knee(none));
}

// `mujoco.servo_ankle_velocity_lead` (docs/mujoco.md, "The servos' velocity lead"): without
// the lead a stance ankle's servo damps the body's rotation over the sole (an ankle torque kv q̇
// that moves the ZMP), and the 6 N·s push early in a step to the swing side (the 4 × 2 sweep's
// 90° cell, stepping in place) falls at 6 s with the interpolated setpoints and ℓ = 0, where the
// held servos survive it; with half the lead on the ankles it is survived, and walk_forward's
// knees stay off their torque limits (measured 3 % over 20 s; any servo 6 %).
TEST(ServoSetpoints, AnkleVelocityLeadSurvivesTheEarlySwingSidePush) {
  Scenario sc;
  sc.duration = 6.5;
  sc.commands = {CommandSegment{0.0, 0.0, 0.0, 0.0}};
  Push p;
  p.t = 4.0;  // the sweep's push_step 6 at phase 0.25: (6 + 0.25) 0.64 s
  p.impulse = {0.0, 6.0, 0.0};
  p.duration = 0.05;
  sc.pushes = {p};
  sc.mujoco.servo_interpolation = true;
  sc.mujoco.servo_velocity_lead = 0.0;
  ASSERT_EQ(sc.mujoco.servo_ankle_velocity_lead, -1.0) << "the others' share by default";
  const RunLog none = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.servo_ankle_velocity_lead = 0.5;
  const RunLog half = mujoco::run_scenario_mujoco(sc);
  EXPECT_TRUE(none.fallen) << "ℓ = 0 on the ankles too";
  ASSERT_FALSE(half.fallen) << "fell at " << half.fall_time;
  Scenario walk =
      load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/walk_forward.yaml");
  walk.duration = 8.0;
  walk.mujoco = sc.mujoco;
  const RunLog w = mujoco::run_scenario_mujoco(walk);
  ASSERT_FALSE(w.fallen) << "fell at " << w.fall_time;
  for (const ServoLimitShare& j : w.torque_limit_by_joint)
    if (j.joint.find("knee") != std::string::npos) EXPECT_LT(j.share, 0.2) << j.joint;
  const double vx = (value(w, w.rows() - 1, "com_x") - value(w, 0, "com_x")) / 8.0;
  EXPECT_GT(vx, 0.8 * walk.commands[0].vx);
}

// scenarios/walk_fast.yaml (issue 14): 0.30 m/s forward for 20 s with T_sp 0.56 s and 0.18 m step
// bounds, on the servo settings of the test above: no fall, the stride-averaged speed within
// 0.02 m/s of the command, the measured ZMP inside the support polygon in every cycle, every knee
// at its torque limit in under 20 % of the cycles (measured 15 %; with the default servos it falls
// at 16.6 s, docs/mujoco.md).
TEST(ServoSetpoints, WalksThirtyCentimetresPerSecondForTwentySeconds) {
  const Scenario sc =
      load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/walk_fast.yaml");
  ASSERT_DOUBLE_EQ(sc.commands[0].vx, 0.30);
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_DOUBLE_EQ(log.duration_s, 20.0);
  const SegmentError e = tracking_error(log, 0.0, sc.duration, 0.30, 0.0, 0.0);
  ASSERT_GT(e.samples, 0);
  EXPECT_LT(std::abs(e.vx), 0.02);
  EXPECT_LT(std::abs(e.vy), 0.02);
  EXPECT_EQ(cycles_within(log, "zmp", 1e-6), static_cast<int>(log.rows()));
  for (const ServoLimitShare& j : log.torque_limit_by_joint)
    if (j.joint.find("knee") != std::string::npos) EXPECT_LT(j.share, 0.2) << j.joint;
  std::printf(
      "walk_fast 20 s: speed error %.4f m/s, some servo at its limit in %.0f %% of cycles\n", e.vx,
      100 * log.torque_limit_share);
}

namespace {

// Issue 14's candidate default as docs/mujoco.md lists it ("The servo settings at the candidate
// default"): candidate_settings.hpp's keys, the trusted anchors and the five keys added since
// (timing search, F/T period mean, tilt from the soles, initial push deviation, velocity integral
// past the limits).
void apply_candidate14(Scenario& sc) {
  apply_candidate(sc);
  apply_trusted_anchors(sc);
  sc.controller.timing_search_active_constraints = 5;
  sc.mujoco.foot_wrench_period_mean = true;
  sc.mujoco.estimation.tilt_from_soles = true;
  sc.mujoco.push_trigger.initial_deviation = 0.01;
  sc.mujoco.velocity_integral.beyond_limits = true;
}

double worst_knee_share(const RunLog& log) {
  double worst = 0.0;
  for (const ServoLimitShare& j : log.torque_limit_by_joint)
    if (j.joint.find("knee") != std::string::npos) worst = std::max(worst, j.share);
  return worst;
}

}  // namespace

// The servo settings at the candidate default (docs/mujoco.md, "The servo settings at the
// candidate default"): walk_forward (0.22 m/s) with the candidate and the held servos with the
// whole lead puts a knee at its torque limit in more than 20 % of the cycles (measured 41 % over
// these 8 s, 48 % over 20 s); interpolated setpoints, ℓ = 0 and ℓ_a = 0.5 keep every knee under
// issue 14's 20 % (measured 1.5 %, 0.6 % over 20 s) and more than halve the share of cycles with
// any servo at its limit (74 → 3.5 %), with no fall, the speed tracked within 0.02 m/s and the
// measured ZMP inside in every cycle. The held run is the negative control.
TEST(ServoSetpoints, AtTheCandidateDefaultTheKneesStayOffTheirTorqueLimits) {
  Scenario sc = load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/walk_forward.yaml");
  sc.duration = 8.0;
  apply_candidate14(sc);
  sc.mujoco.servo_interpolation = false;
  sc.mujoco.servo_velocity_lead = 1.0;
  sc.mujoco.servo_ankle_velocity_lead = -1.0;
  const RunLog held = mujoco::run_scenario_mujoco(sc);
  sc.mujoco.servo_interpolation = true;
  sc.mujoco.servo_velocity_lead = 0.0;
  sc.mujoco.servo_ankle_velocity_lead = 0.5;
  const RunLog moved = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(held.fallen) << "fell at " << held.fall_time;
  ASSERT_FALSE(moved.fallen) << "fell at " << moved.fall_time;
  EXPECT_GT(worst_knee_share(held), 0.2) << "the held servos' knees, the negative control";
  EXPECT_LT(worst_knee_share(moved), 0.2);
  EXPECT_LT(moved.torque_limit_share, 0.5 * held.torque_limit_share);
  const SegmentError e = tracking_error(moved, 0.0, sc.duration, sc.commands[0].vx, 0.0, 0.0);
  ASSERT_GT(e.samples, 0);
  EXPECT_LT(std::abs(e.vx), 0.02);
  EXPECT_LT(std::abs(e.vy), 0.02);
  EXPECT_EQ(cycles_within(moved, "zmp", 1e-6), static_cast<int>(moved.rows()));
  std::printf(
      "walk_forward 8 s at the candidate: knee at its limit %.0f %% held, %.0f %% interpolated "
      "(any servo %.0f / %.0f %%), vx error %.4f m/s\n",
      100 * worst_knee_share(held), 100 * worst_knee_share(moved), 100 * held.torque_limit_share,
      100 * moved.torque_limit_share, e.vx);
}
