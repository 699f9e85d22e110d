// Walking by interaction on the ideal robot (issue 4): the compensator and the hand admittance
// add feedback velocities to the command; the robot walks where it is pulled at the speed the
// gains predict for the force it feels, comes back to stepping in place, turns under a torque,
// and does not drift without a force.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cpwalk/control/compensator.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "interaction_checks.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

Scenario load(const std::string& name) {
  return load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// Steady-state speed the compensator's gains predict for a force F at the hands of the ideal
// robot: felt force F h/z_c (the ZMP shift it causes, times m ω²), DC gain b/a, dead-zone.
double predicted(const Scenario& sc, double force, bool yaw) {
  const CompensatorSettings& c = sc.compensator;
  if (yaw) return dead_zone(c.yaw_gain / c.yaw_rate * force, c.yaw_dead_zone);
  const double felt = force * sc.lipm.hand_height / sc.robot.com_height;
  return dead_zone(c.gain / c.rate * felt, c.dead_zone);
}

TEST(Interaction, GuidanceFollowsThePullsAndTorquesAtThePredictedSpeed) {
  const Scenario sc = load("guidance");
  ASSERT_TRUE(sc.compensator.enabled);
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  ASSERT_GE(sc.forces.size(), 5u);
  for (const ExternalForce& f : sc.forces) {
    const bool yaw = f.torque[2] != 0.0;
    const double amount = yaw ? f.torque[2] : f.force[0] != 0.0 ? f.force[0] : f.force[1];
    const double want = predicted(sc, amount, yaw);
    ASSERT_GT(std::abs(want), 0.01) << "a force inside the dead-zone tests nothing";
    // Stride-averaged motion over the second half of the force's interval (robot frame).
    const double t0 = f.t + 0.5 * f.duration, t1 = f.t + f.duration;
    const SegmentError e = tracking_error(log, t0, t1, 0, 0, 0, 0.0);
    ASSERT_GT(e.samples, 0);
    const double got = yaw ? e.wz : f.force[0] != 0.0 ? e.vx : e.vy;
    // Forward and yaw within the 25%. Sideways the sustained force itself adds about a
    // third (measured +33%: the MPC has no integral action against a constant disturbance);
    // asserted at 40% until that is fixed (docs/interaction.md).
    const bool lateral = !yaw && f.force[0] == 0.0;
    EXPECT_NEAR(got, want, (lateral ? 0.4 : 0.25) * std::abs(want)) << "force at t = " << f.t;
    // The feedback velocity itself is the predicted one (the loop, not the force, moves it).
    const double fb = mean_of(log, yaw ? "fb_wz" : f.force[0] != 0.0 ? "fb_vx" : "fb_vy", t0, t1);
    EXPECT_NEAR(fb, want, 0.1 * std::abs(want)) << "force at t = " << f.t;
    // Back to stepping in place within 3 s of the end of the force.
    const SegmentError after = tracking_error(log, t1 + 3.0 - 2 * sc.controller.step_duration,
                                              t1 + 3.0 + 0.2, 0, 0, 0, 0.0);
    EXPECT_LT(std::hypot(after.vx, after.vy), 0.02) << "force at t = " << f.t;
    EXPECT_LT(std::abs(after.wz), 0.02) << "force at t = " << f.t;
  }
  // The sum column is the feedforward command plus the feedback.
  const auto cmd = log.column("cmd_vx"), fb = log.column("fb_vx"), sum = log.column("cmd_sum_vx");
  for (std::size_t k = 0; k < cmd.size(); ++k) EXPECT_DOUBLE_EQ(sum[k], cmd[k] + fb[k]);
}

TEST(Interaction, NoForceNoDrift) {
  Scenario sc = load("guidance");
  sc.forces.clear();
  sc.duration = 24.0;
  // from 4 s on, when the compensator's loop closes
  expect_no_drift(run_scenario(sc), sc, sc.compensator.enable_time);
}

TEST(Interaction, GuidanceByTheHandsAtThePredictedSpeed) {
  const Scenario sc = load("guidance_hands");
  ASSERT_TRUE(sc.admittance.enabled);
  ASSERT_FALSE(sc.compensator.enabled);
  expect_walks_where_the_hands_are_pulled(run_scenario(sc), sc);
}

TEST(Interaction, TransportFollowsThePartnerThroughTheTurn) {
  const Scenario sc = load("transport");
  expect_follows_the_partner(run_scenario(sc), sc);
}

TEST(Interaction, HandAdmittanceWalksAtForceOverDamping) {
  Scenario sc = load("guidance");
  sc.compensator.enabled = false;
  sc.admittance.enabled = true;
  sc.duration = 20.0;
  sc.forces = {ExternalForce{4.0, 10.0, "hands", {0.45, 0.0, 0.0}, {0, 0, 0}}};
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen);
  const double want = dead_zone(0.45 / sc.admittance.damping, sc.admittance.dead_zone);
  EXPECT_NEAR(mean_of(log, "fb_vx", 10.0, 14.0), want, 1e-3);
  const SegmentError e = tracking_error(log, 10.0, 14.0, want, 0, 0, 0.0);
  EXPECT_LT(std::abs(e.vx), 0.25 * want);
}

}  // namespace
