// The ZMP compensator on the full robot (issue 4): the horizontal force the sole contacts do not
// explain of the estimated CoM's momentum change, averaged over a stride, is the force the robot
// feels; the compensator turns it into feedback velocities. guidance_mujoco.yaml: under sustained
// pulls the robot walks at the speed the gains predict for the force it feels, comes back to
// stepping in place within 3 s after each, turns under a torque and stops when it ends, and does
// not drift without a force.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../scenario/interaction_checks.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

Scenario shipped(const std::string& name) {
  return load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// Mean of a column over the whole strides (2 T_sp) that end at t1 and start after t0: the felt
// force oscillates with the steps by tens of newtons, a stride cancels that.
double stride_mean(const RunLog& log, const Scenario& sc, const std::string& c, double t0,
                   double t1) {
  const double stride = 2 * sc.controller.step_duration;
  const int n = static_cast<int>(std::floor((t1 - t0) / stride + 1e-9));
  return mean_of(log, c, t1 - n * stride - 1e-9, t1 - 1e-9);
}

// The height of the hands (the CoM of the hand bodies, where the scenario's forces act) above the
// floor at the initial keyframe: a horizontal force F there moves the CoP by F h/(m g), which a
// ZMP error reads as F h/z_c (the measure; the full robot's force balance reads F, 5 %
// below it).
double hand_height(const Scenario& sc) {
  char err[1000] = "";
  mjModel* m = mj_loadXML(mujoco::default_model_path().c_str(), nullptr, err, sizeof err);
  if (!m) return NAN;
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, sc.mujoco.keyframe.c_str()));
  mj_forward(m, d);
  const int l = mj_name2id(m, mjOBJ_BODY, "l_hand"), r = mj_name2id(m, mjOBJ_BODY, "r_hand");
  const double h = 0.5 * (d->xipos[3 * l + 2] + d->xipos[3 * r + 2]);
  mj_deleteData(d);
  mj_deleteModel(m);
  return h;
}

TEST(MujocoCompensator, GuidanceFollowsThePullsAndTorquesAtTheFeltForcesSpeed) {
  const Scenario sc = shipped("guidance_mujoco");
  ASSERT_TRUE(sc.compensator.enabled);
  ASSERT_FALSE(sc.admittance.enabled);
  ASSERT_GE(sc.forces.size(), 5u);
  const RobotDescription robot =
      load_robot_description_file(std::string(CPWALK_SOURCE_DIR) + "/models/icub_like/robot.yaml");
  const double h_over_zc = hand_height(sc) / robot.com_height;
  ASSERT_GT(h_over_zc, 1.0);
  ASSERT_LT(h_over_zc, 1.5);
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  const CompensatorSettings& c = sc.compensator;
  for (const ExternalForce& f : sc.forces) {
    const bool yaw = f.torque[2] != 0.0, forward = !yaw && f.force[0] != 0.0;
    const double amount = yaw ? f.torque[2] : forward ? f.force[0] : f.force[1];
    const double t0 = f.t + 0.5 * f.duration, t1 = f.t + f.duration;
    // The force it feels (stride-averaged over the second half of the force) changes from what
    // it felt over the two strides before by the physical force: F h/z_c within 20 % for a pull
    // at the hands (the force balance reads F: h/z_c = 1.05), the torque itself about the
    // vertical.
    const char* felt_col = yaw ? "felt_mz" : forward ? "felt_fx" : "felt_fy";
    const double felt = stride_mean(log, sc, felt_col, t0, t1);
    const double before =
        stride_mean(log, sc, felt_col, f.t - 4 * sc.controller.step_duration, f.t);
    const double physical = yaw ? amount : amount * h_over_zc;
    const SegmentError e = tracking_error(log, t0, t1, 0, 0, 0, 0.0);
    ASSERT_GT(e.samples, 0);
    const double got = yaw ? e.wz : forward ? e.vx : e.vy;
    EXPECT_NEAR(felt - before, physical, 0.2 * std::abs(physical)) << "force at t = " << f.t;
    // The steady state the gains predict for that force (DC gain, dead-zone), well outside the
    // dead-zone (sideways too: 0.03 m/s).
    const double want = yaw ? dead_zone(c.yaw_gain / c.yaw_rate * felt, c.yaw_dead_zone)
                            : dead_zone(c.gain / c.rate * felt, c.dead_zone);
    ASSERT_GT(std::abs(want), 0.025) << "force at t = " << f.t << ": too close to the dead-zone";
    const double fb = stride_mean(log, sc, yaw ? "fb_wz" : forward ? "fb_vx" : "fb_vy", t0, t1);
    EXPECT_NEAR(fb, want, 0.1 * std::abs(want)) << "force at t = " << f.t;
    // The robot walks (or turns) at that speed within 25%, stride-averaged, forward, sideways
    // and in yaw.
    EXPECT_NEAR(got, want, 0.25 * std::abs(want)) << "force at t = " << f.t;
    EXPECT_GT(got * amount, 0.0) << "force at t = " << f.t;
    // Back to stepping in place within 3 s of the end of the force.
    const SegmentError after = tracking_error(log, t1 + 3.0 - 2 * sc.controller.step_duration,
                                              t1 + 3.0 + 0.2, 0, 0, 0, 0.0);
    EXPECT_LT(std::hypot(after.vx, after.vy), 0.02) << "force at t = " << f.t;
    EXPECT_LT(std::abs(after.wz), 0.02) << "force at t = " << f.t;
  }
  // The sum column is the feedforward command plus the feedback plus the velocity integral's
  // correction (0 when it is off; the guided speeds stay inside the command limits).
  const auto cmd = log.column("cmd_vx"), fbx = log.column("fb_vx"), sum = log.column("cmd_sum_vx"),
             vint = log.column("vint_vx");
  for (std::size_t k = 0; k < cmd.size(); ++k) EXPECT_DOUBLE_EQ(sum[k], cmd[k] + fbx[k] + vint[k]);
}

TEST(MujocoCompensator, NoForceNoDrift) {
  Scenario sc = shipped("guidance_mujoco");
  sc.forces.clear();
  sc.duration = 24.0;
  // 20 s from the closing of the loop: the feedback stays exactly zero (inside the dead-zone)
  // and the stride-averaged CoM moves less than 5 cm.
  expect_no_drift(mujoco::run_scenario_mujoco(sc), sc, sc.compensator.enable_time);
}

TEST(MujocoCompensator, WalkingIsNotFeltAsAForce) {
  // The first integration fed the compensator the measured ZMP minus its reference: the full
  // robot's own walking errors read as a forward force and ran the command to its limit. Felt as
  // the force the contacts do not explain (Newton), walking at 0.05 m/s reads 0.00 N on average
  // (stride-averaged, at most ±2 N when the average's ends fall on a touch-down), inside the
  // dead-zone.
  Scenario sc = shipped("guidance_mujoco");
  sc.forces.clear();
  sc.duration = 20.0;
  sc.commands = {CommandSegment{0.0, 0.05, 0.0, 0.0}};
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  const auto t = log.column("t"), fbx = log.column("fb_vx"), fby = log.column("fb_vy"),
             fbw = log.column("fb_wz");
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_LT(std::abs(fbx[k]), sc.compensator.dead_zone) << t[k];
    EXPECT_LT(std::abs(fby[k]), sc.compensator.dead_zone) << t[k];
    EXPECT_LT(std::abs(fbw[k]), sc.compensator.yaw_dead_zone) << t[k];
  }
  const SegmentError e = tracking_error(log, 6.0, 20.0, 0.05, 0, 0, 0.0);
  EXPECT_LT(std::abs(e.vx), 0.02);
}

}  // namespace
