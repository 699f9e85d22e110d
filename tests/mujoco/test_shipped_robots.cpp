// The full-robot closed-loop tests over every shipped robot (models/robots.yaml, issue 19): stand,
// step in place (also with the stabilizer), Table I, turn in place and the four shipped pushes,
// each shipped scenario made
// for the robot by scenario_for_robot() (its derived settings and overrides, speeds scaled to its
// step bounds, pushes to its capturability bound). The first robot of the list (icub_like) is the
// one the scenarios are written for: it runs them unchanged and at full length, and its Table I
// and pushes run in PlantClosedLoop/Full (test_closed_loop_mujoco.cpp, shared with the ideal
// robot); the other robots run shorter stepping and turning runs to keep CI time.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "../scenario/run_checks.hpp"
#include "../scenario/tracking_checks.hpp"
#include "cpwalk/analysis/robot_scaling.hpp"
#include "cpwalk/io/robots.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"
#include "cpwalk/settings/sweep_settings.hpp"

namespace cpwalk {
// How GoogleTest prints a robot in messages: its name, not its bytes.
inline void PrintTo(const ShippedRobot& r, std::ostream* os) { *os << r.name; }
}  // namespace cpwalk

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

std::vector<ShippedRobot> robots() { return shipped_robots(); }

Scenario shipped_scenario(const std::string& name) {
  return load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

class ShippedRobots : public ::testing::TestWithParam<ShippedRobot> {
 protected:
  bool reference() const { return GetParam().name == robots().front().name; }
  // A shipped scenario (or one parsed from text) made for this robot.
  Scenario made(const Scenario& sc) const { return scenario_for_robot(sc, GetParam().model); }
  Scenario shipped(const std::string& name) const { return made(shipped_scenario(name)); }
  Scenario parsed(const std::string& yaml) const {
    return made(parse_scenario(yaml, GetParam().name + ".yaml"));
  }
};

TEST_P(ShippedRobots, StandsAndStepsInPlace) {
  const RunLog stand = mujoco::run_scenario_mujoco(parsed("duration: 3\nstart_stepping: 100\n"));
  EXPECT_FALSE(stand.fallen);
  expect_measured_zmp_inside(stand, 1e-3, 1.0);
  const double duration = reference() ? 10.0 : 6.0;
  const Scenario sc = parsed("duration: " + std::to_string(duration) + "\n");
  const RunLog step = mujoco::run_scenario_mujoco(sc);
  EXPECT_FALSE(step.fallen) << "fell at " << step.fall_time;
  EXPECT_GE(step.steps, static_cast<int>(duration / sc.controller.step_duration) - 2);
  EXPECT_EQ(overlapping_cycles(step), 0);
  expect_measured_zmp_inside(step, 1e-3, 0.95);
  const SegmentError e = tracking_error(step, 2.0, duration, 0, 0, 0);
  EXPECT_LT(std::hypot(e.vx, e.vy), 0.02) << "stepping in place drifts";
  std::printf("[ robot    ] %s: stands 3 s, steps in place %.0f s (%d steps, drift %.4f m/s)\n",
              GetParam().name.c_str(), duration, step.steps, std::hypot(e.vx, e.vy));
}

// The stabilizer's ankle admittance turns each sole by its ankle joints, whose axes point either
// way depending on the model (icub_like: pitch about −y; icub, h1_2_like: about +y): with
// measured_walk.yaml's gains at the default blend every robot steps in place (before the joint
// axes were read, icub and h1_2_like fell within 1 s).
TEST_P(ShippedRobots, StepsInPlaceWithTheStabilizer) {
  Scenario sc = parsed("duration: 4\n");
  sc.stabilizer = shipped("measured_walk").stabilizer;
  ASSERT_TRUE(sc.stabilizer.enabled);
  ASSERT_GT(sc.stabilizer.ankle_admittance, 0.0);
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_GE(log.steps, static_cast<int>(sc.duration / sc.controller.step_duration) - 2);
  EXPECT_EQ(overlapping_cycles(log), 0);
  expect_measured_zmp_inside(log, 1e-3, 0.95);
}

TEST_P(ShippedRobots, TurnsInPlace) {
  Scenario sc = shipped("turn_in_place");
  ASSERT_GE(sc.duration, 20.0);
  if (!reference()) sc.duration = 10.0;
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  const SegmentError e = tracking_error(log, 0.0, sc.duration, 0, 0, sc.commands[0].wz);
  EXPECT_LT(std::abs(e.wz), 0.02);
  EXPECT_EQ(overlapping_cycles(log), 0);
  expect_measured_zmp_inside(log, 1e-3, 0.95);
  expect_measured_zmp_inside(log, 0.01, 1.0);
  std::printf("[ robot    ] %s: turns in place %.0f s at %.3f rad/s (error %.4f rad/s)\n",
              GetParam().name.c_str(), sc.duration, sc.commands[0].wz, e.wz);
}

// walk_turn (0.05 m/s turning 0.2 rad/s, issue 14) made for the robot: the yaw passes π, where the
// estimator's wrapped yaws jump by 2π (before WalkingController::unwrap_yaws every robot fell
// there, icub_like at 17.7 s). The reference robot walks it for 60 s, the others 20 s.
TEST_P(ShippedRobots, WalksWhileTurningPastHalfATurn) {
  Scenario sc = shipped("walk_turn");
  ASSERT_GE(sc.duration, 60.0);
  if (!reference()) sc.duration = 20.0;
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  const std::vector<double> yaw = log.column("yaw");  // the estimator's: wrapped to (−π, π]
  double turned = 0.0;
  for (std::size_t i = 1; i < yaw.size(); ++i) turned += wrap_angle(yaw[i] - yaw[i - 1]);
  EXPECT_GT(turned, 3.3);  // past π
  EXPECT_EQ(overlapping_cycles(log), 0);
  // One cycle in 500 may be a bounce with both soles unloaded (icub at 17.92 s: 0 N on both, no
  // ZMP to measure); every other cycle within 1 cm.
  expect_measured_zmp_inside(log, 0.01, 0.995);
  const double worst = expect_segments_tracked(sc, log, 0.02);
  std::printf("[ robot    ] %s: walk_turn %.0f s at %.3f m/s, %.2f rad/s, worst error %.4f\n",
              GetParam().name.c_str(), sc.duration, sc.commands[0].vx, sc.commands[0].wz, worst);
}

// Table I with the speeds scaled to the robot's step bounds, each segment tracked within
// 0.02 m/s and rad/s (as icub_like in PlantClosedLoop/Full).
TEST_P(ShippedRobots, TableIScaled) {
  if (reference()) GTEST_SKIP() << "PlantClosedLoop/Full.TableIVelocityTracking runs it";
  const Scenario sc = shipped("table1");
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_EQ(overlapping_cycles(log), 0);
  expect_measured_zmp_inside(log, 0.01, 1.0);
  const double worst = expect_segments_tracked(sc, log, 0.02);
  std::printf(
      "[ robot    ] %s: Table I scaled (vx %.3f m/s in the first segment), worst "
      "segment error %.4f\n",
      GetParam().name.c_str(), sc.commands[0].vx, worst);
}

// walk_forward (the fastest speed the velocity limits allow) made for the robot: its speed
// scaled to the step bounds, capped by the robot's own limit (h1_2_like: scaled 0.62 m/s fell at
// 6 s; its overrides.yaml sets 0.5): walked without a fall, tracked within 0.02 m/s.
TEST_P(ShippedRobots, WalksForwardAtTheScaledLimit) {
  if (reference()) GTEST_SKIP() << "MujocoClosedLoop.WalksForwardAtTheFastestSpeedFor20s runs it";
  Scenario sc = shipped("walk_forward");
  sc.duration = 10.0;
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_DOUBLE_EQ(sc.commands[0].vx, sc.controller.velocity_limits.vx);
  EXPECT_EQ(overlapping_cycles(log), 0);
  expect_measured_zmp_inside(log, 0.01, 1.0);
  const double worst = expect_segments_tracked(sc, log, 0.02);
  std::printf("[ robot    ] %s: walk_forward at %.3f m/s, error %.4f m/s\n",
              GetParam().name.c_str(), sc.commands[0].vx, worst);
}

// The four shipped pushes scaled to the robot's capturability bound (scenario_for_robot(): the
// ratio of the two robots' free-timing bounds, the one definition of a push scaled to a robot,
// analysis/robot_scaling.hpp): survived, and stepping in place again at the end.
TEST_P(ShippedRobots, ScaledPushesSurvived) {
  if (reference()) GTEST_SKIP() << "PlantClosedLoop/Full.PushesSurvivedWithStepAdjustment runs it";
  for (const char* name : {"push_forward", "push_backward", "push_left", "push_right"}) {
    const Scenario sc = shipped(name);
    ASSERT_EQ(sc.pushes.size(), 1u);
    const RunLog log = mujoco::run_scenario_mujoco(sc);
    EXPECT_FALSE(log.fallen) << name << " fell at " << log.fall_time;
    EXPECT_EQ(overlapping_cycles(log), 0) << name;
    const SegmentError end = tracking_error(log, log.duration_s - 3.0, log.duration_s, 0, 0, 0, 0);
    EXPECT_LT(std::hypot(end.vx, end.vy), 0.03) << name;
    const std::array<double, 3>& j = sc.pushes[0].impulse;
    std::printf("[ robot    ] %s: %s scaled to (%.2f, %.2f) N s at t = %.3f s: %s\n",
                GetParam().name.c_str(), name, j[0], j[1], sc.pushes[0].t,
                log.fallen ? "fell" : "survived");
  }
}

// Safe swing paths on the full robot (issue 17 §3): sideways and turning commands at the robot's
// limits, combined, and their sign changes, in a narrow stance (min_width = the sole's width +
// 18 mm, so that the keep-out of eq. (27a) and the swing detour bind; icub_like's 0.09 m of the
// ideal robot's SafeSwing test; h1_2_like's 0.098 m, 0.23 m narrower than it stands, with its
// sole_clearance override). Along every swing the soles'
// true polygons (the simulator's, at every IK tick: log sole_gap_min; and at the cycle ends:
// swing_*_true against the stance sole) stay at least 1 cm apart in the ground plane. About 6 s per
// robot.
TEST_P(ShippedRobots, SwingSolesApartSidewaysAndTurningNarrowStance) {
  Scenario sc = parsed("duration: 6\n");
  const std::string dir = std::filesystem::path(GetParam().model).parent_path().string();
  const RobotDescription robot = load_robot_description_file(dir + "/robot.yaml");
  double lo = kInf, hi = -kInf;
  for (const Vec2& v : robot.sole_polygon) {
    lo = std::min(lo, v.y());
    hi = std::max(hi, v.y());
  }
  StepBounds& b = sc.controller.step_bounds;
  b.min_width = std::min(b.min_width, hi - lo + 0.018);
  const double vy = sc.controller.velocity_limits.vy, wz = sc.controller.velocity_limits.wz;
  const double cmds[][2] = {{vy, 0}, {-vy, wz}, {0, -wz}, {vy, -wz}, {-vy, 0}};
  sc.commands.clear();
  for (int i = 0; i < 5; ++i)
    sc.commands.push_back(CommandSegment{1.2 * i, 0.0, cmds[i][0], cmds[i][1]});
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_EQ(overlapping_cycles(log), 0);
  double gap = kInf, gap_end = kInf, at = 0.0;
  std::set<int> swings;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    const int st = static_cast<int>(value(log, k, "planned_support"));
    if (value(log, k, "mode") != 1.0 || (st != 0 && st != 1)) continue;
    swings.insert(static_cast<int>(value(log, k, "step")));
    if (value(log, k, "sole_gap_min") < gap) at = value(log, k, "t");
    gap = std::min(gap, value(log, k, "sole_gap_min"));
    const Pose2 sw{value(log, k, "swing_x_true"), value(log, k, "swing_y_true"),
                   value(log, k, "swing_yaw_true")};
    gap_end =
        std::min(gap_end, polygon_distance(place_polygon(log.sole_polygon, foot(log, k, st == 0)),
                                           place_polygon(log.sole_polygon, sw)));
  }
  EXPECT_GE(static_cast<int>(swings.size()),
            static_cast<int>(0.8 * sc.duration / sc.controller.step_duration));
  EXPECT_GE(gap, 0.01) << "the soles came within 1 cm at t = " << at;
  EXPECT_GE(gap_end, 0.01);
  std::printf(
      "[ robot    ] %s: narrow stance (min_width %.3f m), sideways and turning: closest "
      "soles %.4f m (IK ticks), %.4f m (cycle ends) over %zu swings\n",
      GetParam().name.c_str(), b.min_width, gap, gap_end, swings.size());
}

// The shipped scenarios are unchanged for the robot they are written for.
TEST(ShippedRobotList, ReferenceRobotScenariosUnchanged) {
  const std::vector<ShippedRobot> list = robots();
  ASSERT_GE(list.size(), 2u);
  EXPECT_EQ(list.front().name, "icub_like");
  for (const char* name : {"table1", "push_forward", "push_left"}) {
    const Scenario sc = shipped_scenario(name);
    Scenario made = scenario_for_robot(sc, list.front().model);
    made.mujoco.model = sc.mujoco.model;
    EXPECT_EQ(made, sc) << name;
  }
}

// A push sweep's base scenario for a robot has the velocity limits `cpwalk run --robot` gives
// the robot (scale_speeds()), so a walking sweep can ask for the robot's own speeds; for the
// robot the sweep is written for, nothing changes.
TEST(ShippedRobotList, SweepBaseScaledLikeRun) {
  const std::vector<ShippedRobot> list = robots();
  const Scenario base = PushSweepSettings{}.base;
  for (const ShippedRobot& r : list) {
    const Scenario sweep = sweep_base_for_robot(base, r.model);
    const Scenario run = scenario_for_robot(shipped_scenario("table1"), r.model);
    EXPECT_DOUBLE_EQ(sweep.controller.velocity_limits.vx, run.controller.velocity_limits.vx)
        << r.name;
    EXPECT_DOUBLE_EQ(sweep.controller.velocity_limits.vy, run.controller.velocity_limits.vy)
        << r.name;
    EXPECT_EQ(sweep.controller.step_bounds.max_forward, run.controller.step_bounds.max_forward)
        << r.name;
  }
  Scenario same = sweep_base_for_robot(base, list.front().model);
  same.mujoco.model = base.mujoco.model;
  EXPECT_EQ(same, base);
}

// scale_speeds(): the limits scaled with the step bounds unless the robot sets its own, the
// commands scaled and clamped to the limits, so a scenario "at the limit" stays at the limit.
TEST(ShippedRobotList, ScaleSpeedsKeepsTheRobotsOwnLimitAndClampsTheCommands) {
  const Scenario reference = shipped_scenario("walk_forward");
  Scenario robot = reference;
  robot.controller.step_bounds.max_forward *= 2.0;  // twice the forward speed per step
  robot.controller.velocity_limits.vx = 0.3;        // the robot's own (as if in overrides.yaml)
  robot.commands.push_back({5.0, -0.2, 0.01, 0.1});
  Scenario scaled = robot;
  scale_speeds(scaled, reference.controller);
  EXPECT_DOUBLE_EQ(scaled.controller.velocity_limits.vx,
                   2.0 * reference.controller.velocity_limits.vx);
  EXPECT_DOUBLE_EQ(scaled.commands[0].vx, 2.0 * reference.commands[0].vx);
  EXPECT_DOUBLE_EQ(scaled.commands[1].vx, -0.4);
  EXPECT_DOUBLE_EQ(scaled.commands[1].wz, 0.1);
  Scenario own = robot;
  scale_speeds(own, reference.controller, OwnVelocityLimits{true, false});
  EXPECT_DOUBLE_EQ(own.controller.velocity_limits.vx, 0.3);
  EXPECT_DOUBLE_EQ(own.commands[0].vx, 0.3);  // 0.44 clamped
  EXPECT_DOUBLE_EQ(own.commands[1].vx, -0.3);
  EXPECT_DOUBLE_EQ(own.controller.velocity_limits.vy, scaled.controller.velocity_limits.vy);
}

// Every shipped robot's scaled speeds are within its step bounds and its own limits; a robot
// that sets a limit in overrides.yaml gets it (h1_2_like: vx 0.5 m/s, measured).
TEST(ShippedRobotList, ScaledSpeedsWithinTheRobotsLimits) {
  for (const ShippedRobot& r : robots()) {
    const Scenario sc = scenario_for_robot(shipped_scenario("walk_forward"), r.model);
    const WalkingControllerSettings& c = sc.controller;
    EXPECT_NO_THROW(c.validate()) << r.name;
    EXPECT_LE(c.velocity_limits.vx * c.step_duration, c.step_bounds.max_forward + 1e-12) << r.name;
    for (const CommandSegment& s : sc.commands) EXPECT_LE(std::abs(s.vx), c.velocity_limits.vx);
    if (own_velocity_limits(r.model).vx) {
      const Scenario own = for_robot(shipped_scenario("walk_forward"), r.model);
      EXPECT_DOUBLE_EQ(c.velocity_limits.vx, own.controller.velocity_limits.vx) << r.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedRobots, ::testing::ValuesIn(robots()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
