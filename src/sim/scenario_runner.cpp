#include "cpwalk/sim/scenario_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "cpwalk/control/compensator.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"

namespace cpwalk {

std::vector<double> RunLog::column(const std::string& name) const {
  const int c = column_index(name);
  if (c < 0) throw std::out_of_range("log has no column " + name);
  std::vector<double> v(rows());
  for (std::size_t r = 0; r < v.size(); ++r) v[r] = data[r * columns.size() + c];
  return v;
}

int RunLog::column_index(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

const char* const kColumns[] = {
    "t", "cmd_vx", "cmd_vy", "cmd_wz", "com_x", "com_y", "com_z", "com_vx", "com_vy", "cp_x",
    "cp_y", "zmp_ref_x", "zmp_ref_y", "zmp_x", "zmp_y", "yaw", "yaw_rate", "support", "lfoot_x",
    "lfoot_y", "lfoot_yaw", "rfoot_x", "rfoot_y", "rfoot_yaw", "next_x", "next_y", "next_yaw",
    "cycle_us", "qp_status", "fallen",
    // beyond the required set
    "status", "mode", "phase", "step", "sat_vx", "sat_vy", "sat_wz", "saturated", "com_ref_x",
    "com_ref_y", "cp_ref_x", "cp_ref_y", "yaw_ref", "swing_x", "swing_y", "swing_z", "swing_yaw",
    "orientation_us", "translation_us", "qp_iterations", "active_constraints", "ext_fx", "ext_fy",
    // interaction (robot frame): feedback velocity (compensator + admittance), command + feedback
    "fb_vx", "fb_vy", "fb_wz", "cmd_sum_vx", "cmd_sum_vy", "cmd_sum_wz",
    // push recovery: CP against the last plan's prediction, recovery on, cycles the step waited
    "cp_error", "push_recovery", "step_extended"};

struct ForceSchedule {
  const Scenario* sc;
};

// The force on the ideal robot's CoM equivalent to the scenario's pushes and forces at time t:
// a horizontal force at the hands (height h) moves the effective ZMP like h/z_c times that force
// at the CoM (lipm_simulator_settings.hpp); any other target acts at the CoM.
Vec2 scenario_force(double t, const void* user) {
  const Scenario& sc = *static_cast<const ForceSchedule*>(user)->sc;
  Vec2 f = Vec2::Zero();
  for (const Push& p : sc.pushes)
    if (p.duration > 0 && t >= p.t && t < p.t + p.duration)
      f += Vec2(p.impulse[0], p.impulse[1]) / p.duration;
  const double zc = sc.robot.com_height * sc.lipm.com_height_scale;
  for (const ExternalForce& e : sc.forces)
    if (t >= e.t && t < e.t + e.duration)
      f += Vec2(e.force[0], e.force[1]) * (e.target == "hands" ? sc.lipm.hand_height / zc : 1.0);
  return f;
}

// Forces and vertical torque at time t on the hands only (what wrist sensors measure), and the
// vertical torque of every force (what the feet react).
struct Felt {
  Vec2 hand_force{0, 0};
  double hand_torque = 0.0, torque = 0.0;
};
Felt felt_at(const Scenario& sc, double t) {
  Felt f;
  for (const ExternalForce& e : sc.forces)
    if (t >= e.t && t < e.t + e.duration) {
      f.torque += e.torque[2];
      if (e.target == "hands") {
        f.hand_force += Vec2(e.force[0], e.force[1]);
        f.hand_torque += e.torque[2];
      }
    }
  return f;
}

}  // namespace

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

const std::vector<std::string>& run_log_columns() {
  static const std::vector<std::string> cols(std::begin(kColumns), std::end(kColumns));
  return cols;
}

void summarize_cycle_times(const std::vector<double>& cyc, RunLog& log) {
  log.cycle_us_median = percentile(cyc, 0.5);
  log.cycle_us_p99 = percentile(cyc, 0.99);
  log.cycle_us_max = cyc.empty() ? 0.0 : *std::max_element(cyc.begin(), cyc.end());
}

RunLog run_scenario(const Scenario& sc, const RunOptions& opt) {
  sc.validate();
  if (opt.sim != "lipm")
    fail_field("sim", "\"" + opt.sim + "\"", "\"lipm\" (the only simulator built in)");
  WalkingController ctrl(sc.controller, sc.robot);
  LipmSimulator sim(sc.robot, sc.lipm);
  ForceSchedule sched{&sc};
  sim.set_external_force(&scenario_force, &sched);
  for (const Push& p : sc.pushes)
    if (p.duration == 0.0) sim.add_impulse(p.t, Vec2(p.impulse[0], p.impulse[1]));

  RunLog log;
  log.columns = run_log_columns();
  const std::size_t nc = log.columns.size();
  const double T = sc.controller.sampling_time;
  const long cycles = static_cast<long>(std::floor(sc.duration / T + 1e-9));
  log.data.reserve(static_cast<std::size_t>(cycles) * nc);
  std::vector<double> cyc;
  cyc.reserve(cycles);
  std::vector<double> row(nc);
  // Interaction (paper Fig. 2): feedback velocities added to the feedforward command.
  const double omega_model = sc.robot.omega();
  Compensator compensator(sc.compensator, sc.controller.velocity_limits, sc.robot.mass, omega_model,
                          T);
  Admittance admittance(sc.admittance, sc.controller.velocity_limits, T);
  Vec2 felt_error = Vec2::Zero();  // world frame, from the previous cycle
  ControllerInput prev_in;
  Vec2 prev_cop = Vec2::Zero();
  bool have_prev = false;
  const auto wall0 = std::chrono::steady_clock::now();
  for (long k = 0; k < cycles; ++k) {
    const double t = k * T;
    ControllerInput in = sim.measure();
    in.time = t;
    const CommandSegment cmd = sc.command_at(t);
    // The ZMP error a position-controlled robot feels: its CoP (the simulator's ZMP) minus the
    // effective ZMP that explains the measured CP motion over the last cycle,
    //   ξ_k = e^{ωT} (ξ_{k−1} − p_eff) + p_eff  ⇒  p_eff = (ξ_k − e^{ωT} ξ_{k−1}) / (1 − e^{ωT}).
    // An external force F on the CoM gives p_cop − p_eff = F/(m ω²), as on the full robot.
    if (have_prev) {
      const Vec2 xi0 = Vec2(prev_in.com.x(), prev_in.com.y()) + prev_in.com_velocity / omega_model;
      const Vec2 xi1 = Vec2(in.com.x(), in.com.y()) + in.com_velocity / omega_model;
      felt_error = felt_zmp_error(prev_cop, xi0, xi1, omega_model, T);
    }
    const Mat2 Rt = rotation2(in.yaw).transpose();
    const Felt felt = felt_at(sc, t);
    VelocityCommand fb{0, 0, 0};
    if (sc.compensator.enabled) {
      const VelocityCommand c = compensator.update(t, Rt * felt_error, felt.torque);
      fb = VelocityCommand{fb.vx + c.vx, fb.vy + c.vy, fb.wz + c.wz};
    }
    if (sc.admittance.enabled) {
      const VelocityCommand a = admittance.update(Rt * felt.hand_force, felt.hand_torque);
      fb = VelocityCommand{fb.vx + a.vx, fb.vy + a.vy, fb.wz + a.wz};
    }
    in.command = VelocityCommand{cmd.vx + fb.vx, cmd.vy + fb.vy, cmd.wz + fb.wz};
    in.walk = t >= sc.start_stepping - 1e-12;
    const LipmState before = sim.state();
    const ControllerOutput& out = ctrl.step(in);
    if (opt.after_cycle) opt.after_cycle(k, t, ctrl);
    // ZMP reference against the support the controller assumed (the feet before this cycle).
    {
      const Polygon2 lp = place_polygon(sc.robot.sole_polygon, before.left_foot);
      const Polygon2 rp = place_polygon(sc.robot.sole_polygon, before.right_foot);
      const Polygon2 poly = out.support == Support::kLeft    ? lp
                            : out.support == Support::kRight ? rp
                                                             : hull_of(lp, rp);
      log.zmp_ref_max_outside = std::max(log.zmp_ref_max_outside, distance_to(poly, out.zmp_ref));
    }
    const Vec2 fext = scenario_force(t, &sched);
    sim.advance(out, T);
    const LipmState& st = sim.state();
    if (out.touchdown_at_cycle_end) ++log.steps;
    const Vec2 vel = sim.actual_omega() * (before.cp - before.com);
    double* r = row.data();
    int i = 0;
    auto put = [&](double v) { r[i++] = v; };
    put(t);
    put(cmd.vx);
    put(cmd.vy);
    put(cmd.wz);
    put(before.com.x());
    put(before.com.y());
    put(sc.robot.com_height * sc.lipm.com_height_scale);
    put(vel.x());
    put(vel.y());
    put(before.cp.x());
    put(before.cp.y());
    put(out.zmp_ref.x());
    put(out.zmp_ref.y());
    put(st.zmp.x());
    put(st.zmp.y());
    put(before.yaw);
    put(before.yaw_rate);
    put(static_cast<double>(static_cast<int>(out.support)));
    put(before.left_foot.x);
    put(before.left_foot.y);
    put(before.left_foot.yaw);
    put(before.right_foot.x);
    put(before.right_foot.y);
    put(before.right_foot.yaw);
    put(out.landing.x);
    put(out.landing.y);
    put(out.landing.yaw);
    put(out.total_us);
    put(std::max(static_cast<int>(out.orientation_status),
                 static_cast<int>(out.translation_status)));
    put(st.fallen ? 1.0 : 0.0);
    put(static_cast<int>(out.status));
    put(static_cast<int>(out.mode));
    put(out.phase);
    put(static_cast<double>(out.step_index));
    put(out.command.vx);
    put(out.command.vy);
    put(out.command.wz);
    put(out.command_saturated ? 1.0 : 0.0);
    put(out.com_ref.x());
    put(out.com_ref.y());
    put(out.cp_ref.x());
    put(out.cp_ref.y());
    put(out.yaw_ref);
    put(out.swing.position.x());
    put(out.swing.position.y());
    put(out.swing.position.z());
    put(out.swing.yaw);
    put(out.orientation_us);
    put(out.translation_us);
    put(out.translation_iterations);
    put(out.active_constraints);
    put(fext.x());
    put(fext.y());
    put(fb.vx);
    put(fb.vy);
    put(fb.wz);
    put(in.command.vx);
    put(in.command.vy);
    put(in.command.wz);
    put(out.cp_error);
    put(out.push_recovery ? 1.0 : 0.0);
    put(out.extended_cycles);
    prev_in = in;
    prev_cop = st.zmp;
    have_prev = true;
    log.data.insert(log.data.end(), row.begin(), row.end());
    cyc.push_back(out.total_us);
    if (out.command_saturated) ++log.saturated_cycles;
    if (out.status == CycleStatus::kFallbackPreviousPlan ||
        out.status == CycleStatus::kFallbackCapture)
      ++log.fallback_cycles;
    if (out.status == CycleStatus::kInvalidInput) ++log.invalid_cycles;
    log.duration_s = t + T;
    if (st.fallen) {
      log.fallen = true;
      log.fall_time = t + T;
      break;
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  log.scenario = sc.name;
  log.sim = opt.sim;
  summarize_cycle_times(cyc, log);
  log.real_time_factor = wall > 0 ? log.duration_s / wall : 0.0;
  log.sole_polygon = sc.robot.sole_polygon;
  log.step_duration = sc.controller.step_duration;
  log.sampling_time = T;
  log.pushes = sc.pushes;
  return log;
}

}  // namespace cpwalk
