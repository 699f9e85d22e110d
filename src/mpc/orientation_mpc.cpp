#include "cpwalk/mpc/orientation_mpc.hpp"

#include "cpwalk/core/check.hpp"

namespace cpwalk {

namespace {
int rows_for(int m) { return m > 2 ? m - 2 : 1; }
}  // namespace

OrientationMpc::OrientationMpc(const MpcSettings& s)
    : s_(s),
      ns_(s.samples_per_step()),
      m_(s.steps_in_horizon),
      nmax_(s.horizon_samples()),
      pred_(s.sampling_time, s.horizon_samples()),
      solver_(s.horizon_samples() + s.steps_in_horizon - 1, rows_for(s.steps_in_horizon), s.qp) {
  if (m_ > kMaxSteps) require_int_range("steps_in_horizon", m_, 2, kMaxSteps);
  const double Tsp = s.step_duration;
  const auto& w = s.weights;
  // Stride average of the yaw: row r = (θ_{r+2n} − θ_r)/(2T_sp).
  const int Rmax = nmax_ - 2 * ns_ + 1;
  EU_max_.setZero(std::max(Rmax, 0), nmax_);
  for (int r = 0; r < Rmax; ++r) {
    EU_max_.row(r) = pred_.U_theta().row(r + 2 * ns_ - 1) / (2 * Tsp);
    if (r >= 1) EU_max_.row(r) -= pred_.U_theta().row(r - 1) / (2 * Tsp);
  }
  H_.resize(ns_);
  Linv_.resize(ns_);
  for (int j = 0; j < ns_; ++j) {
    HorizonLayout L{ns_, m_, j, s.sampling_time};
    const int N = L.samples(), nf = m_ - 1, n = N + nf;
    const int R = std::max(N - 2 * ns_ + 1, 0);
    const auto U = pred_.U_theta().topLeftCorner(N, N);
    const auto Ud = pred_.U_dtheta().topLeftCorner(N, N);
    const auto EU = EU_max_.topLeftCorner(R, N);
    MatX Hf = MatX::Zero(N, nf);  // eq. (15): H^f
    for (int i = 0; i < N; ++i) {
      const int st = L.step_of_interval(i);
      if (st >= 1) Hf(i, st - 1) = 1.0;
    }
    MatX H = MatX::Zero(n, n);
    H.topLeftCorner(N, N) = w.yaw_rate * Ud.transpose() * Ud +
                            w.yaw_rate_stride * EU.transpose() * EU +
                            w.yaw_jerk * MatX::Identity(N, N) + w.foot_yaw * U.transpose() * U;
    H.topRightCorner(N, nf) = -w.foot_yaw * U.transpose() * Hf;
    H.bottomLeftCorner(nf, N) = H.topRightCorner(N, nf).transpose();
    H.bottomRightCorner(nf, nf) = w.foot_yaw * Hf.transpose() * Hf;
    Eigen::LLT<MatX> llt(H);
    if (llt.info() != Eigen::Success)
      fail_field("weights", "yaw weights", "a positive definite orientation Hessian");
    MatX L0 = llt.matrixL();
    Linv_[j] = L0.triangularView<Eigen::Lower>().solve(MatX::Identity(n, n));
    H_[j] = H;
  }
  const int n_max = nmax_ + m_ - 1;
  g_.setZero(n_max);
  linv_g_.setZero(n_max);
  x_free_.setZero(n_max);
  lb_.setZero(n_max);
  ub_.setZero(n_max);
  A_.setZero(rows_for(m_), n_max);
  lbA_.setZero(rows_for(m_));
  ubA_.setZero(rows_for(m_));
  s_th_.setZero(nmax_);
  s_dth_.setZero(nmax_);
  tmp_.setZero(nmax_);
  result_.trunk_yaw.setZero(nmax_ + 1);
  result_.trunk_yaw_rate.setZero(nmax_ + 1);
  build_gradient_maps();
}

void OrientationMpc::build_gradient_maps() {
  // Column k of the phase's map: the gradient at the k-th unit vector of (θ̃, θ̇_ref).
  // Their images L⁻¹G and −L⁻ᵀL⁻¹G: the solver's unconstrained start for 4 n multiply-adds each
  // instead of its two triangular products (docs/performance.md).
  gradient_map_.resize(ns_);
  linv_g_map_.resize(ns_);
  x_map_.resize(ns_);
  for (int j = 0; j < ns_; ++j) {
    const int n = HorizonLayout{ns_, m_, j, s_.sampling_time}.samples() + m_ - 1;
    gradient_map_[j].setZero(n, 4);
    for (int k = 0; k < 4; ++k) {
      const Vec3 th = k < 3 ? Vec3(Vec3::Unit(k)) : Vec3::Zero();
      gradient(j, th, k == 3 ? 1.0 : 0.0, gradient_map_[j].col(k));
    }
    linv_g_map_[j] = Linv_[j].triangularView<Eigen::Lower>() * gradient_map_[j];
    x_map_[j] = -(Linv_[j].transpose().triangularView<Eigen::Upper>() * linv_g_map_[j]);
  }
}

qp::QpProblem OrientationMpc::last_problem() const {
  return qp::QpProblem{H_[j_],           g_.head(n_),      A_.topLeftCorner(rows_, n_),
                       lbA_.head(rows_), ubA_.head(rows_), lb_.head(n_),
                       ub_.head(n_)};
}

void OrientationMpc::gradient(int j, const Vec3& th, double wref, Eigen::Ref<VecX> g) {
  // Gradient (eq. 33, in the notation of eq. 24) at the relative state th = θ − θ_f,0 and the
  // reference rate wref; leaves S_θ th and S_θ̇ th in s_th_, s_dth_.
  const HorizonLayout L{ns_, m_, j, s_.sampling_time};
  const int N = L.samples(), nf = m_ - 1;
  const int R = std::max(N - 2 * ns_ + 1, 0);
  const double Tsp = s_.step_duration;
  const auto& w = s_.weights;
  s_th_.head(N).noalias() = pred_.S_theta().topRows(N) * th;
  s_dth_.head(N).noalias() = pred_.S_dtheta().topRows(N) * th;
  auto gj = g.head(N);
  tmp_.head(N) = s_dth_.head(N).array() - wref;
  gj.noalias() = w.yaw_rate * pred_.U_dtheta().topLeftCorner(N, N).transpose() * tmp_.head(N);
  gj.noalias() += w.foot_yaw * pred_.U_theta().topLeftCorner(N, N).transpose() * s_th_.head(N);
  for (int r = 0; r < R; ++r) {
    const double prev = r >= 1 ? s_th_(r - 1) : th(0);
    const double eps = (s_th_(r + 2 * ns_ - 1) - prev) / (2 * Tsp) - wref;
    gj.noalias() += (w.yaw_rate_stride * eps) * EU_max_.row(r).head(N).transpose();
  }
  for (int f = 0; f < nf; ++f) g(N + f) = 0.0;
  for (int i = 0; i < N; ++i) {
    const int st = L.step_of_interval(i);
    if (st >= 1) g(N + st - 1) -= w.foot_yaw * s_th_(i);
  }
}

void OrientationMpc::build_constraints(const OrientationMpcInput& in, int N) {
  // Bounds: jerk free; eq. (28) for step 1 as a bound, the others as rows.
  const int nf = m_ - 1;
  lb_.head(N).setConstant(-kInf);
  ub_.head(N).setConstant(kInf);
  const double lt = s_.step_bounds.max_turn;
  lb_.segment(N, nf).setConstant(-kInf);
  ub_.segment(N, nf).setConstant(kInf);
  if (in.step1_fixed) {
    lb_(N) = ub_(N) = wrap_angle(in.step1_yaw - in.foot_yaw0);
  } else {
    lb_(N) = -lt;
    ub_(N) = lt;
  }
  rows_ = m_ > 2 ? m_ - 2 : 0;
  // A_'s only non-zeros are these rows' two entries (it is zero from construction on): clear
  // the previous build's instead of the whole block (a memset a column, 60 a cycle at Table I).
  for (int q = 2; q < m_ && a_N_ >= 0; ++q) A_(q - 2, a_N_ + q - 1) = A_(q - 2, a_N_ + q - 2) = 0.0;
  a_N_ = N;
  for (int q = 2; q < m_; ++q) {
    const int r = q - 2;
    A_(r, N + q - 1) = 1.0;
    A_(r, N + q - 2) = -1.0;
    lbA_(r) = -lt;
    ubA_(r) = lt;
  }
}

const OrientationMpcResult& OrientationMpc::solve(const OrientationMpcInput& in) {
  const HorizonLayout& L = in.layout;
  const int N = L.samples(), nf = m_ - 1, n = N + nf;
  j_ = L.elapsed;
  n_ = n;
  // The gradient is linear in (θ̃, θ̇_ref): the phase's map (constructor); θ̃ = θ − θ_f,0.
  const Vec3 th(in.yaw - in.foot_yaw0, in.yaw_rate, in.yaw_acc);
  const Eigen::Vector4d v(th(0), th(1), th(2), in.yaw_rate_ref);
  g_.head(n).noalias() = gradient_map_[j_] * v;
  linv_g_.head(n).noalias() = linv_g_map_[j_] * v;
  x_free_.head(n).noalias() = x_map_[j_] * v;
  build_constraints(in, N);
  // The solver's unconstrained start from the phase's maps, and no H: the objective from the
  // multipliers, no stationarity pass over H (last_problem has it, for the dump and the tests).
  qp::QpProblem prob{H_[j_].topLeftCorner(0, 0),
                     g_.head(n_),
                     A_.topLeftCorner(rows_, n_),
                     lbA_.head(rows_),
                     ubA_.head(rows_),
                     lb_.head(n_),
                     ub_.head(n_)};
  prob.linv_g = linv_g_.data();
  prob.unconstrained_x = x_free_.data();
  lap(prof_, CycleStage::kOrientationBuild);
  const qp::QpResult& qr = solver_.solve_with_inverse_factor(prob, Linv_[j_]);
  lap(prof_, CycleStage::kOrientationSolve);
  result_.status = qr.status;
  result_.iterations = qr.iterations;
  result_.samples = N;
  result_.solve_time = qr.solve_time;
  if (qr.status == qp::QpStatus::kOptimal) write_plan(in, qr.x, N);
  lap(prof_, CycleStage::kOrientationBuild);
  return result_;
}

void OrientationMpc::write_plan(const OrientationMpcInput& in, const VecX& x, int N) {
  // The footstep yaws and the trunk yaw over the horizon, eq. (6): θ = S_θ θ̃ + U_θ u + θ_f,0,
  // by the recursion it sums, eq. (5): s_{k+1} = A s_k + B u_k from s_0 = (θ̃, θ̇, θ̈) — the rows
  // of S_θ, U_θ and S_θ̇, U_θ̇ (yaw_prediction.cpp), in O(N) instead of two triangular products.
  result_.foot_yaws[0] = in.foot_yaw0;
  for (int f = 0; f + 1 < m_; ++f) result_.foot_yaws[f + 1] = in.foot_yaw0 + x(N + f);
  result_.trunk_yaw(0) = in.yaw;
  result_.trunk_yaw_rate(0) = in.yaw_rate;
  const Mat3& A = pred_.A();
  const Vec3& B = pred_.B();
  Vec3 st(in.yaw - in.foot_yaw0, in.yaw_rate, in.yaw_acc);
  for (int k = 0; k < N; ++k) {
    st = A * st + B * x(k);
    result_.trunk_yaw(k + 1) = st(0) + in.foot_yaw0;
    result_.trunk_yaw_rate(k + 1) = st(1);
  }
  result_.yaw_acc_next = in.yaw_acc + s_.sampling_time * x(0);
}

}  // namespace cpwalk
