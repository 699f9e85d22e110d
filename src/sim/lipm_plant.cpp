#include "cpwalk/sim/lipm_plant.hpp"

#include "cpwalk/control/compensator.hpp"

namespace cpwalk {

LipmPlant::LipmPlant(const Scenario& sc)
    : robot_(sc.robot),
      settings_(sc.lipm),
      period_(sc.controller.sampling_time),
      last_period_(sc.controller.sampling_time),
      sim_(sc.robot, sc.lipm) {
  sim_.set_external_force(&LipmPlant::force_at, this);
  for (const Push& p : sc.pushes) add_push(p);
  for (const ExternalForce& f : sc.forces) add_force(f);
}

void LipmPlant::add_push(const Push& p) {
  pushes_.push_back(p);
  if (p.duration == 0.0) sim_.add_impulse(p.t, Vec2(p.impulse[0], p.impulse[1]));
}

void LipmPlant::add_force(const ExternalForce& f) { forces_.push_back(f); }

Vec2 LipmPlant::force_at(double t, const void* self) {
  return static_cast<const LipmPlant*>(self)->external_force(t);
}

// The force on the ideal robot's CoM equivalent to the pushes and forces at time t: a horizontal
// force at the hands (height h) moves the effective ZMP like h/z_c times that force at the CoM
// (plant_settings.hpp); any other target acts at the CoM.
Vec2 LipmPlant::external_force(double t) const {
  Vec2 f = Vec2::Zero();
  for (const Push& p : pushes_)
    if (p.duration > 0 && t >= p.t && t < p.t + p.duration)
      f += Vec2(p.impulse[0], p.impulse[1]) / p.duration;
  const double zc = robot_.com_height * settings_.com_height_scale;
  for (const ExternalForce& e : forces_)
    if (t >= e.t && t < e.t + e.duration)
      f += Vec2(e.force[0], e.force[1]) * (e.target == "hands" ? settings_.hand_height / zc : 1.0);
  return f;
}

ControllerInput LipmPlant::measure(double t, const ControllerOutput&) {
  ControllerInput in = sim_.measure();
  in.time = t;
  return in;
}

InteractionSensing LipmPlant::sense_interaction(double t, const ControllerInput& in) {
  // The ZMP error a position-controlled robot feels: its CoP (the simulator's ZMP) minus the
  // effective ZMP that explains the measured CP motion over the last cycle,
  //   ξ_k = e^{ωT} (ξ_{k−1} − p_eff) + p_eff  ⇒  p_eff = (ξ_k − e^{ωT} ξ_{k−1}) / (1 − e^{ωT}).
  // An external force F on the CoM gives p_cop − p_eff = F/(m ω²), as on the full robot.
  const double omega = robot_.omega();
  Vec2 felt_error = Vec2::Zero();  // world frame
  if (have_prev_) {
    const Vec2 xi0 = Vec2(prev_in_.com.x(), prev_in_.com.y()) + prev_in_.com_velocity / omega;
    const Vec2 xi1 = Vec2(in.com.x(), in.com.y()) + in.com_velocity / omega;
    felt_error = felt_zmp_error(prev_cop_, xi0, xi1, omega, last_period_);
  }
  // Ideal wrist sensors: the forces on the hands; the feet react every force's vertical torque.
  InteractionSensing s;
  const Mat2 Rt = rotation2(in.yaw).transpose();
  s.zmp_error = Rt * felt_error;
  Vec2 hand_force = Vec2::Zero();
  for (const ExternalForce& e : forces_)
    if (t >= e.t && t < e.t + e.duration) {
      s.moment += e.torque[2];
      if (e.target == "hands") {
        hand_force += Vec2(e.force[0], e.force[1]);
        s.hand_moment += e.torque[2];
      }
    }
  s.hand_force = Rt * hand_force;
  prev_in_ = in;
  return s;
}

PlantStep LipmPlant::advance(const ControllerInput& in, const ControllerOutput& out) {
  before_ = sim_.state();
  ext_force_ = external_force(in.time);
  support_ = out.support;
  sim_.advance(out, period_);
  prev_cop_ = sim_.state().zmp;
  have_prev_ = true;
  last_period_ = period_;
  return PlantStep{out.touchdown_at_cycle_end, sim_.state().fallen};
}

PlantStep LipmPlant::advance_checked(const ControllerInput& in, const ControllerOutput& out,
                                     double period, double check_interval,
                                     const WalkingController& ctrl, double& elapsed) {
  // Variable periods (plant.hpp): the cycle lasts `period`, or ends at the first check whose
  // true state departs from the plan (WalkingController::replan_due): no touch-down then.
  before_ = sim_.state();
  ext_force_ = external_force(in.time);
  support_ = out.support;
  sim_.begin_cycle(out, period);
  // The check reads the true state: with measurement faults the plan is made from another one,
  // so no check is made (they would depart by the fault, not by a push).
  const LipmSimSettings& f = settings_;
  const bool ideal = f.delay_cycles == 0 && f.noise_com_position == 0.0 &&
                     f.noise_com_velocity == 0.0 && f.noise_zmp == 0.0 && f.bias_com_x == 0.0 &&
                     f.bias_com_y == 0.0 && f.freeze_time < 0.0;
  const double chunk = check_interval > 0.0 && ideal ? check_interval : period;
  bool cut = false;
  elapsed = 0.0;
  while (!cut) {
    elapsed = sim_.advance_within(chunk);
    if (sim_.cycle_complete() || sim_.state().fallen) break;
    ControllerInput probe = sim_.true_input();
    probe.time = in.time + elapsed;
    probe.command = in.command;
    probe.walk = in.walk;
    cut = ctrl.replan_due(probe);
  }
  sim_.end_cycle(out, !cut);
  prev_cop_ = sim_.state().zmp;
  have_prev_ = true;
  last_period_ = elapsed;
  return PlantStep{!cut && out.touchdown_at_cycle_end, sim_.state().fallen};
}

void LipmPlant::write_log(LogRow& row) const {
  const LipmState& b = before_;
  const LipmState& st = sim_.state();
  const Vec2 vel = sim_.actual_omega() * (b.cp - b.com);
  row.set(Col::com_x, b.com.x());
  row.set(Col::com_y, b.com.y());
  row.set(Col::com_z, robot_.com_height * settings_.com_height_scale);
  row.set(Col::com_vx, vel.x());
  row.set(Col::com_vy, vel.y());
  row.set(Col::cp_x, b.cp.x());
  row.set(Col::cp_y, b.cp.y());
  row.set(Col::zmp_x, st.zmp.x());
  row.set(Col::zmp_y, st.zmp.y());
  row.set(Col::yaw, b.yaw);
  row.set(Col::yaw_rate, b.yaw_rate);
  row.set(Col::support, static_cast<double>(static_cast<int>(support_)));
  row.set(Col::lfoot_x, b.left_foot.x);
  row.set(Col::lfoot_y, b.left_foot.y);
  row.set(Col::lfoot_yaw, b.left_foot.yaw);
  row.set(Col::rfoot_x, b.right_foot.x);
  row.set(Col::rfoot_y, b.right_foot.y);
  row.set(Col::rfoot_yaw, b.right_foot.yaw);
  row.set(Col::fallen, st.fallen ? 1.0 : 0.0);
  row.set(Col::ext_fx, ext_force_.x());
  row.set(Col::ext_fy, ext_force_.y());
}

}  // namespace cpwalk
