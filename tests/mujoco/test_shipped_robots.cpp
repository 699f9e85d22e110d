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
#include <ostream>
#include <string>
#include <vector>

#include "../scenario/run_checks.hpp"
#include "cpwalk/analysis/robot_scaling.hpp"
#include "cpwalk/io/robots.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"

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

void expect_measured_zmp_inside(const RunLog& log, double tol, double fraction) {
  EXPECT_GE(cycles_within(log, "zmp", tol), fraction * log.rows())
      << "worst " << worst_outside(log, "zmp") << " m outside";
}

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
  EXPECT_GT(step.real_time_factor, 1.0);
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

// Table I with the speeds scaled to the robot's step bounds, each segment tracked within
// 0.02 m/s and rad/s (as icub_like in PlantClosedLoop/Full).
TEST_P(ShippedRobots, TableIScaled) {
  if (reference()) GTEST_SKIP() << "PlantClosedLoop/Full.TableIVelocityTracking runs it";
  const Scenario sc = shipped("table1");
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_EQ(overlapping_cycles(log), 0);
  expect_measured_zmp_inside(log, 0.01, 1.0);
  double worst = 0.0;
  for (std::size_t s = 0; s < sc.commands.size(); ++s) {
    const CommandSegment& c = sc.commands[s];
    const double t1 = s + 1 < sc.commands.size() ? sc.commands[s + 1].t : sc.duration;
    const SegmentError e = tracking_error(log, c.t, t1, c.vx, c.vy, c.wz);
    ASSERT_GT(e.samples, 10);
    EXPECT_LE(std::abs(e.vx), 0.02) << "segment " << s;
    EXPECT_LE(std::abs(e.vy), 0.02) << "segment " << s;
    EXPECT_LE(std::abs(e.wz), 0.02) << "segment " << s;
    worst = std::max({worst, std::abs(e.vx), std::abs(e.vy), std::abs(e.wz)});
  }
  std::printf(
      "[ robot    ] %s: Table I scaled (vx %.3f m/s in the first segment), worst "
      "segment error %.4f\n",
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

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedRobots, ::testing::ValuesIn(robots()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
