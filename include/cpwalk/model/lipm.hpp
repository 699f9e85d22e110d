#pragma once
/// @file
/// @brief The CoM–CP dynamics of the linear inverted pendulum, paper eq. (1), and its exact
/// discretisation, eq. (3).
///
/// @code{.unparsed}
///   d/dt [c; ξ] = [−ω ω; 0 ω] [c; ξ] + [0; −ω] p        (1)   per horizontal axis h ∈ {x, y}
///   x_{k+1} = A x_k + B p_k,  x = [c; ξ]                  (3)
///   A = [e^{−ωT}  ½e^{ωT}(1 − e^{−2ωT}); 0  e^{ωT}],  B = [1 − ½e^{ωT}(1 + e^{−2ωT}); 1 − e^{ωT}]
/// @endcode
///
/// Symbols: c CoM position (m), ξ = c + ċ/ω capture point (m), p ZMP (m), ω = √(g/z_c) (1/s),
/// T sampling time (s).

#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief The discrete LIPM of eq. (3) for one ω and sampling time T: x_{k+1} = A x_k + B p_k.
struct LipmDiscrete {
  double omega = 0.0;  ///< 1/s
  double T = 0.0;      ///< s
  Mat2 A;              ///< eq. (3)
  Vec2 B;              ///< eq. (3)
};

/// @brief Exact discretisation of eq. (1) with a ZMP held constant over each sample, eq. (3).
LipmDiscrete discretize_lipm(double omega, double T);

/// @brief CoM and CP of both horizontal axes (m).
struct LipmPlanarState {
  Vec2 com{0, 0};  ///< c (x, y)
  Vec2 cp{0, 0};   ///< ξ (x, y)
};

/// @brief One sample of eq. (3) on both horizontal axes: [c; ξ] after T under the ZMP `zmp` held
/// over the sample, x_h ← A x_h + B p_h for h = x, y.
LipmPlanarState lipm_step(const LipmDiscrete& lipm, const Vec2& com, const Vec2& cp,
                          const Vec2& zmp);

/// @brief Continuous-time matrices of eq. (1): ẋ = Ac x + Bc p.
void lipm_continuous(double omega, Mat2& Ac, Vec2& Bc);

/// @brief State [c; ξ] after `dt` seconds from `x` under a constant ZMP p (exact solution of eq.
/// (1)).
Vec2 lipm_propagate(double omega, const Vec2& x, double p, double dt);

}  // namespace cpwalk
