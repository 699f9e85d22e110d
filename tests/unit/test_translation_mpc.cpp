// The translation MPC stage (mpc/translation_mpc.hpp) on inputs built the way
// WalkingController::stepping_cycle builds them (orientation QP first, its yaws and predicted trunk
// yaws substituted; the step-1 box from the swing foot's reach; the landing frozen near touch-down;
// the previous ZMP moved with the footstep at a switch). A small closed loop in this file walks
// an ideal LIPM with both stages and checks, at every cycle:
//   * KKT of the QP as the solver saw it;
//   * the plan: ZMPs inside the shrunk, rotated sole of their footstep, steps inside eqs.
//     (26)-(27), CP and CoM consistent with the LIPM dynamics;
//   * the Hessian and gradient rebuilt densely from the equations (residual blocks);
//   * an independent QP in the paper's variables (ZMPs p), eqs. (2), (4), (12)-(13), (18)-(19),
//     (22)-(23) with the decisions of docs/formulation.md, solved by DenseQpSolver::solve:
//     same ZMP trajectory and footsteps.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "cpwalk/gait/swing_foot.hpp"
#include "cpwalk/model/lipm.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/mpc/orientation_mpc.hpp"
#include "cpwalk/mpc/translation_mpc.hpp"
#include "cpwalk/prediction/cp_prediction.hpp"
#include "cpwalk/qp/dense_qp.hpp"
#include "cpwalk/settings/controller_settings.hpp"

using namespace cpwalk;

namespace {

// ---------------------------------------------------------------------------------------------
// KKT of a QP and its result (sign convention of dense_qp.hpp: H x + g + y_b + Aᵀ y_r = 0,
// y > 0 on an active upper side, y < 0 on an active lower side).
void expect_kkt(const qp::QpProblem& P, const qp::QpResult& R, double tol_stat, double tol_feas,
                const char* what) {
  const int n = static_cast<int>(P.g.size()), m = static_cast<int>(P.A.rows());
  ASSERT_EQ(R.status, qp::QpStatus::kOptimal) << what;
  const VecX x = R.x.head(n), yb = R.y_bounds.head(n), yr = R.y_rows.head(m);
  const VecX Hx = P.H * x;
  const VecX r = Hx + P.g + yb + P.A.transpose() * yr;
  const double scale = 1.0 + Hx.cwiseAbs().maxCoeff() + P.g.cwiseAbs().maxCoeff();
  EXPECT_LT(r.cwiseAbs().maxCoeff() / scale, tol_stat) << what << ": stationarity";
  const VecX Ax = P.A * x;
  for (int i = 0; i < n; ++i) {
    EXPECT_GE(x(i), P.lb(i) - tol_feas) << what << " bound " << i;
    EXPECT_LE(x(i), P.ub(i) + tol_feas) << what << " bound " << i;
    const double ymax = 1e-9 * (1.0 + yb.cwiseAbs().maxCoeff());
    if (yb(i) > ymax) EXPECT_NEAR(x(i), P.ub(i), tol_feas) << what << " bound dual " << i;
    if (yb(i) < -ymax) EXPECT_NEAR(x(i), P.lb(i), tol_feas) << what << " bound dual " << i;
  }
  for (int i = 0; i < m; ++i) {
    EXPECT_GE(Ax(i), P.lbA(i) - tol_feas) << what << " row " << i;
    EXPECT_LE(Ax(i), P.ubA(i) + tol_feas) << what << " row " << i;
    const double ymax = 1e-9 * (1.0 + yr.cwiseAbs().maxCoeff());
    if (yr(i) > ymax) EXPECT_NEAR(Ax(i), P.ubA(i), tol_feas) << what << " row dual " << i;
    if (yr(i) < -ymax) EXPECT_NEAR(Ax(i), P.lbA(i), tol_feas) << what << " row dual " << i;
  }
}

Mat2 rot(double a) {
  Mat2 r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

// ---------------------------------------------------------------------------------------------
// Independent model pieces, written from the paper (not from the library).

// eq. (3), written out.
void lipm_AB(double w, double T, Mat2& A, Vec2& B) {
  const double ep = std::exp(w * T), em = std::exp(-w * T);
  A << em, 0.5 * ep * (1 - em * em), 0, ep;
  B << 1 - 0.5 * ep * (1 + em * em), 1 - ep;
}

// eq. (2) by simulation: S_c, S_ξ (N×2) and U_c, U_ξ (N×N).
void prediction(double w, double T, int N, MatX& Sc, MatX& Sx, MatX& Uc, MatX& Ux) {
  Mat2 A;
  Vec2 B;
  lipm_AB(w, T, A, B);
  Sc.setZero(N, 2);
  Sx.setZero(N, 2);
  Uc.setZero(N, N);
  Ux.setZero(N, N);
  for (int c = 0; c < 2; ++c) {
    Vec2 x = Vec2::Zero();
    x(c) = 1;
    for (int i = 0; i < N; ++i) {
      x = A * x;
      Sc(i, c) = x(0);
      Sx(i, c) = x(1);
    }
  }
  for (int k = 0; k < N; ++k) {  // impulse response of p_k
    Vec2 x = Vec2::Zero();
    for (int i = k; i < N; ++i) {
      x = A * x + (i == k ? B : Vec2::Zero());
      Uc(i, k) = x(0);
      Ux(i, k) = x(1);
    }
  }
}

// Footsteps (relative to f_0) and ξ_N^w − f_0 from w = [Δf_1..Δf_{m−1}, ξ_N^rel], eqs. (16)-(19).
std::vector<Vec2> compose(const VecX& w, const double* yaws, int m) {
  std::vector<Vec2> f(m + 1);
  f[0] = Vec2::Zero();
  for (int s = 1; s < m; ++s) f[s] = f[s - 1] + rot(yaws[s - 1]) * w.segment<2>(2 * (s - 1));
  f[m] = f[m - 1] + rot(yaws[m - 1]) * w.segment<2>(2 * m - 2);
  return f;
}

// The CP reference at samples 1..N for one axis, eqs. (8)-(10) directly.
VecX cp_ref(double w, double T, double Tsp, int n, int m, int j, const std::vector<double>& f,
            double xiN) {
  std::vector<double> ini(m);
  double eos = xiN;
  for (int s = m - 1; s >= 0; --s) {
    ini[s] = std::exp(-w * Tsp) * eos + (1 - std::exp(-w * Tsp)) * f[s];
    eos = ini[s];
  }
  const int N = m * n - j;
  VecX r(N);
  for (int i = 0; i < N; ++i) {
    const int abs_sample = i + 1 + j;    // samples since the start of step 0
    const int s = (abs_sample - 1) / n;  // interval i+j belongs to step s
    const double tau = (abs_sample - s * n) * T;
    r(i) = std::exp(w * tau) * ini[s] + (1 - std::exp(w * tau)) * f[s];
  }
  return r;
}

struct Dense {
  int N = 0, m = 0, nw = 0;
  MatX Sc, Sx, Uc, Ux, Uxinv;
  MatX F[2];    // (m+1)×nw: f_s,h − f_0,h and ξ_N,h − f_0,h as functions of w
  MatX Ref[2];  // N×nw: ξ*_h − f_0,h
  MatX E;       // R×(N+1), acting on [c_0; c_1..c_N]
  MatX D;       // N×N: Δp_i = p_i − p_{i−1} (p_{−1} from the input)
  MatX Bsw[2];  // N×nw: footstep displacement at the SS→SS switches
  VecX vref[2];
  Vec2 x[2];  // (c_0, ξ_0) relative to f_0
  double pprev[2];
};

Dense dense_model(const WalkingControllerSettings& s, const RobotDescription& rb,
                  const TranslationMpcInput& in) {
  Dense d;
  const HorizonLayout& L = in.layout;
  const int n = s.samples_per_step(), m = s.steps_in_horizon, j = L.elapsed;
  const double T = s.sampling_time, Tsp = s.step_duration, w = rb.omega();
  d.N = m * n - j;
  d.m = m;
  d.nw = 2 * m;
  const int N = d.N, nw = d.nw;
  prediction(w, T, N, d.Sc, d.Sx, d.Uc, d.Ux);
  d.Uxinv = d.Ux.triangularView<Eigen::Lower>().solve(MatX::Identity(N, N));
  for (int h = 0; h < 2; ++h) {
    d.F[h].setZero(m + 1, nw);
    d.Ref[h].setZero(N, nw);
  }
  for (int k = 0; k < nw; ++k) {
    VecX e = VecX::Zero(nw);
    e(k) = 1;
    const std::vector<Vec2> f = compose(e, in.yaws.data(), m);
    for (int h = 0; h < 2; ++h) {
      std::vector<double> fh(m);
      for (int st = 0; st <= m; ++st) d.F[h](st, k) = f[st](h);
      for (int st = 0; st < m; ++st) fh[st] = f[st](h);
      d.Ref[h].col(k) = cp_ref(w, T, Tsp, n, m, j, fh, f[m](h));
    }
  }
  const int R = std::max(N - 2 * n + 1, 0);
  d.E.setZero(R, N + 1);
  for (int r = 0; r < R; ++r) {
    d.E(r, r + 2 * n) += 1 / (2 * Tsp);
    d.E(r, r) -= 1 / (2 * Tsp);
  }
  d.D = MatX::Identity(N, N);
  for (int i = 1; i < N; ++i) d.D(i, i - 1) = -1;
  for (int h = 0; h < 2; ++h) {
    d.Bsw[h].setZero(N, nw);
    for (int st = 1; st < m; ++st) {
      if (in.feet[st - 1] == Support::kDouble) continue;
      const int i = (n - j) + (st - 1) * n;  // first interval of step st
      if (i > 0 && i < N) d.Bsw[h].row(i) = d.F[h].row(st) - d.F[h].row(st - 1);
    }
    d.vref[h].setZero(R);
    for (int r = 0; r < R; ++r) {
      const double th = 0.5 * (in.trunk_yaw[r] + in.trunk_yaw[r + 2 * n]);
      d.vref[h](r) = (rot(th) * in.velocity_ref)(h);
    }
    d.x[h] = Vec2(in.com(h) - in.f0(h), in.cp(h) - in.f0(h));
    d.pprev[h] = in.previous_zmp(h) - in.f0(h);
  }
  return d;
}

// Residual blocks of the cost in a variable vector v with the ZMPs p_h = P_h v + p0_h and the CP
// ξ_h = X_h v + x0_h (both affine in v), w = W v:
//   β/2 ‖E [c0; S_c x + U_c p] − v_ref‖² + κ/2 ‖D p − e1 p_prev − B w‖² + γ/2 ‖ξ − Ref w‖²
void accumulate_cost(const WalkingControllerSettings& s, const Dense& d, int h, const MatX& P,
                     const VecX& p0, const MatX& X, const VecX& x0, const MatX& W, MatX& H,
                     VecX& g) {
  const auto& wt = s.weights;
  const int N = d.N;
  const MatX En = d.E.rightCols(N);
  // velocity
  {
    const MatX M = En * d.Uc * P;
    const VecX r = d.vref[h] - d.E.col(0) * d.x[h](0) - En * (d.Sc * d.x[h] + d.Uc * p0);
    H += wt.com_velocity * M.transpose() * M;
    g -= wt.com_velocity * M.transpose() * r;
  }
  // ZMP variation, relative to the footsteps at SS→SS switches
  {
    const MatX M = d.D * P - d.Bsw[h] * W;
    VecX r = -d.D * p0;
    r(0) += d.pprev[h];
    H += wt.zmp_variation * M.transpose() * M;
    g -= wt.zmp_variation * M.transpose() * r;
  }
  // CP tracking
  {
    const MatX M = X - d.Ref[h] * W;
    const VecX r = -x0;
    H += wt.cp_tracking * M.transpose() * M;
    g -= wt.cp_tracking * M.transpose() * r;
  }
}

// Bounds of w, eqs. (26)-(27) with the lateral sign by foot, and the step-1 box / fixed value.
void w_bounds(const WalkingControllerSettings& s, const TranslationMpcInput& in, VecX& lb,
              VecX& ub) {
  const int m = s.steps_in_horizon, nw = 2 * m;
  const StepBounds& sb = s.step_bounds;
  lb.setConstant(nw, -kInf);
  ub.setConstant(nw, kInf);
  for (int q = 1; q < m; ++q) {
    const double sc = in.feet[q - 1] == Support::kDouble ? 0.5 : 1.0;
    lb(2 * q - 2) = -sb.max_backward;
    ub(2 * q - 2) = sb.max_forward;
    if (in.feet[q] == Support::kLeft) {
      lb(2 * q - 1) = sc * sb.min_width;
      ub(2 * q - 1) = sc * sb.max_width;
    } else {
      lb(2 * q - 1) = -sc * sb.max_width;
      ub(2 * q - 1) = -sc * sb.min_width;
    }
  }
  for (int c = 0; c < 2; ++c) {
    if (in.step1_fixed) {
      lb(c) = ub(c) = in.step1_value(c);
    } else {
      lb(c) = std::max(lb(c), in.step1_lo(c));
      ub(c) = std::min(ub(c), in.step1_hi(c));
      EXPECT_LE(lb(c), ub(c)) << "test inputs keep the swing box inside the step bounds";
    }
  }
}

// CoP slabs of step st in world orientation, relative to the footstep: the sole rectangle
// (default iCub sole 0.16 × 0.072 m) shrunk by cop_margin, rotated by the footstep yaw; step 0
// uses the input region (the double-support hull, or the rotated sole).
void cop_slabs(const WalkingControllerSettings& s, const TranslationMpcInput& in, int st,
               std::vector<Vec2>& nrm, std::vector<double>& lo, std::vector<double>& hi) {
  nrm.clear();
  lo.clear();
  hi.clear();
  if (st == 0) {
    for (int d = 0; d < in.region0.count; ++d) {
      nrm.push_back(in.region0.normal[d]);
      lo.push_back(in.region0.lo[d]);
      hi.push_back(in.region0.hi[d]);
    }
    return;
  }
  const double th = in.yaws[st], hx = 0.08 - s.cop_margin, hy = 0.036 - s.cop_margin;
  nrm.push_back(Vec2(std::cos(th), std::sin(th)));
  lo.push_back(-hx);
  hi.push_back(hx);
  nrm.push_back(Vec2(-std::sin(th), std::cos(th)));
  lo.push_back(-hy);
  hi.push_back(hy);
}

struct OracleResult {
  qp::QpStatus status = qp::QpStatus::kInvalidInput;
  VecX p[2];
  std::vector<Vec2> footsteps;  // world
  Vec2 cp_end;
  int active_rows = 0;
};

// The paper's translation QP with the ZMPs as decision variables: u = [p_x; p_y; w].
OracleResult pform_oracle(const WalkingControllerSettings& s, const RobotDescription& rb,
                          const TranslationMpcInput& in) {
  const Dense d = dense_model(s, rb, in);
  const int N = d.N, nw = d.nw, m = d.m, nu = 2 * N + nw;
  MatX H = MatX::Zero(nu, nu);
  VecX g = VecX::Zero(nu);
  for (int h = 0; h < 2; ++h) {
    MatX P = MatX::Zero(N, nu);
    P.block(0, h * N, N, N).setIdentity();
    const MatX X = d.Ux * P;
    const VecX x0 = d.Sx * d.x[h];
    MatX W = MatX::Zero(nw, nu);
    W.rightCols(nw).setIdentity();
    accumulate_cost(s, d, h, P, VecX::Zero(N), X, x0, W, H, g);
  }
  VecX lb = VecX::Constant(nu, -kInf), ub = VecX::Constant(nu, kInf), lbw, ubw;
  w_bounds(s, in, lbw, ubw);
  lb.tail(nw) = lbw;
  ub.tail(nw) = ubw;
  std::vector<VecX> rows;
  std::vector<double> lo, hi;
  for (int i = 0; i < N; ++i) {
    const int st = (i + in.layout.elapsed) / s.samples_per_step();
    std::vector<Vec2> nr;
    std::vector<double> l, u;
    cop_slabs(s, in, st, nr, l, u);
    for (std::size_t k = 0; k < nr.size(); ++k) {
      VecX a = VecX::Zero(nu);
      a(i) = nr[k].x();
      a(N + i) = nr[k].y();
      a.tail(nw) = -(nr[k].x() * d.F[0].row(st) + nr[k].y() * d.F[1].row(st)).transpose();
      rows.push_back(a);
      lo.push_back(l[k]);
      hi.push_back(u[k]);
    }
  }
  const int nr = static_cast<int>(rows.size());
  MatX A(nr, nu);
  for (int r = 0; r < nr; ++r) A.row(r) = rows[r].transpose();
  const VecX lbA = Eigen::Map<VecX>(lo.data(), nr), ubA = Eigen::Map<VecX>(hi.data(), nr);
  qp::QpSettings qs;
  qs.max_iterations = 2000;
  qs.warm_start = false;
  qp::DenseQpSolver solver(nu, nr, qs);
  const qp::QpResult& R = solver.solve(qp::QpProblem{H, g, A, lbA, ubA, lb, ub});
  OracleResult o;
  o.status = R.status;
  if (R.status != qp::QpStatus::kOptimal) return o;
  for (int h = 0; h < 2; ++h) o.p[h] = R.x.segment(h * N, N).array() + in.f0(h);
  const std::vector<Vec2> f = compose(R.x.tail(nw), in.yaws.data(), m);
  for (int st = 0; st < m; ++st) o.footsteps.push_back(f[st] + in.f0);
  o.cp_end = f[m] + in.f0;
  for (int k = 0; k < R.active_count; ++k) o.active_rows += R.active_set[k].index >= nu;
  return o;
}

// The translation Hessian and gradient rebuilt densely in the library's variables
// z = [ξ_x; ξ_y; w], with p_h = U_ξ⁻¹(ξ_h − S_ξ x_h) (numerical inverse).
void dense_xi_form(const WalkingControllerSettings& s, const RobotDescription& rb,
                   const TranslationMpcInput& in, MatX& H, VecX& g) {
  const Dense d = dense_model(s, rb, in);
  const int N = d.N, nw = d.nw, nz = 2 * N + nw;
  H.setZero(nz, nz);
  g.setZero(nz);
  for (int h = 0; h < 2; ++h) {
    MatX X = MatX::Zero(N, nz);
    X.block(0, h * N, N, N).setIdentity();
    const MatX P = d.Uxinv * X;
    const VecX p0 = -d.Uxinv * (d.Sx * d.x[h]);
    MatX W = MatX::Zero(nw, nz);
    W.rightCols(nw).setIdentity();
    accumulate_cost(s, d, h, P, p0, X, VecX::Zero(N), W, H, g);
  }
}

// ---------------------------------------------------------------------------------------------
// A closed loop of both stages on an ideal LIPM, single support only, built like
// WalkingController::stepping_cycle. Exposes the inputs of every cycle.
struct Walker {
  WalkingControllerSettings s;
  RobotDescription rb;
  OrientationMpc om;
  TranslationMpc tm;
  int n, m, j = 0;
  long cycle = 0, step_id = 1;
  Support step0 = Support::kLeft;
  Pose2 left{0, 0.075, 0}, right{0, -0.075, 0};
  Vec2 com{0, 0.04}, comvel{0, 0};
  double yaw = 0, yaw_rate = 0, yaw_acc = 0, time = 0;
  Vec2 last_zmp{0, 0.06};
  Pose2 landing;
  bool have_landing = false;
  SwingFootTrajectory swing;
  Vec2 vcmd{0, 0};
  double wz = 0;
  double max_width = 0;  // TranslationMpcInput::max_width (0: the step bound)
  OrientationMpcInput oin;
  TranslationMpcInput tin;
  SupportRegion sole_region;

  Walker(const WalkingControllerSettings& st, const RobotDescription& r)
      : s(st), rb(r), om(st), tm(st, r), n(st.samples_per_step()), m(st.steps_in_horizon) {
    sole_region = tm.sole_region();
    swing.start(right, s.step_duration, s.swing_apex, time);
  }

  // Builds the inputs (as stepping_cycle does) and solves both stages.
  bool solve() {
    const double T = s.sampling_time;
    const HorizonLayout layout{n, m, j, T};
    std::array<Support, kMaxSteps> feet{};
    feet[0] = step0;
    for (int q = 1; q < m; ++q) feet[q] = other_foot(feet[q - 1]);
    const Pose2 stance = step0 == Support::kLeft ? left : right;
    const Vec2 f0 = stance.position();
    const double time_left = (n - j) * T;
    const Mat2 R0t = rot(stance.yaw).transpose();
    oin = OrientationMpcInput{};
    tin = TranslationMpcInput{};
    const bool frozen = have_landing && time_left <= s.landing_freeze_time + 1e-9;
    if (frozen) {
      tin.step1_fixed = true;
      tin.step1_value = R0t * (landing.position() - f0);
      oin.step1_fixed = true;
      oin.step1_yaw = landing.yaw;
    } else {
      const SwingFootState sw = swing.evaluate(time);
      const Vec2 rel = R0t * (sw.position.head<2>() - f0);
      const double reach = s.swing_max_speed * time_left;
      tin.step1_lo = rel.array() - reach;
      tin.step1_hi = rel.array() + reach;
    }
    oin.layout = layout;
    oin.yaw = yaw;
    oin.yaw_rate = yaw_rate;
    oin.yaw_acc = yaw_acc;
    oin.foot_yaw0 = stance.yaw;
    oin.yaw_rate_ref = wz;
    const OrientationMpcResult& orr = om.solve(oin);
    if (orr.status != qp::QpStatus::kOptimal) return false;
    tin.layout = layout;
    tin.cycle = cycle;
    tin.step_id = step_id;
    tin.com = com;
    tin.cp = com + comvel / rb.omega();
    tin.previous_zmp = last_zmp;
    tin.f0 = f0;
    for (int q = 0; q < m; ++q) tin.yaws[q] = orr.foot_yaws[q];
    tin.feet = feet;
    tin.region0 = rotated(sole_region, stance.yaw);
    tin.trunk_yaw = orr.trunk_yaw.data();
    tin.velocity_ref = vcmd;
    tin.max_width = max_width;
    const TranslationMpcResult& tr = tm.solve(tin);
    return tr.status == qp::QpStatus::kOptimal;
  }

  // Applies the first ZMP to the LIPM for one period and advances the gait clock.
  void advance(const Vec2& push_dv = Vec2::Zero()) {
    const TranslationMpcResult& tr = tm.result();
    const OrientationMpcResult& orr = om.result();
    const double w = rb.omega(), T = s.sampling_time;
    const Vec2 p(tr.zmp_x(0), tr.zmp_y(0));
    Vec2 xi = com + comvel / w;
    for (int h = 0; h < 2; ++h) {
      const Vec2 x1 = lipm_propagate(w, Vec2(com(h), xi(h)), p(h), T);
      com(h) = x1(0);
      xi(h) = x1(1);
    }
    comvel = w * (xi - com) + push_dv;
    yaw = orr.trunk_yaw(1);
    yaw_rate = orr.trunk_yaw_rate(1);
    yaw_acc = orr.yaw_acc_next;
    landing = Pose2{tr.footsteps[1].x(), tr.footsteps[1].y(), orr.foot_yaws[1]};
    have_landing = true;
    swing.replan(time, landing);
    last_zmp = p;
    time += T;
    ++cycle;
    ++j;
    if (j >= n) {  // touch-down: the swing foot is at the landing pose
      Pose2& sw = step0 == Support::kLeft ? right : left;
      sw = landing;
      const Pose2& old_st = step0 == Support::kLeft ? left : right;
      last_zmp += sw.position() - old_st.position();
      step0 = other_foot(step0);
      j = 0;
      ++step_id;
      const Pose2& lift = step0 == Support::kLeft ? right : left;
      swing.start(lift, s.step_duration, s.swing_apex, time);
      have_landing = false;
    }
  }
};

// Plan checks: CoP in the shrunk rotated sole of its footstep, step bounds, LIPM consistency.
void check_plan(const Walker& W, const char* what) {
  const TranslationMpcResult& tr = W.tm.result();
  const TranslationMpcInput& in = W.tin;
  const WalkingControllerSettings& s = W.s;
  const int N = tr.samples, n = W.n, m = W.m;
  ASSERT_EQ(N, m * n - in.layout.elapsed);
  const double hx = 0.08 - s.cop_margin, hy = 0.036 - s.cop_margin, tol = 1e-7;
  for (int i = 0; i < N; ++i) {
    const int st = (i + in.layout.elapsed) / n;
    const Vec2 p(tr.zmp_x(i), tr.zmp_y(i));
    const Vec2 loc = rot(in.yaws[st]).transpose() * (p - tr.footsteps[st]);
    EXPECT_LE(std::abs(loc.x()), hx + tol) << what << " interval " << i;
    EXPECT_LE(std::abs(loc.y()), hy + tol) << what << " interval " << i;
  }
  EXPECT_NEAR((tr.footsteps[0] - in.f0).norm(), 0.0, 1e-12);
  const StepBounds& sb = s.step_bounds;
  for (int q = 1; q < m; ++q) {
    const Vec2 d = rot(in.yaws[q - 1]).transpose() * (tr.footsteps[q] - tr.footsteps[q - 1]);
    EXPECT_GE(d.x(), -sb.max_backward - 1e-9) << what << " step " << q;
    EXPECT_LE(d.x(), sb.max_forward + 1e-9) << what << " step " << q;
    const double sign = in.feet[q] == Support::kLeft ? 1.0 : -1.0;
    EXPECT_GE(sign * d.y(), sb.min_width - 1e-9) << what << " step " << q;
    EXPECT_LE(sign * d.y(), sb.max_width + 1e-9) << what << " step " << q;
  }
  // dynamics: ξ_{i+1} = e^{ωT} ξ_i + (1 − e^{ωT}) p_i, CoM by discretize_lipm
  const double w = W.rb.omega(), e = std::exp(w * s.sampling_time);
  const LipmDiscrete L = discretize_lipm(w, s.sampling_time);
  for (int h = 0; h < 2; ++h) {
    const VecX& zmp = h == 0 ? tr.zmp_x : tr.zmp_y;
    const VecX& cp = h == 0 ? tr.cp_x : tr.cp_y;
    const VecX& com = h == 0 ? tr.com_x : tr.com_y;
    double xi = in.cp(h), c = in.com(h);
    for (int i = 0; i < N; ++i) {
      const double xi1 = e * xi + (1 - e) * zmp(i);
      const double c1 = L.A(0, 0) * c + L.A(0, 1) * xi + L.B(0) * zmp(i);
      // the library reconstructs p from ξ; round-off grows with |ξ| ≤ 1 m: 1e-10 absolute
      EXPECT_NEAR(cp(i), xi1, 1e-10) << what << " h=" << h << " i=" << i;
      EXPECT_NEAR(com(i), c1, 1e-9) << what << " h=" << h << " i=" << i;
      xi = cp(i);  // next step from the plan's own ξ (no drift accumulation)
      c = com(i);
    }
  }
}

WalkingControllerSettings short_settings() {
  // A shorter horizon (3 steps, 1.92 s) for the p-form oracle: U_ξ grows like e^{ωt}, so the
  // p-form Hessian's condition number grows like e^{2ωt_N}; at 1.92 s it is ~1e8 instead of
  // ~1e11 at 2.56 s, which lets a plain Cholesky-based solve reach ~1e-8 m on p.
  WalkingControllerSettings s;
  s.steps_in_horizon = 3;
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

// Walk with a range of commands, a push (CP offset of a few cm, CoP constraints active), and
// compare every cycle with the p-form oracle; check KKT, plan constraints and the Hessian.
TEST(translation_mpc, MatchesPFormOracleWhileWalking) {
  const RobotDescription rb;
  struct Case {
    WalkingControllerSettings s;
    Vec2 v;
    double wz;
    int push_cycle;
    Vec2 push;
  };
  std::vector<Case> cases;
  cases.push_back({short_settings(), Vec2(0.15, 0.0), 0.0, 20, Vec2(0.0, 0.12)});
  cases.push_back({short_settings(), Vec2(0.1, 0.03), 0.25, 35, Vec2(0.15, -0.05)});
  cases.push_back({short_settings(), Vec2(-0.08, -0.02), -0.3, 12, Vec2(-0.1, 0.1)});
  {
    WalkingControllerSettings s = short_settings();
    s.step_duration = 0.4;  // n = 10
    cases.push_back({s, Vec2(0.2, 0.0), 0.2, 25, Vec2(0.0, -0.15)});
  }
  int compared = 0, with_active_rows = 0;
  double worst_p = 0, worst_f = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    Walker W(cases[c].s, rb);
    W.vcmd = cases[c].v;
    W.wz = cases[c].wz;
    for (int k = 0; k < 48; ++k) {
      ASSERT_TRUE(W.solve()) << "case " << c << " cycle " << k;
      const std::string what = "case " + std::to_string(c) + " cycle " + std::to_string(k);
      const TranslationMpcResult& tr = W.tm.result();
      // KKT of the QP as the solver saw it
      expect_kkt(W.tm.last_problem(), W.tm.last_qp_result(), 1e-9, 1e-8, what.c_str());
      check_plan(W, what.c_str());
      if (k % 3 == 0 || k == cases[c].push_cycle + 1) {
        // Hessian and gradient, rebuilt densely from the equations
        MatX H;
        VecX g;
        dense_xi_form(W.s, rb, W.tin, H, g);
        const qp::QpProblem P = W.tm.last_problem();
        ASSERT_EQ(P.H.rows(), H.rows());
        const double hs = H.cwiseAbs().maxCoeff(), gs = 1.0 + g.cwiseAbs().maxCoeff();
        EXPECT_LT((MatX(P.H) - H).cwiseAbs().maxCoeff() / hs, 1e-9) << what;
        EXPECT_LT((VecX(P.g) - g).cwiseAbs().maxCoeff() / gs, 1e-9) << what;
        // the oracle: the paper's QP in p
        const OracleResult o = pform_oracle(W.s, rb, W.tin);
        ASSERT_EQ(o.status, qp::QpStatus::kOptimal) << what;
        for (int i = 0; i < tr.samples; ++i) {
          worst_p = std::max(worst_p, std::abs(o.p[0](i) - tr.zmp_x(i)));
          worst_p = std::max(worst_p, std::abs(o.p[1](i) - tr.zmp_y(i)));
        }
        for (int q = 0; q < W.m; ++q)
          worst_f = std::max(worst_f, (o.footsteps[q] - tr.footsteps[q]).norm());
        EXPECT_LT(worst_p, 1e-5) << what;
        EXPECT_LT(worst_f, 1e-5) << what;
        EXPECT_LT((o.cp_end - tr.cp_end).norm(), 1e-4) << what;
        ++compared;
        with_active_rows += o.active_rows > 0;
      }
      W.advance(k == cases[c].push_cycle ? cases[c].push : Vec2::Zero());
    }
  }
  EXPECT_GT(compared, 60);
  EXPECT_GT(with_active_rows, 5);  // the comparison covers active CoP constraints
  std::ostringstream os;
  os << "worst |p - p_oracle| = " << worst_p << " m, worst footstep difference = " << worst_f
     << " m over " << compared << " QPs (" << with_active_rows << " with active CoP rows)";
  RecordProperty("oracle_agreement", os.str());
}

// The default horizon (4 steps, 2.56 s): KKT, plan, Hessian cross-check, SPD; the p-form oracle
// is also run there with a looser tolerance (its Hessian has a condition number of ~1e11).
TEST(translation_mpc, DefaultHorizonWalking) {
  const RobotDescription rb;
  const WalkingControllerSettings s;
  Walker W(s, rb);
  W.vcmd = Vec2(0.18, 0.02);
  W.wz = 0.15;
  for (int k = 0; k < 40; ++k) {
    ASSERT_TRUE(W.solve()) << k;
    const std::string what = "cycle " + std::to_string(k);
    expect_kkt(W.tm.last_problem(), W.tm.last_qp_result(), 1e-9, 1e-8, what.c_str());
    check_plan(W, what.c_str());
    if (k % 5 == 0) {
      const qp::QpProblem P = W.tm.last_problem();
      const MatX H = P.H;
      EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
      const Eigen::SelfAdjointEigenSolver<MatX> es(H);
      EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << what;
      // the ξ form is well conditioned (docs/formulation.md): a few orders, not 1e10
      EXPECT_LT(es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff(), 1e7) << what;
      MatX Hd;
      VecX gd;
      dense_xi_form(s, rb, W.tin, Hd, gd);
      EXPECT_LT((H - Hd).cwiseAbs().maxCoeff() / Hd.cwiseAbs().maxCoeff(), 1e-9) << what;
      EXPECT_LT((VecX(P.g) - gd).cwiseAbs().maxCoeff() / (1 + gd.cwiseAbs().maxCoeff()), 1e-9)
          << what;
      const OracleResult o = pform_oracle(s, rb, W.tin);
      ASSERT_EQ(o.status, qp::QpStatus::kOptimal) << what;
      const TranslationMpcResult& tr = W.tm.result();
      // 1e-4 m: the p-form at 2.56 s loses ~5 digits to conditioning (notes §6)
      for (int i = 0; i < tr.samples; ++i) {
        EXPECT_NEAR(o.p[0](i), tr.zmp_x(i), 1e-4) << what << " i=" << i;
        EXPECT_NEAR(o.p[1](i), tr.zmp_y(i), 1e-4) << what << " i=" << i;
      }
      for (int q = 0; q < W.m; ++q) EXPECT_LT((o.footsteps[q] - tr.footsteps[q]).norm(), 1e-4);
    }
    W.advance(k == 17 ? Vec2(0.1, -0.1) : Vec2::Zero());
  }
}

// First step of the gait: footstep 0 is a double-support step (reference point the midpoint,
// region the hull of both soles), footstep 1 is the first stance foot, fixed.
TEST(translation_mpc, DoubleSupportStepMatchesOracle) {
  const RobotDescription rb;
  const WalkingControllerSettings s = short_settings();
  OrientationMpc om(s);
  TranslationMpc tm(s, rb);
  const int n = s.samples_per_step(), m = s.steps_in_horizon;
  const Pose2 left{0.01, 0.075, 0.05}, right{-0.01, -0.075, -0.02};
  for (int j : {0, 5, 11, 15}) {
    for (double vy : {-0.03, 0.0, 0.03}) {
      const Support first = vy > 0 ? Support::kRight : Support::kLeft;
      const Pose2 stance{0.5 * (left.x + right.x), 0.5 * (left.y + right.y),
                         0.5 * (left.yaw + right.yaw)};
      const Pose2& known = first == Support::kLeft ? left : right;
      OrientationMpcInput oin;
      oin.layout = HorizonLayout{n, m, j, s.sampling_time};
      oin.foot_yaw0 = stance.yaw;
      oin.yaw = stance.yaw;
      oin.step1_fixed = true;
      oin.step1_yaw = known.yaw;
      const OrientationMpcResult& orr = om.solve(oin);
      ASSERT_EQ(orr.status, qp::QpStatus::kOptimal);
      TranslationMpcInput tin;
      tin.layout = oin.layout;
      tin.f0 = stance.position();
      tin.com = tin.f0 + Vec2(0.0, 0.01 * (j % 3));
      tin.cp = tin.com + Vec2(0.0, -0.02);
      tin.previous_zmp = tin.cp;
      for (int q = 0; q < m; ++q) tin.yaws[q] = orr.foot_yaws[q];
      tin.feet[0] = Support::kDouble;
      tin.feet[1] = first;
      for (int q = 2; q < m; ++q) tin.feet[q] = other_foot(tin.feet[q - 1]);
      const Polygon2 hull =
          hull_of(place_polygon(rb.sole_polygon, left), place_polygon(rb.sole_polygon, right));
      ASSERT_TRUE(make_region(hull, tin.f0, s.cop_margin, tin.region0));
      tin.trunk_yaw = orr.trunk_yaw.data();
      tin.velocity_ref = Vec2(0.05, vy);
      tin.step1_fixed = true;
      tin.step1_value = rot(stance.yaw).transpose() * (known.position() - tin.f0);
      const TranslationMpcResult& tr = tm.solve(tin);
      ASSERT_EQ(tr.status, qp::QpStatus::kOptimal);
      expect_kkt(tm.last_problem(), tm.last_qp_result(), 1e-9, 1e-8, "double support");
      EXPECT_NEAR((tr.footsteps[1] - known.position()).norm(), 0.0, 1e-9);
      // ZMPs of step 0 inside the shrunk hull
      for (int i = 0; i < n - j; ++i)
        EXPECT_TRUE(region_contains(tin.region0, tin.f0, Vec2(tr.zmp_x(i), tr.zmp_y(i)), 1e-7));
      MatX H;
      VecX g;
      dense_xi_form(s, rb, tin, H, g);
      EXPECT_LT((MatX(tm.last_problem().H) - H).cwiseAbs().maxCoeff() / H.cwiseAbs().maxCoeff(),
                1e-9);
      EXPECT_LT(
          (VecX(tm.last_problem().g) - g).cwiseAbs().maxCoeff() / (1 + g.cwiseAbs().maxCoeff()),
          1e-9);
      const OracleResult o = pform_oracle(s, rb, tin);
      ASSERT_EQ(o.status, qp::QpStatus::kOptimal);
      for (int i = 0; i < tr.samples; ++i) {
        EXPECT_NEAR(o.p[0](i), tr.zmp_x(i), 1e-5) << "j=" << j << " i=" << i;
        EXPECT_NEAR(o.p[1](i), tr.zmp_y(i), 1e-5) << "j=" << j << " i=" << i;
      }
      for (int q = 0; q < m; ++q) EXPECT_LT((o.footsteps[q] - tr.footsteps[q]).norm(), 1e-5);
    }
  }
}

// TranslationMpcInput::max_width (push recovery's step-width bound, controller
// push_recovery_max_width): a sideways command that asks for steps wider than
// step_bounds.max_width gets them up to the wider bound, and never beyond it; a value up to
// max_width (0 by default) keeps the bound.
TEST(translation_mpc, PushRecoveryWidthWidensTheStepWidthBound) {
  const RobotDescription rb;
  const WalkingControllerSettings s;
  const double w0 = s.step_bounds.max_width, w1 = w0 + 0.06;
  auto widest = [&](double max_width) {
    Walker W(s, rb);
    W.vcmd = Vec2(0.0, 0.3);  // 0.384 m per stride: a left step wider than max_width
    W.max_width = max_width;
    double widest = 0.0;
    for (int k = 0; k < 32; ++k) {
      EXPECT_TRUE(W.solve()) << k;
      const TranslationMpcResult& tr = W.tm.result();
      for (int q = 1; q < W.m; ++q) {
        const Vec2 d = rot(W.tin.yaws[q - 1]).transpose() * (tr.footsteps[q] - tr.footsteps[q - 1]);
        const double sign = W.tin.feet[q] == Support::kLeft ? 1.0 : -1.0;
        EXPECT_GE(sign * d.y(), s.step_bounds.min_width - 1e-9) << k << " " << q;
        widest = std::max(widest, sign * d.y());
      }
      W.advance();
    }
    return widest;
  };
  EXPECT_NEAR(widest(0.0), w0, 1e-6) << "held by step_bounds.max_width";
  EXPECT_NEAR(widest(0.5 * w0), w0, 1e-6) << "narrower than the step bound: no change";
  const double wide = widest(w1);
  EXPECT_GT(wide, w0 + 0.01);
  EXPECT_LE(wide, w1 + 1e-9);
}
