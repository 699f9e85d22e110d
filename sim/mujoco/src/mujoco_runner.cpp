#include "cpwalk/mujoco/mujoco_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <random>

#include "cpwalk/control/compensator.hpp"
#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/data_paths.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/model/lipm.hpp"
#include "cpwalk/mujoco/hand_wrench.hpp"

namespace cpwalk::mujoco {

namespace fs = std::filesystem;

std::string default_model_path() {
  const std::string found = find_data_file("models/icub_like/icub_like.xml");
  return found.empty() ? std::string("models/icub_like/icub_like.xml") : found;
}

namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::unique_ptr<mjModel, ModelDeleter> load_model(const std::string& path) {
  if (!fs::exists(path)) fail_field("model", "\"" + path + "\"", "an existing MJCF file");
  char err[1000] = "";
  mjModel* m = nullptr;
  {
    // One load at a time: MuJoCo 2.2 does not document its XML loader as thread-safe, and a
    // sweep runs several closed loops in parallel threads.
    static std::mutex load_mutex;
    const std::lock_guard<std::mutex> lock(load_mutex);
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  }
  if (!m) fail_field("model", "\"" + path + "\"", std::string("a valid MJCF model (") + err + ")");
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

int require(const mjModel* m, int type, const std::string& name, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) fail_field(what, "\"" + name + "\"", "a name that exists in the robot model");
  return id;
}

// N: a sole above this normal force is in contact for the log (support, foot poses).
constexpr double kLoadedSoleForce = 1.0;

}  // namespace

RunLog run_scenario_mujoco(const Scenario& sc, const MujocoRunOptions& mo, const RunOptions& opt) {
  sc.validate();
  const MujocoSimSettings& rs = sc.mujoco;
  const std::string model_path = rs.model.empty() ? default_model_path() : rs.model;
  const std::string robot_path =
      rs.robot.empty() ? (fs::path(model_path).parent_path() / "robot.yaml").string() : rs.robot;
  StateEstimatorSettings est_settings = mo.estimator;
  est_settings.contact_threshold = rs.contact_threshold;
  auto model = load_model(model_path);
  mjModel* m = model.get();
  const RobotDescription robot = load_robot_description_file(robot_path);
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(m));
  mjData* d = data.get();
  const int key = require(m, mjOBJ_KEY, rs.keyframe, "keyframe");
  mj_resetDataKeyframe(m, d, key);
  mj_forward(m, d);

  const double T = sc.controller.sampling_time, dt = m->opt.timestep;
  const int steps_per_cycle = static_cast<int>(std::lround(T / dt));
  if (std::abs(steps_per_cycle * dt - T) > 1e-9)
    fail_field("controller.sampling_time", std::to_string(T),
               "a whole multiple of the model's time step (" + std::to_string(dt) + ")");
  const int ik_every = std::max(1, static_cast<int>(std::lround(rs.ik_period / dt)));
  const int push_body = require(m, mjOBJ_BODY, rs.push_body, "push_body");
  const int root = require(m, mjOBJ_BODY, est_settings.root_body, "root_body");
  const int lgeom = require(m, mjOBJ_GEOM, est_settings.left_sole_geom, "left_sole_geom");
  const int rgeom = require(m, mjOBJ_GEOM, est_settings.right_sole_geom, "right_sole_geom");
  const int floor = require(m, mjOBJ_GEOM, est_settings.floor_geom, "floor_geom");
  const int lsite = require(m, mjOBJ_SITE, est_settings.left_sole_site, "left_sole_site");
  const int rsite = require(m, mjOBJ_SITE, est_settings.right_sole_site, "right_sole_site");

  // Where each sustained force acts: `hands` split over both hand bodies, `com` on the root body,
  // any other target on the body of that name.
  const HandWrenchSettings hand_settings;
  const int lhand = require(m, mjOBJ_BODY, hand_settings.left_hand_body, "hand body"),
            rhand = require(m, mjOBJ_BODY, hand_settings.right_hand_body, "hand body");
  std::vector<int> force_body(sc.forces.size(), -1);
  for (std::size_t i = 0; i < sc.forces.size(); ++i) {
    const std::string& tg = sc.forces[i].target;
    if (tg == "com")
      force_body[i] = root;
    else if (tg != "hands") {
      force_body[i] = mj_name2id(m, mjOBJ_BODY, tg.c_str());
      if (force_body[i] < 0)
        fail_field("forces[" + std::to_string(i) + "].target", "\"" + tg + "\"",
                   "\"hands\", \"com\" or a body name of the robot model");
    }
  }
  // Interaction: the hands' external wrench from the wrist sensors drives the admittance.
  HandWrenchEstimator hand_wrench(m, hand_settings);
  Admittance admittance(sc.admittance, sc.controller.velocity_limits, T);
  Vec3 hand_force_sum = Vec3::Zero(), hand_force = Vec3::Zero();  // world; cycle sum and mean
  double hand_moment_sum = 0.0, hand_moment = 0.0;
  // ZMP compensator (paper Fig. 2): the previous cycle's mean horizontal contact force and
  // vertical moment of the contact forces, and the estimated CoM velocity at its start
  // (docs/interaction.md).
  Compensator compensator(sc.compensator, sc.controller.velocity_limits, robot.mass, robot.omega(),
                          T);
  Vec2 felt_contact_force = Vec2::Zero(), felt_com_velocity = Vec2::Zero();
  double felt_moment = 0.0, moment_sum = 0.0, moment_n = 0.0;

  WalkingController ctrl(sc.controller, robot);
  StateEstimator est(m, est_settings);
  WholeBodyIk ik(m, mo.ik);
  auto site_pose = [&](int s) {
    return Pose2{d->site_xpos[3 * s], d->site_xpos[3 * s + 1],
                 std::atan2(d->site_xmat[9 * s + 3], d->site_xmat[9 * s])};
  };
  est.set_anchor(true, site_pose(lsite));
  // Actuator → qpos address of its joint.
  std::vector<int> act_qadr(m->nu);
  for (int a = 0; a < m->nu; ++a) act_qadr[a] = m->jnt_qposadr[m->actuator_trnid[2 * a]];
  std::vector<double> qseed(d->qpos, d->qpos + m->nq);

  std::unique_ptr<VideoRenderer> video;
  Markers markers;
  if (!mo.video_path.empty()) {
    video = std::make_unique<VideoRenderer>(m, mo.video);
    video->open(mo.video_path);
  }
  const int frame_every = std::max(1, static_cast<int>(std::lround(1.0 / (mo.video.fps * dt))));

  RunLog log;
  log.columns = run_log_columns();
  for (const char* c :
       {"pelvis_z",     "ik_com_error",  "ik_foot_error",   "ik_us",        "planned_support",
        "com_est_x",    "com_est_y",     "lfoot_fz",        "rfoot_fz",     "torque_ratio",
        "torque_worst", "zmp_avg_x",     "zmp_avg_y",       "hand_fx",      "hand_fy",
        "hand_mz",      "swing_contact", "early_touchdown", "stance_reach", "felt_fx",
        "felt_fy",      "felt_mz"})
    log.columns.emplace_back(c);
  const std::size_t nc = log.columns.size();
  auto col = [&](const char* name) { return log.column_index(name); };
  const long cycles = static_cast<long>(std::floor(sc.duration / T + 1e-9));
  log.data.reserve(cycles * nc);
  std::vector<double> row(nc), cycle_us, ik_us;
  double ik_com_worst = 0.0, ik_foot_worst = 0.0;
  int ik_failures = 0;
  Pose2 lground = site_pose(lsite), rground = site_pose(rsite);
  Support prev_support = Support::kDouble;
  Vec3 com_prev(d->subtree_com[3 * root], d->subtree_com[3 * root + 1],
                d->subtree_com[3 * root + 2]);
  // The IK holds the CoM at the height of the initial keyframe (the robot's real one); the
  // controller plans with its description's com_height, which a model error can make differ.
  const double ik_com_height =
      com_prev.z() - std::min(d->site_xpos[3 * lsite + 2], d->site_xpos[3 * rsite + 2]);
  const auto wall0 = std::chrono::steady_clock::now();
  bool fallen = false;
  const double omega = robot.omega();
  Vec2 c_ref = Vec2::Zero(), xi_ref = Vec2::Zero();
  double yaw_ref = 0.0, yaw_rate_ref = 0.0;
  double bias_yaw = 0.0, bias_yaw_rate = 0.0;

  // Degraded estimate (mujoco.noise_com_velocity, delay_cycles, freeze_*; docs/faults.md): a
  // delay line of what the controller is given, allocated once.
  struct Measured {
    Vec3 com, com_velocity;
    double yaw, yaw_rate;
  };
  std::vector<Measured> delay_line(rs.delay_cycles + 1);
  int delay_head = 0;
  bool delay_primed = false;
  std::mt19937_64 noise_rng(rs.seed);
  std::normal_distribution<double> n01(0.0, 1.0);

  std::vector<double> setpoint(m->nu, 0.0);  // the last joint setpoints (servo feedforward)
  // kv/kp of each PD servo (gain kp, bias −kp q − kv q̇); 0 for a plain position servo.
  std::vector<double> servo_lead(m->nu, 0.0);
  for (int a = 0; a < m->nu; ++a) {
    const double kp = m->actuator_gainprm[mjNGAIN * a];
    const double kv = -m->actuator_biasprm[mjNBIAS * a + 2];
    if (kp > 0 && kv > 0) servo_lead[a] = kv / kp;
  }
  bool have_setpoint = false;
  bool swing_touching = false;  // the swing foot touched the ground at the last physics step …
  bool swing_loaded = false;    // … and carried its share of the weight
  bool swing_held = false;      // it landed early: held where it touched down until the switch
  SolePose swing_hold{Vec3::Zero(), 0.0}, last_swing_target{Vec3::Zero(), 0.0};
  double reach[2] = {0.0, 0.0};  // m, how far below the ground each stance sole is sent
  for (long k = 0; k < cycles && !fallen; ++k) {
    const double t = k * T;
    const EstimatedState& estimate = est.update(d);  // logged as it is
    EstimatedState es = estimate;                    // given to the controller (faults)
    {
      Measured now{es.com, es.com_velocity, es.yaw, es.yaw_rate};
      if (rs.noise_com_velocity > 0)
        now.com_velocity.head<2>() += rs.noise_com_velocity * Vec2(n01(noise_rng), n01(noise_rng));
      const bool frozen = rs.freeze_time >= 0 && t >= rs.freeze_time - 1e-9 &&
                          t < rs.freeze_time + rs.freeze_cycles * T - 1e-9;
      if (!delay_primed) {
        std::fill(delay_line.begin(), delay_line.end(), now);
        delay_primed = true;
      } else {
        const Measured last = delay_line[delay_head];
        delay_head = (delay_head + 1) % static_cast<int>(delay_line.size());
        delay_line[delay_head] = frozen ? last : now;
      }
      const Measured& used = delay_line[(delay_head + 1) % delay_line.size()];
      es.com = used.com;
      es.com_velocity = used.com_velocity;
      es.yaw = used.yaw;
      es.yaw_rate = used.yaw_rate;
    }
    // Blend the estimate with the controller's own reference for this instant.
    const Vec2 c_meas = es.com.head<2>();
    const Vec2 xi_meas = c_meas + es.com_velocity.head<2>() / omega;
    if (k == 0) {
      c_ref = c_meas;
      xi_ref = xi_meas;
    }
    const double L = rs.state_feedback_gain;
    const Vec2 c_hat = c_ref + L * (c_meas - c_ref), xi_hat = xi_ref + L * (xi_meas - xi_ref);
    ControllerInput in;
    in.time = t;
    in.com = Vec3(c_hat.x(), c_hat.y(), es.com.z());
    in.com_velocity = omega * (xi_hat - c_hat);
    if (k == 0) {
      yaw_ref = es.yaw;
      yaw_rate_ref = es.yaw_rate;
    }
    const double Ly = rs.yaw_feedback_gain;
    // The slowly varying part of the yaw error (a foot that slipped in yaw, compliance) is
    // estimated by a first-order filter and not fed back: the blend would otherwise turn a
    // constant offset into a yaw-rate drift of the plan (docs/mujoco.md).
    const double kb =
        rs.yaw_bias_time_constant > 0 ? std::min(1.0, T / rs.yaw_bias_time_constant) : 0.0;
    bias_yaw += kb * (wrap_angle(es.yaw - yaw_ref) - bias_yaw);
    bias_yaw_rate += kb * (es.yaw_rate - yaw_rate_ref - bias_yaw_rate);
    in.yaw = yaw_ref + Ly * (wrap_angle(es.yaw - yaw_ref) - bias_yaw);
    in.yaw_rate = yaw_rate_ref + Ly * (es.yaw_rate - yaw_rate_ref - bias_yaw_rate);
    in.left_foot = es.left_foot;
    in.right_foot = es.right_foot;
    const CommandSegment cmd = sc.command_at(t);
    // Admittance (paper Sec. III-B): the hands' wrench measured over the previous cycle, in the
    // robot frame (estimated yaw), to a velocity added to the feedforward command.
    VelocityCommand fb{0, 0, 0};
    const Vec2 hand_force_robot = rotation2(es.yaw).transpose() * hand_force.head<2>();
    const double hand_moment_used = hand_moment;
    if (sc.admittance.enabled) fb = admittance.update(hand_force_robot, hand_moment_used);
    // The felt force: the horizontal force the sole contacts do not explain of the estimated
    // CoM's momentum change over the last cycle (Newton; felt_force), in the robot frame. The
    // compensator takes it as the ZMP error it would cause at the CoM, F/(m ω²). (The contact
    // CoP minus the ZMP of the estimated CP motion, felt_zmp_error, reads each touch-down's
    // horizontal impulse as a force: docs/interaction.md.)
    const Vec2 felt_error =
        k > 0 ? Vec2(rotation2(es.yaw).transpose() *
                     felt_force(robot.mass, felt_com_velocity, es.com_velocity.head<2>(),
                                felt_contact_force, T) /
                     (robot.mass * omega * omega))
              : Vec2::Zero();
    const double felt_mz = k > 0 ? felt_moment : 0.0;
    if (sc.compensator.enabled) {
      const VelocityCommand c = compensator.update(t, felt_error, felt_mz);
      fb = VelocityCommand{fb.vx + c.vx, fb.vy + c.vy, fb.wz + c.wz};
    }
    felt_com_velocity = es.com_velocity.head<2>();
    in.command = VelocityCommand{cmd.vx + fb.vx, cmd.vy + fb.vy, cmd.wz + fb.wz};
    in.walk = t >= sc.start_stepping - 1e-12;
    // The swing foot's contact as the sole forces measure it (contact-triggered touch-down).
    const bool was_single =
        ctrl.output().mode == GaitMode::kStepping && prev_support != Support::kDouble;
    if (was_single)
      in.swing_contact = swing_loaded     ? SwingContact::kLoaded
                         : swing_touching ? SwingContact::kTouching
                                          : SwingContact::kNoContact;
    const long prev_step = ctrl.output().step_index;
    const ControllerOutput& out = ctrl.step(in);
    if (opt.after_cycle) opt.after_cycle(k, t, ctrl);
    if (out.step_index != prev_step && was_single) {
      // A step ended (on time, early or late): the foot that swung has landed.
      ++log.steps;
      const bool left_landed = prev_support == Support::kRight;
      markers.footsteps.push_back(FootstepMarker{left_landed ? lground : rground, left_landed});
    }
    if (out.step_index != prev_step) swing_held = false;
    if (out.support != prev_support && out.support != Support::kDouble)
      est.reanchor(out.support == Support::kLeft);
    prev_support = out.support;

    // Reference state at the start of the cycle (what the controller planned from); the
    // reference for the next cycle is its prediction.
    const Vec2 c0 = c_hat, xi0 = xi_hat;
    c_ref = out.com_ref.head<2>();
    xi_ref = out.cp_ref;
    yaw_ref = out.yaw_ref;
    yaw_rate_ref = out.yaw_rate_ref;
    const Pose2 lfoot0 = in.left_foot, rfoot0 = in.right_foot;
    double ik_com_cycle = 0.0, ik_foot_cycle = 0.0, ik_us_cycle = 0.0;
    Vec2 zmp_sum = Vec2::Zero();
    Vec2 contact_force_sum = Vec2::Zero();  // horizontal sole contact force, over the cycle
    double zmp_n = 0.0, lfz = 0.0, rfz = 0.0, torque_ratio = 0.0;
    Vec2 zmp_last = es.zmp;         // at the last physics step of the cycle
    Vec2 ext_force = Vec2::Zero();  // horizontal pushes and forces at the last physics step
    hand_force_sum.setZero();
    hand_moment_sum = 0.0;
    moment_sum = moment_n = 0.0;
    bool zmp_last_valid = false;
    int torque_worst = 0;
    // Single support in this cycle: the swing foot follows its trajectory, the other one stands.
    const bool single = out.mode == GaitMode::kStepping && out.support != Support::kDouble;
    const bool stance[2] = {!(single && out.support == Support::kRight),
                            !(single && out.support == Support::kLeft)};
    for (int s = 0; s < steps_per_cycle; ++s) {
      const double tau = s * dt;
      if (s % ik_every == 0) {
        const double ta = std::min(tau + ik_every * dt, T);  // the setpoint's target time
        IkTargets tg;
        for (int h = 0; h < 2; ++h)
          tg.com(h) = lipm_propagate(omega, Vec2(c0(h), xi0(h)), out.zmp_ref(h), ta)(0);
        tg.com.z() = ik_com_height;
        const SwingFootState sw = out.swing_trajectory.evaluate(t + ta);
        auto ground = [](const Pose2& p) { return SolePose{Vec3(p.x, p.y, 0.0), p.yaw}; };
        SolePose swing{sw.position, sw.yaw};
        if (swing_held) {
          swing = swing_hold;  // landed early: stay where it touched down
        } else {
          // Late: past the planned touch-down and still waiting, reach down for the ground.
          const double late = t + ta - out.swing_trajectory.t_end();
          if (single && out.late_cycles > 0 && late > 0)
            swing.position.z() =
                -std::min(rs.touchdown_max_depth, rs.touchdown_descent_speed * late);
        }
        last_swing_target = swing;
        tg.left_sole = stance[0] ? ground(lfoot0) : swing;
        tg.right_sole = stance[1] ? ground(rfoot0) : swing;
        // Late touch-down on time-driven switching: a stance sole without contact reaches down.
        if (stance[0]) tg.left_sole.position.z() = -reach[0];
        if (stance[1]) tg.right_sole.position.z() = -reach[1];
        tg.pelvis_yaw = in.yaw + wrap_angle(out.yaw_ref - in.yaw) * (ta / T);
        const IkResult& ir = ik.solve(tg, qseed.data());
        if (ir.status == IkStatus::kInvalidInput || !ir.qpos.allFinite()) {
          ++ik_failures;
        } else {
          std::copy(ir.qpos.data(), ir.qpos.data() + m->nq, qseed.begin());
          for (int a = 0; a < m->nu; ++a) {
            // A PD servo (gain kp, bias −kp q − kv q̇) tracks the setpoint's velocity too: the
            // command is q_ref + (kv / kp) q̇_ref, so the torque is kp (q_ref − q) + kv (q̇_ref − q̇).
            const double q_ref = ir.qpos(act_qadr[a]);
            const double qd_ref = have_setpoint ? (q_ref - setpoint[a]) / (ik_every * dt) : 0.0;
            setpoint[a] = q_ref;
            d->ctrl[a] = q_ref + servo_lead[a] * qd_ref;
          }
          have_setpoint = true;
          if (ir.status != IkStatus::kConverged) ++ik_failures;
        }
        ik_com_cycle = std::max(ik_com_cycle, ir.com_error);
        ik_foot_cycle =
            std::max({ik_foot_cycle, ir.left_foot_position_error, ir.right_foot_position_error});
        ik_us_cycle += 1e6 * ir.solve_time;
        ik_us.push_back(1e6 * ir.solve_time);
      }
      // External pushes (on the push body) and sustained forces (world frame).
      mju_zero(d->xfrc_applied, 6 * m->nbody);
      const double tn = t + tau;
      for (const Push& p : sc.pushes) {
        const double dur = p.duration > 0 ? p.duration : dt;
        if (tn >= p.t - 1e-12 && tn < p.t + dur - 1e-12)
          for (int a = 0; a < 3; ++a) d->xfrc_applied[6 * push_body + a] += p.impulse[a] / dur;
      }
      ext_force = Vec2::Zero();
      for (const Push& p : sc.pushes) {
        const double dur = p.duration > 0 ? p.duration : dt;
        if (tn >= p.t - 1e-12 && tn < p.t + dur - 1e-12)
          ext_force += Vec2(p.impulse[0], p.impulse[1]) / dur;
      }
      for (std::size_t i = 0; i < sc.forces.size(); ++i) {
        const ExternalForce& f = sc.forces[i];
        if (!(tn >= f.t && tn < f.t + f.duration)) continue;
        ext_force += Vec2(f.force[0], f.force[1]);
        if (force_body[i] >= 0) {
          for (int a = 0; a < 3; ++a) {
            d->xfrc_applied[6 * force_body[i] + a] += f.force[a];
            d->xfrc_applied[6 * force_body[i] + 3 + a] += f.torque[a];
          }
        } else {  // hands: half on each
          for (int hb : {lhand, rhand})
            for (int a = 0; a < 3; ++a) {
              d->xfrc_applied[6 * hb + a] += 0.5 * f.force[a];
              d->xfrc_applied[6 * hb + 3 + a] += 0.5 * f.torque[a];
            }
        }
      }
      mj_step(m, d);
      {
        const HandWrench hw = hand_wrench.measure(d);
        hand_force_sum += hw.force;
        hand_moment_sum += hw.vertical_moment;
      }
      for (int a = 0; a < m->nu; ++a)
        if (m->actuator_forcelimited[a] && m->actuator_forcerange[2 * a + 1] > 0) {
          const double r = std::abs(d->actuator_force[a]) / m->actuator_forcerange[2 * a + 1];
          if (r > torque_ratio) {
            torque_ratio = r;
            torque_worst = a;
          }
        }
      // Measured ZMP over the cycle, from the sole contact forces; falls.
      double fz_l = 0, fz_r = 0;
      Vec2 mom = Vec2::Zero();
      Vec2 fh = Vec2::Zero();  // horizontal contact force on the robot and its vertical moment
      double mz = 0.0;         // about the world origin (the compensator's moment channel)
      mjtNum f6[6];
      for (int i = 0; i < d->ncon; ++i) {
        const mjContact& c = d->contact[i];
        const int other = c.geom1 == floor ? c.geom2 : c.geom2 == floor ? c.geom1 : -1;
        if (other < 0) continue;
        if (other != lgeom && other != rgeom) {
          fallen = true;  // a body other than the soles touches the floor
          continue;
        }
        mj_contactForce(m, d, i, f6);
        const double fz = std::abs(f6[0] * c.frame[2]);
        (other == lgeom ? fz_l : fz_r) += fz;
        mom += fz * Vec2(c.pos[0], c.pos[1]);
        // Contact frame rows: normal (from geom1 to geom2), tangents; force on geom2.
        const double sg = c.geom2 == floor ? -1.0 : 1.0;
        const Vec2 fc = sg * Vec2(f6[0] * c.frame[0] + f6[1] * c.frame[3] + f6[2] * c.frame[6],
                                  f6[0] * c.frame[1] + f6[1] * c.frame[4] + f6[2] * c.frame[7]);
        fh += fc;
        mz += c.pos[0] * fc.y() - c.pos[1] * fc.x() +
              sg * (f6[3] * c.frame[2] + f6[4] * c.frame[5] + f6[5] * c.frame[8]);
      }
      contact_force_sum += fh;
      if (fz_l + fz_r > est_settings.contact_threshold) {
        // The free moment about the CoP: what an external vertical torque is balanced by.
        const Vec2 p = mom / (fz_l + fz_r);
        moment_sum -= mz - (p.x() * fh.y() - p.y() * fh.x());
        moment_n += 1.0;
        zmp_sum += mom / (fz_l + fz_r);
        zmp_n += 1.0;
      }
      // The row's ZMP and contact state are of the same instant, with the same 1 N bound.
      zmp_last_valid = fz_l + fz_r > kLoadedSoleForce;
      if (zmp_last_valid) zmp_last = mom / (fz_l + fz_r);
      lfz = fz_l;
      rfz = fz_r;
      {
        // Early touch-down: the swing foot carries load late in the step; hold it where it
        // landed until the switch (the controller fixes the next footstep there).
        const double swing_fz = out.support == Support::kLeft ? fz_r : fz_l;
        // Landed: the swing foot carries its share of the weight, not only a contact.
        swing_touching = single && swing_fz > est_settings.contact_threshold;
        swing_loaded = swing_touching && swing_fz > rs.touchdown_load_fraction * (fz_l + fz_r);
        const double window = ctrl.settings().early_touchdown_window;
        const double left = out.swing_trajectory.t_end() - (t + tau + dt);
        if (swing_loaded && !swing_held && window > 0 && left <= window + 1e-9) {
          swing_held = true;
          swing_hold = last_swing_target;
          swing_hold.position.z() = std::min(0.0, swing_hold.position.z());
        }
      }
      {
        // Late touch-down: a sole that should carry the robot and has no contact is sent down
        // (at most touchdown_max_depth), and back up at the same rate once in contact.
        const double rate = rs.touchdown_descent_speed * dt;
        const double fz[2] = {fz_l, fz_r};
        for (int f = 0; f < 2; ++f)
          reach[f] = !stance[f] || out.mode != GaitMode::kStepping ? 0.0
                     : fz[f] > est_settings.contact_threshold
                         ? std::max(0.0, reach[f] - rate)
                         : std::min(rs.touchdown_max_depth, reach[f] + rate);
      }
      if (fz_l > kLoadedSoleForce) lground = site_pose(lsite);
      if (fz_r > kLoadedSoleForce) rground = site_pose(rsite);
      if (d->xpos[3 * root + 2] < rs.fall_pelvis_height) fallen = true;
      if (video && ((k * steps_per_cycle + s) % frame_every == 0)) {
        markers.com = Vec2(d->subtree_com[3 * root], d->subtree_com[3 * root + 1]);
        markers.zmp_ref = out.zmp_ref;
        if (zmp_n > 0) markers.zmp = zmp_sum / zmp_n;
        markers.capture_point = xi0;
        markers.next_footstep = FootstepMarker{out.landing, out.support == Support::kRight};
        video->add_frame(d, markers);
      }
      if (fallen) break;
    }
    hand_force = hand_force_sum / steps_per_cycle;
    felt_contact_force = contact_force_sum / steps_per_cycle;
    felt_moment = moment_n > 0 ? moment_sum / moment_n : 0.0;
    hand_moment = hand_moment_sum / steps_per_cycle;
    // Log row: the true state of the simulated robot (privileged, for evaluation), the
    // estimate the controller used, the controller's outputs and the measured ZMP.
    const Vec3 com(d->subtree_com[3 * root], d->subtree_com[3 * root + 1],
                   d->subtree_com[3 * root + 2]);
    const Vec3 vel = (com - com_prev) / (steps_per_cycle * dt);
    com_prev = com;
    const double wt = omega;
    std::fill(row.begin(), row.end(), 0.0);
    auto set = [&](const char* name, double v) { row[col(name)] = v; };
    set("t", t);
    set("cmd_vx", cmd.vx);
    set("cmd_vy", cmd.vy);
    set("cmd_wz", cmd.wz);
    set("com_x", com.x());
    set("com_y", com.y());
    set("com_z", com.z());
    set("com_vx", vel.x());
    set("com_vy", vel.y());
    set("cp_x", com.x() + vel.x() / wt);
    set("cp_y", com.y() + vel.y() / wt);
    set("zmp_ref_x", out.zmp_ref.x());
    set("zmp_ref_y", out.zmp_ref.y());
    // zmp_x/y: the measured ZMP at the end of the cycle, the same instant as the contact state
    // (`support`) and the foot poses of the row; zmp_avg_x/y: its mean over the cycle.
    const Vec2 zmp_avg = zmp_n > 0 ? Vec2(zmp_sum / zmp_n) : Vec2(es.zmp);
    const Vec2 zmp = zmp_last_valid ? zmp_last : zmp_avg;
    set("zmp_x", zmp.x());
    set("zmp_y", zmp.y());
    set("zmp_avg_x", zmp_avg.x());
    set("zmp_avg_y", zmp_avg.y());
    set("yaw", estimate.yaw);
    set("yaw_rate", estimate.yaw_rate);
    // The contact state of the row is physical: a sole that carries any load (> 1 N) supports
    // the robot and bounds the measured ZMP, even below the controller's contact threshold.
    const bool lc = lfz > kLoadedSoleForce, rc = rfz > kLoadedSoleForce;
    set("support", lc && rc ? 2.0
                   : lc     ? 0.0
                   : rc     ? 1.0
                            : static_cast<double>(static_cast<int>(out.support)));
    set("lfoot_x", lground.x);
    set("lfoot_y", lground.y);
    set("lfoot_yaw", lground.yaw);
    set("rfoot_x", rground.x);
    set("rfoot_y", rground.y);
    set("rfoot_yaw", rground.yaw);
    set("next_x", out.landing.x);
    set("next_y", out.landing.y);
    set("next_yaw", out.landing.yaw);
    set("cycle_us", out.total_us);
    set("qp_status", std::max(static_cast<int>(out.orientation_status),
                              static_cast<int>(out.translation_status)));
    set("fallen", fallen ? 1.0 : 0.0);
    set("status", static_cast<int>(out.status));
    set("mode", static_cast<int>(out.mode));
    set("phase", out.phase);
    set("step", static_cast<double>(out.step_index));
    set("sat_vx", out.command.vx);
    set("sat_vy", out.command.vy);
    set("sat_wz", out.command.wz);
    set("saturated", out.command_saturated ? 1.0 : 0.0);
    set("com_ref_x", out.com_ref.x());
    set("com_ref_y", out.com_ref.y());
    set("cp_ref_x", out.cp_ref.x());
    set("cp_ref_y", out.cp_ref.y());
    set("yaw_ref", out.yaw_ref);
    set("swing_x", out.swing.position.x());
    set("swing_y", out.swing.position.y());
    set("swing_z", out.swing.position.z());
    set("swing_yaw", out.swing.yaw);
    set("orientation_us", out.orientation_us);
    set("translation_us", out.translation_us);
    set("qp_iterations", out.translation_iterations);
    set("active_constraints", out.active_constraints);
    set("ext_fx", ext_force.x());
    set("ext_fy", ext_force.y());
    set("pelvis_z", d->xpos[3 * root + 2]);
    set("ik_com_error", ik_com_cycle);
    set("ik_foot_error", ik_foot_cycle);
    set("ik_us", ik_us_cycle);
    set("planned_support", static_cast<int>(out.support));
    set("com_est_x", estimate.com.x());
    set("com_est_y", estimate.com.y());
    set("lfoot_fz", lfz);
    set("rfoot_fz", rfz);
    set("torque_ratio", torque_ratio);
    set("torque_worst", torque_worst);
    set("fb_vx", fb.vx);
    set("fb_vy", fb.vy);
    set("fb_wz", fb.wz);
    set("cmd_sum_vx", in.command.vx);
    set("cmd_sum_vy", in.command.vy);
    set("cmd_sum_wz", in.command.wz);
    set("cp_error", out.cp_error);
    set("push_recovery", out.push_recovery ? 1.0 : 0.0);
    set("step_extended", out.extended_cycles);
    set("hand_fx", hand_force_robot.x());
    set("hand_fy", hand_force_robot.y());
    set("hand_mz", hand_moment_used);
    set("swing_contact", static_cast<int>(in.swing_contact));
    set("early_touchdown", out.early_touchdown ? 1.0 : 0.0);
    set("stance_reach", std::max(reach[0], reach[1]));
    set("felt_fx", robot.mass * omega * omega * felt_error.x());
    set("felt_fy", robot.mass * omega * omega * felt_error.y());
    set("felt_mz", felt_mz);
    for (double& v : row)
      if (!std::isfinite(v)) v = 0.0;  // never NaN in the log; a non-finite state is a fall
    log.data.insert(log.data.end(), row.begin(), row.end());
    cycle_us.push_back(out.total_us);
    ik_com_worst = std::max(ik_com_worst, ik_com_cycle);
    ik_foot_worst = std::max(ik_foot_worst, ik_foot_cycle);
    if (out.command_saturated) ++log.saturated_cycles;
    if (out.status == CycleStatus::kFallbackPreviousPlan ||
        out.status == CycleStatus::kFallbackCapture)
      ++log.fallback_cycles;
    if (out.status == CycleStatus::kInvalidInput) ++log.invalid_cycles;
    log.duration_s = t + T;
    if (!com.allFinite()) fallen = true;
    if (fallen) {
      log.fallen = true;
      log.fall_time = t + T;
      row[col("fallen")] = 1.0;
      std::copy(row.begin(), row.end(), log.data.end() - nc);
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (video) {
    video->close();
    const std::string sheet = mo.contact_sheet_path.empty()
                                  ? (fs::path(mo.video_path).replace_extension(".png")).string()
                                  : mo.contact_sheet_path;
    video->write_contact_sheet(sheet);
  }
  log.scenario = sc.name;
  log.sim = "mujoco";
  summarize_cycle_times(cycle_us, log);
  log.real_time_factor = wall > 0 ? log.duration_s / wall : 0.0;
  log.sole_polygon = robot.sole_polygon;
  log.step_duration = sc.controller.step_duration;
  log.sampling_time = T;
  log.pushes = sc.pushes;
  log.extra = {{"ik_com_error_max_m", ik_com_worst},
               {"ik_foot_error_max_m", ik_foot_worst},
               {"ik_not_converged_calls", static_cast<double>(ik_failures)},
               {"ik_us_median", percentile(ik_us, 0.5)},
               {"ik_us_p99", percentile(ik_us, 0.99)},
               {"physics_time_step", dt},
               {"ik_period", ik_every * dt}};
  return log;
}

}  // namespace cpwalk::mujoco
