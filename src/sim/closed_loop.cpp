#include "cpwalk/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include "cpwalk/core/check.hpp"
#include "cpwalk/sim/lipm_plant.hpp"

namespace cpwalk {

namespace {

const Scenario& validated(const Scenario& sc) {
  sc.validate();
  return sc;
}

long cycles_in(double duration, double period) {
  return static_cast<long>(std::floor(duration / period + 1e-9));
}

}  // namespace

std::unique_ptr<Plant> make_lipm_plant(const Scenario& scenario) {
  return std::make_unique<LipmPlant>(validated(scenario));
}

ClosedLoop::ClosedLoop(const Scenario& scenario, std::unique_ptr<Plant> plant)
    : sc_(validated(scenario)),
      plant_(std::move(plant)),
      ctrl_(sc_.controller, plant_->robot()),
      compensator_(sc_.compensator, sc_.controller.velocity_limits, plant_->robot().mass,
                   plant_->robot().omega(), sc_.controller.sampling_time),
      admittance_(sc_.admittance, sc_.controller.velocity_limits, sc_.controller.sampling_time),
      period_(sc_.controller.sampling_time),
      cycles_(cycles_in(sc_.duration, period_)) {
  log_.columns = log_column_names(plant_->log_column_count());
  log_.data.reserve(static_cast<std::size_t>(cycles_) * log_.columns.size());
  cycle_us_.reserve(static_cast<std::size_t>(cycles_));
  log_.pushes = sc_.pushes;
  variable_ = plant_->supports_variable_period();
  ctrl_.set_variable_period(variable_);
}

void ClosedLoop::set_command(const VelocityCommand& command) { command_ = command; }

void ClosedLoop::set_duration(double seconds) {
  cycles_ = cycles_in(seconds > 0 ? seconds : sc_.duration, period_);
}

void ClosedLoop::push_now(const std::array<double, 3>& impulse, double duration) {
  Push p;
  p.t = time();
  p.impulse = impulse;
  p.duration = std::max(0.0, duration);
  plant_->add_push(p);
  log_.pushes.push_back(p);
}

void ClosedLoop::force_now(const ExternalForce& force) {
  ExternalForce f = force;
  f.t = time();
  plant_->add_force(f);
}

// Interaction (paper Fig. 2): feedback velocities added to the feedforward command.
VelocityCommand ClosedLoop::feedback(double t, const ControllerInput& in) {
  const InteractionSensing s = plant_->sense_interaction(t, in);
  VelocityCommand fb{0, 0, 0};
  if (sc_.compensator.enabled) {
    const VelocityCommand c = compensator_.update(t, s.zmp_error, s.moment);
    fb = VelocityCommand{fb.vx + c.vx, fb.vy + c.vy, fb.wz + c.wz};
  }
  if (sc_.admittance.enabled) {
    const VelocityCommand a = admittance_.update(s.hand_force, s.hand_moment);
    fb = VelocityCommand{fb.vx + a.vx, fb.vy + a.vy, fb.wz + a.wz};
  }
  return fb;
}

// The plant's command correction (the full robot's velocity integral) added to the command. With
// `mujoco.velocity_integral.beyond_limits` the command is limited first and the controller's
// limits are raised by the correction this cycle (command_limits_with_margin(): at most the step
// bounds' speeds), so that a command at its limit is still corrected; without, the controller
// limits the sum.
void ClosedLoop::add_correction(ControllerInput& in, const VelocityCommand& vc) const {
  if (sc_.mujoco.velocity_integral.beyond_limits) {
    const VelocityLimits& l = sc_.controller.velocity_limits;
    in.command = VelocityCommand{std::clamp(in.command.vx, -l.vx, l.vx),
                                 std::clamp(in.command.vy, -l.vy, l.vy),
                                 std::clamp(in.command.wz, -l.wz, l.wz)};
    in.command_limit_margin = VelocityCommand{std::abs(vc.vx), std::abs(vc.vy), std::abs(vc.wz)};
  }
  in.command = VelocityCommand{in.command.vx + vc.vx, in.command.vy + vc.vy, in.command.wz + vc.wz};
}

bool ClosedLoop::step() {
  if (done()) return false;
  const auto wall0 = std::chrono::steady_clock::now();
  const double t = time();
  ControllerInput in = plant_->measure(t, ctrl_.output());
  in.time = t;
  CommandSegment cmd = sc_.command_at(t);
  if (command_) cmd = CommandSegment{t, command_->vx, command_->vy, command_->wz};
  const VelocityCommand fb = feedback(t, in);
  in.command = VelocityCommand{cmd.vx + fb.vx, cmd.vy + fb.vy, cmd.wz + fb.wz};
  in.walk = walk_ ? *walk_ : t >= sc_.start_stepping - 1e-12;
  if (!plant_->stepping_allowed()) {  // lifted: stand (and hold), step again once balanced
    ctrl_.stop_stepping();
    in.walk = false;
  }
  add_correction(in, plant_->command_correction(in));
  const ControllerOutput& out = ctrl_.step(in);
  if (hook_) hook_(k_, t, ctrl_);
  double elapsed = period_;
  const PlantStep ps = advance_plant(in, out, elapsed);
  write_row(cmd, fb, in, out);
  count(in, out, ps, elapsed);
  ++k_;
  offset_ += elapsed - period_;  // 0 for every cycle of the control period
  wall_ += std::chrono::steady_clock::now() - wall0;
  return true;
}

PlantStep ClosedLoop::advance_plant(const ControllerInput& in, const ControllerOutput& out,
                                    double& elapsed) {
  // A plant with variable periods runs the period the controller asks (a touch-down off the
  // cycle grid) and ends the cycle early when a sub-cycle check sees a push (docs/formulation.md).
  elapsed = period_;
  if (!variable_) return plant_->advance(in, out);
  const double asked = out.cycle_period > 0.0 ? std::min(out.cycle_period, period_) : period_;
  const double check = sc_.controller.push_check_interval;
  if (asked == period_ && !(check > 0.0)) return plant_->advance(in, out);
  return plant_->advance_checked(in, out, asked, check, ctrl_, elapsed);
}

void ClosedLoop::count(const ControllerInput& in, const ControllerOutput& out, const PlantStep& ps,
                       double elapsed) {
  // ZMP reference against the support the controller assumed (the feet it was given).
  const RobotDescription& robot = plant_->robot();
  const Polygon2 lp = place_polygon(robot.sole_polygon, in.left_foot);
  const Polygon2 rp = place_polygon(robot.sole_polygon, in.right_foot);
  const Polygon2 poly = out.support == Support::kLeft    ? lp
                        : out.support == Support::kRight ? rp
                                                         : hull_of(lp, rp);
  log_.zmp_ref_max_outside = std::max(log_.zmp_ref_max_outside, distance_to(poly, out.zmp_ref));
  if (ps.touchdown) ++log_.steps;
  cycle_us_.push_back(out.total_us);
  if (out.command_saturated) ++log_.saturated_cycles;
  if (out.status == CycleStatus::kFallbackPreviousPlan ||
      out.status == CycleStatus::kFallbackCapture)
    ++log_.fallback_cycles;
  if (out.status == CycleStatus::kInvalidInput) ++log_.invalid_cycles;
  log_.duration_s = in.time + elapsed;
  if (ps.fallen) {
    fallen_ = log_.fallen = true;
    log_.fall_time = in.time + elapsed;
  }
}

void ClosedLoop::write_row(const CommandSegment& cmd, const VelocityCommand& fb,
                           const ControllerInput& in, const ControllerOutput& out) {
  LogRow& r = row_;
  r.clear();
  r.set(Col::t, in.time);
  r.set(Col::cmd_vx, cmd.vx);
  r.set(Col::cmd_vy, cmd.vy);
  r.set(Col::cmd_wz, cmd.wz);
  r.set(Col::zmp_ref_x, out.zmp_ref.x());
  r.set(Col::zmp_ref_y, out.zmp_ref.y());
  r.set(Col::next_x, out.landing.x);
  r.set(Col::next_y, out.landing.y);
  r.set(Col::next_yaw, out.landing.yaw);
  r.set(Col::cycle_us, out.total_us);
  r.set(Col::qp_status, std::max(static_cast<int>(out.orientation_status),
                                 static_cast<int>(out.translation_status)));
  r.set(Col::status, static_cast<int>(out.status));
  r.set(Col::mode, static_cast<int>(out.mode));
  r.set(Col::phase, out.phase);
  r.set(Col::step, static_cast<double>(out.step_index));
  r.set(Col::sat_vx, out.command.vx);
  r.set(Col::sat_vy, out.command.vy);
  r.set(Col::sat_wz, out.command.wz);
  r.set(Col::saturated, out.command_saturated ? 1.0 : 0.0);
  r.set(Col::com_ref_x, out.com_ref.x());
  r.set(Col::com_ref_y, out.com_ref.y());
  r.set(Col::cp_ref_x, out.cp_ref.x());
  r.set(Col::cp_ref_y, out.cp_ref.y());
  r.set(Col::yaw_ref, out.yaw_ref);
  r.set(Col::swing_x, out.swing.position.x());
  r.set(Col::swing_y, out.swing.position.y());
  r.set(Col::swing_z, out.swing.position.z());
  r.set(Col::swing_yaw, out.swing.yaw);
  r.set(Col::orientation_us, out.orientation_us);
  r.set(Col::translation_us, out.translation_us);
  r.set(Col::qp_iterations, out.translation_iterations);
  r.set(Col::active_constraints, out.active_constraints);
  r.set(Col::fb_vx, fb.vx);
  r.set(Col::fb_vy, fb.vy);
  r.set(Col::fb_wz, fb.wz);
  r.set(Col::cmd_sum_vx, in.command.vx);
  r.set(Col::cmd_sum_vy, in.command.vy);
  r.set(Col::cmd_sum_wz, in.command.wz);
  r.set(Col::cp_error, out.cp_error);
  r.set(Col::push_recovery, out.push_recovery ? 1.0 : 0.0);
  r.set(Col::step_extended, out.extended_cycles);
  r.set(Col::step_time_left, out.step_time_left);
  plant_->write_log(r);
  r.make_finite();  // never NaN in the log; a non-finite state is a fall
  log_.data.insert(log_.data.end(), r.data(), r.data() + log_.columns.size());
}

RunLog ClosedLoop::run() {
  while (step()) {
  }
  return finish();
}

RunLog ClosedLoop::finish() {
  const double wall = std::chrono::duration<double>(wall_).count();
  plant_->finish();
  log_.scenario = sc_.name;
  log_.sim = plant_->name();
  summarize_cycle_times(cycle_us_, log_);
  log_.real_time_factor = wall > 0 ? log_.duration_s / wall : 0.0;
  log_.sole_polygon = plant_->robot().sole_polygon;
  log_.step_duration = sc_.controller.step_duration;
  log_.sampling_time = period_;
  plant_->summarize(log_);
  return std::move(log_);
}

}  // namespace cpwalk
