// Measured touch-down (ControllerInput::swing_contact): a swing foot that carries load late in a
// step fixes the next footstep where it is without switching early; at the end of a step a foot
// not in contact yet holds the switch for at most late_touchdown_max_cycles; without a
// measurement the gait is time-driven. Also the validation of the touch-down settings.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/settings/plant_settings.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"

using namespace cpwalk;

namespace {

/// The ideal robot stepping in place, with the swing foot's contact given by the test.
struct Loop {
  explicit Loop(double early = 0.16, int late = 2, double switch_window = 0.0)
      : cs(settings(early, late, switch_window)) {}
  static WalkingControllerSettings settings(double early, int late, double switch_window) {
    WalkingControllerSettings s;
    s.early_touchdown_window = early;
    s.late_touchdown_max_cycles = late;
    s.contact_switch_window = switch_window;
    return s;
  }
  WalkingControllerSettings cs;
  RobotDescription robot;
  WalkingController ctrl{cs, robot};
  LipmSimulator sim{robot, LipmSimSettings{}};
  int k = 0;
  /// One cycle; `swing_foot` (if given) replaces the swing foot's measured pose.
  const ControllerOutput& cycle(SwingContact contact, const Pose2* swing_foot = nullptr) {
    ControllerInput in = sim.measure();
    in.time = k++ * cs.sampling_time;
    in.command = VelocityCommand{0.05, 0, 0};
    in.swing_contact = contact;
    const ControllerOutput& prev = ctrl.output();
    if (swing_foot && prev.support != Support::kDouble)
      (prev.support == Support::kLeft ? in.right_foot : in.left_foot) = *swing_foot;
    const ControllerOutput& out = ctrl.step(in);
    sim.advance(out, cs.sampling_time);
    return out;
  }
  /// Runs time-driven cycles until the next cycle is the `j`-th of a single-support step.
  void until_sample(int j) {
    const int n = cs.samples_per_step();
    for (int guard = 0; guard < 10 * n; ++guard) {
      const ControllerOutput& o = ctrl.output();
      if (o.mode == GaitMode::kStepping && o.support != Support::kDouble && o.step_index >= 3 &&
          std::lround(o.phase * n) == j - 1)
        return;
      cycle(SwingContact::kUnknown);
    }
    FAIL() << "sample " << j << " not reached";
  }
};

TEST(Touchdown, UnknownContactIsTimeDriven) {
  Loop a, b(0.0, 0);
  for (int i = 0; i < 80; ++i) {
    const ControllerOutput& oa = a.cycle(SwingContact::kUnknown);
    const ControllerOutput& ob = b.cycle(SwingContact::kUnknown);
    EXPECT_EQ(oa.step_index, ob.step_index);
    EXPECT_EQ(oa.zmp_ref, ob.zmp_ref);
    EXPECT_FALSE(oa.early_touchdown);
    EXPECT_EQ(oa.late_cycles, 0);
  }
}

TEST(Touchdown, EarlyLoadFixesTheNextFootstepWithoutSwitching) {
  Loop L;
  const int n = L.cs.samples_per_step();
  L.until_sample(n - 4);  // 4 samples (0.16 s) before touch-down: early touch-down from here
  const ControllerOutput before = L.ctrl.output();
  const Support stance = before.support;
  const long step = before.step_index;
  const Pose2 landed{before.landing.x - 0.012, before.landing.y + 0.006, before.landing.yaw + 0.02};
  for (int i = n - 4; i < n; ++i) {
    const ControllerOutput& o = L.cycle(SwingContact::kLoaded, &landed);
    EXPECT_TRUE(o.early_touchdown) << i;
    EXPECT_EQ(o.support, stance) << "the support switches on time, not at the contact";
    EXPECT_EQ(o.step_index, step);
    EXPECT_NEAR(o.landing.x, landed.x, 1e-9) << i;
    EXPECT_NEAR(o.landing.y, landed.y, 1e-9) << i;
    EXPECT_NEAR(o.landing.yaw, landed.yaw, 1e-9) << i;
    EXPECT_EQ(o.status, CycleStatus::kOk);
  }
  const ControllerOutput& next = L.cycle(SwingContact::kLoaded, &landed);
  EXPECT_EQ(next.step_index, step + 1) << "the step ends at its planned time";
  EXPECT_NE(next.support, stance);
}

TEST(Touchdown, ALoadedFootInTheSwitchWindowBecomesTheStance) {
  // Touch-down from measured contact: the support switches to the foot that landed 2 cycles
  // early, the next step starts from where it is, and the plan stays a plan (status ok, finite).
  Loop L(0.16, 0, 0.12);
  const int n = L.cs.samples_per_step();
  L.until_sample(n - 2);
  const ControllerOutput before = L.ctrl.output();
  const Support stance = before.support;
  const long step = before.step_index;
  const Pose2 landed{before.landing.x - 0.01, before.landing.y, before.landing.yaw};
  const ControllerOutput& o = L.cycle(SwingContact::kLoaded, &landed);
  EXPECT_TRUE(o.contact_switch);
  EXPECT_EQ(o.step_index, step + 1);
  EXPECT_EQ(o.support, other_foot(stance));
  EXPECT_NEAR(o.stance_foot.x, landed.x, 1e-12);
  EXPECT_NEAR(o.stance_foot.y, landed.y, 1e-12);
  EXPECT_NEAR(o.phase, 0.0, 1e-12);
  EXPECT_EQ(o.status, CycleStatus::kOk);
  EXPECT_TRUE(std::isfinite(o.zmp_ref.x()) && std::isfinite(o.zmp_ref.y()));
  const ControllerOutput& next = L.cycle(SwingContact::kLoaded);
  EXPECT_FALSE(next.contact_switch) << "the new swing foot is far from its touch-down";
  EXPECT_EQ(next.step_index, step + 1);
}

TEST(Touchdown, LoadBeforeTheSwitchWindowIsIgnored) {
  Loop a(0.0, 0, 0.08), b(0.0, 0, 0.0);
  const int n = a.cs.samples_per_step();
  a.until_sample(n - 3);
  b.until_sample(n - 3);
  const ControllerOutput& oa = a.cycle(SwingContact::kLoaded);
  const ControllerOutput& ob = b.cycle(SwingContact::kLoaded);
  EXPECT_FALSE(oa.contact_switch);
  EXPECT_EQ(oa.step_index, ob.step_index);
  EXPECT_EQ(oa.zmp_ref, ob.zmp_ref) << "outside the window the plan rules";
}

TEST(Touchdown, LoadBeforeTheEarlyPhaseIsIgnored) {
  Loop L(0.16, 0);
  const int n = L.cs.samples_per_step();
  L.until_sample(n - 5);  // 0.2 s before touch-down
  const Pose2 elsewhere{L.ctrl.output().landing.x - 0.05, L.ctrl.output().landing.y, 0.0};
  const ControllerOutput& o = L.cycle(SwingContact::kLoaded, &elsewhere);
  EXPECT_FALSE(o.early_touchdown);
  EXPECT_GT(std::abs(o.landing.x - elsewhere.x), 0.01);
}

TEST(Touchdown, LateContactHoldsTheSwitchAtMostTheConfiguredCycles) {
  Loop L(0.0, 2);
  const int n = L.cs.samples_per_step();
  L.until_sample(n);  // the next cycle would start the next step
  const long step = L.ctrl.output().step_index;
  for (int hold = 1; hold <= 2; ++hold) {
    const ControllerOutput& o = L.cycle(SwingContact::kNoContact);
    EXPECT_EQ(o.step_index, step) << hold;
    EXPECT_EQ(o.late_cycles, hold);
    EXPECT_NEAR(o.phase, (n - 1.0) / n, 1e-12) << "the last sample of the step again";
    EXPECT_EQ(o.status, CycleStatus::kOk);
  }
  const ControllerOutput& o = L.cycle(SwingContact::kNoContact);
  EXPECT_EQ(o.step_index, step + 1) << "switched after the allowed wait";
  EXPECT_EQ(o.late_cycles, 0);
}

TEST(Touchdown, ContactEndsTheWait) {
  Loop L(0.0, 5);
  const int n = L.cs.samples_per_step();
  L.until_sample(n);
  const long step = L.ctrl.output().step_index;
  EXPECT_EQ(L.cycle(SwingContact::kNoContact).step_index, step);
  EXPECT_EQ(L.cycle(SwingContact::kTouching).step_index, step + 1);
}

TEST(Touchdown, OutOfRangeContactIsInvalidInput) {
  Loop L;
  L.until_sample(5);
  const ControllerOutput& o = L.cycle(static_cast<SwingContact>(7));
  EXPECT_EQ(o.status, CycleStatus::kInvalidInput);
  EXPECT_TRUE(std::isfinite(o.zmp_ref.x()) && std::isfinite(o.zmp_ref.y()));
}

TEST(Touchdown, MujocoTouchdownSettingsNameTheBadField) {
  auto error = [](auto set) {
    MujocoSimSettings s;
    set(s);
    try {
      s.validate();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.touchdown_descent_speed = -0.1;
            }).find("touchdown_descent_speed = -0.1"),
            std::string::npos);
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.touchdown_max_depth = 0.2;
            }).find("touchdown_max_depth = 0.2"),
            std::string::npos);
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.touchdown_load_fraction = std::numeric_limits<double>::quiet_NaN();
            }).find("touchdown_load_fraction = nan"),
            std::string::npos);
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.swing_clearance_slope = -0.3;
            }).find("swing_clearance_slope = -0.3"),
            std::string::npos);
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.swing_clearance_slope = std::numeric_limits<double>::quiet_NaN();
            }).find("swing_clearance_slope = nan"),
            std::string::npos);
  EXPECT_EQ(error([](MujocoSimSettings& s) { s.swing_clearance_slope = 0.3; }), "no error");
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.swing_landing_speed = -0.1;
            }).find("swing_landing_speed = -0.1"),
            std::string::npos);
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.swing_landing_speed = std::numeric_limits<double>::quiet_NaN();
            }).find("swing_landing_speed = nan"),
            std::string::npos);
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.swing_landing_speed = 3.0;
            }).find("swing_landing_speed = 3"),
            std::string::npos);
  EXPECT_EQ(error([](MujocoSimSettings& s) { s.swing_landing_speed = 0.1; }), "no error");
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.servo_ankle_velocity_lead = 2.5;
            }).find("servo_ankle_velocity_lead = 2.5"),
            std::string::npos);
  EXPECT_NE(error([](MujocoSimSettings& s) {
              s.servo_ankle_velocity_lead = std::numeric_limits<double>::quiet_NaN();
            }).find("servo_ankle_velocity_lead = nan"),
            std::string::npos);
  EXPECT_EQ(error([](MujocoSimSettings& s) { s.servo_ankle_velocity_lead = 0.5; }), "no error");
  EXPECT_EQ(error([](MujocoSimSettings&) {}), "no error");
}

TEST(Touchdown, ContactSwitchWindowIsValidated) {
  WalkingControllerSettings s;
  for (double w : {-0.04, 0.4, std::numeric_limits<double>::quiet_NaN()}) {
    s.contact_switch_window = w;
    try {
      s.validate();
      ADD_FAILURE() << w;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("contact_switch_window = "), std::string::npos)
          << e.what();
    }
  }
  s.contact_switch_window = 0.12;
  EXPECT_NO_THROW(s.validate());
}

// controller.push_recovery_max_width: in [0, 1] (up to step_bounds.max_width: no change).
TEST(Touchdown, PushRecoveryMaxWidthIsValidated) {
  WalkingControllerSettings s;
  for (double w : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    s.push_recovery_max_width = w;
    try {
      s.validate();
      ADD_FAILURE() << w;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("push_recovery_max_width = "), std::string::npos)
          << e.what();
    }
  }
  for (double w : {0.0, 0.1, s.step_bounds.max_width + 0.06}) {
    s.push_recovery_max_width = w;
    EXPECT_NO_THROW(s.validate()) << w;
  }
}

}  // namespace
