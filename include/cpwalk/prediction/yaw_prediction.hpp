#pragma once
/// @file
/// @brief Yaw model of the CoM frame, paper eq. (5), and its predictions, eq. (6).
///
/// @code{.unparsed}
///   θ_{k+1} = A_θ θ_k + B_θ u_k,  θ_k = [θ; θ̇; θ̈],  u = yaw jerk (rad/s³)            (5)
///   A_θ = [1 T T²/2; 0 1 T; 0 0 1],  B_θ = [T³/6; T²/2; T]
///   θ = S_θ θ_k + U_θ u,  θ̇ = S_θ̇ θ_k + U_θ̇ u   (N samples, k+1..k+N)                 (6)
/// @endcode

#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief The yaw model of eq. (5) and the prediction matrices of eq. (6), built once for the
/// maximal horizon N_max.
class YawPrediction {
 public:
  /// @brief Matrices for sampling time `T` (s) and N_max = `max_samples`.
  YawPrediction(double T, int max_samples);

  /// @brief N_max, samples of the matrices.
  int max_samples() const { return n_max_; }
  const Mat3& A() const { return A_; }             ///< A_θ of eq. (5)
  const Vec3& B() const { return B_; }             ///< B_θ of eq. (5)
  const MatX& S_theta() const { return S_th_; }    ///< N_max×3
  const MatX& S_dtheta() const { return S_dth_; }  ///< N_max×3
  const MatX& U_theta() const { return U_th_; }    ///< N_max×N_max, lower-triangular Toeplitz
  const MatX& U_dtheta() const { return U_dth_; }  ///< N_max×N_max

 private:
  int n_max_;
  Mat3 A_;
  Vec3 B_;
  MatX S_th_, S_dth_, U_th_, U_dth_;
};

}  // namespace cpwalk
