// The full robot in closed loop (issue 3): the state estimator against the simulator's truth,
// standing and stepping in place and turning without falling with the measured ZMP inside the
// support polygon, determinism, and bad input (missing model, model without the expected names).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "../common/closed_loop_cases.hpp"
#include "../scenario/run_checks.hpp"
#include "../scenario/tracking_checks.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_plant.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"
#include "cpwalk/mujoco/state_estimator.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

std::string model_path() { return mujoco::default_model_path(); }

Scenario scenario(const std::string& yaml) { return parse_scenario(yaml, "test.yaml"); }

TEST(MujocoEstimator, MatchesTheSimulatorsTruth) {
  char err[1000] = "";
  mjModel* m = mj_loadXML(model_path().c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "walk_ready"));
  mj_forward(m, d);
  const int root = mj_name2id(m, mjOBJ_BODY, "pelvis");
  const int ls = mj_name2id(m, mjOBJ_SITE, "l_sole");
  mujoco::StateEstimator est(m);
  est.set_anchor(true, Pose2{d->site_xpos[3 * ls], d->site_xpos[3 * ls + 1], 0.0});
  for (int a = 0; a < m->nu; ++a) d->ctrl[a] = d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * a]]];
  const int torso = mj_name2id(m, mjOBJ_ACTUATOR, "torso_pitch");
  Vec3 prev(d->subtree_com[3 * root], d->subtree_com[3 * root + 1], d->subtree_com[3 * root + 2]);
  double worst_pos = 0, worst_vel = 0;
  for (int i = 1; i <= 1500; ++i) {
    d->ctrl[torso] = 0.1 * std::sin(2 * M_PI * d->time);  // sway the upper body
    mj_step(m, d);
    const Vec3 com(d->subtree_com[3 * root], d->subtree_com[3 * root + 1],
                   d->subtree_com[3 * root + 2]);
    const Vec3 vel = (com - prev) / m->opt.timestep;
    prev = com;
    if (i % 50 == 0) {
      const mujoco::EstimatedState& s = est.update(d);
      worst_pos = std::max(worst_pos, (s.com - com).norm());
      worst_vel = std::max(worst_vel, (s.com_velocity - vel).head<2>().norm());
      EXPECT_GT(s.left.normal_force + s.right.normal_force, 0.9 * 9.81 * 33.0);
      EXPECT_TRUE(s.zmp_valid);
    }
  }
  EXPECT_LT(worst_pos, 0.002) << "CoM estimate from encoders + IMU + stance foot";
  EXPECT_LT(worst_vel, 0.02);
  mj_deleteData(d);
  mj_deleteModel(m);
}

// Standing, stepping and turning in place: tests/mujoco/test_shipped_robots.cpp, over every
// shipped robot.

Scenario shipped(const std::string& name) {
  return load_scenario_file(std::string(CPWALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// The closed-loop tests shared with the ideal robot (tests/common/closed_loop_cases.hpp): Table I
// within 0.02 per segment, stop-and-go, the shipped pushes, the compensator's guidance
// (guidance_mujoco.yaml) and the cycle-by-cycle equivalence; the measured ZMP inside the
// support on the runs without external forces.
PlantCase mujoco_case() {
  PlantCase pc;
  pc.name = "mujoco";
  pc.make = [](const Scenario& sc) { return mujoco::make_mujoco_plant(sc); };
  pc.tracking = 0.02;
  pc.at_rest = 0.02;
  pc.guidance = "guidance_mujoco";
  pc.short_duration = 3.0;
  pc.extra_checks = [](const Scenario& sc, const RunLog& log) {
    if (!sc.pushes.empty() || !sc.forces.empty()) return;
    expect_measured_zmp_inside(log, 1e-3, 0.95);
    expect_measured_zmp_inside(log, 0.01, 1.0);
  };
  return pc;
}

INSTANTIATE_TEST_SUITE_P(Full, PlantClosedLoop, ::testing::Values(mujoco_case()),
                         [](const auto& info) { return info.param.name; });

TEST(MujocoClosedLoop, WalksForwardAtTheFastestSpeedFor20s) {
  // 0.22 m/s: the velocity limit, just under what the step bound allows (0.15 m per 0.64 s).
  const Scenario sc = shipped("walk_forward");
  ASSERT_GE(sc.duration, 20.0);
  ASSERT_NEAR(sc.commands[0].vx, sc.controller.velocity_limits.vx, 1e-12);
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_EQ(overlapping_cycles(log), 0);
  expect_measured_zmp_inside(log, 1e-3, 0.95);
  expect_measured_zmp_inside(log, 0.01, 1.0);
  const SegmentError e = tracking_error(log, 0.0, sc.duration, sc.commands[0].vx, 0, 0);
  EXPECT_LT(std::abs(e.vx), 0.02);
  EXPECT_LT(std::abs(e.vy), 0.02);
  EXPECT_LT(std::abs(e.wz), 0.02);
  // Late touch-down: a stance sole without contact is sent below the ground, never deeper than
  // mujoco.touchdown_max_depth.
  double deepest = 0.0;
  for (std::size_t k = 0; k < log.rows(); ++k)
    deepest = std::max(deepest, value(log, k, "stance_reach"));
  EXPECT_LE(deepest, sc.mujoco.touchdown_max_depth + 1e-12);
}

// Table I on the full robot with double support share `share`, swing apex `apex` (m) and
// MuJoCo's `integrator`.
Scenario transfer_table1(double share, double apex, const char* integrator = "model") {
  Scenario sc = shipped("table1");
  sc.controller.double_support_share = share;
  sc.controller.swing_apex = apex;
  sc.mujoco.integrator = integrator;
  return sc;
}

void expect_transfer_walks(const Scenario& sc) {
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << sc.controller.double_support_share << " " << sc.controller.swing_apex
                           << ": fell at " << log.fall_time;
  expect_measured_zmp_inside(log, 1e-3, 0.95);
  expect_measured_zmp_inside(log, 0.01, 1.0);
  expect_segments_tracked(sc, log, 0.02);
}

// Double support with a continuous ZMP transfer (docs/formulation.md, eqs. D1–D8) on the full
// robot: Table I within its tolerance (0.02 per segment), the measured ZMP inside the support,
// the ZMP reference moving from foot to foot by at most one transfer cycle's share of the step
// (plus 2 cm within a sole), the controller's support double for d cycles of every step. (The
// measured ZMP is not checked for continuity: its largest change between cycles is still more
// than twice the plan's, docs/formulation.md "The full robot's load transfer, eq. D8".)
TEST(MujocoClosedLoop, DoubleSupportTransferTracksTableI) {
  Scenario sc = shipped("table1");
  sc.controller.double_support_share = 0.25;
  ASSERT_GT(sc.mujoco.transfer.force_gain, 0.0) << "eq. D8 on by default";
  const int d = sc.controller.transfer_samples();
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_EQ(overlapping_cycles(log), 0);
  expect_measured_zmp_inside(log, 1e-3, 0.95);
  expect_measured_zmp_inside(log, 0.01, 1.0);
  expect_segments_tracked(sc, log, 0.02);
  double jump = 0.0, step = 0.0;
  int transfer = 0;
  for (std::size_t k = 1; k < log.rows(); ++k) {
    if (value(log, k, "mode") != 1.0 || value(log, k, "step") < 2.0) continue;
    jump = std::max(jump, std::hypot(value(log, k, "zmp_ref_x") - value(log, k - 1, "zmp_ref_x"),
                                     value(log, k, "zmp_ref_y") - value(log, k - 1, "zmp_ref_y")));
    step = std::max(step, (foot(log, k, true).position() - foot(log, k, false).position()).norm());
    transfer += static_cast<int>(value(log, k, "planned_support")) == 2;  // the controller's
  }
  EXPECT_LE(jump, step / d + 0.02);
  EXPECT_GT(transfer, 20 * d);
}

// Eq. D8 (mujoco.transfer, the force difference control in the transfer) makes the transfer
// robust to the swing apex: Table I at two cells of the grid of docs/formulation.md where it fell
// without it (share 0.25, apex 0.04 m: at 7.0 s; share 0.3, apex 0.032 m: at 5.5 s) walks at the
// default gain, the measured ZMP inside the support, tracked within the full robot's 0.02.
TEST(MujocoClosedLoop, DoubleSupportTransferHoldsAtHigherSwingApexes) {
  ASSERT_GT(Scenario{}.mujoco.transfer.force_gain, 0.0);
  expect_transfer_walks(transfer_table1(0.25, 0.04));
  expect_transfer_walks(transfer_table1(0.3, 0.032));
}

// The same on MuJoCo's Euler integrator (the physics decision, docs/mujoco.md): without eq. D8
// the test's cell (share 0.25, apex 0.028 m) falls at 5.2 s, and 20 of the grid's 21 runs fall.
TEST(MujocoClosedLoop, DoubleSupportTransferHoldsOnTheEulerIntegrator) {
  expect_transfer_walks(transfer_table1(0.25, 0.028, "Euler"));
}

// The transfer's continuity on the full robot (eq. D9, docs/formulation.md): over the walking
// cycles of `log` (from step 2), the largest change between consecutive cycles of the measured
// cycle-mean ZMP and of the plan's ZMP, and the largest share of the load the old stance sole
// still carries at the last cycle of a transfer (cycle means of the physics steps' forces are
// not logged; the row's forces are those of the cycle's last physics step).
struct TransferContinuity {
  double measured_jump = 0.0, planned_jump = 0.0, old_share = 0.0;
  int transfers = 0;
};

TransferContinuity transfer_continuity(const RunLog& log) {
  TransferContinuity c;
  int stance = -1;  // the single support's stance sole before the transfer (0 left, 1 right)
  for (std::size_t k = 1; k + 1 < log.rows(); ++k) {
    const int ps = static_cast<int>(value(log, k, "planned_support"));
    if (ps != 2) stance = ps;
    if (value(log, k, "mode") != 1.0 || value(log, k, "step") < 2.0 ||
        value(log, k - 1, "mode") != 1.0)
      continue;
    c.measured_jump = std::max(
        c.measured_jump, std::hypot(value(log, k, "zmp_avg_x") - value(log, k - 1, "zmp_avg_x"),
                                    value(log, k, "zmp_avg_y") - value(log, k - 1, "zmp_avg_y")));
    c.planned_jump = std::max(
        c.planned_jump, std::hypot(value(log, k, "zmp_ref_x") - value(log, k - 1, "zmp_ref_x"),
                                   value(log, k, "zmp_ref_y") - value(log, k - 1, "zmp_ref_y")));
    if (ps != 2 || stance < 0 || value(log, k + 1, "step") == value(log, k, "step")) continue;
    const double fl = value(log, k, "lfoot_fz"), fr = value(log, k, "rfoot_fz");
    c.old_share = std::max(c.old_share, (stance == 0 ? fl : fr) / std::max(1.0, fl + fr));
    ++c.transfers;
  }
  return c;
}

// Eq. D9 (mujoco.transfer.unload_height): the old stance sole is unloaded over the transfer, so
// the measured ZMP follows the plan's from foot to foot. Table I's first segment (8 s) at share
// 0.25: with h = 3 mm the old sole carries at most 30 % of the load at the transfer's last cycle
// and the measured cycle-mean ZMP changes by at most twice the plan's largest change per cycle;
// without it (h = 0, eq. D8 alone) the old sole lifts off loaded and the ZMP jumps (measured:
// 94 % and 0.127 m against the plan's 0.052 m, docs/formulation.md).
TEST(MujocoClosedLoop, DoubleSupportTransferUnloadsTheOldSoleBeforeItLifts) {
  Scenario sc = shipped("table1");
  sc.duration = 8.0;
  sc.controller.double_support_share = 0.25;
  sc.mujoco.transfer.unload_height = 0.003;
  const RunLog with = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(with.fallen) << "fell at " << with.fall_time;
  const TransferContinuity c = transfer_continuity(with);
  ASSERT_GT(c.transfers, 8);
  EXPECT_LE(c.old_share, 0.3);
  EXPECT_LE(c.measured_jump, 2.0 * c.planned_jump) << "plan " << c.planned_jump;
  sc.mujoco.transfer.unload_height = 0.0;
  const TransferContinuity off = transfer_continuity(mujoco::run_scenario_mujoco(sc));
  EXPECT_GT(off.old_share, 0.3) << "the property fails without eq. D9";
  EXPECT_GT(off.measured_jump, 2.0 * off.planned_jump);
}

TEST(MujocoClosedLoop, EarlyTouchdownHoldsTheFootAndFixesTheStep) {
  // With early touch-down on, the swing foot that carries load late in a step is reported as
  // such and the controller fixes the next footstep where it is (`early_touchdown`).
  Scenario sc = shipped("table1");
  sc.controller.early_touchdown_window = 0.16;
  sc.duration = 10.0;
  const RunLog log = mujoco::run_scenario_mujoco(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  int early = 0, loaded = 0;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    early += value(log, k, "early_touchdown") > 0.5;
    loaded +=
        static_cast<int>(value(log, k, "swing_contact")) == static_cast<int>(SwingContact::kLoaded);
    if (value(log, k, "early_touchdown") > 0.5) {
      EXPECT_GE(value(log, k, "phase"), 0.75 - 1e-9) << "0.16 s of a 0.64 s step";
      EXPECT_EQ(static_cast<int>(value(log, k, "swing_contact")),
                static_cast<int>(SwingContact::kLoaded));
    }
  }
  EXPECT_GT(loaded, 0);
  EXPECT_GT(early, 0) << "no early touch-down in 10 s of Table I";
}

TEST(MujocoClosedLoop, Deterministic) {
  const Scenario sc = scenario("duration: 2\n");
  const RunLog a = mujoco::run_scenario_mujoco(sc), b = mujoco::run_scenario_mujoco(sc);
  ASSERT_EQ(a.data.size(), b.data.size());
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    const std::string& c = a.columns[i % a.columns.size()];
    if (c == "cycle_us" || c == "orientation_us" || c == "translation_us" || c == "ik_us") continue;
    ASSERT_EQ(a.data[i], b.data[i]) << c;
  }
}

TEST(MujocoClosedLoop, BadModelIsAClearError) {
  Scenario sc = scenario("duration: 1\n");
  sc.mujoco.model = "/nonexistent/robot.xml";
  try {
    mujoco::run_scenario_mujoco(sc);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.xml"), std::string::npos);
  }
  // A valid MJCF that is not a walking robot: the missing names are reported.
  const std::string dir = std::string(CPWALK_BINARY_DIR) + "/mujoco_test_models";
  std::system(("mkdir -p " + dir).c_str());
  std::ofstream(dir + "/box.xml")
      << "<mujoco><worldbody><geom name='floor' type='plane' size='1 1 0.1'/>"
         "<body name='pelvis'><freejoint name='root'/><geom type='box' size='.1 .1 .1'/>"
         "</body></worldbody><keyframe><key name='walk_ready'/></keyframe></mujoco>";
  std::ofstream(dir + "/robot.yaml") << "mass: 8\n";
  sc.mujoco.model = dir + "/box.xml";
  try {
    mujoco::run_scenario_mujoco(sc);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a name that exists in the robot model"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(dir + "/broken.xml") << "<mujoco><worldbody><body name='x'>";
  sc.mujoco.model = dir + "/broken.xml";
  EXPECT_THROW(mujoco::run_scenario_mujoco(sc), ConfigError);
}

}  // namespace
