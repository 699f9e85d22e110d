#include "cpwalk/mujoco/mujoco_plant.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "cpwalk/control/compensator.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/model/lipm.hpp"
#include "cpwalk/model/support_polygon.hpp"

namespace cpwalk::mujoco {

namespace fs = std::filesystem;

namespace {

mjModel* load_model(const std::string& path) {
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
  return m;
}

int require(const mjModel* m, int type, const std::string& name, const char* what) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) fail_field(what, "\"" + name + "\"", "a name that exists in the robot model");
  return id;
}

// The actuator has a torque limit (torque_ratio, summary torque_limit_*).
bool torque_limited(const mjModel* m, int a) {
  return m->actuator_forcelimited[a] && m->actuator_forcerange[2 * a + 1] > 0;
}

std::string model_path_of(const MujocoSimSettings& rs) {
  return rs.model.empty() ? default_model_path() : rs.model;
}

// The log column of each of the stabilizer's values (visit_log_values' names, in the column
// table as kMujoco columns); −1 for a name the table lacks (the mujoco tests check there is none).
int stabilizer_column(const char* name) {
  for (std::size_t c = 0; c < kLogColumnCount; ++c)
    if (std::strcmp(kLogColumns[c].name, name) == 0) return static_cast<int>(c);
  return -1;
}

void write_stabilizer_log(LogRow& row, const StabilizerResult& r) {
  auto set = [&row](const char* name, double v) {
    const int c = stabilizer_column(name);
    if (c >= 0) row.set(static_cast<Col>(c), v);
  };
  visit_log_values(set, r);
}

// A sole's F/T measurement in the estimate's frame: the sensor's CoP (sole frame) placed at the
// estimated sole pose, as a robot has it. (The simulator's world and the estimate's frame differ
// once the estimate has drifted, e.g. dead-reckoned while the robot was lifted.)
FootMeasurement measured_sole(const Pose2& sole, const FootWrench& w) {
  return {w.normal_force, sole.position() + rotation2(sole.yaw) * w.local_cop};
}

// The measured ZMP from both soles' F/T measurements (`fallback` when neither is loaded).
Vec2 measured_zmp(const FootMeasurement& l, const FootMeasurement& r, const Vec2& fallback) {
  double f = 0.0;
  Vec2 m = Vec2::Zero();
  for (const FootMeasurement* s : {&l, &r})
    if (s->normal_force > 0.0 && s->cop.allFinite()) {
      m += s->normal_force * s->cop;
      f += s->normal_force;
    }
  return f > 0.0 ? Vec2(m / f) : fallback;
}

// A robot without hands (an imported one, docs/porting.md) measures no hand wrench; one with a
// hand must have both.
bool has_hands(const mjModel* m, const HandWrenchSettings& h) {
  if (mj_name2id(m, mjOBJ_BODY, h.left_hand_body.c_str()) < 0 &&
      mj_name2id(m, mjOBJ_BODY, h.right_hand_body.c_str()) < 0)
    return false;
  require(m, mjOBJ_BODY, h.left_hand_body, "hand body");
  require(m, mjOBJ_BODY, h.right_hand_body, "hand body");
  return true;
}

// The default torso yaw joint is optional (an imported robot may have none, docs/porting.md).
WholeBodyIkSettings ik_settings_for(const mjModel* m, WholeBodyIkSettings s) {
  if (s.torso_yaw_joint == WholeBodyIkSettings{}.torso_yaw_joint &&
      mj_name2id(m, mjOBJ_JOINT, s.torso_yaw_joint.c_str()) < 0)
    s.torso_yaw_joint.clear();
  return s;
}

// N: a sole above this normal force is in contact for the log (support, foot poses).
constexpr double kLoadedSoleForce = 1.0;

}  // namespace

MujocoPlant::MujocoPlant(const Scenario& sc, const MujocoRunOptions& mo)
    : rs_(sc.mujoco),
      options_(mo),
      est_settings_(mo.estimator),
      stab_settings_(sc.stabilizer),
      noise_rng_(sc.mujoco.seed) {
  est_settings_.contact_threshold = rs_.contact_threshold;
  est_settings_.estimation = rs_.estimation;
  m_ = load_model(model_path_of(rs_));
  try {
    robot_ = load_robot_description_file(robot_description_path(rs_));
    d_ = mj_makeData(m_);
    set_up(sc);
  } catch (...) {
    if (d_) mj_deleteData(d_);
    mj_deleteModel(m_);
    throw;
  }
}

MujocoPlant::~MujocoPlant() {
  video_.reset();
  ik_.reset();
  stab_.reset();
  foot_wrench_.reset();
  est_tick_.reset();
  est_.reset();
  hand_wrench_.reset();
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

Pose2 MujocoPlant::site_pose(int s) const {
  return Pose2{d_->site_xpos[3 * s], d_->site_xpos[3 * s + 1],
               std::atan2(d_->site_xmat[9 * s + 3], d_->site_xmat[9 * s])};
}

// Actuator → qpos address of its joint; kv/kp of each PD servo (gain kp, bias −kp q − kv q̇),
// 0 for a plain position servo; the setpoints and the torque-limit counts, allocated once.
void MujocoPlant::set_up_servos() {
  act_qadr_.resize(m_->nu);
  servo_lead_.assign(m_->nu, 0.0);
  setpoint_.assign(m_->nu, 0.0);  // the last joint setpoints (servo feedforward)
  setpoint_from_.assign(m_->nu, 0.0);
  setpoint_ik_.assign(m_->nu, 0.0);
  ctrl_lead_.assign(m_->nu, 0.0);
  at_limit_.assign(m_->nu, 0);
  limit_cycles_.assign(m_->nu, 0);
  for (int a = 0; a < m_->nu; ++a) {
    act_qadr_[a] = m_->jnt_qposadr[m_->actuator_trnid[2 * a]];
    const double kp = m_->actuator_gainprm[mjNGAIN * a];
    const double kv = -m_->actuator_biasprm[mjNBIAS * a + 2];
    if (kp > 0 && kv > 0) servo_lead_[a] = kv / kp;
  }
  // mujoco.servo_ankle_velocity_lead: the ankles' share of the lead (negative: the others').
  const double ankle = rs_.servo_ankle_velocity_lead;
  servo_lead_share_.assign(m_->nu, rs_.servo_velocity_lead);
  for (const char* name : {"l_ankle_pitch", "l_ankle_roll", "r_ankle_pitch", "r_ankle_roll"}) {
    const int jid = mj_name2id(m_, mjOBJ_JOINT, name);
    for (int a = 0; a < m_->nu && jid >= 0 && ankle >= 0.0; ++a)
      if (act_qadr_[a] == m_->jnt_qposadr[jid]) servo_lead_share_[a] = ankle;
  }
}

void MujocoPlant::set_up(const Scenario& sc) {
  const int key = require(m_, mjOBJ_KEY, rs_.keyframe, "keyframe");
  apply_model_errors();
  mj_resetDataKeyframe(m_, d_, key);
  mj_forward(m_, d_);
  T_ = sc.controller.sampling_time;
  dt_ = m_->opt.timestep;
  steps_per_cycle_ = static_cast<int>(std::lround(T_ / dt_));
  if (std::abs(steps_per_cycle_ * dt_ - T_) > 1e-9)
    fail_field("controller.sampling_time", std::to_string(T_),
               "a whole multiple of the model's time step (" + std::to_string(dt_) + ")");
  ik_every_ = std::max(1, static_cast<int>(std::lround(rs_.ik_period / dt_)));
  const HandWrenchSettings hand_settings;
  id_ = Ids{require(m_, mjOBJ_BODY, rs_.push_body, "push_body"),
            require(m_, mjOBJ_BODY, est_settings_.root_body, "root_body"),
            require(m_, mjOBJ_GEOM, est_settings_.left_sole_geom, "left_sole_geom"),
            require(m_, mjOBJ_GEOM, est_settings_.right_sole_geom, "right_sole_geom"),
            require(m_, mjOBJ_GEOM, est_settings_.floor_geom, "floor_geom"),
            require(m_, mjOBJ_SITE, est_settings_.left_sole_site, "left_sole_site"),
            require(m_, mjOBJ_SITE, est_settings_.right_sole_site, "right_sole_site"),
            mj_name2id(m_, mjOBJ_BODY, hand_settings.left_hand_body.c_str()),
            mj_name2id(m_, mjOBJ_BODY, hand_settings.right_hand_body.c_str())};
  const bool hands = has_hands(m_, hand_settings);
  for (const ExternalForce& f : sc.forces) add_force(f);
  pushes_ = sc.pushes;
  // Interaction: the hands' external wrench from the wrist sensors drives the admittance.
  if (hands) hand_wrench_ = std::make_unique<HandWrenchEstimator>(m_, hand_settings);
  est_ = std::make_unique<StateEstimator>(m_, est_settings_);
  set_up_imu();
  ik_ = std::make_unique<WholeBodyIk>(m_, ik_settings_for(m_, options_.ik));
  est_->set_anchor(true, site_pose(id_.lsite));
  set_up_servos();
  qseed_.assign(d_->qpos, d_->qpos + m_->nq);
  if (!options_.video_path.empty()) {
    video_ = std::make_unique<VideoRenderer>(m_, options_.video);
    video_->open(options_.video_path);
  }
  frame_every_ = std::max(1, static_cast<int>(std::lround(1.0 / (options_.video.fps * dt_))));
  const long cycles = static_cast<long>(std::floor(sc.duration / T_ + 1e-9));
  ik_us_.reserve(static_cast<std::size_t>(cycles) * (steps_per_cycle_ / ik_every_ + 1));
  lground_ = site_pose(id_.lsite);
  rground_ = site_pose(id_.rsite);
  const int root = id_.root;
  com_prev_ =
      Vec3(d_->subtree_com[3 * root], d_->subtree_com[3 * root + 1], d_->subtree_com[3 * root + 2]);
  // The IK holds the CoM at the height of the initial keyframe (the robot's real one); the
  // controller plans with its description's com_height, which a model error can make differ.
  ik_com_height_ =
      rs_.com_height_scale * (com_prev_.z() - std::min(d_->site_xpos[3 * id_.lsite + 2],
                                                       d_->site_xpos[3 * id_.rsite + 2]));
  omega_ = robot_.omega();
  early_touchdown_window_ = sc.controller.early_touchdown_window;
  swing_apex_ = sc.controller.swing_apex;
  delay_line_.resize(rs_.delay_cycles + 1);
  if (stab_settings_.enabled || rs_.contact_hold.enabled)
    foot_wrench_ = std::make_unique<FootWrenchEstimator>(m_);
  if (stab_settings_.enabled) set_up_stabilizer(robot_);
  set_up_contact_hold(sc);
  set_up_transfer(sc);
  trigger_fixed_ = sc.controller.push_recovery_trigger;
  if (rs_.push_trigger.deviation_gain > 0)  // one bin per cycle of the nominal step
    trigger_ = std::make_unique<PushTriggerAllowance>(
        rs_.push_trigger,
        std::max(1, static_cast<int>(std::lround(sc.controller.step_duration / T_))),
        sc.controller.step_duration);
  if (rs_.velocity_integral.gain > 0)  // the stride average: 2 T_sp
    vint_ = std::make_unique<VelocityIntegral>(
        rs_.velocity_integral, T_,
        std::max(1, static_cast<int>(std::lround(2.0 * sc.controller.step_duration / T_))));
}

// The velocity integral (docs/stabilizer.md, "The velocity integral"): on the measured CoM (the
// leg odometry's, after the measurement faults) and yaw, re-based while standing or lifted,
// frozen in push recovery.
VelocityCommand MujocoPlant::command_correction(const ControllerInput& in) {
  if (!vint_) return VelocityCommand{};
  VelocityIntegralInput vi;
  vi.command = in.command;
  vi.position = es_.com.head<2>();
  vi.yaw = es_.yaw;
  vi.hold = !in.walk || !stepping_allowed();
  vi.freeze = push_recovery_ && rs_.velocity_integral.freeze_in_push_recovery;
  return vint_->update(vi);
}

// The push trigger's allowance (docs/stabilizer.md, "A push trigger relative to the measured
// state's normal deviation"): the last cycle's CP error enters the mean square of its cycle of
// the step unless it triggered; the allowance is that of the coming cycle (the next of the step,
// the first after a touch-down at the last cycle's end, the standing bin when not stepping).
double MujocoPlant::push_trigger_allowance(const ControllerOutput& last) {
  if (!trigger_) return 0.0;
  if (k_ > 0) trigger_->update(last.cp_error, trigger_bin_, last.cp_error > trigger_last_);
  const int next = static_cast<int>(std::floor(last.phase * trigger_->bins() + 0.5)) + 1;
  trigger_bin_ = last.mode != GaitMode::kStepping ? -1 : last.touchdown_at_cycle_end ? 0 : next;
  const double allowance = trigger_->allowance(trigger_bin_);
  trigger_last_ = trigger_fixed_ + allowance;
  return allowance;
}

// Contact loss → hold at the IK rate, from the soles' F/T sensors with the stabilizer's contact
// thresholds (whether or not the stabilizer is on); the scenario's lifts on the pelvis.
void MujocoPlant::set_up_contact_hold(const Scenario& sc) {
  if (rs_.contact_hold.enabled)
    hold_ = std::make_unique<ContactHold>(rs_.contact_hold, sc.stabilizer.contact,
                                          robot_.mass * robot_.gravity, ik_every_ * dt_);
  if (hold_ && rs_.contact_hold.carried_acceleration > 0.0) {
    hold_quat_adr_ =
        m_->sensor_adr[require(m_, mjOBJ_SENSOR, est_settings_.imu_quat_sensor, "imu_quat_sensor")];
    hold_acc_adr_ =
        m_->sensor_adr[require(m_, mjOBJ_SENSOR, est_settings_.imu_acc_sensor, "imu_acc_sensor")];
  }
  if (!sc.lifts.empty()) lift_ = std::make_unique<PelvisLift>(m_, id_.root, sc.lifts);
}

// Model errors (mujoco.mass_scale, sole_width_error, friction; com_height_scale acts on the IK's
// CoM height): the simulated robot made to differ from the model file, and so from the
// controller's description; and mujoco.integrator (docs/mujoco.md, "The physics decision").
// Nothing changes with the defaults.
void MujocoPlant::apply_model_errors() {
  const int soles[2] = {require(m_, mjOBJ_GEOM, est_settings_.left_sole_geom, "left_sole_geom"),
                        require(m_, mjOBJ_GEOM, est_settings_.right_sole_geom, "right_sole_geom")};
  if (rs_.mass_scale != 1.0) {
    for (int b = 1; b < m_->nbody; ++b) {
      m_->body_mass[b] *= rs_.mass_scale;
      for (int k = 0; k < 3; ++k) m_->body_inertia[3 * b + k] *= rs_.mass_scale;
    }
    mj_setConst(m_, d_);  // the derived constants (subtree masses, inverse weights)
  }
  if (rs_.sole_width_error > 0.0) {
    for (int g : soles) {
      mjtNum& half_width = m_->geom_size[3 * g + 1];
      if (m_->geom_type[g] != mjGEOM_BOX || !(rs_.sole_width_error < 2.0 * half_width))
        fail_field("mujoco.sole_width_error", format_number(rs_.sole_width_error),
                   "less than the width of the sole box " + format_number(2.0 * half_width) + " m");
      half_width -= 0.5 * rs_.sole_width_error;
    }
  }
  if (rs_.friction > 0.0) {
    const int floor = require(m_, mjOBJ_GEOM, est_settings_.floor_geom, "floor_geom");
    for (int g : {soles[0], soles[1], floor}) m_->geom_friction[3 * g] = rs_.friction;
  }
  if (rs_.integrator != "model")
    m_->opt.integrator = rs_.integrator == "Euler" ? mjINT_EULER : mjINT_IMPLICIT;
}

// The simulated IMU's accelerometer over each step (mujoco.accelerometer_from_step), its errors.
void MujocoPlant::set_up_imu() {
  if (rs_.accelerometer_from_step)
    step_acc_ = std::make_unique<StepAccelerometer>(m_, d_, est_settings_.imu_site,
                                                    est_settings_.imu_acc_sensor);
  if (rs_.imu.any()) set_up_imu_noise();
}

// The IMU's errors: their own random stream (the seed's, offset), so that adding them leaves the
// other noises' sequences as they were; the readings of the initial state are corrupted too.
void MujocoPlant::set_up_imu_noise() {
  const ImuSensorNames names{est_settings_.imu_quat_sensor, est_settings_.imu_gyro_sensor,
                             est_settings_.imu_acc_sensor};
  imu_noise_ = std::make_unique<ImuNoise>(m_, rs_.imu, rs_.seed + 0x1a2b3c4dULL, names);
  imu_noise_->apply(d_, dt_);
}

// The load transfer's force difference control (eq. D8), at the IK period, when the steps have
// a double-support transfer and mujoco.transfer.force_gain > 0.
void MujocoPlant::set_up_transfer(const Scenario& sc) {
  sole_local_ = place_polygon(robot_.sole_polygon, Pose2{});
  if (rs_.transfer.landing_depth > 0.0 || rs_.transfer.unload_height > 0.0)
    transfer_d_ = sc.controller.transfer_samples();  // eq. D9
  if (sc.controller.transfer_samples() == 0 || rs_.transfer.force_gain <= 0.0) return;
  StabilizerSettings s;
  s.force_difference_gain = rs_.transfer.force_gain;
  s.force_difference_leak = rs_.transfer.leak;
  s.force_difference_limit = rs_.transfer.limit;
  transfer_fd_ = std::make_unique<ForceDifferenceControl>(s, ik_every_ * dt_);
}

// Eq. D8 at an IK tick: in the transfer, the soles' mean normal forces over the last IK period
// against the split of the planned ZMP between the soles (law 2's α); elsewhere z leaks back.
void MujocoPlant::update_transfer_load() {
  if (!transfer_fd_) return;
  const ControllerOutput& out = *cyc_.out;
  if (in_transfer_ && !stab_apply_ && period_n_ > 0) {
    const double fl = period_fz_[0] / period_n_, fr = period_fz_[1] / period_n_;
    const double alpha =
        distribute_wrench(out.zmp_ref, cyc_.lfoot0, cyc_.rfoot0, sole_local_, Support::kDouble)
            .right_fraction;
    transfer_z_ = transfer_fd_->update(fl - fr, (fl + fr) * (1.0 - 2.0 * alpha));
  } else {
    transfer_z_ = transfer_fd_->relax();
  }
  period_fz_[0] = period_fz_[1] = 0.0;
  period_n_ = 0;
}

// Eq. D9 at a cycle's start: a touch-down at the start of a transfer (at `t`) records the landed
// sole and the offsets the transfer starts from; a new step, after a transfer (the old stance
// sole lifts off), the old sole's offset, where its swing starts.
void MujocoPlant::begin_transfer_cycle(double t, bool touchdown, bool stepped, bool was_transfer) {
  if (transfer_d_ == 0) return;
  if (touchdown) {
    transfer_t0_ = t;
    landed_ = prev_support_ == Support::kRight ? 0 : 1;
    load_ff_from_[0] = load_ff_[0];
    load_ff_from_[1] = load_ff_[1];
  }
  // the old sole's whole offset (with eq. D8's half of z), so that its height target is continuous
  const double d8 = landed_ == 1 ? 0.5 * transfer_z_ : -0.5 * transfer_z_;
  if (stepped) liftoff_z_ = was_transfer && landed_ >= 0 ? load_ff_[1 - landed_] + d8 : 0.0;
}

// Eq. D9 at an IK tick (the setpoint's time `ta` into the cycle): in the transfer the landed sole
// holds −e and the old stance sole rises to h along the quintic s(λ) of the transfer's progress
// λ; elsewhere the offsets leak back to the ground with T_leak.
void MujocoPlant::update_transfer_feedforward(double ta) {
  if (transfer_d_ == 0) return;
  const TransferLoadSettings& s = rs_.transfer;
  if (in_transfer_ && landed_ >= 0) {
    const double lam = std::clamp((cyc_.t + ta - transfer_t0_) / (transfer_d_ * T_), 0.0, 1.0);
    const double b = lam * lam * lam * (10.0 + lam * (6.0 * lam - 15.0));
    const int old = 1 - landed_;
    load_ff_[landed_] = -s.landing_depth;
    load_ff_[old] = load_ff_from_[old] + b * (s.unload_height - load_ff_from_[old]);
    return;
  }
  const double k = std::exp(-ik_every_ * dt_ / s.leak);
  load_ff_[0] *= k;
  load_ff_[1] *= k;
}

// Eq. D9: sole `f` is the old stance sole in a transfer, being unloaded: no late-contact reach
// (it would send the sole down again each time its load falls below the contact threshold).
bool MujocoPlant::unloading(int f) const {
  return transfer_d_ > 0 && rs_.transfer.unload_height > 0.0 && in_transfer_ && landed_ >= 0 &&
         f != landed_;
}

// Eq. D9 on the swing sole's height target `z` at the setpoint's time `ta`, when the steps have
// a transfer: in the first half at least the old sole's offset at lift-off; in the descent
// blended (s(u), u from the half to the touch-down) to e below the ground, and e below after.
double MujocoPlant::transfer_swing_height(const SwingFootTrajectory& tr, double z,
                                          double ta) const {
  if (transfer_d_ == 0) return z;
  const double t = cyc_.t + ta, mid = 0.5 * (tr.t_start() + tr.t_end());
  if (t < mid) return std::max(z, liftoff_z_);
  const double u = tr.t_end() > mid ? std::clamp((t - mid) / (tr.t_end() - mid), 0.0, 1.0) : 1.0;
  return z - rs_.transfer.landing_depth * u * u * u * (10.0 + u * (6.0 * u - 15.0));
}

// The stabilizer at the IK rate, its measurements (the soles' F/T sensors; the fused estimate,
// or a second anchored estimator updated at every IK tick) and the ankle joints it offsets.
void MujocoPlant::set_up_stabilizer(const RobotDescription& robot) {
  stab_ = std::make_unique<Stabilizer>(stab_settings_, robot, ik_every_ * dt_);
  if (!est_settings_.estimation.fused) {
    est_tick_ = std::make_unique<StateEstimator>(m_, est_settings_);
    est_tick_->set_anchor(true, site_pose(id_.lsite));
  }
  const char* joints[4] = {"l_ankle_pitch", "l_ankle_roll", "r_ankle_pitch", "r_ankle_roll"};
  for (int j = 0; j < 4; ++j) {
    const int jid = require(m_, mjOBJ_JOINT, joints[j], "ankle joint");
    ankle_qadr_[j] = m_->jnt_qposadr[jid];
    // The joint's axis (world, at set-up) against its sole's y (pitch) or x (roll) axis: a
    // model whose ankle axis points the other way (icub, h1_2_like: pitch about +y) turns the
    // sole the same way with the opposite joint angle.
    const double* axis = d_->xaxis + 3 * jid;
    const double* sole = d_->site_xmat + 9 * (j < 2 ? id_.lsite : id_.rsite);
    const int c = j % 2 == 0 ? 1 : 0;  // the sole frame's column: y for pitch, x for roll
    const double dot = axis[0] * sole[c] + axis[1] * sole[3 + c] + axis[2] * sole[6 + c];
    ankle_sign_[j] = dot >= 0.0 ? 1.0 : -1.0;
  }
}

// Where each sustained force acts: `hands` split over both hand bodies (−1), `com` on the root
// body, any other target on the body of that name.
int MujocoPlant::force_body(const ExternalForce& f, std::size_t i) const {
  if (f.target == "com") return id_.root;
  if (f.target == "hands" && id_.lhand < 0)
    fail_field("forces[" + std::to_string(i) + "].target", "\"hands\"",
               "\"com\" or a body name: the robot model has no hands");
  if (f.target == "hands") return -1;
  const int b = mj_name2id(m_, mjOBJ_BODY, f.target.c_str());
  if (b < 0)
    fail_field("forces[" + std::to_string(i) + "].target", "\"" + f.target + "\"",
               "\"hands\", \"com\" or a body name of the robot model");
  return b;
}

void MujocoPlant::add_force(const ExternalForce& f) {
  force_body_.push_back(force_body(f, forces_.size()));
  forces_.push_back(f);
}

void MujocoPlant::add_push(const Push& p) { pushes_.push_back(p); }

// Degraded estimate (mujoco.noise_com_velocity, bias_com_*, delay_cycles, freeze_*;
// docs/faults.md), applied
// to the estimator's output before the blend: noise, then a delay line primed with the first
// estimate whose newest entry repeats itself while frozen.
void MujocoPlant::apply_faults(double t) {
  Measured now{es_.com, es_.com_velocity, es_.yaw, es_.yaw_rate};
  if (rs_.noise_com_velocity > 0)
    now.com_velocity.head<2>() += rs_.noise_com_velocity * Vec2(n01_(noise_rng_), n01_(noise_rng_));
  if (rs_.bias_com_x != 0 || rs_.bias_com_y != 0)
    now.com.head<2>() += Vec2(rs_.bias_com_x, rs_.bias_com_y);
  const bool frozen = rs_.freeze_time >= 0 && t >= rs_.freeze_time - 1e-9 &&
                      t < rs_.freeze_time + rs_.freeze_cycles * T_ - 1e-9;
  if (!delay_primed_) {
    std::fill(delay_line_.begin(), delay_line_.end(), now);
    delay_primed_ = true;
  } else {
    const Measured last = delay_line_[delay_head_];
    delay_head_ = (delay_head_ + 1) % static_cast<int>(delay_line_.size());
    delay_line_[delay_head_] = frozen ? last : now;
  }
  const Measured& used = delay_line_[(delay_head_ + 1) % delay_line_.size()];
  es_.com = used.com;
  es_.com_velocity = used.com_velocity;
  es_.yaw = used.yaw;
  es_.yaw_rate = used.yaw_rate;
}

// Blend the estimate with the controller's own reference for this instant (docs/mujoco.md).
ControllerInput MujocoPlant::blend(double t) {
  const Vec2 c_meas = es_.com.head<2>();
  const Vec2 xi_meas = c_meas + es_.com_velocity.head<2>() / omega_;
  if (k_ == 0 || reinit_blend_) {  // the start, or put down after a lift: from the estimate
    c_ref_ = c_meas;
    xi_ref_ = xi_meas;
    yaw_ref_ = es_.yaw;
    yaw_rate_ref_ = es_.yaw_rate;
    bias_yaw_ = bias_yaw_rate_ = 0.0;
    reinit_blend_ = false;
  }
  const double L = rs_.state_feedback_gain;
  c_hat_ = c_ref_ + L * (c_meas - c_ref_);
  xi_hat_ = xi_ref_ + L * (xi_meas - xi_ref_);
  ControllerInput in;
  in.time = t;
  in.com = Vec3(c_hat_.x(), c_hat_.y(), es_.com.z());
  in.com_velocity = omega_ * (xi_hat_ - c_hat_);
  const double Ly = rs_.yaw_feedback_gain;
  // The slowly varying part of the yaw error (a foot that slipped in yaw, compliance) is
  // estimated by a first-order filter and not fed back: the blend would otherwise turn a
  // constant offset into a yaw-rate drift of the plan (docs/mujoco.md).
  const double kb =
      rs_.yaw_bias_time_constant > 0 ? std::min(1.0, T_ / rs_.yaw_bias_time_constant) : 0.0;
  bias_yaw_ += kb * (wrap_angle(es_.yaw - yaw_ref_) - bias_yaw_);
  bias_yaw_rate_ += kb * (es_.yaw_rate - yaw_rate_ref_ - bias_yaw_rate_);
  in.yaw = yaw_ref_ + Ly * (wrap_angle(es_.yaw - yaw_ref_) - bias_yaw_);
  in.yaw_rate = yaw_rate_ref_ + Ly * (es_.yaw_rate - yaw_rate_ref_ - bias_yaw_rate_);
  in.left_foot = es_.left_foot;
  in.right_foot = es_.right_foot;
  return in;
}

ControllerInput MujocoPlant::measure(double t, const ControllerOutput& last) {
  // The fused estimator runs at every physics step (it integrates the accelerometer): its state
  // is already of this instant; the anchored one is evaluated here.
  es_ = est_settings_.estimation.fused && k_ > 0 ? est_->state() : est_->update(d_);
  es_raw_ = es_;  // logged as it is (com_est_*)
  apply_faults(t);
  ControllerInput in = blend(t);
  // The swing foot's contact as the sole forces measure it (contact-triggered touch-down).
  was_single_ = last.mode == GaitMode::kStepping && prev_support_ != Support::kDouble;
  swing_contact_ = SwingContact::kUnknown;
  if (was_single_)
    swing_contact_ = swing_loaded_     ? SwingContact::kLoaded
                     : swing_touching_ ? SwingContact::kTouching
                                       : SwingContact::kNoContact;
  in.swing_contact = swing_contact_;
  in.push_trigger_allowance = push_trigger_allowance(last);
  prev_step_ = last.step_index;
  push_recovery_ = last.push_recovery;
  ++k_;
  return in;
}

InteractionSensing MujocoPlant::sense_interaction(double, const ControllerInput&) {
  // Admittance (paper Sec. III-B): the hands' wrench measured over the previous cycle, in the
  // robot frame (estimated yaw).
  InteractionSensing s;
  hand_force_robot_ = rotation2(es_.yaw).transpose() * hand_force_.head<2>();
  hand_moment_used_ = hand_moment_;
  s.hand_force = hand_force_robot_;
  s.hand_moment = hand_moment_used_;
  // The felt force: the horizontal force the sole contacts do not explain of the estimated
  // CoM's momentum change over the last cycle (Newton; felt_force), in the robot frame. The
  // compensator takes it as the ZMP error it would cause at the CoM, F/(m ω²). (The contact
  // CoP minus the ZMP of the estimated CP motion, felt_zmp_error, reads each touch-down's
  // horizontal impulse as a force: docs/interaction.md.)
  const bool first = k_ == 1;
  const double m = robot_.mass;
  felt_error_ = !first ? Vec2(rotation2(es_.yaw).transpose() *
                              felt_force(m, felt_com_velocity_, es_.com_velocity.head<2>(),
                                         felt_contact_force_, T_) /
                              (m * omega_ * omega_))
                       : Vec2::Zero();
  felt_mz_ = !first ? felt_moment_ : 0.0;
  s.zmp_error = felt_error_;
  s.moment = felt_mz_;
  felt_com_velocity_ = es_.com_velocity.head<2>();
  return s;
}

void MujocoPlant::begin_cycle(const ControllerInput& in, const ControllerOutput& out,
                              PlantStep& ps) {
  // The single support ended (on time, early or late): the foot that swung has landed, at the
  // step's end or, with a ZMP transfer (docs/formulation.md), at the start of its double support.
  const bool transfer = out.mode == GaitMode::kStepping && out.support == Support::kDouble &&
                        out.step_index == prev_step_;
  if ((out.step_index != prev_step_ || transfer) && was_single_) {
    ps.touchdown = true;
    const bool left_landed = prev_support_ == Support::kRight;
    markers_.footsteps.push_back(FootstepMarker{left_landed ? lground_ : rground_, left_landed});
  }
  if (out.step_index != prev_step_) swing_held_ = false;
  if (out.support != prev_support_ && out.support != Support::kDouble) {
    est_->reanchor(out.support == Support::kLeft);
    if (est_tick_) est_tick_->reanchor(out.support == Support::kLeft);
  }
  const bool was_transfer = in_transfer_;
  in_transfer_ = out.mode == GaitMode::kStepping && out.support == Support::kDouble &&
                 (was_single_ || in_transfer_);
  begin_transfer_cycle(in.time, transfer && was_single_, out.step_index != prev_step_,
                       was_transfer);
  prev_support_ = out.support;
  // Reference state at the start of the cycle (what the controller planned from); the
  // reference for the next cycle is its prediction.
  cyc_ = Cycle{};
  cyc_.t = in.time;
  cyc_.c0 = c_hat_;
  cyc_.xi0 = xi_hat_;
  cyc_.lfoot0 = in.left_foot;
  cyc_.rfoot0 = in.right_foot;
  cyc_.in_yaw = in.yaw;
  cyc_.out = &out;
  cyc_.zmp_last = es_.zmp;  // at the last physics step of the cycle
  c_ref_ = out.com_ref.head<2>();
  xi_ref_ = out.cp_ref;
  yaw_ref_ = out.yaw_ref;
  yaw_rate_ref_ = out.yaw_rate_ref;
  hand_force_sum_.setZero();
  hand_moment_sum_ = 0.0;
  moment_sum_ = moment_n_ = 0.0;
  // Single support in this cycle: the swing foot follows its trajectory, the other one stands.
  cyc_.single = out.mode == GaitMode::kStepping && out.support != Support::kDouble;
  cyc_.stance[0] = !(cyc_.single && out.support == Support::kRight);
  cyc_.stance[1] = !(cyc_.single && out.support == Support::kLeft);
  hold_state_ = hold_ ? hold_->state() : HoldState::kContact;
  if (hold_state_ != HoldState::kContact && !holding_) begin_hold();
  holding_ = hold_state_ != HoldState::kContact;
}

// Contact lost (docs/stabilizer.md, "Contact loss"): from now on, lifted and put down until
// balanced, the IK holds the last targets (held_targets); the stabilizer's outputs are not applied.
void MujocoPlant::begin_hold() {
  held_tg_ = last_tg_;
  stab_apply_ = false;
}

// The held posture: the last targets with both soles brought to the ground plane (no swing, no
// late touch-down reach) and the CoM over the middle of the soles, at contact_hold.hold_speed.
IkTargets MujocoPlant::held_targets() {
  const double step = rs_.contact_hold.hold_speed * ik_every_ * dt_;
  const auto toward = [step](double& x, double goal) { x += std::clamp(goal - x, -step, step); };
  IkTargets& h = held_tg_;
  toward(h.left_sole.position.z(), 0.0);
  toward(h.right_sole.position.z(), 0.0);
  const Vec3 mid = 0.5 * (h.left_sole.position + h.right_sole.position);
  toward(h.com.x(), mid.x());
  toward(h.com.y(), mid.y());
  return h;
}

// contact_hold.carried_acceleration: the IMU's upward specific force after a physics step, the
// world z of its accelerometer's reading (site frame) rotated by its orientation sensor's
// quaternion: (R f)_z = 2 (q_x q_z − q_w q_y) f_x + 2 (q_y q_z + q_w q_x) f_y
// + (q_w² − q_x² − q_y² + q_z²) f_z, as the robot's IMU gives them (with mujoco.imu's errors).
void MujocoPlant::add_specific_force() {
  const mjtNum* q = d_->sensordata + hold_quat_adr_;
  const mjtNum* f = d_->sensordata + hold_acc_adr_;
  const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  hold_force_sum_ +=
      (2.0 * (q[1] * q[3] - q[0] * q[2]) * f[0] + 2.0 * (q[2] * q[3] + q[0] * q[1]) * f[1] +
       (q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3]) * f[2]) /
      n2;
  ++hold_force_n_;
}

// The contact-loss state machine at an IK tick, from the soles' F/T sensors and the estimate.
void MujocoPlant::update_hold() {
  if (!hold_) return;
  const FootWrenches fw = foot_wrench_->measure(d_);
  const EstimatedState& e = est_->state();
  ContactHoldInput hi;
  hi.left_force = fw.left.normal_force;
  hi.right_force = fw.right.normal_force;
  hi.cp = e.com.head<2>() + e.com_velocity.head<2>() / omega_;
  hi.com_velocity = e.com_velocity.head<2>();
  hi.support = hull_of(place_polygon(robot_.sole_polygon, e.left_foot),
                       place_polygon(robot_.sole_polygon, e.right_foot));
  if (hold_force_n_ > 0) hi.specific_force_z = hold_force_sum_ / hold_force_n_;
  hold_force_sum_ = 0.0;
  hold_force_n_ = 0;
  const HoldState before = hold_->state();
  if (hold_->update(hi) == HoldState::kContact && before != HoldState::kContact) {
    reinit_blend_ = true;  // balanced: the controller starts again from the estimate
    if (stab_) stab_->reset();
  }
}

// The IK at the start of an IK period `tau` into the cycle, and the servo setpoints.
void MujocoPlant::ik_step(double tau) {
  update_hold();
  if (cyc_.single)  // the soles' true ground-plane distance (log sole_gap_min)
    cyc_.sole_gap = std::min(
        cyc_.sole_gap, polygon_distance(place_polygon(robot_.sole_polygon, site_pose(id_.lsite)),
                                        place_polygon(robot_.sole_polygon, site_pose(id_.rsite))));
  const double ta = std::min(tau + ik_every_ * dt_, T_);  // the setpoint's target time
  update_transfer_load();
  update_transfer_feedforward(ta);
  const IkTargets tg = holding_ ? held_targets() : targets(tau, ta);
  foot_wrench_mean_.reset();  // the next period's samples
  last_tg_ = tg;
  const IkResult& ir = ik_->solve(tg, qseed_.data());
  if (ir.status == IkStatus::kInvalidInput || !ir.qpos.allFinite()) {
    ++ik_failures_;
    setpoint_from_ = setpoint_;  // hold the last setpoint (no allocation: same size)
    std::fill(ctrl_lead_.begin(), ctrl_lead_.end(), 0.0);
  } else {
    std::copy(ir.qpos.data(), ir.qpos.data() + m_->nq, qseed_.begin());
    set_servo_commands(ir.qpos.data());
    have_setpoint_ = true;
    if (ir.status != IkStatus::kConverged) ++ik_failures_;
  }
  cyc_.ik_com = std::max(cyc_.ik_com, ir.com_error);
  cyc_.ik_foot =
      std::max({cyc_.ik_foot, ir.left_foot_position_error, ir.right_foot_position_error});
  cyc_.ik_us += 1e6 * ir.solve_time;
  ik_us_.push_back(1e6 * ir.solve_time);
}

// The servos' commands from the IK's solution `qpos`. A PD servo (gain kp, bias −kp q − kv q̇)
// tracks the setpoint's velocity too: the command is q_ref + (kv / kp) q̇_ref, so the torque is
// kp (q_ref − q) + kv (q̇_ref − q̇). q̇_ref is the setpoint's change over the period times
// mujoco.servo_velocity_lead ℓ (an ankle's: servo_ankle_velocity_lead), plus (1 − ℓ) times the
// stabilizer's ankle offset's change: the offsets keep their whole lead (their admittance loop
// needs it; docs/mujoco.md).
void MujocoPlant::set_servo_commands(const double* qpos) {
  const double period = ik_every_ * dt_;
  for (int a = 0; a < m_->nu; ++a) {
    const double lead = servo_lead_share_[a];  // ℓ, the ankles' own (servo_ankle_velocity_lead)
    const double offset = ankle_offset(act_qadr_[a]);
    const double q_ref = qpos[act_qadr_[a]] + offset;
    const double qd = have_setpoint_ ? (q_ref - setpoint_[a]) / period : 0.0;
    const double qd_offset =
        have_setpoint_ ? (offset - (setpoint_[a] - setpoint_ik_[a])) / period : 0.0;
    setpoint_from_[a] = have_setpoint_ ? setpoint_[a] : q_ref;
    setpoint_[a] = q_ref;
    setpoint_ik_[a] = q_ref - offset;
    ctrl_lead_[a] = servo_lead_[a] * (lead * qd + (1.0 - lead) * qd_offset);
    d_->ctrl[a] = q_ref + ctrl_lead_[a];
  }
}

// The IK's targets at the setpoint's time `ta`: the CoM (com_target), the stance and swing soles
// with the touch-down logic and the stabilizer's height offsets, the pelvis yaw.
IkTargets MujocoPlant::targets(double tau, double ta) {
  const ControllerOutput& out = *cyc_.out;
  IkTargets tg;
  tg.com = com_target(tau, ta);
  const SwingFootState sw = out.swing_trajectory.evaluate(cyc_.t + ta);
  auto ground = [](const Pose2& p) { return SolePose{Vec3(p.x, p.y, 0.0), p.yaw}; };
  SolePose swing{sw.position, sw.yaw};
  if (swing_held_) {
    swing = swing_hold_;  // landed early: stay where it touched down
  } else {
    // Late: past the planned touch-down and still waiting, reach down for the ground.
    const double late = cyc_.t + ta - out.swing_trajectory.t_end();
    if (cyc_.single && out.late_cycles > 0 && late > 0)
      swing.position.z() = -std::min(rs_.touchdown_max_depth, rs_.touchdown_descent_speed * late);
  }
  if (!swing_held_ && cyc_.single)
    swing.position.z() =
        transfer_swing_height(out.swing_trajectory, swing_clearance(out, sw, ta), ta);
  last_swing_target_ = swing;
  last_swing_foot_ = cyc_.single ? swing_foot() : -1;
  tg.left_sole = cyc_.stance[0] ? ground(cyc_.lfoot0) : swing;
  tg.right_sole = cyc_.stance[1] ? ground(cyc_.rfoot0) : swing;
  // Late touch-down on time-driven switching: a stance sole without contact reaches down.
  if (cyc_.stance[0]) tg.left_sole.position.z() = -reach_[0];
  if (cyc_.stance[1]) tg.right_sole.position.z() = -reach_[1];
  if (cyc_.stance[0]) tg.left_sole.position.z() += 0.5 * transfer_z_;  // eq. D8
  if (cyc_.stance[1]) tg.right_sole.position.z() -= 0.5 * transfer_z_;
  if (cyc_.stance[0]) tg.left_sole.position.z() += load_ff_[0];  // eq. D9
  if (cyc_.stance[1]) tg.right_sole.position.z() += load_ff_[1];
  if (stab_apply_ && cyc_.stance[0])
    tg.left_sole.position.z() += stab_->result().left.height_offset;
  if (stab_apply_ && cyc_.stance[1])
    tg.right_sole.position.z() += stab_->result().right.height_offset;
  tg.pelvis_yaw = cyc_.in_yaw + wrap_angle(out.yaw_ref - cyc_.in_yaw) * (ta / T_);
  return tg;
}

// The sole that swings in this cycle (single support): 0 left, 1 right.
int MujocoPlant::swing_foot() const { return cyc_.stance[0] ? 1 : 0; }

// The swing sole's height target with the swing clearance (mujoco.swing_clearance_slope;
// docs/stabilizer.md, "Early landings after a push") and the landing speed
// (mujoco.swing_landing_speed; "Sideways pushes at L = 1"): in the swing's second half at least
// the slope times the horizontal distance of the target from the planned landing and the speed
// times the time left, at most the apex, until the planned touch-down.
// A landing re-planned far late in a swing (after a push) is then reached before the foot comes
// down; a foot already over its landing descends as planned.
double MujocoPlant::swing_clearance(const ControllerOutput& out, const SwingFootState& sw,
                                    double ta) const {
  const double z = sw.position.z();
  const SwingFootTrajectory& tr = out.swing_trajectory;
  const double t = cyc_.t + ta;
  if (t < 0.5 * (tr.t_start() + tr.t_end()) || t >= tr.t_end())
    return z;  // the first half, or late (reaching down for the ground)
  const double d = (sw.position.head<2>() - tr.landing().position()).norm();
  // The landing speed: at least v (t_end − t) above the ground until the planned touch-down.
  const double floor =
      std::max(rs_.swing_clearance_slope * d, rs_.swing_landing_speed * (tr.t_end() - t));
  return floor > 0 ? std::max(z, std::min(swing_apex_, floor)) : z;
}

// The IK's CoM target at the setpoint's time `ta`: the LIPM from the cycle's start state under
// the MPC's ZMP; with the stabilizer, from the CoM command state under its desired ZMP over this
// IK period, plus the CoM admittance's offset (docs/stabilizer.md, "Wired into the full robot").
Vec3 MujocoPlant::com_target(double tau, double ta) {
  const ControllerOutput& out = *cyc_.out;
  Vec3 com(0.0, 0.0, ik_com_height_);
  if (!stab_) {
    for (int h = 0; h < 2; ++h)
      com(h) = lipm_propagate(omega_, Vec2(cyc_.c0(h), cyc_.xi0(h)), out.zmp_ref(h), ta)(0);
    return com;
  }
  if (tau == 0.0) {  // re-based on the controller's state at each cycle's start
    c_cmd_ = cyc_.c0;
    xi_cmd_ = cyc_.xi0;
  }
  const Vec2 p_d = stabilize(tau);
  for (int h = 0; h < 2; ++h) {
    const Vec2 x = lipm_propagate(omega_, Vec2(c_cmd_(h), xi_cmd_(h)), p_d(h), ta - tau);
    c_cmd_(h) = x(0);
    xi_cmd_(h) = x(1);
    com(h) = x(0);
  }
  if (stab_apply_) com.head<2>() += stab_->result().com_offset;
  return com;
}

// One stabilizer update at the IK tick `tau` into the cycle (Kajita 2010; Caron 2019): the
// plan's ZMP and CP at this instant, the estimated CP and ZMP, the soles' F/T measurements.
// Returns the ZMP that drives the CoM command (the MPC's when the update did not run).
Vec2 MujocoPlant::stabilize(double tau) {
  const ControllerOutput& out = *cyc_.out;
  Vec2 xi_ref;
  for (int h = 0; h < 2; ++h)
    xi_ref(h) = lipm_propagate(omega_, Vec2(cyc_.c0(h), cyc_.xi0(h)), out.zmp_ref(h), tau)(1);
  const EstimatedState& e = est_tick_ ? est_tick_->update(d_) : est_->state();
  // The period's mean (mujoco.foot_wrench_period_mean) or the tick's sample.
  const FootWrenches fw =
      foot_wrench_mean_.samples() > 0 ? foot_wrench_mean_.mean() : foot_wrench_->measure(d_);
  StabilizerInput si;
  si.time = cyc_.t + tau;
  si.zmp_ref = out.zmp_ref;
  si.cp_ref = xi_ref;
  si.cp_ref_rate = omega_ * (xi_ref - out.zmp_ref);
  si.cp_measured = e.com.head<2>() + e.com_velocity.head<2>() / omega_;
  si.left_sole = cyc_.lfoot0;
  si.right_sole = cyc_.rfoot0;
  si.support = cyc_.single ? out.support : Support::kDouble;
  si.planned_touchdown = cyc_.single ? out.swing_trajectory.t_end() : kNaN;
  si.left = measured_sole(e.left_foot, fw.left);
  si.right = measured_sole(e.right_foot, fw.right);
  si.zmp_measured = measured_zmp(si.left, si.right, e.zmp);
  const StabilizerResult& r = stab_->update(si);
  stab_apply_ = r.status == StabilizerStatus::kOk;
  return stab_apply_ ? r.zmp_desired : out.zmp_ref;
}

// The stabilizer's ankle offset on the joint at `qadr` (0 when not applied): the sole's pitch
// about its y axis and roll about its x axis, signed by each joint's axis (set_up_stabilizer;
// icub_like: the sole's pitch is −ankle_pitch, its roll +l_ankle_roll and −r_ankle_roll).
double MujocoPlant::ankle_offset(int qadr) const {
  if (!stab_apply_) return 0.0;
  const StabilizerResult& r = stab_->result();
  if (qadr == ankle_qadr_[0]) return ankle_sign_[0] * r.left.ankle_offset.y();
  if (qadr == ankle_qadr_[1]) return ankle_sign_[1] * r.left.ankle_offset.x();
  if (qadr == ankle_qadr_[2]) return ankle_sign_[2] * r.right.ankle_offset.y();
  if (qadr == ankle_qadr_[3]) return ankle_sign_[3] * r.right.ankle_offset.x();
  return 0.0;
}

// External pushes (on the push body) and sustained forces (world frame) at time tn.
void MujocoPlant::apply_external_forces(double tn) {
  mju_zero(d_->xfrc_applied, 6 * m_->nbody);
  cyc_.ext_force = Vec2::Zero();
  for (const Push& p : pushes_) {
    const double dur = p.duration > 0 ? p.duration : dt_;
    if (tn >= p.t - 1e-12 && tn < p.t + dur - 1e-12) {
      for (int a = 0; a < 3; ++a) d_->xfrc_applied[6 * id_.push_body + a] += p.impulse[a] / dur;
      cyc_.ext_force += Vec2(p.impulse[0], p.impulse[1]) / dur;
    }
  }
  for (std::size_t i = 0; i < forces_.size(); ++i) {
    const ExternalForce& f = forces_[i];
    if (!(tn >= f.t && tn < f.t + f.duration)) continue;
    cyc_.ext_force += Vec2(f.force[0], f.force[1]);
    if (force_body_[i] >= 0) {
      for (int a = 0; a < 3; ++a) {
        d_->xfrc_applied[6 * force_body_[i] + a] += f.force[a];
        d_->xfrc_applied[6 * force_body_[i] + 3 + a] += f.torque[a];
      }
    } else {  // hands: half on each
      for (int hb : {id_.lhand, id_.rhand})
        for (int a = 0; a < 3; ++a) {
          d_->xfrc_applied[6 * hb + a] += 0.5 * f.force[a];
          d_->xfrc_applied[6 * hb + 3 + a] += 0.5 * f.torque[a];
        }
    }
  }
  lift_fz_ = lift_ ? lift_->apply(d_, tn) : 0.0;  // the scenario's lifts (the pelvis harness)
}

// After a physics step: the sole contact forces (measured ZMP, the compensator's contact force
// and free moment, falls) and the touch-down logic that reads them.
void MujocoPlant::read_contacts(double tau) {
  const ControllerOutput& out = *cyc_.out;
  double fz_l = 0, fz_r = 0;
  Vec2 mom = Vec2::Zero();
  Vec2 fh = Vec2::Zero();  // horizontal contact force on the robot and its vertical moment
  double mz = 0.0;         // about the world origin (the compensator's moment channel)
  mjtNum f6[6];
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const int other = c.geom1 == id_.floor ? c.geom2 : c.geom2 == id_.floor ? c.geom1 : -1;
    if (other < 0) continue;
    if (other != id_.lgeom && other != id_.rgeom) {
      fallen_ = true;  // a body other than the soles touches the floor
      continue;
    }
    mj_contactForce(m_, d_, i, f6);
    const double fz = std::abs(f6[0] * c.frame[2]);
    (other == id_.lgeom ? fz_l : fz_r) += fz;
    mom += fz * Vec2(c.pos[0], c.pos[1]);
    // Contact frame rows: normal (from geom1 to geom2), tangents; force on geom2.
    const double sg = c.geom2 == id_.floor ? -1.0 : 1.0;
    const Vec2 fc = sg * Vec2(f6[0] * c.frame[0] + f6[1] * c.frame[3] + f6[2] * c.frame[6],
                              f6[0] * c.frame[1] + f6[1] * c.frame[4] + f6[2] * c.frame[7]);
    fh += fc;
    mz += c.pos[0] * fc.y() - c.pos[1] * fc.x() +
          sg * (f6[3] * c.frame[2] + f6[4] * c.frame[5] + f6[5] * c.frame[8]);
  }
  cyc_.contact_force_sum += fh;
  if (fz_l + fz_r > est_settings_.contact_threshold) {
    // The free moment about the CoP: what an external vertical torque is balanced by.
    const Vec2 p = mom / (fz_l + fz_r);
    moment_sum_ -= mz - (p.x() * fh.y() - p.y() * fh.x());
    moment_n_ += 1.0;
    cyc_.zmp_sum += mom / (fz_l + fz_r);
    cyc_.zmp_n += 1.0;
  }
  // The row's ZMP and contact state are of the same instant, with the same 1 N bound.
  cyc_.zmp_last_valid = fz_l + fz_r > kLoadedSoleForce;
  if (cyc_.zmp_last_valid) cyc_.zmp_last = mom / (fz_l + fz_r);
  cyc_.lfz = fz_l;
  cyc_.rfz = fz_r;
  period_fz_[0] += fz_l;
  period_fz_[1] += fz_r;
  ++period_n_;
  // Early touch-down: the swing foot carries load late in the step; hold it where it landed
  // until the switch (the controller fixes the next footstep there).
  const double swing_fz = out.support == Support::kLeft ? fz_r : fz_l;
  // Landed: the swing foot carries its share of the weight, not only a contact.
  swing_touching_ = cyc_.single && swing_fz > est_settings_.contact_threshold;
  swing_loaded_ = swing_touching_ && swing_fz > rs_.touchdown_load_fraction * (fz_l + fz_r);
  const double window = early_touchdown_window_;
  const double left = out.swing_trajectory.t_end() - (cyc_.t + tau + dt_);
  if (swing_loaded_ && !swing_held_ && window > 0 && left <= window + 1e-9) {
    swing_held_ = true;
    swing_hold_ = last_swing_target_;
    swing_hold_.position.z() = std::min(0.0, swing_hold_.position.z());
  }
  // Late touch-down: a sole that should carry the robot and has no contact is sent down (at
  // most touchdown_max_depth), and back up at the same rate once in contact.
  const double rate = rs_.touchdown_descent_speed * dt_;
  const double fz[2] = {fz_l, fz_r};
  for (int f = 0; f < 2; ++f)
    reach_[f] = !cyc_.stance[f] || out.mode != GaitMode::kStepping ? 0.0
                : unloading(f)                                     ? std::max(0.0, reach_[f] - rate)
                : fz[f] > est_settings_.contact_threshold
                    ? std::max(0.0, reach_[f] - rate)
                    : std::min(rs_.touchdown_max_depth, reach_[f] + rate);
  if (fz_l > kLoadedSoleForce) lground_ = site_pose(id_.lsite);
  if (fz_r > kLoadedSoleForce) rground_ = site_pose(id_.rsite);
}

// servo_interpolation: physics step `s`'s setpoint, the straight line from the previous solve's
// to the last one at the end of the step, plus the period's velocity feedforward (ik_step()).
void MujocoPlant::interpolate_setpoints(int s) {
  const double w = static_cast<double>(s % ik_every_ + 1) / ik_every_;
  for (int a = 0; a < m_->nu; ++a)
    d_->ctrl[a] = setpoint_from_[a] + w * (setpoint_[a] - setpoint_from_[a]) + ctrl_lead_[a];
}

void MujocoPlant::physics_step(int s) {
  const double tau = s * dt_;
  if (s % ik_every_ == 0) ik_step(tau);
  if (rs_.servo_interpolation && have_setpoint_) interpolate_setpoints(s);
  apply_external_forces(cyc_.t + tau);
  mj_step(m_, d_);
  if (step_acc_) step_acc_->apply(d_);
  if (imu_noise_) imu_noise_->apply(d_, dt_);
  if (hold_acc_adr_ >= 0) add_specific_force();
  if (est_settings_.estimation.fused) est_->update(d_);
  if (stab_ && rs_.foot_wrench_period_mean) foot_wrench_mean_.add(foot_wrench_->measure(d_));
  if (hand_wrench_) {
    const HandWrench hw = hand_wrench_->measure(d_);
    hand_force_sum_ += hw.force;
    hand_moment_sum_ += hw.vertical_moment;
  }
  for (int a = 0; a < m_->nu; ++a)
    if (torque_limited(m_, a)) {
      const double r = std::abs(d_->actuator_force[a]) / m_->actuator_forcerange[2 * a + 1];
      if (r > cyc_.torque_ratio) {
        cyc_.torque_ratio = r;
        cyc_.torque_worst = a;
      }
      if (r >= kTorqueLimitRatio) at_limit_[a] = 1;
    }
  read_contacts(tau);
  if (d_->xpos[3 * id_.root + 2] < rs_.fall_pelvis_height) fallen_ = true;
  if (video_ && ((k_ - 1) * steps_per_cycle_ + s) % frame_every_ == 0) {
    const ControllerOutput& out = *cyc_.out;
    markers_.com = Vec2(d_->subtree_com[3 * id_.root], d_->subtree_com[3 * id_.root + 1]);
    markers_.zmp_ref = out.zmp_ref;
    if (cyc_.zmp_n > 0) markers_.zmp = cyc_.zmp_sum / cyc_.zmp_n;
    markers_.capture_point = cyc_.xi0;
    markers_.next_footstep = FootstepMarker{out.landing, out.support == Support::kRight};
    video_->add_frame(d_, markers_);
  }
}

// The cycle's servos at their torque limit into the run's counts (summary torque_limit_*).
void MujocoPlant::count_torque_limits() {
  bool any = false;
  for (int a = 0; a < m_->nu; ++a) {
    limit_cycles_[a] += at_limit_[a];
    any = any || at_limit_[a];
    at_limit_[a] = 0;
  }
  any_limit_cycles_ += any ? 1 : 0;
  ++limit_cycles_run_;
}

// The cycle's means (what the interaction feedback reads next cycle) and the true CoM.
void MujocoPlant::end_cycle() {
  count_torque_limits();
  hand_force_ = hand_force_sum_ / steps_per_cycle_;
  felt_contact_force_ = cyc_.contact_force_sum / steps_per_cycle_;
  felt_moment_ = moment_n_ > 0 ? moment_sum_ / moment_n_ : 0.0;
  hand_moment_ = hand_moment_sum_ / steps_per_cycle_;
  const int root = id_.root;
  com_ =
      Vec3(d_->subtree_com[3 * root], d_->subtree_com[3 * root + 1], d_->subtree_com[3 * root + 2]);
  vel_ = (com_ - com_prev_) / (steps_per_cycle_ * dt_);
  com_prev_ = com_;
  ik_com_worst_ = std::max(ik_com_worst_, cyc_.ik_com);
  ik_foot_worst_ = std::max(ik_foot_worst_, cyc_.ik_foot);
}

PlantStep MujocoPlant::advance(const ControllerInput& in, const ControllerOutput& out) {
  PlantStep ps;
  if (fallen_) {
    ps.fallen = true;
    return ps;
  }
  begin_cycle(in, out, ps);
  planned_support_ = out.support;
  early_touchdown_ = out.early_touchdown;
  contact_switch_ = out.contact_switch;
  for (int s = 0; s < steps_per_cycle_; ++s) {
    physics_step(s);
    if (fallen_) break;
  }
  end_cycle();
  if (!com_.allFinite()) fallen_ = true;
  cyc_.out = nullptr;
  ps.fallen = fallen_;
  return ps;
}

namespace {

// The true capture point with the instantaneous CoM velocity, at the instant of `com` (the derived
// quantities of the last physics step), and the true soles; the push sweep's bound reads them.
void write_true_state(LogRow& row, const mjModel* m, mjData* d, const Vec3& com, double omega,
                      int root, int lsite, int rsite) {
  mj_subtreeVel(m, d);
  const double* v = d->subtree_linvel + 3 * root;
  row.set(Col::true_cp_x, com.x() + v[0] / omega);
  row.set(Col::true_cp_y, com.y() + v[1] / omega);
  row.set(Col::lsole_x, d->site_xpos[3 * lsite]);
  row.set(Col::lsole_y, d->site_xpos[3 * lsite + 1]);
  row.set(Col::rsole_x, d->site_xpos[3 * rsite]);
  row.set(Col::rsole_y, d->site_xpos[3 * rsite + 1]);
}

void write_velocity_integral_log(LogRow& row, const VelocityIntegral& vi) {
  row.set(Col::vint_vx, vi.correction().vx);
  row.set(Col::vint_vy, vi.correction().vy);
  row.set(Col::vint_ex, vi.error().x());
  row.set(Col::vint_ey, vi.error().y());
}

}  // namespace

// The true state of the simulated robot (privileged, for evaluation), the estimate the
// controller used and the measured ZMP.
void MujocoPlant::write_log(LogRow& row) const {
  const EstimatedState& estimate = es_raw_;  // at the cycle's start, before the faults
  row.set(Col::com_x, com_.x());
  row.set(Col::com_y, com_.y());
  row.set(Col::com_z, com_.z());
  row.set(Col::com_vx, vel_.x());
  row.set(Col::com_vy, vel_.y());
  row.set(Col::cp_x, com_.x() + vel_.x() / omega_);
  row.set(Col::cp_y, com_.y() + vel_.y() / omega_);
  // zmp_x/y: the measured ZMP at the end of the cycle, the same instant as the contact state
  // (`support`) and the foot poses of the row; zmp_avg_x/y: its mean over the cycle.
  const Vec2 zmp_avg = cyc_.zmp_n > 0 ? Vec2(cyc_.zmp_sum / cyc_.zmp_n) : Vec2(es_.zmp);
  const Vec2 zmp = cyc_.zmp_last_valid ? cyc_.zmp_last : zmp_avg;
  row.set(Col::zmp_x, zmp.x());
  row.set(Col::zmp_y, zmp.y());
  row.set(Col::zmp_avg_x, zmp_avg.x());
  row.set(Col::zmp_avg_y, zmp_avg.y());
  row.set(Col::yaw, estimate.yaw);
  row.set(Col::yaw_rate, estimate.yaw_rate);
  // The contact state of the row is physical: a sole that carries any load (> 1 N) supports
  // the robot and bounds the measured ZMP, even below the controller's contact threshold.
  const bool lc = cyc_.lfz > kLoadedSoleForce, rc = cyc_.rfz > kLoadedSoleForce;
  row.set(Col::support, lc && rc ? 2.0
                        : lc     ? 0.0
                        : rc     ? 1.0
                                 : static_cast<double>(static_cast<int>(planned_support_)));
  row.set(Col::lfoot_x, lground_.x);
  row.set(Col::lfoot_y, lground_.y);
  row.set(Col::lfoot_yaw, lground_.yaw);
  row.set(Col::rfoot_x, rground_.x);
  row.set(Col::rfoot_y, rground_.y);
  row.set(Col::rfoot_yaw, rground_.yaw);
  row.set(Col::fallen, fallen_ ? 1.0 : 0.0);
  row.set(Col::ext_fx, cyc_.ext_force.x());
  row.set(Col::ext_fy, cyc_.ext_force.y());
  row.set(Col::pelvis_z, d_->xpos[3 * id_.root + 2]);
  row.set(Col::ik_com_error, cyc_.ik_com);
  row.set(Col::ik_foot_error, cyc_.ik_foot);
  row.set(Col::ik_us, cyc_.ik_us);
  row.set(Col::planned_support, static_cast<int>(planned_support_));
  row.set(Col::com_est_x, estimate.com.x());
  row.set(Col::com_est_y, estimate.com.y());
  row.set(Col::lfoot_fz, cyc_.lfz);
  row.set(Col::rfoot_fz, cyc_.rfz);
  row.set(Col::torque_ratio, cyc_.torque_ratio);
  row.set(Col::torque_worst, cyc_.torque_worst);
  row.set(Col::hand_fx, hand_force_robot_.x());
  row.set(Col::hand_fy, hand_force_robot_.y());
  row.set(Col::hand_mz, hand_moment_used_);
  row.set(Col::swing_contact, static_cast<int>(swing_contact_));
  row.set(Col::early_touchdown, early_touchdown_ ? 1.0 : 0.0);
  row.set(Col::contact_switch, contact_switch_ ? 1.0 : 0.0);
  row.set(Col::stance_reach, std::max(reach_[0], reach_[1]));
  const double mw2 = robot_.mass * omega_ * omega_;
  row.set(Col::felt_fx, mw2 * felt_error_.x());
  row.set(Col::felt_fy, mw2 * felt_error_.y());
  row.set(Col::felt_mz, felt_mz_);
  if (stab_) write_stabilizer_log(row, stab_->result());  // else 0 (the row is cleared)
  row.set(Col::contact_hold, static_cast<int>(hold_state_));
  row.set(Col::lift_fz, lift_fz_);
  row.set(Col::pelvis_x, d_->xpos[3 * id_.root]);
  row.set(Col::pelvis_y, d_->xpos[3 * id_.root + 1]);
  const int f = cyc_.single ? swing_foot() : -1;
  row.set(Col::swing_z_target,
          f >= 0 && last_swing_foot_ == f ? last_swing_target_.position.z() : 0.0);
  const EstimatedState& e = est_->state();
  row.set(Col::swing_z_est, f < 0 ? 0.0 : f == 0 ? e.left_foot_z : e.right_foot_z);
  const double zl = d_->site_xpos[3 * id_.lsite + 2], zr = d_->site_xpos[3 * id_.rsite + 2];
  row.set(Col::swing_z_true, f < 0 ? 0.0 : f == 0 ? zl : zr);
  row.set(Col::stance_z_true, f < 0 ? std::min(zl, zr) : f == 0 ? zr : zl);
  write_true_state(row, m_, d_, com_, omega_, id_.root, id_.lsite, id_.rsite);
  const Pose2 sw = f < 0 ? Pose2{0.0, 0.0, 0.0} : site_pose(f == 0 ? id_.lsite : id_.rsite);
  row.set(Col::swing_x_true, sw.x);
  row.set(Col::swing_y_true, sw.y);
  row.set(Col::swing_yaw_true, sw.yaw);
  row.set(Col::sole_gap_min, f < 0 || !std::isfinite(cyc_.sole_gap) ? 0.0 : cyc_.sole_gap);
  if (vint_) write_velocity_integral_log(row, *vint_);
  row.set(Col::cp_trigger, trigger_ ? trigger_last_ : trigger_fixed_);
}

void MujocoPlant::summarize(RunSummary& s) const {
  s.extra = {{"ik_com_error_max_m", ik_com_worst_},
             {"ik_foot_error_max_m", ik_foot_worst_},
             {"ik_not_converged_calls", static_cast<double>(ik_failures_)},
             {"ik_us_median", percentile(ik_us_, 0.5)},
             {"ik_us_p99", percentile(ik_us_, 0.99)},
             {"physics_time_step", dt_},
             {"ik_period", ik_every_ * dt_}};
  const double n = std::max(1.0, static_cast<double>(limit_cycles_run_));
  s.torque_limit_share = static_cast<double>(any_limit_cycles_) / n;
  s.torque_limit_by_joint.clear();
  for (int a = 0; a < m_->nu; ++a)
    if (torque_limited(m_, a)) {
      const char* name = mj_id2name(m_, mjOBJ_ACTUATOR, a);
      s.torque_limit_by_joint.push_back(
          {name ? name : std::to_string(a), static_cast<double>(limit_cycles_[a]) / n});
    }
  if (!hold_) return;
  s.extra.emplace_back("contact_losses", static_cast<double>(hold_->losses()));
  if (rs_.contact_hold.carried_acceleration > 0.0)
    s.extra.emplace_back("contact_flights", static_cast<double>(hold_->flights()));
  s.extra.emplace_back("contact_hold_s", hold_->held_time());
  s.extra.emplace_back("resume_after_put_down_max_s", hold_->resume_delay_max());
}

void MujocoPlant::finish() {
  if (!video_) return;
  video_->close();
  const std::string sheet = options_.contact_sheet_path.empty()
                                ? (fs::path(options_.video_path).replace_extension(".png")).string()
                                : options_.contact_sheet_path;
  video_->write_contact_sheet(sheet);
  video_.reset();
}

std::unique_ptr<Plant> make_mujoco_plant(const Scenario& scenario,
                                         const MujocoRunOptions& options) {
  scenario.validate();
  return std::make_unique<MujocoPlant>(scenario, options);
}

}  // namespace cpwalk::mujoco
