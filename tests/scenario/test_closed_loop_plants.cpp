// The closed-loop tests shared by both plants (tests/common/closed_loop_cases.hpp) on the ideal
// robot; the full robot runs the same bodies in tests/mujoco/test_closed_loop_mujoco.cpp.

#include <algorithm>
#include <memory>
#include <vector>

#include "../common/closed_loop_cases.hpp"
#include "cpwalk/sim/closed_loop.hpp"

using namespace cpwalk;
using namespace cpwalk::testing;

namespace {

PlantCase lipm_case() {
  PlantCase pc;
  pc.name = "lipm";
  pc.make = [](const Scenario& sc) { return make_lipm_plant(sc); };
  pc.tracking = 0.01;
  pc.at_rest = 0.02;
  pc.guidance = "guidance";
  pc.sweep_segment = 2.5;
  pc.extra_checks = [](const Scenario&, const RunLog& log) {
    EXPECT_LE(worst_outside(log, "zmp_ref"), 1e-6);
    EXPECT_EQ(log.fallback_cycles, 0);
  };
  return pc;
}

INSTANTIATE_TEST_SUITE_P(Ideal, PlantClosedLoop, ::testing::Values(lipm_case()),
                         [](const auto& info) { return info.param.name; });

// Where the keep-out binds (issue 17 §3): a stance narrower than two soles side by side
// (min_width 0.09 m < 0.072 m + the rotated sole's extent + the margin when turning). The landing
// steps respect |Δy| >= h(θ) of eq. (27a) (with the swing detour of eq. S2 where a path would
// still pass closer): no sample of any swing within 1 cm of the stance sole, no footprint overlap.
TEST(SafeSwing, NarrowStanceKeepsTheSolesApart) {
  WalkingControllerSettings cs;
  cs.step_bounds.min_width = 0.09;
  const Scenario sc = swing_sweep_scenario(cs, 2.5);
  const RunLog log = run_scenario(sc);
  ASSERT_FALSE(log.fallen) << "fell at " << log.fall_time;
  EXPECT_EQ(overlapping_cycles(log), 0);
  const SwingClearanceCheck sw = swing_clearance(log);
  EXPECT_GE(sw.min, 0.01) << "at t = " << sw.t;
  const StepBounds& b = cs.step_bounds;
  int bound = 0, steps = 0;
  for (std::size_t k = 1; k < log.rows(); ++k)
    for (bool left : {true, false}) {
      const Pose2 a = foot(log, k - 1, left), f = foot(log, k, left), s = foot(log, k, !left);
      if (std::abs(a.x - f.x) + std::abs(a.y - f.y) + std::abs(a.yaw - f.yaw) < 1e-12) continue;
      const double th = std::remainder(f.yaw - s.yaw, 2 * M_PI);
      const Vec2 d = rotation2(s.yaw).transpose() * (f.position() - s.position());
      const double h = lateral_keep_out(log.sole_polygon, th, b.sole_clearance, left);
      EXPECT_GE(left ? d.y() : -d.y(), std::max(b.min_width, h) - 1e-6)
          << "t " << value(log, k, "t");
      ++steps;
      if (h > b.min_width) ++bound;
    }
  EXPECT_GT(steps, 20);
  EXPECT_GT(bound, 5) << "the keep-out never bound: the test does not test it";
  std::printf(
      "[ swing    ] narrow stance: min clearance %.4f m, keep-out above min_width on %d "
      "of %d steps\n",
      sw.min, bound, steps);
}

// run_scenario is the thin wrapper of the same loop.
TEST(ClosedLoopWrapper, RunScenarioIsTheClosedLoopOnLipmPlant) {
  const Scenario sc = shipped_scenario("push_left");
  expect_same_log(run_scenario(sc), ClosedLoop(sc, make_lipm_plant(sc)).run());
}

TEST(ClosedLoopWrapper, SetDurationAndWalkBetweenCycles) {
  Scenario sc;
  sc.duration = 2.0;
  ClosedLoop loop(sc, make_lipm_plant(sc));
  loop.set_walk(false);
  loop.set_duration(1.0);
  const RunLog log = loop.run();
  EXPECT_EQ(log.rows(), 25u);
  for (double m : log.column("mode")) EXPECT_EQ(m, 0.0) << "stepping although not asked to";
}

// `mujoco.velocity_integral.beyond_limits` in the loop (ClosedLoop::add_correction): a plant whose
// command correction is a constant (the ideal robot's, delegated to, is zero). Off, the
// controller limits command plus correction, and a command at its limit is not corrected; on,
// the command is limited first and the correction passes the limit, up to the step bound's speed.
class CorrectedPlant final : public Plant {
 public:
  CorrectedPlant(const Scenario& sc, double vx) : lipm_(make_lipm_plant(sc)), vx_(vx) {}
  std::string name() const override { return "corrected lipm"; }
  const RobotDescription& robot() const override { return lipm_->robot(); }
  std::size_t log_column_count() const override { return lipm_->log_column_count(); }
  ControllerInput measure(double t, const ControllerOutput& last) override {
    return lipm_->measure(t, last);
  }
  InteractionSensing sense_interaction(double t, const ControllerInput& in) override {
    return lipm_->sense_interaction(t, in);
  }
  PlantStep advance(const ControllerInput& in, const ControllerOutput& out) override {
    return lipm_->advance(in, out);
  }
  void write_log(LogRow& row) const override { lipm_->write_log(row); }
  void add_push(const Push& push) override { lipm_->add_push(push); }
  void add_force(const ExternalForce& force) override { lipm_->add_force(force); }
  VelocityCommand command_correction(const ControllerInput&) override { return {vx_, 0, 0}; }

 private:
  std::unique_ptr<Plant> lipm_;
  double vx_;
};

double largest_applied_vx(const Scenario& sc, double correction) {
  const RunLog log = ClosedLoop(sc, std::make_unique<CorrectedPlant>(sc, correction)).run();
  const std::vector<double> v = log.column("sat_vx");
  return *std::max_element(v.begin(), v.end());
}

TEST(VelocityIntegralBeyondLimits, TheCorrectionPassesTheCommandLimitOnlyWhenOn) {
  Scenario sc;
  sc.duration = 2.0;
  const double limit = sc.controller.velocity_limits.vx;
  const StepBounds& b = sc.controller.step_bounds;
  const double bound = std::min(b.max_forward, b.max_backward) / sc.controller.step_duration;
  ASSERT_GT(bound, limit + 0.01);
  sc.commands = {CommandSegment{0.0, limit, 0.0, 0.0}};
  sc.mujoco.velocity_integral.beyond_limits = false;
  EXPECT_NEAR(largest_applied_vx(sc, 0.01), limit, 1e-12);  // off: clipped at the limit
  sc.mujoco.velocity_integral.beyond_limits = true;
  EXPECT_NEAR(largest_applied_vx(sc, 0.01), limit + 0.01, 1e-12);   // on: corrected
  EXPECT_NEAR(largest_applied_vx(sc, 0.5), bound, 1e-12);           // at most the step bound
  sc.commands = {CommandSegment{0.0, limit + 0.05, 0.0, 0.0}};      // a command over its limit
  EXPECT_NEAR(largest_applied_vx(sc, -0.01), limit - 0.01, 1e-12);  // is limited first
  EXPECT_NEAR(largest_applied_vx(sc, 0.0), limit, 1e-12);           // a zero correction: as off
}

}  // namespace
