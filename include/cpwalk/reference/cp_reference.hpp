#pragma once
/// @file
/// @brief The self-generated CP reference, paper eqs. (8)–(14).
///
/// @code{.unparsed}
///   ξ*(τ) = e^{ωτ} ξ_ini,s + (1 − e^{ωτ}) f_s,  τ ∈ [0, T_sp]                        (8)
///   ξ_ini,s = e^{−ωT_sp} ξ_eos,s + (1 − e^{−ωT_sp}) f_s,   ξ_eos,s−1 = ξ_ini,s          (9)(10)
///   ξ_ini,0:m−1 = N_e ξ_N + M_e f_0:m−1                                               (11)
///   ξ*_k = Ξ_f f_0:m−1 + Ξ_ξN ξ_N                                                      (12)
///   with f_0:m−1 = V_c f_0 + V_f f_1:m−1                                               (13)(14)
/// @endcode
///
/// With a double-support share (HorizonLayout::transfer = d > 0; docs/formulation.md, "Double
/// support with a continuous ZMP transfer") the last d samples of every step but the last move
/// the reference ZMP linearly from f_s to f_{s+1} (T_ss = T_sp − dT, ṗ = (f_{s+1} − f_s)/(dT)):
/// @code{.unparsed}
///   ξ*(τ) = p(u) + ṗ/ω + e^{ωu} (ξ_ds,s − f_s − ṗ/ω),  u = τ − T_ss                    (D1)
///   ξ_ds,s = f_s + ṗ/ω + e^{−ωT_ds} (ξ_eos,s − f_{s+1} − ṗ/ω)                           (D2)
///   ξ_ini,s = e^{−ωT_ss} ξ_ds,s + (1 − e^{−ωT_ss}) f_s                                 (D3)
/// @endcode
/// and eq. (8) in the single support; d = 0 is the paper's reference above, bit for bit.
///
/// Steps are numbered from 0 (the current, known footstep f_0; the paper's f_1) to m−1; ξ_N is
/// the CP at the end of step m−1, i.e. at the end of the horizon (see horizon.hpp).

#include "cpwalk/core/types.hpp"
#include "cpwalk/reference/horizon.hpp"

namespace cpwalk {

/// @brief N_e and M_e of eq. (11) for m steps (N_e: m, M_e: m×m), dense, for construction and
/// tests.
void cp_backward_recursion(double omega, double step_duration, int m, VecX& Ne, MatX& Me);

/// @brief Fills Xi_f (N×m, leading block of a preallocated matrix) and Xi_N (N) of eq. (12) for the
/// given layout: ξ*_{i+1} = Σ_s Xi_f(i, s) f_s + Xi_N(i) ξ_N, with the layout's ZMP transfer
/// (eqs. D1–D4) when layout.transfer > 0. Allocates nothing when the outputs are large enough.
void cp_reference_matrices(double omega, double step_duration, const HorizonLayout& layout,
                           MatX& Xi_f, VecX& Xi_N);

}  // namespace cpwalk
