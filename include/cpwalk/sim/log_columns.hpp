#pragma once
/// @file
/// @brief The columns of log.csv, defined once: name, unit, meaning and which plants write them.
///
/// docs/log_columns.md, the Python column list (python/cpwalk/columns.py,
/// `cpwalk.log_columns()`) and the plot script's required columns are generated from this table
/// (`cpwalk columns --markdown | --python`; a test fails when a generated file is stale).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace cpwalk {

/// @brief Which plants write a column.
enum class ColumnPlants {
  kRequired,  ///< every plant, and every log.csv has it (the plot script needs it)
  kAll,       ///< every plant
  kMujoco,    ///< the full robot only (appended after the columns of every plant)
};

/// @brief The column table as an X-macro: `X(name, unit, plants, description)` for each column, in
/// log.csv order, the columns of every plant first.
// clang-format off
#define CPWALK_LOG_COLUMNS(X)                                                                      \
  X(t, "s", kRequired, "time at the start of the cycle")                                           \
  X(cmd_vx, "m/s", kRequired, "velocity command of the scenario, robot frame (before saturation)") \
  X(cmd_vy, "m/s", kRequired, "lateral velocity command of the scenario, robot frame")             \
  X(cmd_wz, "rad/s", kRequired, "yaw-rate command of the scenario")                               \
  X(com_x, "m", kRequired, "CoM (true state of the simulated robot)")                              \
  X(com_y, "m", kRequired, "CoM (true state of the simulated robot)")                              \
  X(com_z, "m", kRequired, "CoM height (ideal robot: the LIPM height)")                            \
  X(com_vx, "m/s", kRequired, "CoM velocity")                                                      \
  X(com_vy, "m/s", kRequired, "CoM velocity")                                                      \
  X(cp_x, "m", kRequired, "capture point xi = c + c'/omega (with the robot's actual omega)")      \
  X(cp_y, "m", kRequired, "capture point")                                                         \
  X(zmp_ref_x, "m", kRequired, "ZMP reference p_k commanded for the cycle")                       \
  X(zmp_ref_y, "m", kRequired, "ZMP reference p_k commanded for the cycle")                       \
  X(zmp_x, "m", kRequired, "ZMP actually applied (ideal robot: the reference clamped to the real " \
    "support polygon; full robot: measured from the sole contacts at the end of the cycle)")      \
  X(zmp_y, "m", kRequired, "ZMP actually applied")                                                 \
  X(yaw, "rad", kRequired, "trunk (CoM frame) yaw")                                                \
  X(yaw_rate, "rad/s", kRequired, "trunk yaw rate")                                                \
  X(support, "-", kRequired, "0 left foot, 1 right foot, 2 both (standing, or the double-support " \
    "start step); full robot: the soles that carry load")                                         \
  X(lfoot_x, "m", kRequired, "left sole centre on the ground, or as last placed")                 \
  X(lfoot_y, "m", kRequired, "left sole centre")                                                   \
  X(lfoot_yaw, "rad", kRequired, "left sole yaw")                                                  \
  X(rfoot_x, "m", kRequired, "right sole centre on the ground, or as last placed")                \
  X(rfoot_y, "m", kRequired, "right sole centre")                                                  \
  X(rfoot_yaw, "rad", kRequired, "right sole yaw")                                                 \
  X(next_x, "m", kRequired, "planned landing pose of the swing foot (re-planned every cycle)")     \
  X(next_y, "m", kRequired, "planned landing pose of the swing foot")                             \
  X(next_yaw, "rad", kRequired, "planned landing yaw of the swing foot")                          \
  X(cycle_us, "us", kRequired, "wall time of the whole controller cycle (both QPs, building and "  \
    "solving)")                                                                                    \
  X(qp_status, "-", kRequired, "worst status of the two QPs: 0 optimal, 1 infeasible, 2 iteration " \
    "limit, 3 time limit, 4 numerical failure, 5 invalid input")                                  \
  X(fallen, "0/1", kRequired, "the robot has fallen (ideal robot: CoM more than "                  \
    "`lipm.fall_com_distance` from the support polygon; full robot: docs/mujoco.md)")             \
  X(status, "-", kAll, "cycle status: 0 ok, 1 previous plan (a QP failed), 2 capture fallback, "   \
    "3 invalid input")                                                                             \
  X(mode, "-", kAll, "0 standing, 1 stepping")                                                     \
  X(phase, "-", kAll, "elapsed fraction of the current step, [0, 1)")                              \
  X(step, "-", kAll, "index of the current step")                                                  \
  X(sat_vx, "m/s", kAll, "command after saturation and rate limiting to "                          \
    "`controller.velocity_limits`")                                                                \
  X(sat_vy, "m/s", kAll, "lateral command after saturation and rate limiting")                    \
  X(sat_wz, "rad/s", kAll, "yaw-rate command after saturation and rate limiting")                 \
  X(saturated, "0/1", kAll, "the command was clipped by `controller.velocity_limits` (magnitude "  \
    "or rate limits)")                                                                             \
  X(com_ref_x, "m", kAll, "CoM reference at the end of the cycle")                                 \
  X(com_ref_y, "m", kAll, "CoM reference at the end of the cycle")                                 \
  X(cp_ref_x, "m", kAll, "CP reference at the end of the cycle")                                   \
  X(cp_ref_y, "m", kAll, "CP reference at the end of the cycle")                                   \
  X(yaw_ref, "rad", kAll, "trunk yaw reference at the end of the cycle")                           \
  X(swing_x, "m", kAll, "swing-foot reference at the start of the cycle")                          \
  X(swing_y, "m", kAll, "swing-foot reference at the start of the cycle")                          \
  X(swing_z, "m", kAll, "swing-foot reference height at the start of the cycle")                   \
  X(swing_yaw, "rad", kAll, "swing-foot reference yaw at the start of the cycle")                  \
  X(orientation_us, "us", kAll, "wall time of the orientation MPC stage")                         \
  X(translation_us, "us", kAll, "wall time of the translation MPC stage")                         \
  X(qp_iterations, "-", kAll, "active-set changes of the translation QP")                          \
  X(active_constraints, "-", kAll, "active constraints at the translation QP's optimum")           \
  X(ext_fx, "N", kAll, "external horizontal force applied (pushes with a duration, sustained "     \
    "forces)")                                                                                     \
  X(ext_fy, "N", kAll, "external horizontal force applied")                                        \
  X(fb_vx, "m/s", kAll, "interaction feedback velocity (robot frame): compensator plus hand "      \
    "admittance, 0 when neither is enabled ([interaction.md](interaction.md))")                   \
  X(fb_vy, "m/s", kAll, "interaction feedback velocity, lateral")                                 \
  X(fb_wz, "rad/s", kAll, "interaction feedback yaw rate")                                         \
  X(cmd_sum_vx, "m/s", kAll, "the command given to the controller: feedforward `cmd_*` plus "      \
    "feedback `fb_*` plus the full robot's velocity integral `vint_*` (before saturation)")      \
  X(cmd_sum_vy, "m/s", kAll, "the command given to the controller, lateral")                      \
  X(cmd_sum_wz, "rad/s", kAll, "the command given to the controller, yaw rate")                   \
  X(cp_error, "m", kAll, "distance of the measured CP from the CP the last cycle's plan "          \
    "predicted for now (push detection, [formulation.md](formulation.md#push-recovery))")        \
  X(push_recovery, "0/1", kAll, "push recovery on: `cp_error` exceeded "                           \
    "`controller.push_recovery_trigger` within the last `push_recovery_time`")                    \
  X(step_extended, "-", kAll, "cycles the current step's touch-down has been moved later in push " \
    "recovery")                                                                                    \
  X(step_time_left, "s", kAll, "planned time from the cycle's start to the current step's "        \
    "touch-down (step timing, [formulation.md](formulation.md#step-timing))")                      \
  X(pelvis_z, "m", kMujoco, "pelvis height")                                                       \
  X(ik_com_error, "m", kMujoco, "worst IK residual of the CoM in the cycle")                       \
  X(ik_foot_error, "m", kMujoco, "worst IK residual of the soles in the cycle")                    \
  X(ik_us, "us", kMujoco, "IK time in the cycle")                                                  \
  X(planned_support, "-", kMujoco, "the controller's support (0, 1, 2)")                          \
  X(com_est_x, "m", kMujoco, "the estimated CoM")                                                  \
  X(com_est_y, "m", kMujoco, "the estimated CoM")                                                  \
  X(lfoot_fz, "N", kMujoco, "normal force on the left sole at the end of the cycle")               \
  X(rfoot_fz, "N", kMujoco, "normal force on the right sole at the end of the cycle")              \
  X(torque_ratio, "-", kMujoco, "largest |torque| / limit over the actuators in the cycle")        \
  X(torque_worst, "-", kMujoco, "the actuator of `torque_ratio`")                                  \
  X(zmp_avg_x, "m", kMujoco, "the measured ZMP averaged over the cycle")                           \
  X(zmp_avg_y, "m", kMujoco, "the measured ZMP averaged over the cycle")                           \
  X(hand_fx, "N", kMujoco, "external force on both hands from the wrist sensors (robot frame), "   \
    "mean over the previous cycle: what the admittance used in this cycle "                        \
    "([interaction.md](interaction.md))")                                                          \
  X(hand_fy, "N", kMujoco, "external force on both hands, lateral (robot frame)")                  \
  X(hand_mz, "N*m", kMujoco, "the same for the vertical moment about the pelvis")               \
  X(swing_contact, "-", kMujoco, "the swing foot's contact the controller was given: 0 not "       \
    "measured (standing, double support), 1 off the ground, 2 touching (above "                   \
    "`contact_threshold`), 3 carrying more than `touchdown_load_fraction` of the normal force")   \
  X(early_touchdown, "0/1", kMujoco, "the swing foot landed early and the controller fixed the "   \
    "next footstep at its pose")                                                                   \
  X(contact_switch, "0/1", kMujoco, "the support switched at the swing foot's measured "        \
    "touch-down, before the planned one (`controller.contact_switch_window`)")                    \
  X(stance_reach, "m", kMujoco, "how far below the ground a stance sole without contact is sent "  \
    "(late touch-down)")                                                                           \
  X(felt_fx, "N", kMujoco, "the force the ZMP compensator reads (robot frame): the mass times the " \
    "estimated CoM velocity's change over the previous cycle minus the cycle's mean horizontal "  \
    "sole contact force (`felt_force`); before its stride average "                                \
    "([interaction.md](interaction.md))")                                                          \
  X(felt_fy, "N", kMujoco, "the force the ZMP compensator reads, lateral (robot frame)")          \
  X(felt_mz, "N*m", kMujoco, "the vertical moment the ZMP compensator reads: minus the free "  \
    "moment of the contact forces about the CoP, mean over the previous cycle")                             \
  X(stab_status, "-", kMujoco, "stabilizer status at the cycle's last IK tick: 0 ok, 1 disabled (all `stab_*` columns 0), 2 invalid input, 3 contact lost ([stabilizer.md](stabilizer.md))")                             \
  X(stab_zmp_d_x, "m", kMujoco, "stabilizer: desired ZMP p_d (DCM tracking, in the support polygon), world")                             \
  X(stab_zmp_d_y, "m", kMujoco, "stabilizer: desired ZMP p_d, lateral")                             \
  X(stab_cp_err_x, "m", kMujoco, "stabilizer: estimated minus reference capture point at the IK tick")                             \
  X(stab_cp_err_y, "m", kMujoco, "stabilizer: capture-point error, lateral")                             \
  X(stab_zmp_sat, "0/1", kMujoco, "stabilizer: the desired ZMP was projected onto the support polygon")                             \
  X(stab_l_cop_d_x, "m", kMujoco, "stabilizer: desired CoP of the left sole, world")                             \
  X(stab_l_cop_d_y, "m", kMujoco, "stabilizer: desired CoP of the left sole, world")                             \
  X(stab_l_cop_m_x, "m", kMujoco, "stabilizer: measured CoP of the left sole (F/T sensor), world")                             \
  X(stab_l_cop_m_y, "m", kMujoco, "stabilizer: measured CoP of the left sole, world")                             \
  X(stab_l_fz_d, "N", kMujoco, "stabilizer: desired normal force of the left sole")                             \
  X(stab_l_fz_m, "N", kMujoco, "stabilizer: measured normal force of the left sole (F/T sensor)")                             \
  X(stab_l_roll, "rad", kMujoco, "stabilizer: ankle admittance's roll offset of the left sole")                             \
  X(stab_l_pitch, "rad", kMujoco, "stabilizer: ankle admittance's pitch offset of the left sole")                             \
  X(stab_l_dz, "m", kMujoco, "stabilizer: force difference control's height offset of the left sole")                             \
  X(stab_r_cop_d_x, "m", kMujoco, "stabilizer: desired CoP of the right sole, world")                             \
  X(stab_r_cop_d_y, "m", kMujoco, "stabilizer: desired CoP of the right sole, world")                             \
  X(stab_r_cop_m_x, "m", kMujoco, "stabilizer: measured CoP of the right sole (F/T sensor), world")                             \
  X(stab_r_cop_m_y, "m", kMujoco, "stabilizer: measured CoP of the right sole, world")                             \
  X(stab_r_fz_d, "N", kMujoco, "stabilizer: desired normal force of the right sole")                             \
  X(stab_r_fz_m, "N", kMujoco, "stabilizer: measured normal force of the right sole (F/T sensor)")                             \
  X(stab_r_roll, "rad", kMujoco, "stabilizer: ankle admittance's roll offset of the right sole")                             \
  X(stab_r_pitch, "rad", kMujoco, "stabilizer: ankle admittance's pitch offset of the right sole")                             \
  X(stab_r_dz, "m", kMujoco, "stabilizer: force difference control's height offset of the right sole")                             \
  X(stab_com_dx, "m", kMujoco, "stabilizer: CoM admittance's offset of the CoM target")                             \
  X(stab_com_dy, "m", kMujoco, "stabilizer: CoM admittance's offset, lateral")                             \
  X(stab_contact_lost, "0/1", kMujoco, "stabilizer: both soles unloaded (robot lifted)")         \
  X(contact_hold, "-", kMujoco, "contact-loss hold at the cycle's start: 0 on the ground (steps "  \
    "as requested), 1 lifted (both soles unloaded: no stepping, posture held), 2 put down, "      \
    "standing until balanced ([stabilizer.md](stabilizer.md#contact-loss))")                     \
  X(lift_fz, "N", kMujoco, "vertical force of the scenario's lift on the pelvis at the cycle's "   \
    "end (`lifts`)")                                                                               \
  X(pelvis_x, "m", kMujoco, "pelvis position (true state of the simulated robot)")                \
  X(pelvis_y, "m", kMujoco, "pelvis position, lateral (true state)")                           \
  X(swing_z_target, "m", kMujoco, "the IK's height target of the swing sole at the cycle's last " \
    "IK tick (0 in double support)")                                                              \
  X(swing_z_est, "m", kMujoco, "the swing sole's estimated height (encoders, IMU) at the cycle's " \
    "end (0 in double support)")                                                                  \
  X(swing_z_true, "m", kMujoco, "the swing sole's true height (simulator) at the cycle's end (0 in " \
    "double support)")                                                                            \
  X(stance_z_true, "m", kMujoco, "the stance sole's true height at the cycle's end, the lower " \
    "sole's in double support (below 0: sunk into the soft floor contact)")                        \
  X(true_cp_x, "m", kMujoco, "capture point of the true state at the cycle's end, the instant of "   \
    "`support` and the foot poses: the CoM plus its instantaneous velocity (the simulator's "         \
    "subtree velocity) / omega (`cp_x` uses the velocity averaged over the cycle)")                 \
  X(true_cp_y, "m", kMujoco, "capture point of the true state at the cycle's end, lateral")       \
  X(lsole_x, "m", kMujoco, "true left sole centre at the cycle's end, also in the air (`lfoot_x` " \
    "is where it was last loaded)")                                                               \
  X(lsole_y, "m", kMujoco, "true left sole centre at the cycle's end, lateral")                   \
  X(rsole_x, "m", kMujoco, "true right sole centre at the cycle's end, also in the air")          \
  X(rsole_y, "m", kMujoco, "true right sole centre at the cycle's end, lateral") \
  X(swing_x_true, "m", kMujoco, "the swing sole's true pose (simulator) at the cycle's end, in the " \
    "air or not (0 in double support; the stance sole: `lfoot_*`/`rfoot_*`)")                    \
  X(swing_y_true, "m", kMujoco, "the swing sole's true pose at the cycle's end, lateral")          \
  X(swing_yaw_true, "rad", kMujoco, "the swing sole's true yaw at the cycle's end")                \
  X(sole_gap_min, "m", kMujoco, "the smallest ground-plane distance between the two soles' true "   \
    "polygons over the cycle's IK ticks in single support (0 if they overlap; 0 in double "       \
    "support)")                                                                                \
  X(vint_vx, "m/s", kMujoco, "the velocity integral's correction added to the command, robot "    \
    "frame (mujoco.velocity_integral; 0 when off or re-based)")                                   \
  X(vint_vy, "m/s", kMujoco, "the velocity integral's lateral correction, robot frame")            \
  X(vint_ex, "m", kMujoco, "the velocity integral's error: the integrated command minus the "     \
    "stride-averaged estimated CoM, world frame")                                                 \
  X(vint_ey, "m", kMujoco, "the velocity integral's error, world y")                              \
  X(cp_trigger, "m", kMujoco, "the push-recovery trigger of the cycle: "                           \
    "`controller.push_recovery_trigger` plus the allowance of mujoco.push_trigger")
// clang-format on

/// @brief A column's index in a full log row (LogRow), by name: `Col::com_x`.
enum class Col : int {
/// @brief A row of CPWALK_LOG_COLUMNS as its enumerator (defined only here).
#define CPWALK_COLUMN_ENUM(name, unit, plants, description) name,
  CPWALK_LOG_COLUMNS(CPWALK_COLUMN_ENUM)
#undef CPWALK_COLUMN_ENUM
      kCount
};

/// @brief Number of columns in the table.
inline constexpr std::size_t kLogColumnCount = static_cast<std::size_t>(Col::kCount);

/// @brief One column of the table.
struct LogColumn {
  const char* name;         ///< header in log.csv
  const char* unit;         ///< SI unit ("-" for an index or a status, "0/1" for a flag)
  ColumnPlants plants;      ///< which plants write it
  const char* description;  ///< meaning (Markdown)
};

/// @brief A row of CPWALK_LOG_COLUMNS as its LogColumn (defined only for kLogColumns).
#define CPWALK_COLUMN_ROW(name, unit, plants, description) \
  {#name, unit, ColumnPlants::plants, description},
/// @brief The table, in log.csv order (the columns of every plant first).
inline constexpr std::array<LogColumn, kLogColumnCount> kLogColumns{
    {CPWALK_LOG_COLUMNS(CPWALK_COLUMN_ROW)
#undef CPWALK_COLUMN_ROW
    }};

/// @brief Columns written by every plant (a prefix of the table).
inline constexpr std::size_t kCommonColumnCount = static_cast<std::size_t>(Col::pelvis_z);

/// @brief One log row with every column of the table (a plant fills those it writes).
class LogRow {
 public:
  /** @brief Sets column `c`. */
  void set(Col c, double v) { v_[static_cast<std::size_t>(c)] = v; }
  /** @brief Column `c`. */
  double operator[](Col c) const { return v_[static_cast<std::size_t>(c)]; }
  /** @brief All values, in table order. */
  const double* data() const { return v_.data(); }
  /** @brief Zero every column. */
  void clear() { v_.fill(0.0); }
  /** @brief A non-finite value (never expected: a non-finite state is a fall) becomes 0. */
  void make_finite();

 private:
  std::array<double, kLogColumnCount> v_{};
};

/// @brief The names of the first `count` columns of the table (a plant's log.csv header).
std::vector<std::string> log_column_names(std::size_t count = kCommonColumnCount);

}  // namespace cpwalk
