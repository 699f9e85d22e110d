#pragma once
/// @file
/// @brief The stabilizer stage (docs/stabilizer.md): a fast loop, at the whole-body IK's rate,
/// between the walking controller and a position-controlled robot. It tracks the capture point
/// (DCM) with the measured state and realises the resulting desired ZMP through the feet's
/// contact forces, as the stabilizers of Kajita et al. (IROS 2010, "Biped walking stabilization
/// based on linear inverted pendulum tracking"), Caron et al. (ICRA 2019, "Stair climbing
/// stabilization of the HRP-4 humanoid robot using whole-body admittance control") and Romualdi
/// et al. (Humanoids 2018, the iCub DCM walking controllers).
///
/// Laws (each a small class or function below, each unit-tested on a model with a known answer):
///   1. DCM tracking (DcmTracker): p_d = p_ff + k_p (ξ − ξ_ref) + k_i ∫(ξ − ξ_ref) dt, then
///      projected onto the support polygon shrunk by a margin. On the LIPM ξ̇ = ω (ξ − p) with
///      the reference consistent (ξ̇_ref = ω (ξ_ref − p_ff)), the error e = ξ − ξ_ref obeys
///      ė = −(k_p − 1) ω e (Kajita 2010 eq. 23's DCM form; Caron 2019 eq. 8).
///   2. Wrench distribution (distribute_wrench): in double support the desired ZMP is split
///      between the soles by its position α along the segment between the sole centres (force
///      ratio) and its perpendicular residual, added to both soles' CoPs (Kajita 2010 Sec. III-B).
///   3. Foot CoP (ankle) admittance (AnkleAdmittance): Δθ̇ = −A (τ_d − τ_m) − Δθ / T_leak,
///      clamped (Caron 2019 eq. 15, the damping control of Kajita 2010 eq. 26).
///   4. Foot force difference control (ForceDifferenceControl): ż_diff = K (Δf_m − Δf_d) −
///      z_diff / T_leak, Δf = f_left − f_right; the left sole rises by z_diff/2, the right sole
///      sinks by z_diff/2 (Kajita 2010 eq. 27).
///   5. CoM admittance (ComAdmittance): Δċ = A_c (p_m − p_d) − Δc / T_leak, clamped (the
///      first-order form of Caron 2019 eq. 19).
///   6. Contact events (ContactMonitor): per-sole contact with hysteresis, touch-down within a
///      window of the planned one, contact lost when both soles are unloaded (robot lifted).
///
/// Frames: positions in the world frame; ankle offsets (roll about the sole's x, pitch about its
/// y, right-hand rule) and CoP errors in the sole frame. Torques are the ground's on the sole
/// about its centre: τ = (f_z c_y, −f_z c_x) for a CoP c (sole frame) and normal force f_z.
///
/// No heap allocation in update(), no throw after construction, never a non-finite output: a
/// non-finite input holds the last outputs (status kInvalidInput).

#include <array>
#include <vector>

#include "cpwalk/core/types.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/settings/stabilizer_settings.hpp"

namespace cpwalk {

/// @brief `poly` (convex, counter-clockwise) with every edge moved inwards by `margin` (m).
/// Throws ConfigError when the result is empty or does not contain the polygon's centroid.
Polygon2 shrink_polygon(const Polygon2& poly, double margin);

/// @brief x ← e^{−dt/T} x + dt u, then clamped to ±limit: a leaky, bounded integrator.
double leaky_integrate(double x, double u, double dt, double leak_time, double limit);

// ---------------------------------------------------------------------------------------------
/// @brief Law 1: capture-point tracking (see the file comment).
class DcmTracker {
 public:
  /// @brief For the LIPM of `omega` (1/s), updated every `period` (s).
  DcmTracker(const StabilizerSettings& s, double omega, double period);
  /// @brief Output of one update.
  struct Output {
    Vec2 zmp_desired = Vec2::Zero();   ///< m, projected onto the polygon
    Vec2 zmp_feedback = Vec2::Zero();  ///< m, before the projection
    Vec2 cp_error = Vec2::Zero();      ///< m, ξ − ξ_ref
    bool saturated = false;            ///< the projection moved the ZMP
  };
  /// @brief One update: the feed-forward ZMP `zmp_ff`, the CP error, the support `polygon`.
  /// The integral grows only while the ZMP is not saturated (conditional anti-windup).
  Output update(const Vec2& zmp_ff, const Vec2& cp_error, const Polygon2& polygon);
  /// @brief The CP-error integral, m·s.
  const Vec2& integral() const { return integral_; }
  /// @brief Zero integral.
  void reset() { integral_.setZero(); }

 private:
  double kp_, ki_, limit_, leak_, dt_;
  Vec2 integral_ = Vec2::Zero();
};

// ---------------------------------------------------------------------------------------------
/// @brief Law 2's output: the desired CoP (world) and normal-force fraction of each sole.
struct WrenchDistribution {
  Vec2 left_cop = Vec2::Zero();   ///< m, world
  Vec2 right_cop = Vec2::Zero();  ///< m, world
  double right_fraction = 0.0;    ///< share of the normal force on the right sole, [0, 1]
};

/// @brief Law 2: splits the desired ZMP `zmp` between the soles at `left` and `right` (world
/// poses) whose polygons (sole frame) are `sole`. `support` kLeft/kRight puts all of it on that
/// sole; kDouble: α = the ZMP's projection on the segment left → right, clamped to [0, 1]; the
/// residual r = zmp − (left + α (right − left)) is added to both sole centres and each CoP is
/// kept in its sole: (1 − α) c_l + α c_r = zmp whenever neither CoP is clamped.
WrenchDistribution distribute_wrench(const Vec2& zmp, const Pose2& left, const Pose2& right,
                                     const Polygon2& sole, Support support);

// ---------------------------------------------------------------------------------------------
/// @brief Law 3: one sole's CoP admittance (see the file comment). Output (roll, pitch), rad.
class AnkleAdmittance {
 public:
  AnkleAdmittance(const StabilizerSettings& s, double period);  ///< updated every `period` (s)
  /// @brief Loaded sole: CoPs (sole frame, m) and the measured normal force (N). The torque error
  /// is f_m (c_d − c_m) in the τ convention of the file comment.
  const Vec2& update(const Vec2& cop_desired, const Vec2& cop_measured, double normal_force);
  /// @brief Unloaded or swinging sole: the offsets leak back to zero.
  const Vec2& relax();
  const Vec2& offset() const { return offset_; }  ///< rad, (roll, pitch)
  void reset() { offset_.setZero(); }             ///< zero offsets

 private:
  double a_, leak_, limit_, dt_;
  Vec2 offset_ = Vec2::Zero();
};

// ---------------------------------------------------------------------------------------------
/// @brief Law 4: foot force difference control (see the file comment). Output z_diff, m.
class ForceDifferenceControl {
 public:
  ForceDifferenceControl(const StabilizerSettings& s, double period);  ///< every `period` (s)
  /// @brief Double support: measured and desired normal-force differences f_left − f_right (N).
  double update(double difference_measured, double difference_desired);
  double relax();                       ///< single support: leak back to zero
  double offset() const { return z_; }  ///< m, z_diff
  void reset() { z_ = 0.0; }            ///< zero

 private:
  double k_, leak_, limit_, dt_;
  double z_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
/// @brief Law 5: CoM admittance (see the file comment). Output Δc (x, y), m.
class ComAdmittance {
 public:
  ComAdmittance(const StabilizerSettings& s, double period);  ///< updated every `period` (s)
  /// @brief The measured and desired ZMP (m).
  const Vec2& update(const Vec2& zmp_measured, const Vec2& zmp_desired);
  const Vec2& relax();                            ///< no valid measurement: leak to zero
  const Vec2& offset() const { return offset_; }  ///< m
  void reset() { offset_.setZero(); }             ///< zero

 private:
  double a_, leak_, limit_, dt_;
  Vec2 offset_ = Vec2::Zero();
};

// ---------------------------------------------------------------------------------------------
/// @brief Law 6's output for one update.
struct ContactEvents {
  bool left_contact = false;         ///< the left sole is in contact (hysteresis)
  bool right_contact = false;        ///< the right sole is in contact
  bool touchdown = false;            ///< a sole touched down in this update
  bool touchdown_in_window = false;  ///< ... within the window of the planned touch-down
  bool contact_lost = false;         ///< both soles unloaded for at least loss_time
  double unloaded_time = 0.0;        ///< s, how long both soles have been unloaded
};

/// @brief Law 6: contact state machine from the soles' normal forces (see ContactEvents).
class ContactMonitor {
 public:
  ContactMonitor(const ContactMonitorSettings& s, double period);  ///< every `period` (s)
  /// @brief One update at time `t` (s) with the soles' normal forces (N) and the planned
  /// touch-down time of the swinging sole (NaN: none planned). Non-finite forces count as 0.
  const ContactEvents& update(double t, double left_force, double right_force,
                              double planned_touchdown);
  const ContactEvents& events() const { return ev_; }  ///< the last update's events
  /// @brief Both soles in contact, nothing lost (a robot standing on the ground).
  void reset();

 private:
  ContactMonitorSettings s_;
  double dt_;
  ContactEvents ev_;
};

// ---------------------------------------------------------------------------------------------
/// @brief A sole's measured normal force and CoP.
struct FootMeasurement {
  double normal_force = 0.0;  ///< N, ≥ 0 when the sole is loaded
  Vec2 cop = Vec2::Zero();    ///< m, world (meaningful above StabilizerSettings::cop_min_force)
};

/// @brief Input of one stabilizer update (world frame).
struct StabilizerInput {
  double time = 0.0;                   ///< s
  Vec2 zmp_ref = Vec2::Zero();         ///< m, the walking controller's ZMP at this instant
  Vec2 cp_ref = Vec2::Zero();          ///< m, its capture point at this instant
  Vec2 cp_ref_rate = Vec2::Zero();     ///< m/s, its rate (used with cp_rate_feedforward)
  Vec2 cp_measured = Vec2::Zero();     ///< m, the estimated capture point
  Vec2 zmp_measured = Vec2::Zero();    ///< m, the measured ZMP (both soles)
  Pose2 left_sole;                     ///< left sole centre (the IK's target)
  Pose2 right_sole;                    ///< right sole centre (the IK's target)
  Support support = Support::kDouble;  ///< planned support (kDouble: both soles down)
  double planned_touchdown = kNaN;     ///< s, planned touch-down of the swinging sole (NaN: none)
  FootMeasurement left;                ///< the left sole's F/T measurement
  FootMeasurement right;               ///< the right sole's F/T measurement
};

/// @brief Status of one update.
enum class StabilizerStatus : int {
  kOk = 0,            ///< every law ran
  kDisabled = 1,      ///< settings.enabled is false: zero offsets; zmp_desired is only logged
  kInvalidInput = 2,  ///< a non-finite input: the previous outputs are held
  kContactLost = 3,   ///< both soles unloaded: the offsets leak to zero, the integral is reset
};

/// @brief Name of a status, e.g. "ok".
const char* to_string(StabilizerStatus s);

/// @brief One sole's commands and measurements.
struct FootStabilization {
  Vec2 cop_desired = Vec2::Zero();   ///< m, world
  Vec2 cop_measured = Vec2::Zero();  ///< m, world
  double force_desired = 0.0;        ///< N
  double force_measured = 0.0;       ///< N
  Vec2 ankle_offset = Vec2::Zero();  ///< rad, (roll, pitch) of the sole's orientation target
  double height_offset = 0.0;        ///< m, of the sole's height target
};

/// @brief Result of one update: what the IK's targets should add, and what a plant logs.
struct StabilizerResult {
  StabilizerStatus status = StabilizerStatus::kDisabled;  ///< outcome
  Vec2 zmp_desired = Vec2::Zero();   ///< m, DCM tracking's desired ZMP (in the polygon)
  Vec2 zmp_feedback = Vec2::Zero();  ///< m, before the projection
  Vec2 cp_error = Vec2::Zero();      ///< m, ξ_measured − ξ_ref
  Vec2 dcm_integral = Vec2::Zero();  ///< m·s
  bool zmp_saturated = false;        ///< the projection moved the desired ZMP
  FootStabilization left;            ///< the left sole
  FootStabilization right;           ///< the right sole
  Vec2 com_offset = Vec2::Zero();    ///< m, add to the IK's CoM target (x, y)
  ContactEvents contact;             ///< contact state and events
};

/// @brief Calls `v(column, value)` for the result's log columns (names `stab_*`), so that a
/// plant can log them without knowing the fields.
template <class V>
void visit_log_values(V& v, const StabilizerResult& r) {
  v("stab_status", static_cast<double>(static_cast<int>(r.status)));
  v("stab_zmp_d_x", r.zmp_desired.x());
  v("stab_zmp_d_y", r.zmp_desired.y());
  v("stab_cp_err_x", r.cp_error.x());
  v("stab_cp_err_y", r.cp_error.y());
  v("stab_zmp_sat", r.zmp_saturated ? 1.0 : 0.0);
  const FootStabilization* feet[2] = {&r.left, &r.right};
  const char* names[2][10] = {
      {"stab_l_cop_d_x", "stab_l_cop_d_y", "stab_l_cop_m_x", "stab_l_cop_m_y", "stab_l_fz_d",
       "stab_l_fz_m", "stab_l_roll", "stab_l_pitch", "stab_l_dz", ""},
      {"stab_r_cop_d_x", "stab_r_cop_d_y", "stab_r_cop_m_x", "stab_r_cop_m_y", "stab_r_fz_d",
       "stab_r_fz_m", "stab_r_roll", "stab_r_pitch", "stab_r_dz", ""}};
  for (int f = 0; f < 2; ++f) {
    const FootStabilization& s = *feet[f];
    const double values[9] = {s.cop_desired.x(),  s.cop_desired.y(),  s.cop_measured.x(),
                              s.cop_measured.y(), s.force_desired,    s.force_measured,
                              s.ankle_offset.x(), s.ankle_offset.y(), s.height_offset};
    for (int i = 0; i < 9; ++i) v(names[f][i], values[i]);
  }
  v("stab_com_dx", r.com_offset.x());
  v("stab_com_dy", r.com_offset.y());
  v("stab_contact_lost", r.contact.contact_lost ? 1.0 : 0.0);
}

/// @brief The stabilizer: the six laws in order (docs/stabilizer.md's block diagram).
class Stabilizer {
 public:
  /// @brief For `robot` (ω, sole polygon), updated every `period` (s). Throws ConfigError on bad
  /// settings (validate()), a non-positive period or a margin that empties the sole.
  Stabilizer(const StabilizerSettings& settings, const RobotDescription& robot, double period);
  /// @brief One update (no heap, no throw).
  const StabilizerResult& update(const StabilizerInput& in);
  /// @brief Back to rest: zero offsets and integral, both soles in contact.
  void reset();
  const StabilizerResult& result() const { return result_; }  ///< the last result
  const StabilizerSettings& settings() const { return s_; }   ///< the settings in use
  const Polygon2& sole() const { return sole_; }  ///< the shrunk sole polygon (sole frame)

 private:
  bool valid(const StabilizerInput& in) const;
  Polygon2 support_polygon(const StabilizerInput& in) const;
  void update_feet(const StabilizerInput& in, const WrenchDistribution& w, bool loaded_l,
                   bool loaded_r);

  StabilizerSettings s_;
  double omega_, dt_;
  Polygon2 sole_;                    // shrunk by zmp_margin, sole frame
  std::vector<Vec2> sole_vertices_;  // the same, for place_polygon
  DcmTracker dcm_;
  AnkleAdmittance ankle_[2];
  ForceDifferenceControl force_difference_;
  ComAdmittance com_;
  ContactMonitor contact_;
  StabilizerResult result_;
};

}  // namespace cpwalk
