#pragma once
// The full robot's candidate default of issue 14 (docs/stabilizer.md), one definition for the
// tests that run it: the measured state fed back with the stabilizer, S6 (touch-down from
// measured contact, step timing adaptation, swing clearance and landing speed), the velocity
// integral (settle_time 2.56 s), settling anchors and the relative push trigger with its dead
// zone. What each test adds on top (trusted anchors, the step accelerometer, …) it sets itself.

#include "cpwalk/settings/scenario.hpp"

namespace cpwalk::testing {

inline void apply_candidate(Scenario& sc) {
  sc.controller.contact_switch_window = 0.08;
  sc.controller.step_timing_adaptation = true;
  MujocoSimSettings& mj = sc.mujoco;
  mj.state_feedback_gain = 1.0;
  mj.estimation.fused = true;
  mj.estimation.settle_speed = 0.02;
  mj.push_trigger.deviation_gain = 3.0;
  mj.push_trigger.dead_zone = 0.003;
  mj.swing_clearance_slope = 0.32;
  mj.swing_landing_speed = 0.1;
  mj.velocity_integral.gain = 1.0;
  mj.velocity_integral.settle_time = 2.56;
  sc.stabilizer.enabled = true;
  sc.stabilizer.dcm_gain = 3.0;
  sc.stabilizer.ankle_admittance = 0.02;
}

/// The fixes of the stepping drift (docs/stabilizer.md, "The stance sole's motion under its
/// anchor"): a sole trusted after 0.04 s of unbroken load, the accelerometer read over each step.
inline void apply_trusted_anchors(Scenario& sc) {
  sc.mujoco.estimation.trust_time = 0.04;
  sc.mujoco.accelerometer_from_step = true;
}

}  // namespace cpwalk::testing
