#pragma once
/// @file
/// @brief The orientation QP, solved first each cycle (paper §II-C, §II-E.1, eqs. (5)–(7), (15),
/// (23), (28)).
///
/// @code{.unparsed}
///   min  α_θ/2 ‖θ̇ − θ̇_ref‖² + β_θ/2 ‖Ē θ − θ̇_ref‖² + κ_θ/2 ‖u‖² + γ_θ/2 ‖θ − θ*‖²
///   over u = [yaw jerk (N); θ_f,1 … θ_f,m−1]
///   with θ = S_θ θ_k + U_θ u (6),  θ* = H^c θ_f,0 + H^f θ_f,1:m−1 (15),
///        |θ_f,s − θ_f,s−1| ≤ l_θ (28)
/// @endcode
///
/// Ē is the stride average of eq. (4) applied to the yaw (the "stride-averaged yaw rate" term of
/// notes §1.1). Yaws are expressed relative to the current footstep yaw θ_f,0. The Hessian
/// depends only on the phase j, so its inverse Cholesky factor is built for every j at
/// construction; a cycle builds only the gradient.

#include <array>
#include <vector>

#include "cpwalk/core/cycle_profile.hpp"
#include "cpwalk/prediction/yaw_prediction.hpp"
#include "cpwalk/qp/dense_qp.hpp"
#include "cpwalk/reference/horizon.hpp"
#include "cpwalk/settings/mpc_settings.hpp"

namespace cpwalk {

/// @brief Input of one orientation solve (world frame unless stated).
struct OrientationMpcInput {
  HorizonLayout layout;       ///< the horizon of this cycle
  double yaw = 0.0;           ///< rad, trunk (CoM frame) yaw θ_k
  double yaw_rate = 0.0;      ///< rad/s
  double yaw_acc = 0.0;       ///< rad/s²
  double foot_yaw0 = 0.0;     ///< rad, yaw θ_f,0 of the current footstep (world)
  double yaw_rate_ref = 0.0;  ///< rad/s, command
  bool step1_fixed = false;   ///< the yaw of footstep 1 is known (placed, or frozen)
  double step1_yaw = 0.0;     ///< rad (world), used when step1_fixed
};

/// @brief Output of one orientation solve: the footstep yaws and the predicted trunk yaw.
struct OrientationMpcResult {
  qp::QpStatus status = qp::QpStatus::kInvalidInput;  ///< status of the QP
  int iterations = 0;                                 ///< QP iterations
  double solve_time = 0.0;                            ///< s, QP only
  int samples = 0;                                    ///< N
  std::array<double, kMaxSteps> foot_yaws{};          ///< rad, world: [0] = θ_f,0, then the plan
  VecX trunk_yaw;                                     ///< rad, samples 0..N (0 = current)
  VecX trunk_yaw_rate;                                ///< rad/s, samples 0..N
  double yaw_acc_next = 0.0;                          ///< rad/s², θ̈ at sample 1
};

/// @brief The orientation QP: footstep yaws and trunk yaw over the horizon (see the file comment).
class OrientationMpc {
 public:
  /// @brief Builds the prediction and the per-phase Hessian factors; allocates everything.
  explicit OrientationMpc(const MpcSettings& settings);
  /// @brief One solve. Allocates nothing. On a non-optimal status the plan fields keep their
  /// previous values; the caller decides the fallback (see WalkingController).
  const OrientationMpcResult& solve(const OrientationMpcInput& in);
  /// @brief The result of the last solve.
  const OrientationMpcResult& result() const { return result_; }
  /// @brief New solver settings (iteration cap, time budget); throws ConfigError on bad values.
  void set_qp_settings(const qp::QpSettings& s) { solver_.set_settings(s); }
  /// @brief The last QP (for --dump-qp and tests).
  qp::QpProblem last_problem() const;
  /// @brief The QP solver's result of the last solve.
  const qp::QpResult& last_qp_result() const { return solver_.result(); }
  /// @brief Laps of the per-stage breakdown go to `p` (nullptr: none, the default).
  void set_profile(CycleProfile* p) { prof_ = p; }

 private:
  void build_gradient_maps();
  void gradient(int j, const Vec3& th, double wref, Eigen::Ref<VecX> g);
  void build_constraints(const OrientationMpcInput& in, int N);
  void write_plan(const OrientationMpcInput& in, const VecX& x, int N);

  MpcSettings s_;
  int ns_, m_, nmax_;
  YawPrediction pred_;
  MatX EU_max_;                     // stride-average of U_θ, (N_max−2n+1)×N_max
  std::vector<MatX> H_, Linv_;      // per phase j
  std::vector<MatX> gradient_map_;  // per phase j: n × 4, the gradient of (θ̃, θ̇_ref) (eq. 33)
  // Per phase j, n × 4: L⁻¹ times the gradient map, and the unconstrained minimiser's map
  // −L⁻ᵀL⁻¹ (qp::QpProblem::linv_g, unconstrained_x).
  std::vector<MatX> linv_g_map_, x_map_;
  qp::DenseQpSolver solver_;
  VecX g_, linv_g_, x_free_, lb_, ub_, lbA_, ubA_, s_th_, s_dth_, tmp_;
  MatX A_;
  int a_N_ = -1;  // the N whose step-to-step rows A_ holds (build_constraints); −1: none yet
  int n_ = 0, rows_ = 0, j_ = 0;
  OrientationMpcResult result_;
  CycleProfile* prof_ = nullptr;
};

}  // namespace cpwalk
