// The orientation MPC stage (mpc/orientation_mpc.hpp), solved first each cycle: KKT of its QP,
// its Hessian and gradient rebuilt densely from eqs. (5)-(7), (15), (23) (own triple-integrator
// simulation), the Hessian symmetric positive definite, and the plan's behaviour: a zero yaw-rate
// command keeps the footstep yaws, a constant command turns them monotonically within max_turn
// (eq. 28), a fixed step-1 yaw is honoured.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "cpwalk/mpc/orientation_mpc.hpp"
#include "cpwalk/qp/dense_qp.hpp"
#include "cpwalk/settings/controller_settings.hpp"

using namespace cpwalk;

namespace {

void expect_kkt(const qp::QpProblem& P, const qp::QpResult& R, const std::string& what) {
  const int n = static_cast<int>(P.g.size()), m = static_cast<int>(P.A.rows());
  ASSERT_EQ(R.status, qp::QpStatus::kOptimal) << what;
  const VecX x = R.x.head(n), yb = R.y_bounds.head(n), yr = R.y_rows.head(m);
  const VecX Hx = P.H * x;
  const VecX r = Hx + P.g + yb + P.A.transpose() * yr;
  const double scale = 1.0 + Hx.cwiseAbs().maxCoeff() + P.g.cwiseAbs().maxCoeff();
  EXPECT_LT(r.cwiseAbs().maxCoeff() / scale, 1e-9) << what << ": stationarity";
  const VecX Ax = P.A * x;
  const double tol = 1e-9;
  for (int i = 0; i < n; ++i) {
    EXPECT_GE(x(i), P.lb(i) - tol) << what;
    EXPECT_LE(x(i), P.ub(i) + tol) << what;
    const double ymin = 1e-9 * (1 + yb.cwiseAbs().maxCoeff());
    if (yb(i) > ymin) EXPECT_NEAR(x(i), P.ub(i), tol) << what << " bound " << i;
    if (yb(i) < -ymin) EXPECT_NEAR(x(i), P.lb(i), tol) << what << " bound " << i;
  }
  for (int i = 0; i < m; ++i) {
    EXPECT_GE(Ax(i), P.lbA(i) - tol) << what;
    EXPECT_LE(Ax(i), P.ubA(i) + tol) << what;
    const double ymin = 1e-9 * (1 + yr.cwiseAbs().maxCoeff());
    if (yr(i) > ymin) EXPECT_NEAR(Ax(i), P.ubA(i), tol) << what << " row " << i;
    if (yr(i) < -ymin) EXPECT_NEAR(Ax(i), P.lbA(i), tol) << what << " row " << i;
  }
}

// The orientation QP rebuilt densely: u = [jerk (N); θ_f,1..m−1 − θ_f,0].
void dense_orientation(const WalkingControllerSettings& s, const OrientationMpcInput& in, MatX& H,
                       VecX& g) {
  const int n = s.samples_per_step(), m = s.steps_in_horizon, j = in.layout.elapsed;
  const int N = m * n - j, nf = m - 1, nu = N + nf;
  const double T = s.sampling_time, Tsp = s.step_duration;
  const auto& w = s.weights;
  // eq. (5)/(6) by simulating the triple integrator
  Mat3 A;
  A << 1, T, T * T / 2, 0, 1, T, 0, 0, 1;
  const Vec3 B(T * T * T / 6, T * T / 2, T);
  const Vec3 x0(in.yaw - in.foot_yaw0, in.yaw_rate, in.yaw_acc);
  MatX U(N, N), Ud(N, N);
  VecX s0(N), sd0(N);
  {
    Vec3 x = x0;
    for (int i = 0; i < N; ++i) {
      x = A * x;
      s0(i) = x(0);
      sd0(i) = x(1);
    }
    for (int k = 0; k < N; ++k) {
      Vec3 y = Vec3::Zero();
      for (int i = 0; i < N; ++i) {
        y = A * y + (i == k ? B : Vec3::Zero());
        U(i, k) = y(0);
        Ud(i, k) = y(1);
      }
    }
  }
  // θ = s0 + Θ u, θ̇ = sd0 + Θd u, with Θ = [U 0], Θd = [Ud 0]
  MatX Th = MatX::Zero(N, nu), Thd = MatX::Zero(N, nu);
  Th.leftCols(N) = U;
  Thd.leftCols(N) = Ud;
  // H^f of eq. (15): sample i+1 tracks the yaw of the footstep of interval i
  MatX Hf = MatX::Zero(N, nu);
  for (int i = 0; i < N; ++i) {
    const int st = (i + j) / n;
    if (st >= 1) Hf(i, N + st - 1) = 1;
  }
  const int R = std::max(N - 2 * n + 1, 0);
  MatX Eb = MatX::Zero(R, nu);  // stride average on [θ_0; θ]
  VecX eb0(R);
  for (int r = 0; r < R; ++r) {
    Eb.row(r) = Th.row(r + 2 * n - 1) / (2 * Tsp);
    const double prev = r >= 1 ? s0(r - 1) : x0(0);
    if (r >= 1) Eb.row(r) -= Th.row(r - 1) / (2 * Tsp);
    eb0(r) = (s0(r + 2 * n - 1) - prev) / (2 * Tsp);
  }
  MatX J = MatX::Zero(N, nu);
  J.leftCols(N).setIdentity();
  const VecX wref = VecX::Constant(N, in.yaw_rate_ref);
  H = w.yaw_rate * Thd.transpose() * Thd + w.yaw_rate_stride * Eb.transpose() * Eb +
      w.yaw_jerk * J.transpose() * J + w.foot_yaw * (Th - Hf).transpose() * (Th - Hf);
  g = w.yaw_rate * Thd.transpose() * (sd0 - wref) +
      w.yaw_rate_stride * Eb.transpose() * (eb0 - wref.head(R)) +
      w.foot_yaw * (Th - Hf).transpose() * s0;
}

}  // namespace

TEST(orientation_mpc, KktAndDenseHessian) {
  const WalkingControllerSettings s;
  OrientationMpc om(s);
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = s.samples_per_step();
  for (int trial = 0; trial < 40; ++trial) {
    OrientationMpcInput in;
    in.layout = HorizonLayout{n, s.steps_in_horizon, trial % n, s.sampling_time};
    in.foot_yaw0 = 3.0 * u(rng);
    in.yaw = in.foot_yaw0 + 0.2 * u(rng);
    in.yaw_rate = 0.3 * u(rng);
    in.yaw_acc = 0.5 * u(rng);
    in.yaw_rate_ref = (trial % 5 == 0) ? 2.0 * u(rng) : 0.3 * u(rng);  // some beyond max_turn
    in.step1_fixed = trial % 4 == 3;
    in.step1_yaw = in.foot_yaw0 + 0.3 * u(rng);
    const OrientationMpcResult& r = om.solve(in);
    const std::string what = "trial " + std::to_string(trial);
    ASSERT_EQ(r.status, qp::QpStatus::kOptimal) << what;
    const qp::QpProblem P = om.last_problem();
    expect_kkt(P, om.last_qp_result(), what);
    MatX H;
    VecX g;
    dense_orientation(s, in, H, g);
    ASSERT_EQ(P.H.rows(), H.rows());
    EXPECT_LT((MatX(P.H) - H).cwiseAbs().maxCoeff() / H.cwiseAbs().maxCoeff(), 1e-10) << what;
    EXPECT_LT((VecX(P.g) - g).cwiseAbs().maxCoeff() / (1 + g.cwiseAbs().maxCoeff()), 1e-10) << what;
    const MatX Hm = P.H;
    EXPECT_EQ((Hm - Hm.transpose()).cwiseAbs().maxCoeff(), 0.0) << what;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(Hm).eigenvalues().minCoeff(), 0.0) << what;
    // the plan: eq. (28) and the fixed step-1 yaw, trunk yaw from the model
    EXPECT_DOUBLE_EQ(r.foot_yaws[0], in.foot_yaw0);
    for (int q = 1; q < s.steps_in_horizon; ++q)
      EXPECT_LE(std::abs(r.foot_yaws[q] - r.foot_yaws[q - 1]), s.step_bounds.max_turn + 1e-9);
    if (in.step1_fixed) EXPECT_NEAR(r.foot_yaws[1], in.step1_yaw, 1e-12) << what;
    EXPECT_DOUBLE_EQ(r.trunk_yaw(0), in.yaw);
    EXPECT_DOUBLE_EQ(r.trunk_yaw_rate(0), in.yaw_rate);
    EXPECT_EQ(r.samples, P.g.size() - (s.steps_in_horizon - 1));
    // yaw_acc_next is θ̈ at sample 1 = θ̈_k + T·jerk_0
    EXPECT_NEAR(r.yaw_acc_next, in.yaw_acc + s.sampling_time * om.last_qp_result().x(0), 1e-12);
    // trunk yaw and rate are the trajectory of eq. (5) under the optimal jerk
    Vec3 x(in.yaw, in.yaw_rate, in.yaw_acc);
    const double T = s.sampling_time;
    for (int i = 0; i < r.samples; ++i) {
      const double jk = om.last_qp_result().x(i);
      x = Vec3(x(0) + T * x(1) + T * T / 2 * x(2) + T * T * T / 6 * jk,
               x(1) + T * x(2) + T * T / 2 * jk, x(2) + T * jk);
      EXPECT_NEAR(r.trunk_yaw(i + 1), x(0), 1e-9) << what << " i=" << i;
      EXPECT_NEAR(r.trunk_yaw_rate(i + 1), x(1), 1e-9) << what << " i=" << i;
    }
  }
}

// The step-to-step rows of eq. (28) (θ_f,q − θ_f,q−1 within ±max_turn, q ≥ 2) are the plain
// dense rows at every phase, whatever the phases before: the MPC clears only the entries it wrote
// the build before (OrientationMpc::build_constraints), so a stale ±1 of another horizon length
// would show here. Phases in a random order, horizons of 3 to 7 steps.
TEST(orientation_mpc, StepRowsAreTheDenseRowsAtEveryPhase) {
  std::mt19937_64 rng(53);
  for (int m = 3; m <= 7; ++m) {
    WalkingControllerSettings s;
    s.steps_in_horizon = m;
    OrientationMpc om(s);
    const int n = s.samples_per_step();
    for (int trial = 0; trial < 3 * n; ++trial) {
      OrientationMpcInput in;
      const int j = std::uniform_int_distribution<int>(0, n - 1)(rng);
      in.layout = HorizonLayout{n, m, j, s.sampling_time};
      in.yaw_rate_ref = 0.1;
      ASSERT_EQ(om.solve(in).status, qp::QpStatus::kOptimal);
      const qp::QpProblem P = om.last_problem();
      const int N = m * n - j, nu = N + m - 1;
      MatX A = MatX::Zero(m - 2, nu);
      for (int q = 2; q < m; ++q) A(q - 2, N + q - 1) = 1.0, A(q - 2, N + q - 2) = -1.0;
      ASSERT_EQ(P.A.rows(), A.rows());
      ASSERT_EQ(P.A.cols(), A.cols());
      EXPECT_TRUE(MatX(P.A) == A) << "steps " << m << " trial " << trial << " phase " << j;
      EXPECT_TRUE((P.lbA.array() == -s.step_bounds.max_turn).all());
      EXPECT_TRUE((P.ubA.array() == s.step_bounds.max_turn).all());
    }
  }
}

// Zero command from rest, aligned with the current footstep: nothing turns.
TEST(orientation_mpc, ZeroCommandKeepsFootstepYaws) {
  const WalkingControllerSettings s;
  OrientationMpc om(s);
  for (int j : {0, 7, 15}) {
    for (double y0 : {0.0, 1.2, -3.1}) {
      OrientationMpcInput in;
      in.layout = HorizonLayout{s.samples_per_step(), s.steps_in_horizon, j, s.sampling_time};
      in.foot_yaw0 = y0;
      in.yaw = y0;
      const OrientationMpcResult& r = om.solve(in);
      ASSERT_EQ(r.status, qp::QpStatus::kOptimal);
      for (int q = 0; q < s.steps_in_horizon; ++q) EXPECT_NEAR(r.foot_yaws[q], y0, 1e-9);
      for (int i = 0; i <= r.samples; ++i) {
        EXPECT_NEAR(r.trunk_yaw(i), y0, 1e-9);
        EXPECT_NEAR(r.trunk_yaw_rate(i), 0.0, 1e-9);
      }
    }
  }
}

// Constant command in a closed loop (the trunk follows its plan, footsteps switch every T_sp):
// the footstep yaws of every plan increase monotonically and respect max_turn; a command beyond
// what max_turn allows saturates the turn at exactly max_turn.
TEST(orientation_mpc, ConstantCommandTurnsMonotonically) {
  for (double wz : {0.3, -0.2, 1.5}) {
    WalkingControllerSettings s;
    OrientationMpc om(s);
    const int n = s.samples_per_step(), m = s.steps_in_horizon;
    double foot = 0.4, yaw = 0.4, rate = 0, acc = 0, landing = 0;
    bool saturated = false;
    for (int k = 0; k < 10 * n; ++k) {
      const int j = k % n;
      if (k > 0 && j == 0) foot = landing;  // touch-down
      OrientationMpcInput in;
      in.layout = HorizonLayout{n, m, j, s.sampling_time};
      in.foot_yaw0 = foot;
      in.yaw = yaw;
      in.yaw_rate = rate;
      in.yaw_acc = acc;
      in.yaw_rate_ref = wz;
      const double left = (n - j) * s.sampling_time;
      if (k >= n && left <= s.landing_freeze_time + 1e-9) {  // frozen landing, as the controller
        in.step1_fixed = true;
        in.step1_yaw = landing;
      }
      const OrientationMpcResult& r = om.solve(in);
      ASSERT_EQ(r.status, qp::QpStatus::kOptimal) << k;
      expect_kkt(om.last_problem(), om.last_qp_result(), "cycle " + std::to_string(k));
      const double sg = wz > 0 ? 1.0 : -1.0;
      for (int q = 1; q < m; ++q) {
        const double d = sg * (r.foot_yaws[q] - r.foot_yaws[q - 1]);
        if (k >= 2 * n) EXPECT_GT(d, 0.0) << "cycle " << k << " step " << q;  // after start-up
        EXPECT_LE(d, s.step_bounds.max_turn + 1e-9) << "cycle " << k << " step " << q;
        saturated |= d > s.step_bounds.max_turn - 1e-9;
      }
      yaw = r.trunk_yaw(1);
      rate = r.trunk_yaw_rate(1);
      acc = r.yaw_acc_next;
      landing = r.foot_yaws[1];
    }
    // steady state: the trunk turns at the commanded rate unless max_turn limits it
    const double reachable = s.step_bounds.max_turn / s.step_duration;
    if (std::abs(wz) < reachable) {
      EXPECT_NEAR(rate, wz, 0.1 * std::abs(wz));
      EXPECT_FALSE(saturated);
    } else {
      EXPECT_TRUE(saturated);
      EXPECT_LE(std::abs(rate), reachable * 1.3);
    }
  }
}
