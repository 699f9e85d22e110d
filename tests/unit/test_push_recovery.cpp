// Push recovery (WalkingControllerSettings::push_recovery_*, docs/formulation.md "Push
// recovery"): a measured CP that leaves the last plan's prediction by more than the trigger
// switches recovery on for push_recovery_time; in recovery the ZMP may use the whole sole, the
// landing is not frozen, and the last cycle of a step may wait for the swing foot (the step is
// extended) when that helps capture. On the ideal robot, with the standard stepping-in-place
// runs of the push sweep (step 6 = 3.84-4.48 s, a right-foot stance).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/settings/scenario.hpp"
#include "cpwalk/sim/scenario_runner.hpp"

using namespace cpwalk;

namespace {

constexpr double kStepStart = 3.84;  // step 6, a right-foot stance, stepping in place from t = 0
constexpr double kStepEnd = 4.48;

/// Stepping in place from t = 0 with one 0.05 s push.
Scenario stepping(double t_push, double jx, double jy, double duration = 8.0) {
  Scenario sc;
  // Fixed timing with the late step extension, the special case these tests are about, on
  // purpose (the step timing adaptation, the default, decides the timing instead; the case below
  // that switches it back on, and the push sweep tests).
  sc.controller.step_timing_adaptation = false;
  sc.name = "push_recovery_test";
  sc.duration = duration;
  sc.start_stepping = 0.0;
  sc.commands = {CommandSegment{0.0, 0.0, 0.0, 0.0}};
  if (jx != 0.0 || jy != 0.0) sc.pushes = {Push{t_push, {jx, jy, 0.0}, 0.05}};
  return sc;
}

std::size_t row_at(const std::vector<double>& t, double time) {
  return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), time - 1e-9) - t.begin());
}

/// The times of the touch-downs (the support column changes), s.
std::vector<double> switches(const RunLog& log) {
  const auto t = log.column("t"), support = log.column("support");
  std::vector<double> out;
  for (std::size_t k = 1; k < t.size(); ++k)
    if (support[k] != support[k - 1]) out.push_back(t[k]);
  return out;
}

TEST(PushRecovery, WithoutAPushThePredictionIsExactAndRecoveryStaysOff) {
  const Scenario sc = stepping(0.0, 0.0, 0.0, 10.0);
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen);
  const auto err = log.column("cp_error"), on = log.column("push_recovery");
  for (std::size_t k = 0; k < err.size(); ++k) {
    EXPECT_LT(err[k], 1e-9) << k;  // the ideal robot moves exactly as planned
    EXPECT_EQ(on[k], 0.0) << k;
  }
}

TEST(PushRecovery, APushSwitchesItOnForItsTimeAndTheZmpUsesTheWholeSole) {
  // 13 N·s forward in the middle of the step: the CP jumps by about J/(m ω) = 9 cm.
  const Scenario sc = stepping(4.1, 13.0, 0.0);
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen);
  const auto t = log.column("t"), err = log.column("cp_error"), on = log.column("push_recovery");
  const auto zx = log.column("zmp_ref_x"), zy = log.column("zmp_ref_y");
  const auto sup = log.column("support");
  const auto lx = log.column("lfoot_x"), ly = log.column("lfoot_y"), lw = log.column("lfoot_yaw");
  const auto rx = log.column("rfoot_x"), ry = log.column("rfoot_y"), rw = log.column("rfoot_yaw");
  const WalkingControllerSettings& cs = sc.controller;
  const std::size_t k0 = row_at(t, 4.12);  // the first cycle after the push started
  EXPECT_GT(err[k0], cs.push_recovery_trigger);
  for (std::size_t k = 0; k < k0; ++k) EXPECT_EQ(on[k], 0.0) << t[k];
  double last_on = -1.0, deepest = 0.0;
  for (std::size_t k = k0; k < t.size(); ++k) {
    if (on[k] != 0.0) last_on = t[k];
    if (sup[k] == static_cast<double>(Support::kDouble)) continue;
    const bool left = sup[k] == static_cast<double>(Support::kLeft);
    const Pose2 foot = left ? Pose2{lx[k], ly[k], lw[k]} : Pose2{rx[k], ry[k], rw[k]};
    const Polygon2 sole = place_polygon(sc.robot.sole_polygon, foot);
    const Vec2 z(zx[k], zy[k]);
    // Always inside the sole; outside recovery also inside the margin.
    const double inside = -edge_distance(sole, z);
    EXPECT_GT(inside, -1e-9) << t[k];
    if (on[k] == 0.0) EXPECT_GT(inside, cs.cop_margin - 1e-9) << t[k];
    if (on[k] != 0.0) deepest = std::max(deepest, cs.cop_margin - inside);
  }
  EXPECT_GT(deepest, 0.5 * sc.controller.cop_margin) << "the ZMP never used the sole's rim";
  // On from the detection until push_recovery_time after the last cycle that saw the push.
  EXPECT_GT(last_on, 4.12 + cs.push_recovery_time - 0.04 - 1e-9);
  EXPECT_LT(last_on, 4.16 + cs.push_recovery_time + 0.04 + 1e-9);
}

TEST(PushRecovery, ATriggerOfZeroSwitchesItOff) {
  Scenario sc = stepping(4.1, 8.0, 0.0);
  sc.controller.push_recovery_trigger = 0.0;
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen);
  for (double v : log.column("push_recovery")) EXPECT_EQ(v, 0.0);
  for (double v : log.column("step_extended")) EXPECT_EQ(v, 0.0);
  const auto err = log.column("cp_error");
  EXPECT_GT(*std::max_element(err.begin(), err.end()), 0.01);
}

TEST(PushRecovery, ALatePushExtendsTheStepAndIsSurvived) {
  // 20 N·s forward 0.053 s before the end of the step: the controller sees a quarter of it at its
  // last cycle of the step, when the swing foot can reach 6 cm farther; the step waits for the
  // foot (docs/sweep.md).
  const Scenario sc = stepping(kStepEnd - 0.053, 20.0, 0.0);
  Scenario fixed = sc;
  fixed.controller.step_extension_max = 0.0;
  const RunLog without = run_scenario(fixed);
  EXPECT_TRUE(without.fallen) << "the push does not need the extension";
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  const auto ext = log.column("step_extended");
  const double most = *std::max_element(ext.begin(), ext.end());
  EXPECT_GE(most, 1.0);
  EXPECT_LE(most, std::lround(sc.controller.step_extension_max / sc.controller.sampling_time));
  // The touch-down of the pushed step is `most` cycles late, the next steps last T_sp again.
  const std::vector<double> sw = switches(log);
  const auto it = std::find_if(sw.begin(), sw.end(), [](double x) { return x > kStepEnd - 0.01; });
  ASSERT_NE(it, sw.end());
  EXPECT_NEAR(*it, kStepEnd + most * sc.controller.sampling_time, 1e-6);
  ASSERT_NE(it + 1, sw.end());
  EXPECT_NEAR(*(it + 1) - *it, sc.controller.step_duration, 1e-6);
  // With the step timing adaptation (the default) the same push is survived too, its pushed step
  // lasting no longer than T_max.
  Scenario adapted = sc;
  adapted.controller.step_timing_adaptation = true;
  const RunLog alog = run_scenario(adapted);
  EXPECT_FALSE(alog.fallen) << "with the adaptation: fell at " << alog.fall_time;
  const auto ae = alog.column("step_extended");
  EXPECT_LE(*std::max_element(ae.begin(), ae.end()),
            std::lround(sc.controller.step_extension_max / sc.controller.sampling_time));
  // The swing foot stays above the ground until the late touch-down and moves continuously.
  const auto t = log.column("t"), sx = log.column("swing_x"), sz = log.column("swing_z");
  for (std::size_t k = row_at(t, kStepStart + 0.04); k < row_at(t, *it); ++k) {
    EXPECT_GE(sz[k], -1e-12) << t[k];
    if (k > 0) EXPECT_LT(std::abs(sx[k] - sx[k - 1]), 1.5 * 0.04 * 1.5 + 1e-9) << t[k];
  }
}

TEST(PushRecovery, ALatePushTowardsTheSwingSideDoesNotWait) {
  // Left, towards the swing foot: waiting would let the CP run farther out than the steps after
  // the landing can catch (the next step must go back to the right), so the step ends on time.
  // Towards the stance side a larger push (8 N·s: 5 N·s is detected only at the switch) makes it
  // wait: the CP stays over the stance foot.
  const RunLog left = run_scenario(stepping(kStepEnd - 0.053, 0.0, 5.0));
  ASSERT_FALSE(left.fallen);
  const auto t = left.column("t"), ext = left.column("step_extended");
  for (std::size_t k = row_at(t, kStepStart); k < row_at(t, kStepEnd + 0.2); ++k)
    EXPECT_EQ(ext[k], 0.0) << t[k];
  const RunLog right = run_scenario(stepping(kStepEnd - 0.053, 0.0, -8.0));
  ASSERT_FALSE(right.fallen);
  const auto e2 = right.column("step_extended");
  EXPECT_GE(*std::max_element(e2.begin(), e2.end()), 1.0);
}

TEST(PushRecovery, SettingsAreValidated) {
  const auto message = [](WalkingControllerSettings s) {
    try {
      s.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  WalkingControllerSettings s;
  s.push_recovery_trigger = -0.01;
  EXPECT_NE(message(s).find("push_recovery_trigger = -0.01"), std::string::npos) << message(s);
  s = WalkingControllerSettings{};
  s.push_recovery_time = std::nan("");
  EXPECT_NE(message(s).find("push_recovery_time"), std::string::npos) << message(s);
  s = WalkingControllerSettings{};
  s.step_extension_max = kMaxStepExtension + 0.1;
  EXPECT_NE(message(s).find("step_extension_max"), std::string::npos) << message(s);
  s.step_extension_max = -0.04;
  EXPECT_NE(message(s).find("step_extension_max"), std::string::npos) << message(s);
  s = WalkingControllerSettings{};
  s.step_time_min = -0.2;
  EXPECT_NE(message(s).find("step_time_min = -0.2"), std::string::npos) << message(s);
  s = WalkingControllerSettings{};
  s.step_timing_weight = std::nan("");
  EXPECT_NE(message(s).find("step_timing_weight"), std::string::npos) << message(s);
  EXPECT_EQ(message(WalkingControllerSettings{}), "");
}

}  // namespace
