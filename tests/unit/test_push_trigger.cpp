// The full robot's push-trigger allowance (issue 14, docs/stabilizer.md "A push trigger relative
// to the measured state's normal deviation"): each cycle of the step converges to k times the RMS
// of its own errors (the known answer of the exponentially weighted mean square), the bins are
// independent (a touch-down transient in the first cycles of the step does not raise the trigger
// in the middle of the step), errors that triggered do not enter, k = 0 gives no allowance,
// standing has its own bin, non-finite errors are ignored, no allocation, settings errors name
// the field.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../common/allocation_counter.hpp"
#include "cpwalk/controller/push_recovery.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/stabilizer/push_trigger.hpp"

using namespace cpwalk;

namespace {

constexpr int kBins = 16;
constexpr double kStep = 0.64;

// Only the gain set: no initial deviation, no dead zone (the known answers below assume both 0).
PushTriggerSettings gain(double k) {
  PushTriggerSettings s;
  s.deviation_gain = k;
  s.initial_deviation = 0.0;
  s.dead_zone = 0.0;
  return s;
}

// `steps` steps whose errors are `first` in the first two cycles of the step and `rest` after.
void walk(PushTriggerAllowance& a, int steps, double first, double rest) {
  for (int n = 0; n < steps; ++n)
    for (int b = 0; b < kBins; ++b) a.update(b < 2 ? first : rest, b, false);
}

}  // namespace

TEST(PushTrigger, EachCycleOfTheStepConvergesToItsOwnDeviation) {
  PushTriggerAllowance a(gain(3.0), kBins, kStep);
  EXPECT_EQ(a.bins(), kBins);
  EXPECT_EQ(a.allowance(0), 0.0) << "initial_deviation 0";
  walk(a, 200, 0.012, 0.003);
  EXPECT_NEAR(a.deviation(0), 0.012, 1e-9);
  EXPECT_NEAR(a.deviation(1), 0.012, 1e-9);
  EXPECT_NEAR(a.deviation(8), 0.003, 1e-9);
  EXPECT_NEAR(a.allowance(0), 0.036, 1e-9);
  EXPECT_NEAR(a.allowance(kBins + 5), a.allowance(kBins - 1), 0.0) << "clamped to the last bin";
  EXPECT_EQ(a.deviation(-1), 0.0) << "standing: its own bin, never updated here";
}

TEST(PushTrigger, TheMeanSquareFollowsItsTimeConstant) {
  PushTriggerSettings s = gain(1.0);
  s.time_constant = 2.56;  // 4 steps: a = 0.25 per update
  PushTriggerAllowance a(s, kBins, kStep);
  a.update(0.02, 3, false);
  EXPECT_NEAR(a.deviation(3), std::sqrt(0.25) * 0.02, 1e-12);
  a.update(0.02, 3, false);
  EXPECT_NEAR(a.deviation(3), std::sqrt(1.0 - 0.75 * 0.75) * 0.02, 1e-12);
}

TEST(PushTrigger, ErrorsThatTriggeredDoNotEnter) {
  PushTriggerAllowance a(gain(3.0), kBins, kStep);
  walk(a, 50, 0.004, 0.004);
  const double before = a.deviation(5);
  a.update(0.08, 5, true);  // a push
  EXPECT_EQ(a.deviation(5), before);
  a.update(std::nan(""), 5, false);
  EXPECT_EQ(a.deviation(5), before);
}

TEST(PushTrigger, ZeroGainGivesNoAllowanceAndStandingHasItsOwnBin) {
  PushTriggerAllowance off(gain(0.0), kBins, kStep);
  walk(off, 20, 0.05, 0.05);
  EXPECT_EQ(off.allowance(0), 0.0);
  PushTriggerSettings s = gain(2.0);
  s.initial_deviation = 0.005;
  PushTriggerAllowance a(s, kBins, kStep);
  EXPECT_NEAR(a.allowance(-1), 0.01, 1e-15);
  for (int i = 0; i < 100; ++i) a.update(0.001, -1, false);
  EXPECT_NEAR(a.deviation(-1), 0.001, 1e-6);
  EXPECT_NEAR(a.deviation(0), 0.005, 1e-15) << "the stepping bins untouched";
}

// The dead zone d (issue 14, item 1: small pushes in the middle of the step): the allowance is
// k max(0, σ_b − d), so a bin whose deviation is under d keeps the fixed trigger (allowance 0)
// and a touch-down bin keeps k (σ_b − d). Known answer after convergence: σ = 12 mm in bins 0-1,
// 3 mm after; k = 3, d = 4 mm: 3 (12 − 4) = 24 mm and 0.
TEST(PushTrigger, TheDeadZoneKeepsTheFixedTriggerWhereTheDeviationIsSmall) {
  PushTriggerSettings s = gain(3.0);
  s.dead_zone = 0.004;
  PushTriggerAllowance a(s, kBins, kStep);
  walk(a, 200, 0.012, 0.003);
  EXPECT_NEAR(a.deviation(8), 0.003, 1e-9) << "the deviation itself is unchanged";
  EXPECT_NEAR(a.allowance(0), 3.0 * (0.012 - 0.004), 1e-9);
  EXPECT_EQ(a.allowance(8), 0.0) << "under the dead zone: the fixed trigger";
  s.dead_zone = 0.0;
  PushTriggerAllowance plain(s, kBins, kStep);
  walk(plain, 200, 0.012, 0.003);
  EXPECT_NEAR(plain.allowance(8), 0.009, 1e-9) << "d = 0: k sigma, as before";
}

// The touch-down cycles n: the allowance k σ_b only in bins b < n (the cycles after a
// touch-down), 0 in the others and standing. Known answer: n = 2, σ = 12 / 3 mm, k = 3.
TEST(PushTrigger, TheTouchdownCyclesLimitTheAllowanceToTheStartOfTheStep) {
  PushTriggerSettings s = gain(3.0);
  s.touchdown_cycles = 2;
  s.initial_deviation = 0.005;
  PushTriggerAllowance a(s, kBins, kStep);
  EXPECT_EQ(a.allowance(-1), 0.0) << "standing: the fixed trigger";
  walk(a, 200, 0.012, 0.003);
  EXPECT_NEAR(a.allowance(0), 0.036, 1e-9);
  EXPECT_NEAR(a.allowance(1), 0.036, 1e-9);
  EXPECT_EQ(a.allowance(2), 0.0);
  EXPECT_EQ(a.allowance(kBins - 1), 0.0);
  EXPECT_NEAR(a.deviation(8), 0.003, 1e-9) << "every bin still learns its deviation";
}

TEST(PushTrigger, NoAllocationInTheCycle) {
  PushTriggerAllowance a(gain(3.0), kBins, kStep);
  const long before = allocation_count();
  double sum = 0.0;
  for (int i = 0; i < 1000; ++i) {
    a.update(0.001 * (i % 7), i % (kBins + 2) - 1, i % 13 == 0);
    sum += a.allowance(i % kBins);
  }
  EXPECT_EQ(allocation_count(), before);
  EXPECT_GT(sum, 0.0);
}

TEST(PushTrigger, SettingsValidateNameTheField) {
  auto message = [](const PushTriggerSettings& s) {
    try {
      s.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PushTriggerSettings s;
  EXPECT_EQ(message(s), "");
  s.deviation_gain = -1.0;
  EXPECT_NE(message(s).find("push_trigger.deviation_gain"), std::string::npos) << message(s);
  s = PushTriggerSettings{};
  s.time_constant = std::nan("");
  EXPECT_NE(message(s).find("push_trigger.time_constant"), std::string::npos);
  s = PushTriggerSettings{};
  s.initial_deviation = 2.0;
  EXPECT_NE(message(s).find("push_trigger.initial_deviation"), std::string::npos);
  s = PushTriggerSettings{};
  s.dead_zone = -0.001;
  EXPECT_NE(message(s).find("push_trigger.dead_zone"), std::string::npos);
  s = PushTriggerSettings{};
  s.touchdown_cycles = -1;
  EXPECT_NE(message(s).find("push_trigger.touchdown_cycles"), std::string::npos);
  EXPECT_THROW(PushTriggerAllowance(PushTriggerSettings{}, 0, kStep), ConfigError);
  EXPECT_THROW(PushTriggerAllowance(PushTriggerSettings{}, kBins, 0.0), ConfigError);
}

// The controller's side (PushRecovery::measure with ControllerInput::push_trigger_allowance): an
// error above the fixed trigger but within the allowance does not trigger, above both it does; a
// negative or non-finite allowance is none.
TEST(PushTrigger, TheAllowanceRaisesTheControllersTrigger) {
  WalkingControllerSettings s;
  s.push_recovery_trigger = 0.01;
  PushRecovery r;
  r.predict(Vec2(0.0, 0.0), true);
  EXPECT_NEAR(r.measure(Vec2(0.015, 0.0), 1.0, s, 0.01), 0.015, 1e-15);
  EXPECT_FALSE(r.fresh(s));
  EXPECT_FALSE(r.active(true, 1.0));
  r.measure(Vec2(0.025, 0.0), 1.0, s, 0.01);
  EXPECT_TRUE(r.fresh(s));
  EXPECT_TRUE(r.active(true, 1.0 + s.push_recovery_time));
  PushRecovery n;
  n.predict(Vec2(0.0, 0.0), true);
  n.measure(Vec2(0.015, 0.0), 1.0, s, std::nan(""));
  EXPECT_TRUE(n.fresh(s)) << "a non-finite allowance is none";
  n.measure(Vec2(0.015, 0.0), 2.0, s, -1.0);
  EXPECT_TRUE(n.active(true, 2.0)) << "a negative allowance is none";
}
