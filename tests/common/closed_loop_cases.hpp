#pragma once
// Closed-loop tests written once and run on both plants (issue 13): the ideal robot in the
// scenario tests (tests/scenario/test_closed_loop_plants.cpp), the full robot in the MuJoCo tests
// (tests/mujoco/test_closed_loop_mujoco.cpp), which each instantiate PlantClosedLoop with their
// PlantCase. Table I tracking, stop-and-go, pushes survived with step adjustment, the ZMP
// compensator's guidance, and ClosedLoop driven cycle by cycle (commands changed and pushes added
// between cycles) equal to the scenario that schedules the same.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "../scenario/interaction_checks.hpp"
#include "../scenario/run_checks.hpp"
#include "../scenario/tracking_checks.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/closed_loop.hpp"

namespace cpwalk::testing {

/// A plant under test and what is asked of it.
struct PlantCase {
  std::string name;                                             ///< test name suffix
  std::function<std::unique_ptr<Plant>(const Scenario&)> make;  ///< the plant for a scenario
  double tracking = 0.01;  ///< m/s, rad/s: stride-averaged velocity error allowed per segment
  double at_rest = 0.02;   ///< m/s: stride speed allowed when stepping in place
  std::string guidance = "guidance";  ///< the compensator's guidance scenario for this plant
  double short_duration = 4.0;        ///< s, of the cycle-by-cycle equivalence runs
  double sweep_segment = 2.0;         ///< s, each command of the swing-clearance sweep
  /// Plant-specific properties of every run (e.g. the measured ZMP inside the support).
  std::function<void(const Scenario&, const RunLog&)> extra_checks;
};

/// How GoogleTest prints a case in test names and messages: the plant's name, not its bytes.
inline void PrintTo(const PlantCase& c, std::ostream* os) { *os << c.name; }

inline Scenario shipped_scenario(const std::string& name) {
  return load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

class PlantClosedLoop : public ::testing::TestWithParam<PlantCase> {
 protected:
  RunLog run(const Scenario& sc) const { return ClosedLoop(sc, GetParam().make(sc)).run(); }
  void common_checks(const Scenario& sc, const RunLog& log) const {
    EXPECT_EQ(overlapping_cycles(log), 0);
    const SwingClearanceCheck sw = swing_clearance(log);
    EXPECT_GE(sw.min, 0.01) << sc.name
                            << ": swing sole within 1 cm of the stance sole at t = " << sw.t;
    for (double v : log.data) ASSERT_TRUE(std::isfinite(v)) << "non-finite log value";
    if (GetParam().extra_checks) GetParam().extra_checks(sc, log);
  }
};

/// Equal logs apart from the wall-clock columns.
inline void expect_same_log(const RunLog& a, const RunLog& b) {
  ASSERT_EQ(a.columns, b.columns);
  ASSERT_EQ(a.data.size(), b.data.size());
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    const std::string& c = a.columns[i % a.columns.size()];
    if (c == "cycle_us" || c == "orientation_us" || c == "translation_us" || c == "ik_us") continue;
    ASSERT_EQ(a.data[i], b.data[i]) << "column " << c << " row " << i / a.columns.size();
  }
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.fallen, b.fallen);
}

TEST_P(PlantClosedLoop, TableIVelocityTracking) {
  const Scenario sc = shipped_scenario("table1");
  const RunLog log = run(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_NEAR(log.duration_s, sc.duration, 1e-6);
  EXPECT_EQ(log.sim, GetParam().make(sc)->name());
  common_checks(sc, log);
  expect_segments_tracked(sc, log, GetParam().tracking);
}

TEST_P(PlantClosedLoop, StopAndGo) {
  const Scenario sc = shipped_scenario("stop_and_go");
  const RunLog log = run(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  common_checks(sc, log);
  // The stop segment ends stepping in place (stride speed small at its end).
  const SegmentError stop = tracking_error(log, 5.0, 9.0, 0.0, 0.0, 0.0);
  EXPECT_LE(std::hypot(stop.vx, stop.vy), GetParam().at_rest);
  EXPECT_GT(log.column("com_x").back(), 1.0) << "it did not go again";
}

// Each shipped push is survived, a planned landing moves toward it within the two steps after it
// (compared with the same run without the push), and the robot is back to stepping in place.
TEST_P(PlantClosedLoop, PushesSurvivedWithStepAdjustment) {
  Scenario calm = shipped_scenario("push_forward");
  calm.pushes.clear();
  const RunLog ref = run(calm);
  ASSERT_FALSE(ref.fallen);
  for (const char* name : {"push_forward", "push_backward", "push_left", "push_right"}) {
    const Scenario sc = shipped_scenario(name);
    ASSERT_EQ(sc.pushes.size(), 1u);
    const Vec2 j(sc.pushes[0].impulse[0], sc.pushes[0].impulse[1]);
    const RunLog log = run(sc);
    EXPECT_FALSE(log.fallen) << name << " fell at " << log.fall_time;
    common_checks(sc, log);
    ASSERT_EQ(log.pushes.size(), 1u);
    const SegmentError end = tracking_error(log, log.duration_s - 3.0, log.duration_s, 0, 0, 0, 0);
    EXPECT_LT(std::hypot(end.vx, end.vy), 1.5 * GetParam().at_rest) << name;
    const std::size_t kp =
        static_cast<std::size_t>(std::lround(sc.pushes[0].t / log.sampling_time));
    const std::size_t n =
        static_cast<std::size_t>(std::lround(log.step_duration / log.sampling_time));
    double shift = 0.0;
    for (std::size_t k = kp; k < kp + 2 * n && k < log.rows() && k < ref.rows(); ++k)
      shift = std::max(shift,
                       j.normalized().dot(Vec2(value(log, k, "next_x") - value(ref, k, "next_x"),
                                               value(log, k, "next_y") - value(ref, k, "next_y"))));
    EXPECT_GT(shift, 0.01) << name << ": no footstep moved toward the push";
  }
}

// The ZMP compensator's guidance: under each sustained pull the robot walks the way it is pulled
// (stride-averaged, second half of the force), the feedback velocity has the sign of the pull,
// and it stands (steps in place) again 3 s after the force ends.
TEST_P(PlantClosedLoop, CompensatorGuidanceFollowsThePulls) {
  const Scenario sc = shipped_scenario(GetParam().guidance);
  ASSERT_TRUE(sc.compensator.enabled);
  const RunLog log = run(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  common_checks(sc, log);
  for (const ExternalForce& f : sc.forces) {
    if (f.torque[2] != 0.0) continue;  // the pulls (forward and sideways)
    const bool forward = f.force[0] != 0.0;
    const double pull = forward ? f.force[0] : f.force[1];
    const double t0 = f.t + 0.5 * f.duration, t1 = f.t + f.duration;
    const SegmentError e = tracking_error(log, t0, t1, 0, 0, 0, 0.0);
    ASSERT_GT(e.samples, 0);
    const double speed = forward ? e.vx : e.vy;
    EXPECT_GT(speed * pull, 0.0) << "force at t = " << f.t;
    EXPECT_GT(mean_of(log, forward ? "fb_vx" : "fb_vy", t0, t1) * pull, 0.0) << "at " << f.t;
    const double t_end = std::min(t1 + 3.2, sc.duration);
    const SegmentError after =
        tracking_error(log, t_end - 2 * sc.controller.step_duration - 0.2, t_end, 0, 0, 0, 0.0);
    EXPECT_LT(std::abs(forward ? after.vx : after.vy), 0.5 * std::abs(speed)) << "at " << f.t;
  }
}

// Safe swing paths (issue 17 §3): sideways and turning commands at the limits, combined, and
// their sign changes (each segment `seg` s; the command limiter's rates shape the changes). Along
// every swing the swing sole (the controller's reference that the full robot's IK follows) stays
// at least 1 cm from the stance sole in the ground plane, and no two footprints overlap.
inline Scenario swing_sweep_scenario(const WalkingControllerSettings& cs, double seg) {
  const double vy = cs.velocity_limits.vy, wz = cs.velocity_limits.wz;
  Scenario sc;
  sc.name = "swing_sweep";
  sc.controller = cs;
  const double cmds[][3] = {{0, vy, 0},   {0, -vy, 0},  {0, 0, wz},  {0, 0, -wz},
                            {0, vy, -wz}, {0, -vy, wz}, {0.1, 0, wz}};
  double t = 0.0;
  for (const auto& c : cmds) {
    sc.commands.push_back(CommandSegment{t, c[0], c[1], c[2]});
    t += seg;
  }
  sc.duration = t;
  return sc;
}

TEST_P(PlantClosedLoop, SwingClearsTheStanceSoleSidewaysAndTurning) {
  const Scenario sc = swing_sweep_scenario(WalkingControllerSettings{}, GetParam().sweep_segment);
  const RunLog log = run(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  common_checks(sc, log);  // the clearance and overlap checks
  const SwingClearanceCheck sw = swing_clearance(log);
  EXPECT_GE(sw.swings, static_cast<int>(0.8 * sc.duration / sc.controller.step_duration));
  std::printf("[ swing    ] %s: min clearance %.4f m at t = %.2f s over %d swings\n",
              GetParam().name.c_str(), sw.min, sw.t, sw.swings);
}

// ClosedLoop driven from outside, one cycle at a time, with the command changed and a push added
// between cycles, gives the log of the scenario that schedules the same command segments and push.
TEST_P(PlantClosedLoop, SteppedCycleByCycleEqualsTheScenario) {
  const double T = 0.04, dur = GetParam().short_duration;
  const long k_change = 40, k_push = 60;  // 1.6 s, 2.4 s
  Scenario scheduled;
  scheduled.name = "stepped";
  scheduled.duration = dur;
  scheduled.commands = {CommandSegment{0.0, 0.08, 0.0, 0.0},
                        CommandSegment{k_change * T, 0.0, 0.02, 0.15}};
  scheduled.pushes = {Push{k_push * T, {4.0, 2.0, 0.0}, 0.0}};
  const RunLog want = run(scheduled);

  Scenario bare = scheduled;
  bare.commands = {CommandSegment{0.0, 0.0, 0.0, 0.0}};
  bare.pushes.clear();
  ClosedLoop loop(bare, GetParam().make(bare));
  loop.set_command(VelocityCommand{0.08, 0.0, 0.0});
  while (!loop.done()) {
    if (loop.cycles_run() == k_change) loop.set_command(VelocityCommand{0.0, 0.02, 0.15});
    if (loop.cycles_run() == k_push) loop.push_now({4.0, 2.0, 0.0});
    // A row per controller cycle at its start: k T until the push, then also the re-plans
    // inside a cycle of a plant with variable cycles (push_check_interval).
    const double t0 = loop.time();
    if (loop.cycles_run() <= k_push) EXPECT_EQ(t0, loop.cycles_run() * T);
    ASSERT_TRUE(loop.step());
    EXPECT_EQ(loop.last_row()[cpwalk::Col::t], t0);
  }
  EXPECT_FALSE(loop.step());
  const RunLog got = loop.finish();
  ASSERT_FALSE(want.fallen);
  expect_same_log(want, got);
  ASSERT_EQ(got.pushes.size(), 1u);
  EXPECT_NEAR(got.pushes[0].t, k_push * T, 1e-12);
}

}  // namespace cpwalk::testing
