#pragma once
/// @file
/// @brief Settings of the stabilizer stage (stabilizer/stabilizer.hpp, docs/stabilizer.md): the
/// fast loop between the walking controller and a position-controlled robot's whole-body IK that
/// tracks the capture point (DCM) with measured feedback and realises the desired ZMP through the
/// feet's contact forces (Kajita et al. IROS 2010; Caron et al. ICRA 2019; Romualdi et al. 2018).
/// Plain structs with defaults, SI units in the comments.

namespace cpwalk {

/// @brief Contact detection from the soles' measured normal forces (ContactMonitor).
struct ContactMonitorSettings {
  double on_force = 20.0;   ///< N, a sole touches down when its normal force rises above this
  double off_force = 10.0;  ///< N, and lifts off when it falls below this (hysteresis)
  double touchdown_window =
      0.1;                  ///< s, a touch-down within this time of the planned one is on time
  double loss_time = 0.05;  ///< s, both soles unloaded this long: contact lost (robot lifted)
  /** @brief Field-wise equality. */
  bool operator==(const ContactMonitorSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, ContactMonitorSettings& s) {
  v("on_force", s.on_force, "N, a sole is in contact when its normal force rises above this");
  v("off_force", s.off_force, "N, and out of contact when it falls below this (< on_force)");
  v("touchdown_window", s.touchdown_window,
    "s, a touch-down within this time of the planned one is on time");
  v("loss_time", s.loss_time, "s, both soles unloaded this long = contact lost (lifted)");
}

/// @brief Settings of the Stabilizer (a scenario's `stabilizer:` section when a plant uses it).
struct StabilizerSettings {
  bool enabled = false;  ///< the plant applies the stabilizer's outputs (off: pass-through)
  // ---- DCM (capture point) tracking ----
  /** @brief 1, k_p of p_d = p_ref + k_p (ξ − ξ_ref): > 1 makes the CP error decay as
   * exp(−(k_p − 1) ω t) on the LIPM. */
  double dcm_gain = 2.0;
  double dcm_integral_gain = 0.0;    ///< 1/s, k_i of + k_i ∫(ξ − ξ_ref) dt (0: none)
  double dcm_integral_limit = 0.02;  ///< m·s, |∫(ξ − ξ_ref) dt| bound (anti-windup)
  double dcm_integral_leak = 10.0;   ///< s, the integral leaks back to zero with this time constant
  bool cp_rate_feedforward = false;  ///< p_ff = ξ_ref − ξ̇_ref/ω instead of the MPC's ZMP
  double zmp_margin = 0.005;         ///< m, the desired ZMP is kept this far inside the polygon
  // ---- foot CoP (ankle) admittance ----
  double ankle_admittance = 0.0;  ///< rad/(N·m·s), A of Δθ̇ = −A (τ_d − τ_m) (0: off)
  double ankle_leak = 0.5;        ///< s, Δθ leaks back to zero with this time constant
  double ankle_limit = 0.1;       ///< rad, |Δθ| bound (roll and pitch)
  // ---- foot force difference control (double support) ----
  double force_difference_gain = 0.0;    ///< m/(N·s), K of ż_diff = K (Δf_m − Δf_d) (0: off)
  double force_difference_leak = 0.2;    ///< s, z_diff leaks back to zero with this time constant
  double force_difference_limit = 0.02;  ///< m, |z_diff| bound
  // ---- CoM admittance ----
  double com_admittance = 0.0;     ///< 1/s, A_c of Δċ = A_c (p_m − p_d) (0: off)
  double com_leak = 1.0;           ///< s, Δc leaks back to zero with this time constant
  double com_limit = 0.02;         ///< m, |Δc| bound per axis
  double cop_min_force = 20.0;     ///< N, a sole's CoP is used only above this normal force
  ContactMonitorSettings contact;  ///< touch-down and contact-loss detection
  /** @brief Field-wise equality. */
  bool operator==(const StabilizerSettings&) const = default;
  void validate() const;  ///< throws ConfigError naming the field
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, StabilizerSettings& s) {
  v("enabled", s.enabled, "apply the stabilizer's outputs (off = pass-through)");
  v("dcm_gain", s.dcm_gain,
    "1, k_p of p_d = p_ref + k_p (cp - cp_ref); > 1, CP error decays at (k_p - 1) omega");
  v("dcm_integral_gain", s.dcm_integral_gain, "1/s, k_i on the integral of the CP error");
  v("dcm_integral_limit", s.dcm_integral_limit, "m*s, bound of the CP-error integral");
  v("dcm_integral_leak", s.dcm_integral_leak, "s, leak time constant of the CP-error integral");
  v("cp_rate_feedforward", s.cp_rate_feedforward,
    "use cp_ref - cp_ref_rate/omega as the feed-forward ZMP instead of the MPC's ZMP");
  v("zmp_margin", s.zmp_margin, "m, desired ZMP kept this far inside the support polygon");
  v("ankle_admittance", s.ankle_admittance,
    "rad/(N*m*s), foot CoP admittance A of dtheta' = -A (tau_d - tau_m), 0 = off");
  v("ankle_leak", s.ankle_leak, "s, leak time constant of the ankle offsets");
  v("ankle_limit", s.ankle_limit, "rad, bound of the ankle roll/pitch offsets");
  v("force_difference_gain", s.force_difference_gain,
    "m/(N*s), foot force difference gain K of z_diff' = K (df_m - df_d), 0 = off");
  v("force_difference_leak", s.force_difference_leak, "s, leak time constant of z_diff");
  v("force_difference_limit", s.force_difference_limit, "m, bound of z_diff");
  v("com_admittance", s.com_admittance,
    "1/s, CoM admittance A_c of dc' = A_c (zmp_measured - zmp_desired), 0 = off");
  v("com_leak", s.com_leak, "s, leak time constant of the CoM offset");
  v("com_limit", s.com_limit, "m, bound of the CoM offset per axis");
  v("cop_min_force", s.cop_min_force, "N, a sole's measured CoP is used above this force");
  v("contact", s.contact, "touch-down and contact-loss detection");
}

}  // namespace cpwalk
