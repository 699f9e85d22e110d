#pragma once
/// @file
/// @brief Whole-body inverse kinematics of a floating-base humanoid on a MuJoCo model
/// (docs/ik.md).
///
/// From the walking controller's references — CoM position, the two sole poses (flat,
/// position + yaw, world frame), pelvis yaw and optionally trunk yaw — find the full
/// configuration qpos (floating base + every joint) so that the caller can send the joint part to
/// the position actuators. Differential IK on MuJoCo's Jacobians, two priority levels:
///   - level 1 (weighted, Levenberg-Marquardt damped least squares, 18 rows):
///     CoM position (3), left sole position (3) + orientation (3), right sole position (3) +
///     orientation (3), pelvis orientation (3: upright, yaw following the target);
///   - level 2 (in the null space of level 1): posture — every joint towards `posture`
///     (regularises torso and arms; the torso_yaw joint follows the trunk-yaw target).
///
/// Joint limits (with a margin) are enforced every iteration: joints at a limit that the step
/// pushes outwards are locked for that iteration, and the configuration is clamped.
///
/// The IK never touches the simulation: it owns a kinematic mjData of its own, and solve() does
/// not allocate heap memory (all matrices are sized at construction).

#include <mujoco/mujoco.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cpwalk/core/types.hpp"
#include "cpwalk/mujoco/fast_kinematics.hpp"

namespace cpwalk::mujoco {

/// @brief Settings of WholeBodyIk. Names must exist in the model (ConfigError otherwise).
struct WholeBodyIkSettings {
  // ---- model names ----
  std::string left_sole_site = "l_sole";   ///< site at the left sole centre, x forward, z up
  std::string right_sole_site = "r_sole";  ///< site at the right sole centre
  std::string pelvis_body = "pelvis";      ///< root body (its subtree CoM is the robot's CoM)
  std::string free_joint = "root";         ///< free joint of the pelvis
  /** @brief Joint following IkTargets::torso_yaw (relative to the pelvis yaw); "" = none. Its
   *  axis must be vertical at the posture, up or down (a down axis is followed with the sign
   *  reversed, as iCub's). */
  std::string torso_yaw_joint = "torso_yaw";
  /// @brief Leg joints: must exist (checked at construction); they and the floating base carry the
  /// level-1 tasks at full mobility.
  std::vector<std::string> leg_joints = {
      "l_hip_pitch", "l_hip_roll", "l_hip_yaw", "l_knee", "l_ankle_pitch", "l_ankle_roll",
      "r_hip_pitch", "r_hip_roll", "r_hip_yaw", "r_knee", "r_ankle_pitch", "r_ankle_roll"};

  // ---- level-1 task weights (relative; matter when the tasks conflict / are unreachable) ----
  double com_weight = 1.0;                 ///< CoM position, per m²
  double foot_position_weight = 1.0;       ///< each sole position, per m²
  double foot_orientation_weight = 0.1;    ///< each sole orientation, per rad²
  double pelvis_orientation_weight = 0.1;  ///< pelvis orientation, per rad²
  /** @brief Mobility of every other joint (torso, arms) in level 1, in (0, 1]: the least-squares
   * step minimises Σ (Δq_i / mobility_i)², so the CoM is carried by the base and legs and the upper
   *  body only helps when they cannot (e.g. an ankle on its limit). */
  double upper_body_mobility = 0.1;
  // ---- level 2: posture ----
  /// @brief Fraction of the posture error (rad) corrected per iteration, in the null space of
  /// level 1.
  double posture_weight = 0.3;
  /// @brief Largest posture correction per iteration (rad).
  double posture_max_step = 0.05;

  // ---- damped least squares (Levenberg-Marquardt) ----
  /// @brief λ² = damping² + damping_error_gain · Σ w‖e‖² (weighted squared error of level 1).
  double damping = 1e-3;            ///< base damping λ0 (m, rad)
  double damping_error_gain = 1.0;  ///< growth of λ² with the weighted squared error (1)

  // ---- iterations ----
  int max_iterations = 30;              ///< per solve() call
  double position_tolerance = 1e-4;     ///< m: CoM and sole positions
  double orientation_tolerance = 1e-3;  ///< rad: sole and pelvis orientations
  double max_step = 0.2;                ///< largest |Δq| per iteration (rad; m for the base)
  /** @brief Stall: the weighted error decreases by less than this fraction for `stall_iterations`
   *  iterations in a row → unreachable. */
  double stall_ratio = 1e-3;
  int stall_iterations = 5;  ///< consecutive stalled iterations that make a target unreachable

  // ---- joint limits ----
  double joint_limit_margin = 0.01;  ///< rad: the IK keeps limited joints this far inside

  // ---- posture reference ----
  /// @brief Full qpos (nq) of the posture; empty → the keyframe `posture_keyframe` if the model has
  /// it, else the model's qpos0.
  VecX posture;
  std::string posture_keyframe = "walk_ready";  ///< keyframe of the posture when it is empty
};

/// @brief Flat sole pose in the world frame (roll = pitch = 0).
struct SolePose {
  Vec3 position = Vec3::Zero();  ///< m, site origin
  double yaw = 0.0;              ///< rad
};

/// @brief References of one IK call (world frame).
struct IkTargets {
  Vec3 com = Vec3::Zero();          ///< m
  SolePose left_sole;               ///< left sole target
  SolePose right_sole;              ///< right sole target
  double pelvis_yaw = 0.0;          ///< rad; the pelvis is kept upright
  std::optional<double> torso_yaw;  ///< rad, world; unset → the posture's torso yaw
};

/// @brief Outcome of WholeBodyIk::solve().
enum class IkStatus : int {
  kConverged = 0,      ///< every level-1 error within tolerance
  kMaxIterations = 1,  ///< still making progress when the iteration budget ran out
  kUnreachable = 2,    ///< progress stalled above tolerance (out of reach / joint limits)
  kInvalidInput = 3,   ///< non-finite target or seed; qpos is the seed (or the last solution)
};

/// @brief Name of a status, e.g. "converged" (for logs and messages).
const char* to_string(IkStatus s);

/// @brief Result of one IK call: status, the remaining level-1 errors and the configuration.
struct IkResult {
  IkStatus status = IkStatus::kInvalidInput;  ///< outcome
  int iterations = 0;                         ///< steps taken in this call
  double com_error = 0.0;                     ///< m
  double left_foot_position_error = 0.0;      ///< m
  double left_foot_orientation_error = 0.0;   ///< rad
  double right_foot_position_error = 0.0;     ///< m
  double right_foot_orientation_error = 0.0;  ///< rad
  double pelvis_orientation_error = 0.0;      ///< rad
  int joints_at_limit = 0;                    ///< limited joints on their (margin) bound
  double solve_time = 0.0;                    ///< s, wall clock of the call
  VecX qpos;                                  ///< full configuration (nq): free joint + joints
};

/// @brief Whole-body differential IK with two priority levels (see the file comment).
class WholeBodyIk {
 public:
  /// @brief `model` is not owned and must outlive the IK. Throws cpwalk::ConfigError naming the
  /// missing site/body/joint/keyframe size when the model does not match the settings.
  WholeBodyIk(const mjModel* model, WholeBodyIkSettings settings = {});
  ~WholeBodyIk();                                       ///< Frees the kinematic mjData.
  WholeBodyIk(WholeBodyIk&&) noexcept;                  ///< Movable.
  WholeBodyIk& operator=(WholeBodyIk&&) noexcept;       ///< Movable.
  WholeBodyIk(const WholeBodyIk&) = delete;             ///< Not copyable.
  WholeBodyIk& operator=(const WholeBodyIk&) = delete;  ///< Not copyable.

  /// @brief Solve from `qpos_seed` (nq values: free joint + joints; nullptr → the previous
  /// solution, or the posture on the first call). No heap allocation. The reference stays valid
  /// until the next call.
  const IkResult& solve(const IkTargets& targets, const double* qpos_seed);

  /// @brief The result of the last solve().
  const IkResult& result() const { return result_; }
  /// @brief The settings in use.
  const WholeBodyIkSettings& settings() const { return settings_; }
  /// @brief The model (not owned).
  const mjModel* model() const { return model_; }
  /// @brief Posture reference actually used (nq).
  const VecX& posture() const { return posture_; }

  /// @brief Forward kinematics of `qpos` with the IK's own mjData: CoM, sole positions and yaws
  /// (helper for tests and callers that need the targets of a configuration; no allocation).
  IkTargets forward(const double* qpos);

 private:
  void validate_settings() const;  // throws ConfigError naming the field
  void resolve_model_names();      // sites, bodies, joints; the IK's mobility per DoF
  void set_up_posture_and_limits();
  void allocate_workspace();
  struct Deleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  void evaluate(const IkTargets& t);  // FK at data_->qpos, fills error_ (18) and result_ errors
  bool converged() const;
  void clamp_to_limits(double* qpos) const;
  // The phases of solve() (docs/ik.md): reject a non-finite input, seed, iterate.
  bool reject_invalid(const IkTargets& t, const double* qpos_seed);  // true: kInvalidInput
  void seed(const IkTargets& t, const double* qpos_seed);            // data_->qpos, posture target
  IkStatus iterate(const IkTargets& t);      // until converged / stalled / budget
  void build_jacobian();                     // a_ = √W J D at data_->qpos
  void posture_error(double posture_scale);  // posture_err_ (level 2's input)
  void step_within_limits(double lambda2);   // lock passes, step scaling, integration
  void two_level_step(double lambda2);       // dq_ = level 1 + projected level 2
  bool lock_joints_past_limits();            // true when a joint was newly locked
  void resolve_torso_yaw_sign();             // torso_yaw_sign_ from the axis at the posture

  const mjModel* model_ = nullptr;
  WholeBodyIkSettings settings_;
  std::unique_ptr<mjData, Deleter> data_;
  mjModel kin_model_{};  // model_ without geoms (fast_kinematics.hpp): evaluate()'s FK
  // The qpos data_'s kinematics are of (evaluate() skips them when data_->qpos is bit for bit
  // the same: a seed that is the previous solution); kin_valid_ false: unknown.
  VecX kin_qpos_;
  std::vector<double> subtree_mass_;  // nbody scratch of com_positions()
  bool kin_valid_ = false;
  int left_site_ = -1, right_site_ = -1, pelvis_ = -1, free_qadr_ = -1, free_vadr_ = -1;
  int torso_yaw_qadr_ = -1, torso_yaw_jnt_ = -1;
  double torso_yaw_sign_ = 1.0;  // +1 axis up along the pelvis z at the posture, -1 down
  int nv_ = 0, nq_ = 0;

  // Limited 1-DoF joints: qpos address, dof address, bounds with margin.
  std::vector<int> lim_qadr_, lim_vadr_;
  std::vector<double> lim_lo_, lim_hi_;

  // The level-1 stack's fixed row count and its matrices (docs/ik.md, "Speed").
  static constexpr int kTaskRows = 18;
  static constexpr int kTaskBlocks = kTaskRows / 3;  // CoM, left sole p/R, right sole p/R, pelvis
  using TaskMatrix = Eigen::Matrix<double, kTaskRows, Eigen::Dynamic>;
  using TaskSquare = Eigen::Matrix<double, kTaskRows, kTaskRows>;
  using TaskVector = Eigen::Matrix<double, kTaskRows, 1>;
  // A run of consecutive dofs.
  struct DofRange {
    int begin = 0, size = 0;
  };
  // Two task blocks (3 rows each, i <= j) and a run of dofs on which both can be nonzero.
  struct SharedRange {
    int i = 0, j = 0;
    DofRange dofs;
  };
  void resolve_task_supports();    // support_, shared_, com_dofs_ (construction)
  void com_rows(const mjData* d);  // a_'s CoM rows
  void point_rows(const mjData* d, int body, const mjtNum* point, int row_p, int row_r);
  void gram();                                                 // m_ = A Aᵀ
  void transpose_times(const TaskVector& y, VecX& out) const;  // out = Aᵀ y
  void times(const VecX& x, TaskVector& out) const;            // out = A x

  VecX posture_;
  VecX posture_target_;  // posture_ with the torso-yaw target applied (nq)
  TaskVector sqrt_w_;    // 18 row weights √w
  Mat3 target_rotation_[3] = {Mat3::Identity(), Mat3::Identity(),
                              Mat3::Identity()};  // R_z(yaw): left, right sole, pelvis
  VecX mobility_;                                 // nv column scales D (1 for base and legs)
  // The dofs on which each task block's Jacobian can be nonzero (the CoM: the pelvis subtree's;
  // a sole or the pelvis: its body's dof chain, as mj_jac), as runs; the rest of a_ stays zero.
  std::vector<DofRange> support_[kTaskBlocks];
  std::vector<SharedRange> shared_;  // the runs of two blocks' common support (A Aᵀ's blocks)
  // The CoM Jacobian per dof v of the pelvis subtree (docs/ik.md): column v is
  // (M_k / M) (cdof_lin_v + cdof_ang_v × (subtree_com_k − c)), k the dof's body.
  std::vector<int> com_dofs_;           // the dofs of the pelvis subtree
  std::vector<double> com_mass_ratio_;  // M_k / M per entry of com_dofs_
  TaskMatrix a_;         // 18 × nv weighted level-1 Jacobian (locked columns zeroed)
  TaskVector error_;     // 18 level-1 errors (unweighted)
  TaskVector b_;         // 18 weighted errors
  TaskSquare m_;         // 18 × 18: A Aᵀ
  TaskSquare m_damped_;  // 18 × 18
  Eigen::LLT<TaskSquare> llt_;
  TaskVector y_;    // 18
  TaskVector rhs_;  // 18: b minus the motion of the joints fixed on a bound
  VecX dq_, dq_posture_, posture_err_, fixed_step_, projected_;  // nv
  std::vector<char> locked_;                                     // nv
  IkResult result_;
  bool have_solution_ = false;
};

}  // namespace cpwalk::mujoco
