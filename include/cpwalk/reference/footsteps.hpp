#pragma once
/// @file
/// @brief Footstep positions from relative displacements, paper eqs. (16)–(22).
///
/// @code{.unparsed}
///   f_s^w = f_{s−1}^w + R(θ_{s−1}) Δf_s                                          (16)(17)
///   f_0:m−1 = 1 f_0 + R_xy Δf,   ξ_N^w = f_{m−1}^w + R(θ_{m−1}) ξ_N^{rel}         (18)(19)
///   f_{h,0:m−1} = f_{h,0} 1 + F_h Δf   (F_h = V_f R_h of eq. 22)                   (22)
/// @endcode
///
/// Δf = [Δf_1; …; Δf_{m−1}] (2(m−1)), each Δf_s in the frame of the previous footstep s−1, so
/// that the step bounds (26)–(27) are simple bounds. The end-of-horizon CP is expressed in the
/// frame of the last footstep, centred on it (the paper's R^w_{s_{i+2}} ξ_N^{s_{i+2}},
/// docs/formulation.md).

#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief Fills F_x, F_y (m × 2m: Δf columns then the two ξ_N^rel columns) of eq. (22).
///
/// For w = [Δf; ξ_N^rel]:
/// @code{.unparsed}
///   f_{h,s} − f_{h,0} = F_h(s, :) w    (s = 0..m−1; the ξ_N columns are zero there) and
///   ξ_{N,h}^w − f_{h,0} = F_h(m, :) w  (row m: the end-of-horizon CP).
/// @endcode
/// Outputs must be at least (m+1) × 2m; yaws θ_0..θ_{m−1} are the footstep yaws (rad).
void footstep_matrices(const double* yaws, int m, MatX& F_x, MatX& F_y);

}  // namespace cpwalk
