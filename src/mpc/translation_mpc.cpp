#include "cpwalk/mpc/translation_mpc.hpp"

#include <algorithm>
#include <cmath>

#include "cpwalk/core/check.hpp"
#include "cpwalk/reference/cp_reference.hpp"
#include "cpwalk/reference/footsteps.hpp"

namespace cpwalk {

namespace {

// In-place Cholesky of a small SPD matrix (lower factor), returns false if not PD.
bool small_cholesky(MatX& M, int n) {
  for (int j = 0; j < n; ++j) {
    double d = M(j, j);
    for (int k = 0; k < j; ++k) d -= M(j, k) * M(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    d = std::sqrt(d);
    M(j, j) = d;
    for (int i = j + 1; i < n; ++i) {
      double v = M(i, j);
      for (int k = 0; k < j; ++k) v -= M(i, k) * M(j, k);
      M(i, j) = v / d;
    }
    for (int i = 0; i < j; ++i) M(i, j) = 0.0;
  }
  return true;
}

// Inverse of a small lower-triangular matrix.
void small_lower_inverse(const MatX& L, MatX& Li, int n) {
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r < n; ++r) {
      if (r < c) {
        Li(r, c) = 0.0;
        continue;
      }
      double v = (r == c) ? 1.0 : 0.0;
      for (int k = c; k < r; ++k) v -= L(r, k) * Li(k, c);
      Li(r, c) = v / L(r, r);
    }
  }
}

// The small dense products of the footstep block (sizes 2m ≤ 2 kMaxSteps; 8 at Table I), as
// plain loops over column-major storage: Eigen's GEMM packs and its coefficient-based product
// indexes, both costing several times the multiply-adds at these sizes (docs/performance.md).
// C(i, j) += s Σ_p A(i, p) B(p, j), A r × k (leading dimension lda), B(p, j) = B[p bsr + j bsc],
// C r × c (ldc). Zero entries of B are skipped (the footstep matrices F_h are block lower
// triangular and the switch rows of T_h mostly zero): a skipped term adds an exact zero.
void small_ab(int r, int k, int c, double s, const double* A, long lda, const double* B, long bsr,
              long bsc, double* C, long ldc) {
  for (int j = 0; j < c; ++j) {
    double* Cj = C + j * ldc;
    for (int p = 0; p < k; ++p) {
      const double b = B[p * bsr + j * bsc];
      if (b == 0.0) continue;
      const double sb = s * b;
      const double* Ap = A + p * lda;
      for (int i = 0; i < r; ++i) Cj[i] += Ap[i] * sb;
    }
  }
}

// C(i, j) += s Σ_p A(p, i) B(p, j): A k × r (lda), B k × c (ldb), C r × c (ldc); only i ≥ j
// when `lower` (a symmetric result's lower triangle). The sum runs over the rows between the
// first and the last non-zero of A's column i (the same sum: the terms left out are exact zeros).
void small_atb(int r, int k, int c, double s, const double* A, long lda, const double* B, long ldb,
               double* C, long ldc, bool lower) {
  for (int i = 0; i < r; ++i) {
    const double* Ai = A + i * lda;
    int p0 = 0, p1 = k;
    while (p0 < p1 && Ai[p0] == 0.0) ++p0;
    while (p1 > p0 && Ai[p1 - 1] == 0.0) --p1;
    if (p0 == p1) continue;
    for (int j = 0; j < (lower ? i + 1 : c); ++j) {
      const double* Bj = B + j * ldb;
      double acc = 0.0;
      for (int p = p0; p < p1; ++p) acc += Ai[p] * Bj[p];
      C[i + j * ldc] += s * acc;
    }
  }
}

}  // namespace

TranslationMpc::TranslationMpc(const MpcSettings& s, const RobotDescription& robot)
    : s_(s),
      robot_(robot),
      ns_(s.samples_per_step()),
      m_(s.steps_in_horizon),
      nmax_(s.horizon_samples()),
      nw_(2 * s.steps_in_horizon),
      rows_max_(0),
      pred_(robot.omega(), s.sampling_time, s.horizon_samples()),
      sole_region_(
          region_of(place_polygon(robot.sole_polygon, Pose2{}), Vec2::Zero(), s.cop_margin)),
      full_sole_region_(region_of(place_polygon(robot.sole_polygon, Pose2{}), Vec2::Zero(), 0.0)),
      // Rows: the current step's region (at most kMax slabs) and a sole's (the margin can only
      // remove slabs) for each sample, and a second sole's for each sample of a transfer.
      solver_(
          2 * s.horizon_samples() + 2 * s.steps_in_horizon,
          s.samples_per_step() * SupportRegion::kMax +
              (s.horizon_samples() + s.steps_in_horizon * s.transfer_samples()) *
                  region_of(place_polygon(robot.sole_polygon, Pose2{}), Vec2::Zero(), 0.0).count,
          s.qp),
      transfer_(s.transfer_samples()) {
  if (m_ > kMaxSteps) require_int_range("steps_in_horizon", m_, 2, kMaxSteps);
  rows_max_ = solver_.max_rows();
  boundary_.resize(static_cast<size_t>(m_) * (transfer_ + 1));
  // D P_ξ: Δp_i = p_i − p_{i−1} (eq. 23) as a function of ξ.
  MatX D = MatX::Identity(nmax_, nmax_);
  for (int i = 1; i < nmax_; ++i) D(i, i - 1) = -1.0;
  DP_max_ = D * pred_.P_xi();
  // E G_c: stride-averaged CoM velocity (eq. 4) as a function of ξ.
  EG_max_ = stride_average_matrix(nmax_, ns_, s.step_duration) * pred_.G_c();
  for (std::vector<MatX>* v : {&Hj_, &Linvj_, &Xi_fj_, &Z0j_, &Zj_, &Zpj_, &ZtZj_, &Sj_, &Wj_})
    v->resize(ns_);
  Xi_Nj_.resize(ns_);
  for (int j = 0; j < ns_; ++j) build_phase(j);
  allocate_workspace();
}

void TranslationMpc::build_phase(int j) {
  // What depends on the phase j only: the ξ–ξ block of the Hessian (the same for x and y) and
  // its inverse factor, placed in the whole Hessian and factor of the phase (the footstep rows
  // and columns are written every cycle), and the CP reference of eq. (12).
  const int N = nmax_ - j, n = 2 * N + nw_;
  const int R = std::max(N - 2 * ns_ + 1, 0);
  const auto& w = s_.weights;
  const auto DP = DP_max_.topLeftCorner(N, N);
  const auto EG = EG_max_.topLeftCorner(R, N);
  MatX H0 = w.cp_tracking * MatX::Identity(N, N);
  H0.noalias() += w.zmp_variation * DP.transpose() * DP;
  H0.noalias() += w.com_velocity * EG.transpose() * EG;
  Eigen::LLT<MatX> llt(H0);
  if (llt.info() != Eigen::Success)
    fail_field("weights", "translation weights", "a positive definite Hessian");
  MatX L0 = llt.matrixL();
  const MatX L0inv = L0.triangularView<Eigen::Lower>().solve(MatX::Identity(N, N));
  Hj_[j].setZero(n, n);
  Hj_[j].topLeftCorner(N, N) = H0;
  Hj_[j].block(N, N, N, N) = H0;
  Linvj_[j].setZero(n, n);
  Linvj_[j].topLeftCorner(N, N) = L0inv;
  Linvj_[j].block(N, N, N, N) = L0inv;
  Xi_fj_[j].setZero(N, m_);
  Xi_Nj_[j].setZero(N);
  const HorizonLayout L{ns_, m_, j, s_.sampling_time, transfer_};
  cp_reference_matrices(robot_.omega(), s_.step_duration, L, Xi_fj_[j], Xi_Nj_[j]);
  build_reference_sums(j);
  build_factor_basis(j, L0inv);
}

void TranslationMpc::build_reference_sums(int j) {
  // G_h = Ξ_f F_h(0:m) + Ξ_ξN F_h(m) (build_cp_reference). By eq. (22) the column of Δf_q in F_h
  // is constant on rows q..m (footstep_matrices) and zero above, so G_h's column is that constant
  // times the suffix sum S_q = Σ_{r=q}^{m−1} Ξ_f(:, r) + Ξ_ξN (the ξ_N^rel columns: S_m = Ξ_ξN).
  const MatX& Xi_f = Xi_fj_[j];
  const VecX& Xi_N = Xi_Nj_[j];
  MatX& S = Sj_[j];
  S.setZero(Xi_f.rows(), m_);
  S.col(m_ - 1) = Xi_N;
  for (int q = m_ - 1; q >= 1; --q) S.col(q - 1) = S.col(q) + Xi_f.col(q);
  // The Gram of [Ξ_f Ξ_ξN] (build_hessian), the same arithmetic as it had there.
  MatX& W = Wj_[j];
  W.setZero(m_ + 1, m_ + 1);
  W.topLeftCorner(m_, m_).noalias() = Xi_f.transpose().lazyProduct(Xi_f);
  W.col(m_).head(m_).noalias() = Xi_f.transpose() * Xi_N;
  W.row(m_).head(m_) = W.col(m_).head(m_).transpose();
  W(m_, m_) = Xi_N.squaredNorm();
}

void TranslationMpc::build_factor_basis(int j, const MatX& L0inv) {
  // The ξ_h–w block of the Hessian is C_h = Z0 T_h (build_factor): the columns of Z0 are those
  // of Ξ_f and Ξ_ξN (C_h's −γ G_h, eq. 30) and, for each step s ≥ 1 whose first interval i is
  // inside the horizon, the ZMP variation's −κ (D P_ξ)ᵀ e_i (rows i, i−1, i−2; build_hessian).
  const int N = nmax_ - j;
  MatX& Z0 = Z0j_[j];
  Z0.setZero(N, 2 * m_);
  Z0.leftCols(m_) = Xi_fj_[j];
  Z0.col(m_) = Xi_Nj_[j];
  const HorizonLayout L{ns_, m_, j, s_.sampling_time, transfer_};
  const double kappa = s_.weights.zmp_variation;
  const double dpv[3] = {pred_.a(), pred_.b() - pred_.a(), -pred_.b()};
  std::vector<SwitchEntry> entries(transfer_ + 1);
  for (int st = 1; st < m_; ++st) {
    const int ne = switch_entries(L, st, entries.data());
    for (int e = 0; e < ne; ++e) {
      const int i = entries[e].interval;
      for (int c = 0; c < 3; ++c)
        if (i - c >= 0) Z0(i - c, m_ + st) += -kappa * dpv[c] * entries[e].weight;
    }
  }
  Zj_[j].noalias() = L0inv.triangularView<Eigen::Lower>() * Z0;
  Zpj_[j].noalias() = L0inv.transpose().triangularView<Eigen::Upper>() * Zj_[j];
  ZtZj_[j].noalias() = Zj_[j].transpose() * Zj_[j];
}

void TranslationMpc::allocate_workspace() {
  const int n_max = 2 * nmax_ + nw_;
  Fx_.setZero(m_ + 1, nw_);
  Fy_.setZero(m_ + 1, nw_);
  Tx_.setZero(2 * m_, nw_);
  Ty_.setZero(2 * m_, nw_);
  Ux_.setZero(nw_, 2 * m_);
  HUx_.setZero(nw_, 2 * m_);
  for (CopCache& c : cop_cache_) {
    c.f0.assign(static_cast<size_t>(SupportRegion::kMax) * nw_, 0.0);
    c.f1.assign(static_cast<size_t>(SupportRegion::kMax) * nw_, 0.0);
  }
  HUy_.setZero(nw_, 2 * m_);
  Uy_.setZero(nw_, 2 * m_);
  ZT_.setZero(2 * m_, nw_);
  S_.setZero(nw_, nw_);
  L22_.setZero(nw_, nw_);
  L22inv_.setZero(nw_, nw_);
  A_.setZero(rows_max_, n_max);
  g_.setZero(n_max);
  lb_.setZero(n_max);
  ub_.setZero(n_max);
  lbA_.setZero(rows_max_);
  ubA_.setZero(rows_max_);
  cc_x_.setZero(nmax_);
  vel_y_.setZero(nmax_);
  gct_.setZero(nmax_);
  cc_y_.setZero(nmax_);
  tmp_.setZero(std::max(nmax_, m_));
  brow_.setZero(nw_);
  cos_th_.setZero(nmax_);
  sin_th_.setZero(nmax_);
  row_interval_.assign(rows_max_, 0);
  row_slab_.assign(rows_max_, 0);
  row_count_.assign(rows_max_, 0);
  row_col_.assign(static_cast<size_t>(rows_max_) * (4 + nw_), 0);
  row_val_.assign(static_cast<size_t>(rows_max_) * (4 + nw_), 0.0);
  sparse_rows_ = qp::SparseRows{row_count_.data(), row_col_.data(), row_val_.data(), 4 + nw_};
  remembered_.resize(n_max + rows_max_);
  guess_.resize(n_max + rows_max_);
  for (VecX* v : {&result_.zmp_x, &result_.zmp_y, &result_.cp_x, &result_.cp_y, &result_.com_x,
                  &result_.com_y, &result_.cp_ref_x, &result_.cp_ref_y})
    v->setZero(nmax_);
}

qp::QpProblem TranslationMpc::last_problem() const {
  // The solver reads only the lower triangle's footstep rows of H (the block pattern), so a cycle
  // writes only those (build_hessian); their mirror, for a caller that reads the whole H (the
  // dump, a dense solver, the tests), is written here.
  const int N = N_, nw = nw_;
  MatX& H = Hj_[j_];
  for (int h = 0; h < 2; ++h)  // the rows the solver takes in product form (build_hessian)
    H.block(2 * N, h * N, nw, N).noalias() = (h == 0 ? HUx_ : HUy_) * Z0j_[j_].transpose();
  H.block(0, 2 * N, 2 * N, nw) = H.block(2 * N, 0, nw, 2 * N).transpose();
  // The CoP rows are kept compressed only (write_cop_row): their dense A, in the view's corner
  // (what lies outside it is never seen).
  A_.topLeftCorner(rows_, n_).setZero();
  for (int r = 0; r < rows_; ++r) {
    const size_t base = static_cast<size_t>(r) * (4 + nw_);
    for (int k = 0; k < row_count_[r]; ++k) A_(r, row_col_[base + k]) = row_val_[base + k];
  }
  return problem_view();
}

qp::QpProblem TranslationMpc::problem_view() const {
  return qp::QpProblem{Hj_[j_].topLeftCorner(n_, n_),
                       g_.head(n_),
                       A_.topLeftCorner(rows_, n_),
                       lbA_.head(rows_),
                       ubA_.head(rows_),
                       lb_.head(n_),
                       ub_.head(n_)};
}

void TranslationMpc::build(const TranslationMpcInput& in) {
  N_ = in.layout.samples();
  n_ = 2 * N_ + nw_;
  j_ = in.layout.elapsed;
  // H and L⁻¹ = [L0⁻¹ 0 0; 0 L0⁻¹ 0; * * L22⁻¹] (build_factor): the ξ_y–ξ_x blocks are zero,
  // the two ξ diagonal blocks the same.
  blocks_.count = 3;
  blocks_.start = {0, N_, 2 * N_, n_};
  blocks_.set_lower(2, 0);
  blocks_.set_lower(2, 1);
  blocks_.set_same_diagonal(1, 0);  // H0 and L0⁻¹ for both axes: read once (two-column passes)
  build_cp_reference(in);
  lap(prof_, CycleStage::kCpReference);
  build_hessian(in);
  lap(prof_, CycleStage::kTranslationHessian);
  build_factor(in);
  lap(prof_, CycleStage::kTranslationFactor);
  build_gradient(in);
  build_bounds(in);
  lap(prof_, CycleStage::kTranslationVectors);
  build_cop_rows(in);
}

void TranslationMpc::build_cp_reference(const TranslationMpcInput& in) {
  // CP reference, eqs. (8)–(14), and footsteps, eqs. (16)–(22): ξ*_h − f_0,h = G_h w with
  // G_h = Ξ_f F_h(0:m) + Ξ_ξN F_h(m), column k the phase's suffix sum S_{k/2+1} times F_h(m, k)
  // (build_reference_sums). Ξ_f, Ξ_ξN and S depend on the phase only (build_phase); G_h is never
  // formed: the Hessian's −γ G_hᵀ is T_hᵀ Z0ᵀ in product form (build_hessian), γ G_hᵀG_h
  // γ F_hᵀ W F_h, and the plan's G_h w is S times m numbers (write_plan).
  footstep_matrices(in.yaws.data(), m_, Fx_, Fy_);
}

void TranslationMpc::build_hessian(const TranslationMpcInput& in) {
  // Hessian (eq. 30 in the ξ variables). Its ξ–ξ blocks are the phase's (build_phase): only the
  // footstep/ξ_N rows of the lower triangle are written (last_problem writes their mirror).
  // Its footstep rows −γ G_hᵀ + (the switches' −κ B_hᵀ D P_ξ) are C_hᵀ = T_hᵀ Z0ᵀ
  // (build_factor_basis): given to the solver in product form U_h = T_hᵀ (nw × 2m), V = Z0 (the
  // phase's, N × 2m) instead of written into H (qp::FactoredBlocks; last_problem() writes them).
  const HorizonLayout& L = in.layout;
  const int N = N_, nw = nw_;
  const double gamma = s_.weights.cp_tracking;
  MatX& H = Hj_[j_];
  auto Hw = H.block(2 * N, 2 * N, nw, nw);
  // The SS→SS switches inside the horizon (below), then T_h (fill_factor_coefficients).
  nboundary_ = 0;
  for (int st = 1; st < m_; ++st) {
    if (in.feet[st - 1] == Support::kDouble) continue;
    nboundary_ += switch_entries(L, st, boundary_.data() + nboundary_);
  }
  h_factored_.count = 2;
  for (int h = 0; h < 2; ++h) {
    MatX& T = h == 0 ? Tx_ : Ty_;
    MatX& U = h == 0 ? HUx_ : HUy_;
    fill_factor_coefficients(h == 0 ? Fx_ : Fy_, T);
    U = T.transpose();
    h_factored_.block[h] = qp::FactoredBlock{
        2, h, 2 * m_, U.data(), nw, Z0j_[j_].data(), static_cast<int>(Z0j_[j_].rows())};
  }
  // γ G_hᵀ G_h with G_h = [Ξ_f Ξ_ξN] F_h (build_cp_reference): γ F_hᵀ W F_h with the Gram
  // W = [Ξ_f Ξ_ξN]ᵀ[Ξ_f Ξ_ξN] ((m+1)², the same for both axes, per phase): (m+1)² nw
  // multiply-adds instead of 2 N nw², which grew as the cube of the steps in the horizon
  // (docs/performance.md). On the stack (fixed maximal sizes), coefficient-based products (no
  // GEMM packing at these sizes).
  // Plain loops (small_ab, small_atb), W F_h on the stack ((m+1) × nw, at most 11 × 20).
  const MatX& W = Wj_[j_];  // the phase's (build_reference_sums)
  const int m1 = m_ + 1;
  std::array<double, (kMaxSteps + 1) * 2 * kMaxSteps> WF;
  Hw.setZero();
  for (const MatX* F : {&Fx_, &Fy_}) {
    std::fill_n(WF.begin(), m1 * nw, 0.0);
    small_ab(m1, m1, nw, 1.0, W.data(), W.rows(), F->data(), 1, F->rows(), WF.data(), m1);
    small_atb(nw, m1, nw, gamma, F->data(), F->rows(), WF.data(), m1, Hw.data(), Hw.outerStride(),
              true);  // the lower triangle; the upper mirrored below
  }
  // ZMP variation relative to the footsteps: at a switch between two single-support steps the
  // ZMP's jump by the step itself, f_s − f_{s−1} = B_h w, is not penalised (docs/formulation.md):
  //   κ/2 ‖D P_ξ ξ_h + δ_h − B_h w‖²  adds −κ (DP)ᵀB_h to the ξ–w block and κ B_hᵀB_h to w–w.
  // Only the first interval of each step s ≥ 1 has a row in B_h (its ξ–w part is in Z0's
  // switch columns, build_factor_basis).
  const double kappa = s_.weights.zmp_variation;
  for (int k = 0; k < nboundary_; ++k) {
    const auto [i, st, wt] = boundary_[k];
    for (int h = 0; h < 2; ++h) {
      const MatX& F = h == 0 ? Fx_ : Fy_;
      brow_ = (F.row(st) - F.row(st - 1)).transpose();
      // The rank-one update (k b) bᵀ column by column (Eigen's outer product costs more here).
      const double k2 = kappa * wt * wt;
      for (int c = 0; c < nw; ++c)
        for (int r = c; r < nw; ++r) Hw(r, c) += (k2 * brow_(r)) * brow_(c);
    }
  }
  for (int c = 1; c < nw; ++c)  // the whole block: the solver's H x reads it (qp::BlockPattern)
    for (int r = 0; r < c; ++r) Hw(r, c) = Hw(c, r);
}

void TranslationMpc::build_factor(const TranslationMpcInput& /*in*/) {
  // The Hessian's inverse Cholesky factor by a Schur complement: L = [L0 0 0; 0 L0 0; Yxᵀ Yyᵀ L22],
  // Y_h = L0⁻¹ C_h, C_h = H_{ξ_h w}, L22 L22ᵀ = H_ww − Σ_h Y_hᵀ Y_h; the last rows of L⁻¹ are
  // [−L22⁻¹ Y_xᵀ L0⁻¹, −L22⁻¹ Y_yᵀ L0⁻¹, L22⁻¹]. With C_h = Z0 T_h (build_factor_basis) and the
  // phase's Z = L0⁻¹ Z0: Y_h = Z T_h, Y_hᵀ Y_h = T_hᵀ (ZᵀZ) T_h, Y_hᵀ L0⁻¹ = T_hᵀ (L0⁻ᵀ Z)ᵀ.
  const int N = N_, nw = nw_;
  const MatX& H = Hj_[j_];
  const MatX& ZtZ = ZtZj_[j_];  // T_h: build_hessian
  // The products are 2m × 2m × nw (8 × 8 × 8 at Table I): plain loops (small_ab, small_atb),
  // S's lower triangle only (its upper one is never read).
  S_ = H.block(2 * N, 2 * N, nw, nw);
  const int w2 = 2 * m_;
  for (const MatX* T : {&Tx_, &Ty_}) {
    ZT_.setZero();
    small_ab(w2, w2, nw, 1.0, ZtZ.data(), ZtZ.rows(), T->data(), 1, T->rows(), ZT_.data(),
             ZT_.rows());
    small_atb(nw, w2, nw, -1.0, T->data(), T->rows(), ZT_.data(), ZT_.rows(), S_.data(), S_.rows(),
              true);  // the lower triangle, all small_cholesky reads
  }
  L22_ = S_;
  const bool pd = small_cholesky(L22_, nw);
  small_lower_inverse(L22_, L22inv_, nw);
  // The phase's factor has its ξ blocks (build_phase) and zeros above the last nw rows. Its
  // footstep rows −L22⁻¹T_hᵀ(L0⁻ᵀZ)ᵀ stay in product form U_h V (qp::FactoredBlocks):
  // U_h = −L22⁻¹T_hᵀ (nw × 2m), V = L0⁻ᵀZ (the phase's, N × 2m), so that a cycle forms nw × 2m
  // products instead of nw × 2m × N a axis; the solver applies them (docs/qp.md).
  MatX& Linv = Linvj_[j_];
  Linv(0, 0) = Linv(N, N);  // L0⁻¹(0, 0): a failed cycle of this phase may have left its NaN
  Linv.block(2 * N, 2 * N, nw, nw) = L22inv_;
  linv_factored_.count = 2;
  for (int h = 0; h < 2; ++h) {
    MatX& U = h == 0 ? Ux_ : Uy_;
    const MatX& T = h == 0 ? Tx_ : Ty_;  // U(i, j) = −Σ_p L22⁻¹(i, p) T(j, p)
    U.setZero();
    small_ab(nw, nw, 2 * m_, -1.0, L22inv_.data(), L22inv_.rows(), T.data(), T.rows(), 1, U.data(),
             U.rows());
    linv_factored_.block[h] = qp::FactoredBlock{
        2, h, 2 * m_, U.data(), nw, Zpj_[j_].data(), static_cast<int>(Zpj_[j_].rows())};
  }
  if (!pd) Linv(0, 0) = kNaN;  // reported by the solver as invalid input
}

void TranslationMpc::fill_factor_coefficients(const MatX& F, MatX& T) const {
  // T_h (2m × nw): rows 0..m −γ F_h (the columns Ξ_f, Ξ_ξN of Z0), row m + s the switch of step s
  // (F_h(s) − F_h(s−1), zero unless s is a single-support switch inside the horizon).
  T.topRows(m_ + 1) = -s_.weights.cp_tracking * F;
  T.bottomRows(m_ - 1).setZero();
  for (int k = 0; k < nboundary_; ++k) {
    const int st = boundary_[k].step;
    T.row(m_ + st) = F.row(st) - F.row(st - 1);
  }
}

void TranslationMpc::build_gradient(const TranslationMpcInput& in) {
  // Gradient (eq. 33 in the ξ variables), relative to f_0.
  const int N = N_, nw = nw_;
  const double Tsp = s_.step_duration;
  const auto& w = s_.weights;
  const double b = pred_.b();
  const int R = std::max(N - 2 * ns_ + 1, 0);
  const MatX& Sc = pred_.S_c();
  const MatX& Uc = pred_.U_c();
  constant_ = 0.0;  // the cost's constant (result_.cost)
  double th_prev = kNaN;
  for (int r = 0; r < R; ++r) {  // the stride-averaged trunk yaw of each row of eq. (4)
    const double th = 0.5 * (in.trunk_yaw[r] + in.trunk_yaw[r + 2 * ns_]);
    // A constant yaw (straight walking): the same cos and sin (the same sign of a zero too).
    if (th == th_prev && std::signbit(th) == std::signbit(th_prev)) {
      cos_th_(r) = cos_th_(r - 1);
      sin_th_(r) = sin_th_(r - 1);
      continue;
    }
    cos_th_(r) = std::cos(th);
    sin_th_(r) = std::sin(th);
    th_prev = th;
  }
  for (int h = 0; h < 2; ++h) {
    const double c0 = in.com(h) - in.f0(h), xi0 = in.cp(h) - in.f0(h);
    const double pprev = in.previous_zmp(h) - in.f0(h);
    VecX& cc = h == 0 ? cc_x_ : cc_y_;
    for (int k = 0; k < N; ++k) cc(k) = Sc(k, 0) * c0 + Sc(k, 1) * xi0 + Uc(k, 0) * b * xi0;
    auto gh = g_.segment(h * N, N);
    const double d0 = b * xi0 - pprev, d1 = -b * xi0;
    gh = (w.zmp_variation * d0) * DP_max_.row(0).head(N).transpose();
    gh += (w.zmp_variation * d1) * DP_max_.row(1).head(N).transpose();
    for (int r = 0; r < R; ++r) {
      const double c = cos_th_(r), sn = sin_th_(r);
      const double vref = h == 0 ? c * in.velocity_ref.x() - sn * in.velocity_ref.y()
                                 : sn * in.velocity_ref.x() + c * in.velocity_ref.y();
      const double prev = r >= 1 ? cc(r - 1) : c0;
      tmp_(r) = (cc(r + 2 * ns_ - 1) - prev) / (2 * Tsp) - vref;
    }
    if (R > 0) add_velocity_gradient(R, N, w.com_velocity, gh);
    constant_ += 0.5 * w.com_velocity * tmp_.head(R).squaredNorm() +
                 0.5 * w.zmp_variation * (d0 * d0 + d1 * d1);
  }
  // w gradient of the relative ZMP variation: −κ B_hᵀ δ_h (δ_h is non-zero in rows 0 and 1 only).
  g_.segment(2 * N, nw).setZero();
  for (int k = 0; k < nboundary_; ++k) {
    const auto [i, st, wt] = boundary_[k];
    if (i > 1) continue;
    for (int h = 0; h < 2; ++h) {
      const MatX& F = h == 0 ? Fx_ : Fy_;
      const double xi0 = in.cp(h) - in.f0(h);
      const double pprev = in.previous_zmp(h) - in.f0(h);
      const double delta = i == 0 ? b * xi0 - pprev : -b * xi0;
      brow_ = (F.row(st) - F.row(st - 1)).transpose();
      g_.segment(2 * N, nw) -= (w.zmp_variation * delta * wt) * brow_;
    }
  }
}

void TranslationMpc::add_velocity_gradient(int R, int N, double beta, Eigen::Ref<VecX> gh) {
  // gh += β (E G_c)ᵀ t, t = tmp_(0:R) (the velocity residuals of eq. 4's rows), in O(N):
  // y = Eᵀ t (E: row r has +1/(2T_sp) at sample r + 2n − 1 and, for r ≥ 1, −1/(2T_sp) at
  // r − 1; stride_average_matrix), then G_cᵀ y by the recursion of eq. (3)
  // (CpPrediction::G_c_transpose_times) instead of the dense R × N product.
  const double sc = 1.0 / (2.0 * s_.step_duration);
  auto y = vel_y_.head(N);
  y.setZero();
  for (int r = 0; r < R; ++r) {
    y(r + 2 * ns_ - 1) += sc * tmp_(r);
    if (r >= 1) y(r - 1) -= sc * tmp_(r);
  }
  pred_.G_c_transpose_times(y.data(), N, gct_.data());
  gh += beta * gct_.head(N);
}

void TranslationMpc::build_bounds(const TranslationMpcInput& in) {
  // Bounds: ξ free; step bounds (26)(27) on Δf, Δf_1 also within the swing foot's reach; ξ_N free.
  const int N = N_, nw = nw_;
  lb_.head(2 * N).setConstant(-kInf);
  ub_.head(2 * N).setConstant(kInf);
  const StepBounds& sb = s_.step_bounds;
  const double max_width = std::max(sb.max_width, in.max_width);
  for (int q = 1; q < m_; ++q) {
    const int ix = 2 * N + 2 * (q - 1);
    lb_(ix) = -sb.max_backward;
    ub_(ix) = sb.max_forward;
    const bool left = in.feet[q] == Support::kLeft;
    const bool from_double = in.feet[q - 1] == Support::kDouble;
    const double scale = from_double ? 0.5 : 1.0;
    // Eq. (27a): the keep-out h(θ) of the stance sole at the step's relative yaw (from the
    // orientation QP) raises l_y,min where it is larger; not from the double-support mid pose.
    const double wmin =
        from_double
            ? sb.min_width
            : std::max(sb.min_width, lateral_keep_out(robot_.sole_polygon,
                                                      wrap_angle(in.yaws[q] - in.yaws[q - 1]),
                                                      sb.sole_clearance, left));
    lb_(ix + 1) = left ? scale * wmin : -scale * max_width;
    ub_(ix + 1) = left ? scale * max_width : -scale * wmin;
  }
  lb_.segment(2 * N + nw - 2, 2).setConstant(-kInf);
  ub_.segment(2 * N + nw - 2, 2).setConstant(kInf);
  const int ix = 2 * N;
  for (int c = 0; c < 2; ++c) {
    step1_box_lo_(c) = lb_(ix + c);
    step1_box_hi_(c) = ub_(ix + c);
    if (in.step1_fixed) {
      lb_(ix + c) = ub_(ix + c) = in.step1_value(c);
      continue;
    }
    const double lo = std::max(lb_(ix + c), in.step1_lo(c));
    const double hi = std::min(ub_(ix + c), in.step1_hi(c));
    if (lo <= hi) {
      lb_(ix + c) = lo;
      ub_(ix + c) = hi;
    } else {  // the swing foot cannot reach the step bounds in time: closest reachable point
      const double centre = 0.5 * (in.step1_lo(c) + in.step1_hi(c));
      lb_(ix + c) = ub_(ix + c) = std::clamp(centre, lb_(ix + c), ub_(ix + c));
    }
  }
}

void TranslationMpc::build_cop_rows(const TranslationMpcInput& in) {
  // CoP in the support polygon of the stance footstep, eq. (29); in a ZMP transfer (eq. D5) in
  // both soles' slabs about the point (1 − λ) f_s + λ f_{s+1}, a subset of their convex hull.
  const HorizonLayout& L = in.layout;
  const int N = N_;
  std::array<SupportRegion, kMaxSteps> regions;
  regions[0] = in.region0;
  const SupportRegion& sole = in.full_sole ? full_sole_region_ : sole_region_;
  for (int q = 1; q < m_; ++q) regions[q] = rotated(sole, in.yaws[q]);
  const auto moving = [&](int i, int st) {
    return st < m_ - 1 && L.in_transfer(i) && !(st == 0 && in.feet[0] == Support::kDouble);
  };
  for (CopCache& c : cop_cache_) c.reg = nullptr;  // the regions of this build (add_cop_rows)
  int rows = 0;
  for (int i = 0; i < N; ++i) {
    const int st = L.step_of_interval(i);
    rows += regions[st].count + (moving(i, st) ? regions[st + 1].count : 0);
  }
  rows = std::min(rows, rows_max_);
  int r = 0;
  int prev_r0 = 0, prev_rows = 0, prev_st = -1;  // interval i − 1's rows (-1: not repeatable)
  for (int i = 0; i < N; ++i) {
    const int st = L.step_of_interval(i), r0 = r;
    if (!moving(i, st)) {
      // Interval i − 1 ≥ 1 of the same step, whole, outside a transfer: its rows again, the ξ
      // columns one further (repeat_cop_rows) — the same numbers write_cop_row would write.
      if (i >= 2 && prev_st == st && prev_rows == regions[st].count)
        r = repeat_cop_rows(prev_r0, prev_rows, r, rows, i);
      else
        r = add_cop_rows(in, i, regions[st], st, st, 0.0, r, rows);
      prev_r0 = r0, prev_rows = r - r0, prev_st = st;
      continue;
    }
    const double lambda = L.transfer_progress(i);
    r = add_cop_rows(in, i, regions[st], st, st + 1, lambda, r, rows, 0);
    r = add_cop_rows(in, i, regions[st + 1], st, st + 1, lambda, r, rows, regions[st].count);
    prev_st = -1;
  }
  rows_ = r;
}

int TranslationMpc::repeat_cop_rows(int src, int count, int r, int rows, int i) {
  // Rows src.. of interval i − 1 ≥ 1 (all four ξ entries: i − 2, i − 1, N + i − 2, N + i − 1,
  // then the footsteps) as rows r.. of interval i: the same values, bounds (no offset after
  // interval 0) and slabs (add_cop_rows, write_cop_row). The rows of an interval are adjacent
  // and follow those of interval i − 1 (r = src + count), so each array is one block copy
  // (whole strides: what lies past a row's count is never read), then the ξ columns one
  // further: two copies an interval instead of two calls of memmove a row.
  const int c = std::min(count, rows - r);
  if (c <= 0) return r;
  const size_t stride = static_cast<size_t>(4 + nw_), len = stride * static_cast<size_t>(c);
  std::copy_n(row_col_.data() + src * stride, len, row_col_.data() + r * stride);
  std::copy_n(row_val_.data() + src * stride, len, row_val_.data() + r * stride);
  for (int d = 0; d < c; ++d) {  // c: the slabs of a region, at most SupportRegion::kMax
    int* dc = row_col_.data() + (r + d) * stride;
    for (int e = 0; e < 4; ++e) ++dc[e];
    row_count_[r + d] = row_count_[src + d];
    row_slab_[r + d] = row_slab_[src + d];
    row_interval_[r + d] = i;
    lbA_(r + d) = lbA_(src + d);
    ubA_(r + d) = ubA_(src + d);
  }
  return r + c;
}

int TranslationMpc::add_cop_rows(const TranslationMpcInput& in, int i, const SupportRegion& reg,
                                 int s0, int s1, double lambda, int r, int rows, int slab0) {
  // lo_d ≤ n_dᵀ (p_i − c_i) ≤ hi_d with p_i = a ξ_{i+1} + b ξ_i and the centre
  // c_i = (1 − λ) f_{s0} + λ f_{s1} (relative to f_0; F_h row 0 is zero). Written straight into
  // the compressed rows the solver reads (last_problem() scatters them into the dense A).
  const double b = pred_.b();
  const bool footsteps = s0 >= 1 || (s1 >= 1 && lambda > 0.0);
  // −n_dᵀF(s0) and −n_dᵀF(s1) of every slab: the same for all intervals of a step (a
  // transfer's second region in the second slot), computed once a build.
  CopCache& cc = cop_cache_[slab0 == 0 ? 0 : 1];
  if (footsteps && !(cc.reg == &reg && cc.s0 == s0 && cc.s1 == s1)) {
    for (int d = 0; d < reg.count; ++d) {
      const double nx = reg.normal[d].x(), ny = reg.normal[d].y();
      double* f0 = cc.f0.data() + static_cast<size_t>(d) * nw_;
      double* f1 = cc.f1.data() + static_cast<size_t>(d) * nw_;
      for (int q = 0; q < nw_; ++q) {  // negated: the rows' entries (write_cop_row)
        f0[q] = -(nx * Fx_(s0, q) + ny * Fy_(s0, q));
        f1[q] = -(nx * Fx_(s1, q) + ny * Fy_(s1, q));
      }
    }
    cc.reg = &reg, cc.s0 = s0, cc.s1 = s1;
  }
  for (int d = 0; d < reg.count && r < rows; ++d, ++r) {
    const double nx = reg.normal[d].x(), ny = reg.normal[d].y();
    double off = 0.0;
    if (i < 1) off = b * (nx * (in.cp.x() - in.f0.x()) + ny * (in.cp.y() - in.f0.y()));
    const size_t fd = static_cast<size_t>(d) * nw_;
    write_cop_row(r, i, Vec2(nx, ny), footsteps ? s0 : -1, s1, lambda, cc.f0.data() + fd,
                  cc.f1.data() + fd);
    lbA_(r) = reg.lo[d] - off;
    ubA_(r) = reg.hi[d] - off;
    row_interval_[r] = i;
    row_slab_[r] = slab0 + d;
  }
  return r;
}

void TranslationMpc::write_cop_row(int r, int i, const Vec2& nd, int s0, int s1, double lambda,
                                   const double* ndF0, const double* ndF1) {
  // Row r's non-zeros in increasing column order: ξ_x (i−1, i), ξ_y (N+i−1, N+i), and unless
  // s0 < 0 the footsteps, −n_dᵀ((1 − λ) F(s0) + λ F(s1)) (−n_dᵀ F(s0) when s0 = s1), from
  // ndF0 = −n_dᵀF(s0) and ndF1 = −n_dᵀF(s1) (add_cop_rows): (1 − λ) ndF0 + λ ndF1 is
  // −(1 − λ) n_dᵀF(s0) − λ n_dᵀF(s1) bit for bit (negation is exact).
  const int N = N_, nw = nw_;
  const double a = pred_.a(), b = pred_.b();
  const size_t base = static_cast<size_t>(r) * (4 + nw);
  int* col = row_col_.data() + base;
  double* val = row_val_.data() + base;
  int k = 0;
  if (i >= 1) col[k] = i - 1, val[k++] = b * nd.x();
  col[k] = i, val[k++] = a * nd.x();
  if (i >= 1) col[k] = N + i - 1, val[k++] = b * nd.y();
  col[k] = N + i, val[k++] = a * nd.y();
  if (s0 >= 0) {
    int* c = col + k;
    double* v = val + k;
    for (int q = 0; q < nw; ++q) c[q] = 2 * N + q;
    if (s0 == s1) {
      std::copy_n(ndF0, nw, v);
    } else {
      const double l0 = 1.0 - lambda;
      for (int q = 0; q < nw; ++q) v[q] = l0 * ndF0[q] + lambda * ndF1[q];
    }
    k += nw;
  }
  row_count_[r] = k;
}

int TranslationMpc::switch_entries(const HorizonLayout& L, int st, SwitchEntry* out) const {
  // The reference ZMP's increments from f_{st−1} to f_st inside the horizon: the whole step at
  // the first interval of st (the paper's switch), or over a transfer of d samples the increments
  // of its interval means, 0.5/d, 1/d, …, 1/d, 0.5/d (eq. D6).
  const int N = L.samples(), d = L.transfer;
  const int first = L.first_interval(st);
  if (d == 0) {
    if (first <= 0 || first >= N) return 0;
    out[0] = SwitchEntry{first, st, 1.0};
    return 1;
  }
  int k = 0;
  for (int q = 0; q <= d; ++q) {
    const int i = first - d + q;  // the transfer's d intervals, then the first of step st
    if (i < 0 || i >= N) continue;
    out[k++] = SwitchEntry{i, st, (q == 0 || q == d) ? 0.5 / d : 1.0 / d};
  }
  return k;
}

void TranslationMpc::warm_start_guess(const TranslationMpcInput& in) {
  // Map the previous active set (by absolute time/step) onto this cycle's indices.
  const int N = N_;
  int count = 0;
  for (int k = 0; k < remembered_count_; ++k) {
    const Remembered& rm = remembered_[k];
    if (rm.row) {
      const long i = rm.key - in.cycle;
      if (i < 0 || i >= N) continue;
      // rows are ordered by interval; find the first row of interval i
      int lo = 0, hi = rows_;
      while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (row_interval_[mid] < i)
          lo = mid + 1;
        else
          hi = mid;
      }
      const int idx = lo + rm.sub;
      if (idx < rows_ && row_interval_[idx] == i && row_slab_[idx] == rm.sub)
        guess_[count++] = qp::ActiveConstraint{n_ + idx, rm.upper};
    } else {
      const long q = rm.key - in.step_id;
      if (q < 1 || q >= m_) continue;
      const int idx = 2 * N + 2 * static_cast<int>(q - 1) + rm.sub;
      if (lb_(idx) == ub_(idx)) continue;
      guess_[count++] = qp::ActiveConstraint{idx, rm.upper};
    }
  }
  solver_.set_working_set_guess(guess_.data(), count);
}

void TranslationMpc::remember_active_set(const TranslationMpcInput& in) {
  const qp::QpResult& qr = solver_.result();
  int count = 0;
  for (int k = 0; k < qr.active_count; ++k) {
    const qp::ActiveConstraint& ac = qr.active_set[k];
    if (ac.index >= n_) {
      const int r = ac.index - n_;
      remembered_[count++] = Remembered{true, in.cycle + row_interval_[r], row_slab_[r], ac.upper};
    } else if (ac.index >= 2 * N_ && ac.index < 2 * N_ + nw_ - 2) {
      const int v = ac.index - 2 * N_;
      remembered_[count++] = Remembered{false, in.step_id + v / 2 + 1, v % 2, ac.upper};
    }
  }
  remembered_count_ = count;
}

TranslationMpc::WarmStart TranslationMpc::make_warm_start() const {
  WarmStart w;
  w.entries_.resize(remembered_.size());
  return w;
}

void TranslationMpc::save_warm_start(WarmStart& w) const {
  const int k = std::min(remembered_count_, static_cast<int>(w.entries_.size()));
  std::copy_n(remembered_.begin(), k, w.entries_.begin());
  w.count_ = k;
}

void TranslationMpc::restore_warm_start(const WarmStart& w) {
  const int k = std::min(w.count_, static_cast<int>(remembered_.size()));
  std::copy_n(w.entries_.begin(), k, remembered_.begin());
  remembered_count_ = k;
}

const TranslationMpcResult& TranslationMpc::solve(const TranslationMpcInput& in) {
  build(in);
  if (s_.qp.warm_start) warm_start_guess(in);
  lap(prof_, CycleStage::kTranslationRows);
  qp::QpProblem prob = problem_view();   // the lower triangle of H only (last_problem)
  prob.rows = &sparse_rows_;             // the solver never reads A densely
  prob.blocks = &blocks_;                // nor the zero ξ_x–ξ_y blocks of H and L⁻¹
  prob.linv_factored = &linv_factored_;  // L⁻¹'s footstep rows in product form (build_factor)
  prob.h_factored = &h_factored_;        // and H's (build_hessian)
  prob.objective_limit = in.cost_limit - constant_;  // result_.cost = objective + constant_
  const qp::QpResult& qr = solver_.solve_with_inverse_factor(prob, Linvj_[j_]);
  lap(prof_, CycleStage::kTranslationSolve);
  // No clock reads of its own (about 0.15 us each on a VM's kvm-clock): the solver's time, and
  // the build's from the profile when there is one.
  result_.build_time = prof_ ? 1e-6 * build_us(*prof_) : 0.0;
  result_.solve_time = qr.solve_time;
  result_.status = qr.status;
  result_.iterations = qr.iterations;
  result_.samples = N_;
  result_.active = qr.active_count;
  result_.cost = qr.objective + constant_;
  if (qr.status != qp::QpStatus::kOptimal) {
    remembered_count_ = 0;
    result_.step1_bound = {};
    return result_;
  }
  remember_active_set(in);
  write_plan(in, qr.x);
  classify_step1(in, qr.x);
  lap(prof_, CycleStage::kTranslationPlan);
  return result_;
}

double TranslationMpc::build_us(const CycleProfile& p) {
  double us = 0.0;
  for (CycleStage s :
       {CycleStage::kCpReference, CycleStage::kTranslationHessian, CycleStage::kTranslationFactor,
        CycleStage::kTranslationVectors, CycleStage::kTranslationRows})
    us += p.us(s);
  return us;
}

void TranslationMpc::write_plan(const TranslationMpcInput& in, const VecX& x) {
  const int N = N_;
  const double a = pred_.a(), b = pred_.b();
  const auto wv = x.segment(2 * N, nw_);
  for (int h = 0; h < 2; ++h) {
    const auto xi = x.segment(h * N, N);
    const double f0 = in.f0(h), xi0 = in.cp(h) - f0;
    VecX& zmp = h == 0 ? result_.zmp_x : result_.zmp_y;
    VecX& cp = h == 0 ? result_.cp_x : result_.cp_y;
    VecX& com = h == 0 ? result_.com_x : result_.com_y;
    VecX& ref = h == 0 ? result_.cp_ref_x : result_.cp_ref_y;
    const VecX& cc = h == 0 ? cc_x_ : cc_y_;
    for (int i = 0; i < N; ++i) zmp(i) = f0 + a * xi(i) + b * (i == 0 ? xi0 : xi(i - 1));
    cp.head(N) = xi.array() + f0;
    // c = G_c ξ + S_c x_k + U_c e₁ b ξ_k (cp_prediction.hpp), G_c ξ by eq. (3)'s CoM row: O(N).
    pred_.G_c_times(xi.data(), N, com.data());
    com.head(N) += cc.head(N);
    com.head(N).array() += f0;
    // ξ* − f_0 = G_h w (build_cp_reference): column k of G_h is F_h(m, k) S(:, k/2), so
    // G_h w = S c with c_q = F_h(m, 2q) w_2q + F_h(m, 2q+1) w_2q+1 (N m products, not N nw).
    const MatX& F = h == 0 ? Fx_ : Fy_;
    for (int q = 0; q < m_; ++q)
      tmp_(q) = F(m_, 2 * q) * wv(2 * q) + F(m_, 2 * q + 1) * wv(2 * q + 1);
    ref.head(N).noalias() = Sj_[j_].topRows(N) * tmp_.head(m_);
    ref.head(N).array() += f0;
  }
  for (int st = 0; st < m_; ++st)
    result_.footsteps[st] = in.f0 + Vec2(Fx_.row(st).dot(wv), Fy_.row(st).dot(wv));
  result_.cp_end = in.f0 + Vec2(Fx_.row(m_).dot(wv), Fy_.row(m_).dot(wv));
}

void TranslationMpc::classify_step1(const TranslationMpcInput& in, const VecX& x) {
  // Which box bounds Δf_1 (push recovery's step extension reads it: a landing held back by the
  // swing foot's reach asks for a longer step).
  constexpr double tol = 1e-6;  // m
  for (int c = 0; c < 2; ++c) {
    Step1Bound& sb = result_.step1_bound[c];
    if (in.step1_fixed) {
      sb = Step1Bound::kFixed;
      continue;
    }
    const double v = x(2 * N_ + c);
    const bool reach_lo = in.step1_lo(c) > step1_box_lo_(c) + tol && v < in.step1_lo(c) + tol;
    const bool reach_hi = in.step1_hi(c) < step1_box_hi_(c) - tol && v > in.step1_hi(c) - tol;
    if (reach_lo || reach_hi)
      sb = Step1Bound::kReach;
    else if (v < step1_box_lo_(c) + tol || v > step1_box_hi_(c) - tol)
      sb = Step1Bound::kStepBounds;
    else
      sb = Step1Bound::kFree;
  }
}

}  // namespace cpwalk
