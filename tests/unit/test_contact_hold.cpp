// Contact loss → hold (issue 14, docs/stabilizer.md "Contact loss"): WalkingController's
// stop_stepping() (back to standing, the counters go on, a new gait on request, no allocation),
// GaitClock::stop(), and the ContactHold state machine (loss after loss_time, put down, balanced
// for settle_time, lifted again, disabled, bad settings, no allocation; a ballistic flight is no
// lift with carried_acceleration).

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../common/allocation_counter.hpp"
#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"
#include "cpwalk/stabilizer/contact_hold.hpp"

using namespace cpwalk;

namespace {

// The ideal robot stepping in place from standing: `cycles` cycles, walk requested.
struct IdealLoop {
  WalkingControllerSettings settings;
  RobotDescription robot;
  WalkingController ctrl{settings, robot};
  LipmSimulator sim{robot, LipmSimSettings{}};
  long k = 0;

  const ControllerOutput& cycle(bool walk) {
    ControllerInput in = sim.measure();
    in.time = static_cast<double>(k++) * settings.sampling_time;
    in.command = {0.0, 0.0, 0.0};
    in.walk = walk;
    const ControllerOutput& out = ctrl.step(in);
    sim.advance(out, settings.sampling_time);
    return out;
  }
};

TEST(GaitClockStop, BackToStandingKeepsTheCounters) {
  GaitClock c(16);
  c.start_stepping(true);
  for (int j = 0; j < 16; ++j) c.advance();
  c.switch_support();
  c.advance();
  c.count_cycle();
  const long steps = c.step_id(), cycles = c.cycle();
  c.stop();
  EXPECT_FALSE(c.stepping());
  EXPECT_TRUE(c.ds());
  EXPECT_EQ(c.sample(), 0);
  EXPECT_EQ(c.late_wait(), 0);
  EXPECT_EQ(c.extend_wait(), 0);
  EXPECT_EQ(c.step_id(), steps);
  EXPECT_EQ(c.cycle(), cycles);
}

TEST(WalkingControllerStop, StandsThenStartsANewGaitOnRequest) {
  IdealLoop loop;
  const int ns = loop.settings.samples_per_step();
  for (int k = 0; k < 3 * ns + ns / 2; ++k) loop.cycle(true);  // mid-swing of the 3rd step
  ASSERT_EQ(loop.ctrl.output().mode, GaitMode::kStepping);
  ASSERT_NE(loop.ctrl.output().support, Support::kDouble);
  const long steps = loop.ctrl.output().step_index;
  loop.ctrl.stop_stepping();
  EXPECT_FALSE(loop.ctrl.stepping());
  // Walk still requested by the input: stop_stepping holds only until the input asks again, so
  // the caller asks for standing while it must hold.
  for (int k = 0; k < 2 * ns; ++k) {
    const ControllerOutput& o = loop.cycle(false);
    EXPECT_EQ(o.mode, GaitMode::kStanding);
    EXPECT_EQ(o.support, Support::kDouble);
    EXPECT_EQ(o.step_index, steps) << "no new footstep while standing";
    EXPECT_EQ(o.status, CycleStatus::kOk);
  }
  // The ideal robot, standing on the balance law, is at rest over the middle of its feet.
  const Vec2 mid =
      0.5 * (loop.sim.measure().left_foot.position() + loop.sim.measure().right_foot.position());
  const Vec2 cp = loop.sim.state().cp;
  EXPECT_LT((cp - mid).norm(), 0.02);
  // Requested again: a new gait, its double-support step first, then single support.
  const ControllerOutput& first = loop.cycle(true);
  EXPECT_EQ(first.mode, GaitMode::kStepping);
  EXPECT_EQ(first.support, Support::kDouble);
  EXPECT_EQ(first.step_index, steps + 1);
  bool single = false;
  for (int k = 0; k < 2 * ns; ++k) single = single || loop.cycle(true).support != Support::kDouble;
  EXPECT_TRUE(single);
  EXPECT_FALSE(loop.sim.state().fallen);
}

TEST(WalkingControllerStop, NothingWhenStandingAndNoAllocation) {
  IdealLoop a, b;
  for (int k = 0; k < 5; ++k) {
    a.cycle(false);
    b.ctrl.stop_stepping();  // standing: nothing
    b.cycle(false);
    EXPECT_EQ(a.ctrl.output().zmp_ref, b.ctrl.output().zmp_ref);
  }
  for (int k = 0; k < 40; ++k) a.cycle(true);
  const long before = allocation_count();
  a.ctrl.stop_stepping();
  for (int k = 0; k < 10; ++k) a.cycle(false);
  for (int k = 0; k < 40; ++k) a.cycle(true);
  EXPECT_EQ(allocation_count(), before);
}

// ---------------------------------------------------------------------------------- ContactHold

constexpr double kPeriod = 0.005, kWeight = 330.0;

ContactHoldInput standing(double f = 0.5 * kWeight) {
  ContactHoldInput in;
  in.left_force = in.right_force = f;
  const std::vector<Vec2> sole = RobotDescription{}.sole_polygon;
  in.support = hull_of(place_polygon(sole, Pose2{0.0, 0.1, 0.0}),
                       place_polygon(sole, Pose2{0.0, -0.1, 0.0}));
  return in;
}

int updates(double seconds) { return static_cast<int>(std::lround(seconds / kPeriod)); }

TEST(ContactHold, LossAfterLossTimeThenSettlesBalancedAndResumes) {
  const ContactHoldSettings s;
  const ContactMonitorSettings c;
  ContactHold h(s, c, kWeight, kPeriod);
  EXPECT_TRUE(h.stepping_allowed());
  for (int k = 0; k < 100; ++k) EXPECT_EQ(h.update(standing()), HoldState::kContact);
  ContactHoldInput air = standing(0.0);
  for (int k = 0; k < updates(c.loss_time) - 1; ++k)
    EXPECT_EQ(h.update(air), HoldState::kContact) << "not before loss_time";
  EXPECT_EQ(h.update(air), HoldState::kLifted);
  EXPECT_FALSE(h.stepping_allowed());
  EXPECT_EQ(h.losses(), 1);
  // One sole down is not "put down".
  ContactHoldInput one = standing();
  one.right_force = 0.0;
  for (int k = 0; k < 20; ++k) EXPECT_EQ(h.update(one), HoldState::kLifted);
  // Both down but unbalanced (CP outside the hull, then too fast, then too little load): waits.
  ContactHoldInput out = standing();
  out.cp = Vec2(0.2, 0.0);
  for (int k = 0; k < updates(1.0); ++k) EXPECT_EQ(h.update(out), HoldState::kSettling);
  ContactHoldInput fast = standing();
  fast.com_velocity = Vec2(0.0, 2.0 * s.max_com_velocity);
  for (int k = 0; k < updates(1.0); ++k) EXPECT_EQ(h.update(fast), HoldState::kSettling);
  ContactHoldInput light = standing(0.4 * s.min_load_fraction * kWeight);
  for (int k = 0; k < updates(1.0); ++k) EXPECT_EQ(h.update(light), HoldState::kSettling);
  // Balanced for settle_time: stepping again.
  int k = 0;
  while (h.update(standing()) == HoldState::kSettling && k < 1000) ++k;
  EXPECT_EQ(h.state(), HoldState::kContact);
  EXPECT_NEAR((k + 1) * kPeriod, s.settle_time, 1.5 * kPeriod);
  EXPECT_NEAR(h.resume_delay_max(), 3.0 + s.settle_time, 2 * kPeriod);  // from both soles down
  EXPECT_GT(h.held_time(), 3.0);
}

TEST(ContactHold, LiftedAgainWhileSettlingAndDisabled) {
  const ContactMonitorSettings c;
  ContactHold h(ContactHoldSettings{}, c, kWeight, kPeriod);
  for (int k = 0; k < updates(0.2); ++k) h.update(standing(0.0));
  h.update(standing());
  ASSERT_EQ(h.state(), HoldState::kSettling);
  for (int k = 0; k < updates(0.2); ++k) h.update(standing(0.0));
  EXPECT_EQ(h.state(), HoldState::kLifted);
  EXPECT_EQ(h.losses(), 1) << "one lift";
  ContactHoldSettings off;
  off.enabled = false;
  ContactHold d(off, c, kWeight, kPeriod);
  for (int k = 0; k < updates(1.0); ++k) EXPECT_EQ(d.update(standing(0.0)), HoldState::kContact);
  EXPECT_TRUE(d.contact().contact_lost) << "detected, not acted upon";
}

// contact_hold.carried_acceleration: both soles unloaded for loss_time are a lift only if the
// IMU's upward specific force since they unloaded averages at least the threshold. A ballistic
// flight between two steps (about 0, here -2 m/s^2 as measured in the misfiring sweep cell) is
// not held however long it lasts; carried (about g) it is, after loss_time as before; without
// the setting (0) the same flight is held.
ContactHoldInput unloaded(double specific_force) {
  ContactHoldInput in = standing(0.0);
  in.specific_force_z = specific_force;
  return in;
}

TEST(ContactHold, AFlightBetweenStepsIsNoLiftUnlessTheRobotIsCarried) {
  const ContactMonitorSettings c;
  ContactHoldSettings s;
  s.carried_acceleration = 4.9;
  ContactHold h(s, c, kWeight, kPeriod);
  for (int round = 0; round < 2; ++round) {
    for (int k = 0; k < updates(0.1); ++k) h.update(standing());
    for (int k = 0; k < updates(4.0 * c.loss_time); ++k)
      EXPECT_EQ(h.update(unloaded(-2.0)), HoldState::kContact) << "ballistic: no lift";
    EXPECT_TRUE(h.contact().contact_lost) << "unloaded for loss_time";
  }
  EXPECT_EQ(h.flights(), 2) << "one count per flight";
  EXPECT_EQ(h.losses(), 0);
  EXPECT_TRUE(std::isnan(h.unloaded_specific_force()) || h.unloaded_specific_force() < 0.0);
  // Landed, then carried: held after loss_time, as without the setting.
  for (int k = 0; k < updates(0.1); ++k) h.update(standing());
  EXPECT_TRUE(std::isnan(h.unloaded_specific_force())) << "reset by the landing";
  for (int k = 0; k < updates(c.loss_time) - 1; ++k)
    EXPECT_EQ(h.update(unloaded(9.81)), HoldState::kContact) << "not before loss_time";
  EXPECT_EQ(h.update(unloaded(9.81)), HoldState::kLifted);
  EXPECT_EQ(h.losses(), 1);
  EXPECT_NEAR(h.unloaded_specific_force(), 9.81, 1e-12);
  // Put down and lifted again while settling: carried, held again; a flight there is not.
  h.update(standing());
  ASSERT_EQ(h.state(), HoldState::kSettling);
  for (int k = 0; k < updates(2.0 * c.loss_time); ++k) h.update(unloaded(0.0));
  EXPECT_EQ(h.state(), HoldState::kSettling) << "ballistic while settling";
  for (int k = 0; k < updates(2.0 * c.loss_time); ++k) h.update(standing());
  for (int k = 0; k < updates(2.0 * c.loss_time); ++k) h.update(unloaded(9.81));
  EXPECT_EQ(h.state(), HoldState::kLifted);
  // Without the setting the ballistic flight is a lift.
  ContactHoldSettings force_only;
  force_only.carried_acceleration = 0.0;
  ContactHold old(force_only, c, kWeight, kPeriod);
  for (int k = 0; k < updates(2.0 * c.loss_time); ++k) old.update(unloaded(-2.0));
  EXPECT_EQ(old.state(), HoldState::kLifted);
  EXPECT_EQ(old.flights(), 0);
}

// The mean is over the whole unloaded time: a robot that starts ballistic and is then carried is
// held once the mean passes the threshold; a non-finite reading is counted as carried.
TEST(ContactHold, TheCarriedTestAveragesSinceTheSolesUnloadedAndNaNIsCarried) {
  const ContactMonitorSettings c;
  ContactHoldSettings s;
  s.carried_acceleration = 4.9;
  ContactHold h(s, c, kWeight, kPeriod);
  const int n = updates(c.loss_time);
  for (int k = 0; k < n; ++k) h.update(unloaded(0.0));
  int k = 0;
  while (h.update(unloaded(9.8)) == HoldState::kContact && k < 1000) ++k;
  EXPECT_EQ(h.state(), HoldState::kLifted);
  EXPECT_NEAR(k + 1, n, 1) << "the mean 9.8 k / (n + k) reaches 4.9 at k = n";
  ContactHold nan_imu(s, c, kWeight, kPeriod);
  for (int j = 0; j < n; ++j) nan_imu.update(unloaded(kNaN));
  EXPECT_EQ(nan_imu.state(), HoldState::kLifted) << "no IMU reading: the force-only rule";
}

TEST(ContactHold, NonFiniteIsUnloadedAndNothingAllocates) {
  ContactHold h(ContactHoldSettings{}, ContactMonitorSettings{}, kWeight, kPeriod);
  const ContactHoldInput bad = standing(kNaN);
  ContactHoldInput nan_cp = standing();
  nan_cp.cp = Vec2(kNaN, 0.0);
  const long before = allocation_count();
  for (int k = 0; k < updates(0.2); ++k) h.update(bad);
  EXPECT_EQ(h.state(), HoldState::kLifted);
  for (int k = 0; k < updates(1.0); ++k) EXPECT_NE(h.update(nan_cp), HoldState::kContact);
  EXPECT_EQ(allocation_count(), before);
}

TEST(ContactHold, BadSettingsNameTheField) {
  auto message = [](const ContactHoldSettings& s, const ContactMonitorSettings& c, double w) {
    try {
      ContactHold h(s, c, w, kPeriod);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ContactHoldSettings s;
  s.settle_time = -1.0;
  EXPECT_NE(message(s, {}, kWeight).find("mujoco.contact_hold.settle_time"), std::string::npos);
  s = {};
  s.max_com_velocity = kNaN;
  EXPECT_NE(message(s, {}, kWeight).find("contact_hold.max_com_velocity"), std::string::npos);
  s = {};
  s.carried_acceleration = -1.0;
  EXPECT_NE(message(s, {}, kWeight).find("contact_hold.carried_acceleration"), std::string::npos);
  ContactMonitorSettings c;
  c.off_force = 30.0;  // above on_force
  EXPECT_NE(message({}, c, kWeight).find("stabilizer.contact.off_force"), std::string::npos);
  EXPECT_NE(message({}, {}, 0.0).find("weight"), std::string::npos);
}

}  // namespace
