#pragma once
/// @file
/// @brief The full robot as a Plant (cpwalk/sim/plant.hpp): MuJoCo physics at the model's time
/// step, the state estimator, its blend with the controller's plan and the measurement faults,
/// the whole-body IK at `ik_period` and the PD servos (mujoco_runner.hpp describes the loop).

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "cpwalk/mujoco/foot_wrench.hpp"
#include "cpwalk/mujoco/hand_wrench.hpp"
#include "cpwalk/mujoco/imu_noise.hpp"
#include "cpwalk/mujoco/mujoco_runner.hpp"
#include "cpwalk/mujoco/pelvis_lift.hpp"
#include "cpwalk/mujoco/state_estimator.hpp"
#include "cpwalk/mujoco/step_accelerometer.hpp"
#include "cpwalk/mujoco/video_renderer.hpp"
#include "cpwalk/mujoco/whole_body_ik.hpp"
#include "cpwalk/sim/plant.hpp"
#include "cpwalk/stabilizer/contact_hold.hpp"
#include "cpwalk/stabilizer/push_trigger.hpp"
#include "cpwalk/stabilizer/stabilizer.hpp"
#include "cpwalk/stabilizer/velocity_integral.hpp"

namespace cpwalk::mujoco {

/// @brief The full robot driven by ClosedLoop; throws ConfigError (bad model, missing names, no
/// EGL context for a video) on construction.
class MujocoPlant final : public Plant {
 public:
  /// @brief The scenario's `mujoco` settings, pushes and forces (validated by the caller).
  MujocoPlant(const Scenario& scenario, const MujocoRunOptions& options);
  ~MujocoPlant() override;

  std::string name() const override { return "mujoco"; }
  const RobotDescription& robot() const override { return robot_; }
  std::size_t log_column_count() const override { return kLogColumnCount; }
  ControllerInput measure(double t, const ControllerOutput& last) override;
  InteractionSensing sense_interaction(double t, const ControllerInput& in) override;
  PlantStep advance(const ControllerInput& in, const ControllerOutput& out) override;
  void write_log(LogRow& row) const override;
  void add_push(const Push& push) override;
  void add_force(const ExternalForce& force) override;
  void summarize(RunSummary& summary) const override;
  void finish() override;
  /// @brief False while the robot is lifted or, put down again, not yet balanced (ContactHold).
  bool stepping_allowed() const override { return !hold_ || hold_->stepping_allowed(); }
  /// @brief The velocity integral's correction (mujoco.velocity_integral), zero when off.
  VelocityCommand command_correction(const ControllerInput& in) override;

  /// @brief The simulation (read-only: for a viewer).
  const mjData* data() const { return d_; }
  /// @brief The model.
  const mjModel* model() const { return m_; }

 private:
  struct Ids {
    int push_body, root, lgeom, rgeom, floor, lsite, rsite, lhand, rhand;
  };
  // Degraded estimate (noise_com_velocity, delay_cycles, freeze_*): a delay line of what the
  // controller is given, allocated once.
  struct Measured {
    Vec3 com, com_velocity;
    double yaw, yaw_rate;
  };
  // The cycle being advanced: what the controller planned from, and the sums over its physics.
  struct Cycle {
    double t = 0.0;
    Vec2 c0{0, 0}, xi0{0, 0};
    Pose2 lfoot0, rfoot0;
    double in_yaw = 0.0;
    bool single = false, stance[2] = {true, true};
    const ControllerOutput* out = nullptr;
    double ik_com = 0.0, ik_foot = 0.0, ik_us = 0.0;
    double sole_gap = kInf;  // smallest true distance of the two soles at the IK ticks (single)
    Vec2 zmp_sum{0, 0}, contact_force_sum{0, 0}, zmp_last{0, 0}, ext_force{0, 0};
    double zmp_n = 0.0, lfz = 0.0, rfz = 0.0, torque_ratio = 0.0;
    bool zmp_last_valid = false;
    int torque_worst = 0;
  };

  MujocoSimSettings rs_;
  MujocoRunOptions options_;
  StateEstimatorSettings est_settings_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  RobotDescription robot_;
  Ids id_{};
  double T_, dt_, omega_;
  int steps_per_cycle_, ik_every_, frame_every_;
  std::vector<Push> pushes_;
  std::vector<ExternalForce> forces_;
  std::vector<int> force_body_;
  std::unique_ptr<HandWrenchEstimator> hand_wrench_;
  std::unique_ptr<StateEstimator> est_;
  std::unique_ptr<WholeBodyIk> ik_;
  std::unique_ptr<VideoRenderer> video_;
  // the stabilizer (scenario `stabilizer.enabled`, docs/stabilizer.md): null when off
  StabilizerSettings stab_settings_;
  std::unique_ptr<Stabilizer> stab_;
  std::unique_ptr<FootWrenchEstimator> foot_wrench_;
  FootWrenchMean foot_wrench_mean_;  // mujoco.foot_wrench_period_mean: this IK period's samples
  std::unique_ptr<StateEstimator> est_tick_;     // per-IK-tick estimate (anchored estimation only)
  std::unique_ptr<StepAccelerometer> step_acc_;  // mujoco.accelerometer_from_step, or none
  std::unique_ptr<ImuNoise> imu_noise_;   // errors of the IMU's readings (mujoco.imu), or none
  Vec2 c_cmd_{0, 0}, xi_cmd_{0, 0};       // the IK's CoM command state (LIPM)
  int ankle_qadr_[4] = {-1, -1, -1, -1};  // qpos of l_ankle_pitch, l_ankle_roll, r_…, r_…
  double ankle_sign_[4] = {1, 1, 1, 1};   // joint angle per sole rotation (ankle_offset)
  bool stab_apply_ = false;               // the last update's outputs are applied
  // the load transfer in double support (mujoco.transfer, eq. D8): null when off or σ = 0
  std::unique_ptr<ForceDifferenceControl> transfer_fd_;
  Polygon2 sole_local_;               // the sole polygon in its own frame
  bool in_transfer_ = false;          // this cycle is in a walking step's transfer
  double transfer_z_ = 0.0;           // m, z of eq. D8 (left sole +z/2, right −z/2)
  double period_fz_[2] = {0.0, 0.0};  // N, the soles' normal forces summed over the IK period
  int period_n_ = 0;                  // physics steps in period_fz_
  // eq. D9 (mujoco.transfer.landing_depth, unload_height): the soles' height feedforward
  int transfer_d_ = 0;                   // d: cycles of a step's transfer (0: no transfer)
  double transfer_t0_ = 0.0;             // s, the current transfer's start (the touch-down)
  int landed_ = -1;                      // the sole that landed at its start (0 left, 1 right)
  double load_ff_[2] = {0.0, 0.0};       // m, the stance soles' height offsets
  double load_ff_from_[2] = {0.0, 0.0};  // m, their values at the transfer's start
  double liftoff_z_ = 0.0;  // m, the old sole's offset at the switch: the swing starts there
  // contact loss (mujoco.contact_hold, docs/stabilizer.md "Contact loss") and the lifts
  std::unique_ptr<ContactHold> hold_;              // null when disabled
  std::unique_ptr<PelvisLift> lift_;               // null without lifts
  std::unique_ptr<VelocityIntegral> vint_;         // mujoco.velocity_integral, null when off
  std::unique_ptr<PushTriggerAllowance> trigger_;  // mujoco.push_trigger, null when off
  int trigger_bin_ = -1;        // the cycle of the step the last allowance was for (-1: standing)
  double trigger_fixed_ = 0.0;  // m, controller.push_recovery_trigger
  double trigger_last_ = 0.0;   // m, the last cycle's trigger (fixed + allowance)
  bool push_recovery_ = false;  // the last output was in push recovery
  HoldState hold_state_ = HoldState::kContact;  // at the cycle's start (logged)
  // contact_hold.carried_acceleration > 0: the IMU's upward specific force summed over the IK
  // period (its quaternion and accelerometer sensors' data addresses; -1: not read)
  int hold_quat_adr_ = -1, hold_acc_adr_ = -1;
  double hold_force_sum_ = 0.0;
  int hold_force_n_ = 0;
  bool holding_ = false;       // this cycle holds the posture (lifted at its start)
  bool reinit_blend_ = false;  // put down: the next blend starts from the estimate
  IkTargets last_tg_, held_tg_;
  double lift_fz_ = 0.0;  // N, the lift's vertical force at the last physics step
  Markers markers_;
  std::vector<int> act_qadr_;
  std::vector<double> qseed_, setpoint_, servo_lead_, ik_us_;
  std::vector<double> servo_lead_share_;  // ℓ per actuator (servo_ankle_velocity_lead)
  // servo_interpolation: the previous solve's setpoint and the velocity feedforward of the period
  std::vector<double> setpoint_from_, ctrl_lead_;
  std::vector<double> setpoint_ik_;  // the last setpoints without the stabilizer's ankle offsets
  bool have_setpoint_ = false;
  long k_ = 0;  // cycles measured
  // summary
  double ik_com_worst_ = 0.0, ik_foot_worst_ = 0.0;
  int ik_failures_ = 0;
  // servos at their torque limit (summary torque_limit_*): in this cycle, and cycles counted
  std::vector<char> at_limit_;
  std::vector<long> limit_cycles_;
  long any_limit_cycles_ = 0, limit_cycles_run_ = 0;
  // feet, contacts and the touch-down logic
  Pose2 lground_, rground_;
  Support prev_support_ = Support::kDouble;
  long prev_step_ = 0;
  bool was_single_ = false;
  SwingContact swing_contact_ = SwingContact::kUnknown;
  bool swing_touching_ = false;  // the swing foot touched the ground at the last physics step …
  bool swing_loaded_ = false;    // … and carried its share of the weight
  bool swing_held_ = false;      // it landed early: held where it touched down until the switch
  SolePose swing_hold_{Vec3::Zero(), 0.0}, last_swing_target_{Vec3::Zero(), 0.0};
  double reach_[2] = {0.0, 0.0};  // m, how far below the ground each stance sole is sent
  int last_swing_foot_ = -1;      // 0 left, 1 right: the sole of last_swing_target_ (−1: none)
  double ik_com_height_ = 0.0, early_touchdown_window_ = 0.0;
  double swing_apex_ = 0.028;  // m, the controller's swing apex (the clearance's cap)
  // the estimate, its faults and its blend with the plan
  EstimatedState es_;
  EstimatedState es_raw_;  // the estimator's output at the cycle's start (logged)
  std::vector<Measured> delay_line_;
  int delay_head_ = 0;
  bool delay_primed_ = false;
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  Vec2 c_ref_{0, 0}, xi_ref_{0, 0}, c_hat_{0, 0}, xi_hat_{0, 0};
  double yaw_ref_ = 0.0, yaw_rate_ref_ = 0.0, bias_yaw_ = 0.0, bias_yaw_rate_ = 0.0;
  // interaction sensing
  Vec3 hand_force_sum_ = Vec3::Zero(), hand_force_ = Vec3::Zero();  // world; cycle sum, mean
  double hand_moment_sum_ = 0.0, hand_moment_ = 0.0;
  Vec2 felt_contact_force_{0, 0}, felt_com_velocity_{0, 0};
  double felt_moment_ = 0.0, moment_sum_ = 0.0, moment_n_ = 0.0;
  Vec2 hand_force_robot_{0, 0}, felt_error_{0, 0};
  double hand_moment_used_ = 0.0, felt_mz_ = 0.0;
  // the cycle just advanced, for write_log()
  Cycle cyc_;
  Vec3 com_prev_ = Vec3::Zero(), com_ = Vec3::Zero(), vel_ = Vec3::Zero();
  Support planned_support_ = Support::kDouble;
  bool early_touchdown_ = false, contact_switch_ = false, fallen_ = false;

  void set_up(const Scenario& sc);
  void set_up_servos();
  void apply_faults(double t);
  ControllerInput blend(double t);
  void begin_cycle(const ControllerInput& in, const ControllerOutput& out, PlantStep& ps);
  void ik_step(double tau);
  void set_servo_commands(const double* qpos);
  IkTargets targets(double tau, double ta);
  double swing_clearance(const ControllerOutput& out, const SwingFootState& sw, double ta) const;
  int swing_foot() const;
  IkTargets held_targets();
  void update_hold();
  void begin_hold();
  void set_up_stabilizer(const RobotDescription& robot);
  void set_up_imu();
  void set_up_transfer(const Scenario& sc);
  void update_transfer_load();
  void update_transfer_feedforward(double ta);
  bool unloading(int f) const;
  void begin_transfer_cycle(double t, bool touchdown, bool stepped, bool was_transfer);
  double transfer_swing_height(const SwingFootTrajectory& tr, double z, double ta) const;
  void set_up_imu_noise();
  void apply_model_errors();
  double push_trigger_allowance(const ControllerOutput& last);  // mujoco.push_trigger
  void set_up_contact_hold(const Scenario& sc);
  void add_specific_force();  // contact_hold.carried_acceleration: this physics step's sample
  Vec2 stabilize(double tau);
  Vec3 com_target(double tau, double ta);
  double ankle_offset(int qadr) const;
  void apply_external_forces(double tn);
  void read_contacts(double tau);
  void physics_step(int s);
  void interpolate_setpoints(int s);
  void count_torque_limits();
  void end_cycle();
  Pose2 site_pose(int site) const;
  int force_body(const ExternalForce& f, std::size_t index) const;
};

/// @brief A MujocoPlant for `scenario` (validated here) behind the Plant interface.
std::unique_ptr<Plant> make_mujoco_plant(const Scenario& scenario,
                                         const MujocoRunOptions& options = {});

}  // namespace cpwalk::mujoco
