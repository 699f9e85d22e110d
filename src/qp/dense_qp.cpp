// Goldfarb–Idnani dual active-set method for dense strictly convex QPs.
//
// Reference: D. Goldfarb, A. Idnani, "A numerically stable dual method for solving strictly
// convex quadratic programs", Math. Programming 27 (1983) 1–33. Step numbers in the comments
// ("GI step 1", "2(a)", ...) refer to the algorithm as stated in §3 of that paper.
//
// Representation (see docs/qp.md): every active constraint is written nᵀx ≥ b. With H = L Lᵀ the
// paper's operator J = L⁻ᵀ Q, Q = [Q1 Q2] orthogonal, Jᵀ N = [R; 0]. We keep only Q1 (n×q,
// orthonormal columns) and the upper-triangular R (q×q), never Q2: since Q2 Q2ᵀ = I − Q1 Q1ᵀ,
//   d1 = J1ᵀ n_p = Q1ᵀ L⁻¹ n_p,   z = J2 J2ᵀ n_p = L⁻ᵀ (I − Q1 Q1ᵀ) L⁻¹ n_p,   r = R⁻¹ d1.
// Adding a constraint appends one Gram–Schmidt column to Q1 (classical GS with DGKS
// re-orthogonalisation, Daniel–Gragg–Kaufman–Stewart 1976), dropping one removes a column of R
// and restores the triangle with Givens rotations applied to rows of R and columns of Q1.
// Cost per iteration: O(n² + qn) instead of O(n²) Householder/Givens work on a full n×n J.

#include "cpwalk/qp/dense_qp.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Jacobi>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "cpwalk/core/check.hpp"

namespace cpwalk::qp {

std::string_view to_string(QpStatus s) {
  switch (s) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kMaxIterations:
      return "max_iterations";
    case QpStatus::kTimeLimit:
      return "time_limit";
    case QpStatus::kNumericalFailure:
      return "numerical_failure";
    case QpStatus::kInvalidInput:
      return "invalid_input";
    case QpStatus::kObjectiveLimit:
      return "objective_limit";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;

/// Shortest text that reads back to v ("0.01", not "0.01000000000000000021").
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// x·0 is 0 for finite x and NaN for ±inf/NaN: one vectorised pass (Eigen's allFinite() is not).
template <class M>
bool all_finite(const M& a) {
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    if (!((a.col(j).array() * 0.0).sum() == 0.0)) return false;
  return true;
}

// The scans of every constraint (input checks, residuals, GI step 1) two or four at a time.
// SSE2 (x86-64's baseline) where the compiler has it, else the same tests one by one; GCC did
// not vectorise these loops itself (docs/performance.md, ninth round). Comparisons only: the
// results are the scalar tests' exactly.
// Pairs i, i+1 for i < n − 1 (even count), the last one alone: f(i, two).
template <class F>
void for_pairs(int n, F&& f) {
  int i = 0;
  for (; i + 2 <= n; i += 2) f(i, true);
  if (i < n) f(i, false);
}
// lo ≤ hi, lo < +inf, hi > −inf for both of a pair (false for a NaN on either side).
inline bool bounds_ok2(const double* lo, const double* hi) {
#if defined(__SSE2__)
  const __m128d l = _mm_loadu_pd(lo), u = _mm_loadu_pd(hi);
  const __m128d ok = _mm_and_pd(
      _mm_cmple_pd(l, u),
      _mm_and_pd(_mm_cmplt_pd(l, _mm_set1_pd(kInf)), _mm_cmpgt_pd(u, _mm_set1_pd(-kInf))));
  return _mm_movemask_pd(ok) == 3;
#else
  return lo[0] <= hi[0] && lo[0] < kInf && hi[0] > -kInf && lo[1] <= hi[1] && lo[1] < kInf &&
         hi[1] > -kInf;
#endif
}
// lo − v > 0 or v − hi > 0 for either of a pair.
inline bool violated2(const double* v, const double* lo, const double* hi) {
#if defined(__SSE2__)
  const __m128d x = _mm_loadu_pd(v), z = _mm_setzero_pd();
  const __m128d viol = _mm_or_pd(_mm_cmpgt_pd(_mm_sub_pd(_mm_loadu_pd(lo), x), z),
                                 _mm_cmpgt_pd(_mm_sub_pd(x, _mm_loadu_pd(hi)), z));
  return _mm_movemask_pd(viol) != 0;
#else
  return lo[0] - v[0] > 0.0 || v[0] - hi[0] > 0.0 || lo[1] - v[1] > 0.0 || v[1] - hi[1] > 0.0;
#endif
}
inline bool violated1(double v, double lo, double hi) { return lo - v > 0.0 || v - hi > 0.0; }
// lo = hi for either of a pair.
inline bool equal2(const double* lo, const double* hi) {
#if defined(__SSE2__)
  return _mm_movemask_pd(_mm_cmpeq_pd(_mm_loadu_pd(lo), _mm_loadu_pd(hi))) != 0;
#else
  return lo[0] == hi[0] || lo[1] == hi[1];
#endif
}
// Some c[t] ≥ c[t+1] for t in [0, k − 1), k ≥ 5: four steps at a time, the last four steps
// overlapping the ones before (a step tested twice gives the same answer).
inline bool not_increasing(const int* c, int k) {
#if defined(__SSE2__)
  __m128i bad = _mm_setzero_si128();
  const auto step = [&](int t) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + t));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + t + 1));
    bad = _mm_or_si128(bad, _mm_or_si128(_mm_cmpgt_epi32(a, b), _mm_cmpeq_epi32(a, b)));
  };
  for (int t = 0; t + 5 <= k; t += 4) step(t);
  step(k - 5);
  return _mm_movemask_epi8(bad) != 0;
#else
  for (int t = 1; t < k; ++t)
    if (c[t] <= c[t - 1]) return true;
  return false;
#endif
}

// Two-column kernels for a diagonal block shared by two blocks of the pattern
// (BlockPattern::same_diagonal): the n×n block M (column-major, leading dimension ld) is read
// once for both columns, four of its columns at a time.
// (o0, o1) ← (L v0, L v1) for lower-triangular L.
void lower_times_two(const double* __restrict L, Eigen::Index ld, int n,
                     const double* __restrict v0, const double* __restrict v1,
                     double* __restrict o0, double* __restrict o1) {
  for (int i = 0; i < n; ++i) o0[i] = o1[i] = 0.0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    const double *c0 = L + k * ld, *c1 = c0 + ld, *c2 = c1 + ld, *c3 = c2 + ld;
    const double a0 = v0[k], a1 = v0[k + 1], a2 = v0[k + 2], a3 = v0[k + 3];
    const double b0 = v1[k], b1 = v1[k + 1], b2 = v1[k + 2], b3 = v1[k + 3];
    o0[k] += c0[k] * a0;
    o1[k] += c0[k] * b0;
    o0[k + 1] += c0[k + 1] * a0 + c1[k + 1] * a1;
    o1[k + 1] += c0[k + 1] * b0 + c1[k + 1] * b1;
    o0[k + 2] += c0[k + 2] * a0 + c1[k + 2] * a1 + c2[k + 2] * a2;
    o1[k + 2] += c0[k + 2] * b0 + c1[k + 2] * b1 + c2[k + 2] * b2;
    for (int i = k + 3; i < n; ++i) {
      o0[i] += c0[i] * a0 + c1[i] * a1 + c2[i] * a2 + c3[i] * a3;
      o1[i] += c0[i] * b0 + c1[i] * b1 + c2[i] * b2 + c3[i] * b3;
    }
  }
  for (; k < n; ++k) {
    const double* c = L + k * ld;
    for (int i = k; i < n; ++i) o0[i] += c[i] * v0[k], o1[i] += c[i] * v1[k];
  }
}

// (o0, o1) ← (Lᵀ v0, Lᵀ v1) for lower-triangular L.
void lower_t_times_two(const double* __restrict L, Eigen::Index ld, int n,
                       const double* __restrict v0, const double* __restrict v1,
                       double* __restrict o0, double* __restrict o1) {
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    const double *c0 = L + k * ld, *c1 = c0 + ld, *c2 = c1 + ld, *c3 = c2 + ld;
    double s00 = 0, s01 = 0, s02 = 0, s03 = 0, s10 = 0, s11 = 0, s12 = 0, s13 = 0;
    for (int i = k; i < k + 3; ++i) {  // the corner of the triangle
      s00 += c0[i] * v0[i], s10 += c0[i] * v1[i];
      if (i >= k + 1) s01 += c1[i] * v0[i], s11 += c1[i] * v1[i];
      if (i >= k + 2) s02 += c2[i] * v0[i], s12 += c2[i] * v1[i];
    }
    for (int i = k + 3; i < n; ++i) {
      const double x = v0[i], y = v1[i];
      s00 += c0[i] * x, s01 += c1[i] * x, s02 += c2[i] * x, s03 += c3[i] * x;
      s10 += c0[i] * y, s11 += c1[i] * y, s12 += c2[i] * y, s13 += c3[i] * y;
    }
    o0[k] = s00, o0[k + 1] = s01, o0[k + 2] = s02, o0[k + 3] = s03;
    o1[k] = s10, o1[k + 1] = s11, o1[k + 2] = s12, o1[k + 3] = s13;
  }
  for (; k < n; ++k) {
    const double* c = L + k * ld;
    double s0 = 0.0, s1 = 0.0;
    for (int i = k; i < n; ++i) s0 += c[i] * v0[i], s1 += c[i] * v1[i];
    o0[k] = s0, o1[k] = s1;
  }
}

// (o0, o1) ← (M v0, M v1) for a general square M.
void square_times_two(const double* __restrict M, Eigen::Index ld, int n,
                      const double* __restrict v0, const double* __restrict v1,
                      double* __restrict o0, double* __restrict o1) {
  for (int i = 0; i < n; ++i) o0[i] = o1[i] = 0.0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    const double *c0 = M + k * ld, *c1 = c0 + ld, *c2 = c1 + ld, *c3 = c2 + ld;
    const double a0 = v0[k], a1 = v0[k + 1], a2 = v0[k + 2], a3 = v0[k + 3];
    const double b0 = v1[k], b1 = v1[k + 1], b2 = v1[k + 2], b3 = v1[k + 3];
    for (int i = 0; i < n; ++i) {
      o0[i] += c0[i] * a0 + c1[i] * a1 + c2[i] * a2 + c3[i] * a3;
      o1[i] += c0[i] * b0 + c1[i] * b1 + c2[i] * b2 + c3[i] * b3;
    }
  }
  for (; k < n; ++k) {
    const double* c = M + k * ld;
    for (int i = 0; i < n; ++i) o0[i] += c[i] * v0[k], o1[i] += c[i] * v1[k];
  }
}

// Constraint state codes (per constraint index, bounds first, then rows).
constexpr signed char kInactive = 0;
constexpr signed char kActiveLower = 1;
constexpr signed char kActiveUpper = 2;
constexpr signed char kPending = 3;  // collected for a forced add

}  // namespace

// The one check of QpSettings (the solver, the MPC settings, the YAML reader and Python use it).
void validate_settings(const QpSettings& s) {
  if (s.max_iterations < 0 || s.max_iterations > kMaxIterationCap)
    fail_field("max_iterations", std::to_string(s.max_iterations),
               "an integer >= 0 and <= " + std::to_string(kMaxIterationCap) + " (0: automatic)");
  if (!std::isfinite(s.time_limit) || !(s.time_limit >= 0.0))
    fail_field("time_limit", num(s.time_limit), "a finite number >= 0");
  if (!std::isfinite(s.feasibility_tolerance) || !(s.feasibility_tolerance > 0.0) ||
      !(s.feasibility_tolerance <= 1.0))
    fail_field("feasibility_tolerance", num(s.feasibility_tolerance), "a number in (0, 1]");
  if (!std::isfinite(s.dependency_tolerance) || !(s.dependency_tolerance > 0.0) ||
      !(s.dependency_tolerance <= 1e-2))
    fail_field("dependency_tolerance", num(s.dependency_tolerance),
               "a number in (0, 1) and <= 0.01");
}

// Automatic cap (max_iterations = 0): kAutoIterationsPerConstraint · (n + m); docs/qp.md
// "Iteration cap" has the measurement behind the multiple.
int iteration_cap(const QpSettings& s, int n, int m) {
  if (s.max_iterations > 0) return s.max_iterations;
  const long cap = static_cast<long>(kAutoIterationsPerConstraint) *
                   (std::max(n, 0) + static_cast<long>(std::max(m, 0)));
  return static_cast<int>(std::clamp<long>(cap, 1, kMaxIterationCap));
}

struct DenseQpSolver::Workspace {
  Workspace(int max_n, int max_m)
      : L(max_n, max_n),
        Q(max_n, max_n),
        R(max_n, max_n),
        u(max_n),
        act_b(max_n),
        x(max_n),
        x_save(max_n),
        u_save(max_n),
        ghat(max_n),
        bp(max_n),
        d1(max_n),
        c(max_n),
        w(max_n),
        z(max_n),
        r(max_n),
        tmp(max_n),
        tmp2(max_n),
        hx(max_n),
        res(max_n),
        s(max_m),
        row_norm(max_m),
        act_index(max_n),
        act_upper(max_n),
        act_eq(max_n),
        state(max_n + max_m),
        cand_index(max_n + max_m),
        cand_col(max_n + max_m),
        cand_upper(max_n + max_m),
        cand_eq(max_n + max_m),
        Nb(max_n, max_n),
        Bb(max_n, max_n),
        sp_cnt(max_m),
        sp_col(static_cast<size_t>(max_m) * max_n),
        sp_val(static_cast<size_t>(max_m) * max_n),
        guess(max_n + max_m),
        pacc(max_n, FactoredBlocks::kMax + 1) {
    L.setZero();
    Q.setZero();
    R.setZero();
    Nb.setZero();  // touched here, not at their first use in a cycle (page faults: tail latency)
    Bb.setZero();
    pacc.setZero();
  }

  // ---- problem views for the current solve ----
  const QpProblem* prob = nullptr;
  const CRefMatX* linv = nullptr;  // non-null in inverse-factor mode
  int n = 0;
  int m = 0;

  // ---- block pattern of H and L⁻¹ (QpProblem::blocks); one dense block when none is given ----
  static constexpr int kMaxB = BlockPattern::kMaxBlocks;
  int nb = 1;
  std::array<int, kMaxB + 1> bs{};
  std::array<bool, kMaxB * kMaxB> bnz{};
  std::array<int, kMaxB> copy_of{};  // the block whose diagonal block this one's equals, or −1
  bool structured = false;
  int blen(int b) const { return bs[b + 1] - bs[b]; }
  bool nz(int I, int J) const { return I == J || bnz[static_cast<size_t>(I) * kMaxB + J]; }
  int block_of(int k) const {
    int b = 0;
    while (bs[b + 1] <= k) ++b;
    return b;
  }
  void set_blocks(const BlockPattern* p) {
    structured = p != nullptr;
    nb = p ? p->count : 1;
    bs[0] = 0;
    bs[1] = n;
    bnz.fill(false);
    copy_of.fill(-1);
    if (!p) return;
    for (int b = 0; b <= nb; ++b) bs[b] = p->start[b];
    for (int b = 0; b < nb; ++b) copy_of[b] = p->same_diagonal_as(b);
    for (int I = 0; I < nb; ++I)
      for (int J = 0; J < I; ++J) bnz[static_cast<size_t>(I) * kMaxB + J] = p->lower(I, J);
  }

  // ---- blocks in product form U Vᵀ (QpProblem::linv_factored, h_factored) ----
  using CMap = Eigen::Map<const MatX, 0, Eigen::OuterStride<>>;
  const FactoredBlocks* lf = nullptr;                       // of L⁻¹
  const FactoredBlocks* hf = nullptr;                       // of H
  std::array<signed char, kMaxB * kMaxB> lf_at{}, hf_at{};  // block (I, J): its entry, or −1
  MatX pacc;  // rank-sized accumulators: column f for L⁻¹'s block f, the last a scratch
  static void index_factored(const FactoredBlocks* f, std::array<signed char, kMaxB * kMaxB>& at) {
    at.fill(-1);
    if (!f) return;
    for (int e = 0; e < f->count; ++e)
      at[static_cast<size_t>(f->block[e].I) * kMaxB + f->block[e].J] = static_cast<signed char>(e);
  }
  const FactoredBlock* lfac(int I, int J) const {
    const int e = lf_at[static_cast<size_t>(I) * kMaxB + J];
    return e < 0 ? nullptr : &lf->block[e];
  }
  const FactoredBlock* hfac(int I, int J) const {
    const int e = hf_at[static_cast<size_t>(I) * kMaxB + J];
    return e < 0 ? nullptr : &hf->block[e];
  }
  CMap fU(const FactoredBlock& f) const {
    return CMap(f.U, blen(f.I), f.rank, Eigen::OuterStride<>(f.ldu));
  }
  CMap fV(const FactoredBlock& f) const {
    return CMap(f.V, blen(f.J), f.rank, Eigen::OuterStride<>(f.ldv));
  }
  // out += U (Vᵀ v) and out += V (Uᵀ v) through the scratch column of pacc.
  void factored_times(const FactoredBlock& f, const double* v, double* out) {
    auto t = pacc.col(FactoredBlocks::kMax).head(f.rank);
    t.noalias() = fV(f).transpose() * Eigen::Map<const VecX>(v, blen(f.J));
    Eigen::Map<VecX>(out, blen(f.I)).noalias() += fU(f) * t;
  }
  void factored_t_times(const FactoredBlock& f, const double* v, double* out) {
    auto t = pacc.col(FactoredBlocks::kMax).head(f.rank);
    t.noalias() = fU(f).transpose() * Eigen::Map<const VecX>(v, blen(f.I));
    Eigen::Map<VecX>(out, blen(f.J)).noalias() += fV(f) * t;
  }

  // ---- factorisation ----
  MatX L;  // Cholesky factor (lower) when H is given
  MatX Q;  // columns 0..q-1: Q1
  MatX R;  // top-left q×q: upper triangular
  int q = 0;
  bool rotate_d1 = false;  // drop() also turns d1 (drop_keeping_decomposition)

  // ---- active set (GI convention: n_jᵀx ≥ b_j, multiplier u_j ≥ 0 unless equality) ----
  VecX u, act_b;
  VecX x, x_save, u_save, ghat;
  VecX bp, d1, c, w, z, r, tmp, tmp2, hx, res;
  VecX s, row_norm;  // s = A x; Euclidean row norms of A
  std::vector<int> act_index;
  std::vector<char> act_upper;
  std::vector<char> act_eq;
  std::vector<signed char> state;

  std::vector<int> cand_index, cand_col;  // forced-add candidates; their column in Nb/Bb
  std::vector<char> cand_upper, cand_eq;
  MatX Nb, Bb;  // batch of normals (columns) and Bb = L⁻¹ Nb

  // Rows of A in compressed form (its non-zeros: column, value), built on demand: a row when it
  // is first needed as a normal (L⁻¹aᵢ, aᵢᵀv, N u), all rows at once when the main loop's scan
  // A x has run kDenseScans times. Row i occupies sp_col/sp_val[i·n, i·n + sp_cnt[i]);
  // sp_cnt[i] < 0: not built. NaN and ±inf are non-zeros, so they still propagate.
  std::vector<int> sp_cnt, sp_col;
  std::vector<double> sp_val;
  // Where the rows are read from: sp_col/sp_val (stride n), or the caller's QpProblem::rows.
  const int* spc = nullptr;
  const double* spv = nullptr;
  size_t sps = 0;
  const int* row_cols(int i) const { return spc + static_cast<size_t>(i) * sps; }
  const double* row_vals(int i) const { return spv + static_cast<size_t>(i) * sps; }
  bool sp_all = false;               // every row built (the scan uses the compressed rows)
  bool sp_given = false;             // the caller's rows (QpProblem::rows): A is never read
  long sp_nnz = 0;                   // non-zeros of A when sp_all
  long sp_rows = 0, sp_row_nnz = 0;  // rows compressed one by one, and their non-zeros

  std::vector<ActiveConstraint> guess;
  int guess_count = 0;

  // ---- state of one solve (DenseQpSolver::run and its phases) ----
  Clock::time_point t_start{};
  bool have_h = false;  // H is n×n (factored, or used for the residuals and the refinement)
  double ftol = 0.0;    // settings of this solve
  double dep_tol = 0.0;
  double tlim = 0.0;
  int max_it = 0;
  int iterations = 0;
  QpStatus status = QpStatus::kOptimal;
  bool budget_hit = false;  // out_of_budget() said so (status tells which budget)
  int ncand = 0;            // forced-add candidates collected
  double st_final = kNaN;   // stationarity residual at the returned (x, u); hx = H x
  // ½xᵀHx + gᵀx of the iterate, tracked from the S-pair on (QpProblem::objective_limit): a lower
  // bound of the optimum at every GI iterate. fscale: ½‖L⁻¹g‖², the scale of its rounding.
  double fval = 0.0, fscale = 0.0;
  // The caller's −L⁻ᵀĝ (QpProblem::unconstrained_x) while ĝ is its L⁻¹g; nullptr otherwise.
  const double* given_x = nullptr;

  // The violated constraint p that GI step 2 is adding, and the state of its steps.
  struct Adding {
    int index = -1;
    bool upper = false;
    bool eq = false;
    double s = 0.0;          // s_p = n_pᵀx − b_p (< 0 while violated)
    double u = 0.0;          // its multiplier u_p
    double bnorm = 0.0;      // ‖L⁻¹ n_p‖
    bool have_dec = false;   // (d1, w) of bp kept up to date through the last drop
    double rho = 0.0;        // ‖w‖ of that decomposition
    double nz = 0.0;         // n_pᵀ z
    bool dependent = false;  // no primal direction: dual step only
  } add;

  // s = A x. A NaN/inf anywhere in A makes s non-finite (NaN·0 = inf·0 = NaN), so the first
  // product also validates A (a finite A whose product overflows is rejected the same way).
  // Row norms, used to scale violations when choosing the constraint to add, are computed
  // lazily, only for rows found violated (NaN = not computed yet).
  // After kDenseScans products with the dense A, a solve that keeps iterating compresses A's
  // rows (one pass over A) when the rows used so far are sparse, and computes A x from the
  // non-zeros when they are at most a quarter of A; the few-iteration solves of a warm-started
  // sequence never pay for it.
  static constexpr int kDenseScans = 6;
  int scans = 0;
  bool s_current = false;  // s = A x for the current x
  bool compute_s() {
    s_current = true;
    if (m == 0) return true;
    if (!sp_all && ++scans > kDenseScans && rows_look_sparse()) build_all_sparse_rows();
    if (sp_all && (sp_given || 4 * sp_nnz <= static_cast<long>(m) * n)) {
      for (int i = 0; i < m; ++i) s[i] = sparse_row_dot(i, x.data());
    } else {
      s.head(m).noalias() = prob->A * x.head(n);
    }
    return all_finite(s.head(m));
  }
  double lazy_row_norm(int i) {
    if (std::isnan(row_norm[i])) {
      const int k = sparse_row(i);
      row_norm[i] = Eigen::Map<const VecX>(row_vals(i), k).norm();
    }
    return row_norm[i];
  }

  // Iteration cap or time limit reached (sets status).
  bool out_of_budget() {
    if (iterations >= max_it) {
      status = QpStatus::kMaxIterations;
      return true;
    }
    if (tlim > 0.0 && std::chrono::duration<double>(Clock::now() - t_start).count() > tlim) {
      status = QpStatus::kTimeLimit;
      return true;
    }
    return false;
  }

  void push_candidate(int idx, bool upper, bool eq) {
    state[idx] = kPending;
    cand_index[ncand] = idx;
    cand_upper[ncand] = upper ? 1 : 0;
    cand_eq[ncand] = eq ? 1 : 0;
    ++ncand;
  }

  // In inverse-factor mode: Bb columns ← L⁻¹ n_j of the row candidates c0..c0+cn−1, their
  // column in cand_col. L⁻¹aᵢ column by column from Linv for sparse rows (cost Σ n − col over
  // the non-zeros); the others in one blocked product.
  void candidate_images(int c0, int cn) {
    int nrows = 0;  // batch the rows of A of this chunk
    for (int c = c0; c < c0 + cn; ++c) {
      const int idx = cand_index[c];
      if (idx < n) continue;
      const int i = idx - n;
      sparse_row(i);
      if (2 * sparse_image_cost(i) <= static_cast<long>(n) * n) {
        cand_col[c] = -1;
        continue;
      }
      dense_row(i, sign(cand_upper[c]), Nb.col(nrows).head(n));
      cand_col[c] = nrows++;
    }
    if (nrows > 0) linv_times_batch(nrows);
    int next = nrows;
    for (int c = c0; c < c0 + cn; ++c) {
      const int idx = cand_index[c];
      if (idx < n || cand_col[c] >= 0) continue;
      sparse_linv_image(idx - n, sign(cand_upper[c]), Bb.col(next).head(n));
      cand_col[c] = next++;
    }
  }

  // GI step 2(b): partial step length t1 (first active inequality whose multiplier reaches 0)
  // and that constraint k (−1 when none).
  double partial_step_length(int* k) const {
    double t1 = kInf;
    *k = -1;
    for (int j = 0; j < q; ++j) {
      if (act_eq[j] || !(r[j] > 0.0)) continue;
      const double t = u[j] / r[j];
      if (t < t1) t1 = t, *k = j;
    }
    return t1;
  }

  // tmp ← N uv = Σ_j uv_j n_j over the working set.
  void normals_times(const VecX& uv) {
    tmp.head(n).setZero();
    for (int j = 0; j < q; ++j) {
      const int idx = act_index[j];
      const double sg = sign(act_upper[j]);
      if (idx < n) {
        tmp[idx] += sg * uv[j];
      } else {
        sparse_row(idx - n);
        sparse_row_axpy(idx - n, sg * uv[j], tmp.head(n));
      }
    }
  }

  // Scaled stationarity residual ‖Hx + g − N u‖∞ / scale at (xv, uv); leaves hx = H xv,
  // res = Hx + g − N u, tmp = N u.
  double stationarity(const VecX& xv, const VecX& uv, double* scale) {
    const QpProblem& p = *prob;
    h_times(xv);
    res.head(n) = hx.head(n) + p.g;
    normals_times(uv);
    res.head(n) -= tmp.head(n);
    *scale = 1.0 + hx.head(n).lpNorm<Eigen::Infinity>() + p.g.lpNorm<Eigen::Infinity>() +
             tmp.head(n).lpNorm<Eigen::Infinity>();
    return res.head(n).lpNorm<Eigen::Infinity>() / *scale;
  }

  // Every inactive bound and row satisfied within ftol at x (s = A x current).
  bool inactive_constraints_satisfied() const {
    const QpProblem& p = *prob;
    bool ok = true;
    for (int i = 0; i < n && ok; ++i)
      if (state[i] == kInactive && (p.lb[i] - x[i] > ftol * std::max(1.0, std::abs(p.lb[i])) ||
                                    x[i] - p.ub[i] > ftol * std::max(1.0, std::abs(p.ub[i]))))
        ok = false;
    for (int i = 0; i < m && ok; ++i)
      if (state[n + i] == kInactive &&
          (p.lbA[i] - s[i] > ftol * std::max(1.0, std::abs(p.lbA[i])) ||
           s[i] - p.ubA[i] > ftol * std::max(1.0, std::abs(p.ubA[i]))))
        ok = false;
    return ok;
  }

  // Compressed row i of A (built on the first call).
  int sparse_row(int i) {
    if (sp_cnt[i] >= 0) return sp_cnt[i];
    const auto row = prob->A.row(i);
    int* cols = &sp_col[static_cast<size_t>(i) * n];
    double* vals = &sp_val[static_cast<size_t>(i) * n];
    int k = 0;
    for (int j = 0; j < n; ++j) {  // branch-free: always store, advance on a non-zero
      const double v = row(j);
      cols[k] = j;
      vals[k] = v;
      k += (v != 0.0);
    }
    sp_cnt[i] = k;
    ++sp_rows;
    sp_row_nnz += k;
    return k;
  }
  // The rows compressed so far (the normals used) have at most a quarter non-zeros on average:
  // compressing all of A is likely to pay.
  bool rows_look_sparse() const { return 4 * sp_row_nnz <= sp_rows * static_cast<long>(n); }
  // Every row, in one pass over A in its storage order; runs of 4 zeros in a column are skipped
  // with one test (NaN is not == 0, so it is kept).
  void build_all_sparse_rows() {
    for (int i = 0; i < m; ++i) sp_cnt[i] = 0;
    const auto& A = prob->A;
    auto put = [&](int i, int j, double v) {
      const size_t pos = static_cast<size_t>(i) * n + sp_cnt[i];
      sp_col[pos] = j;
      sp_val[pos] = v;
      sp_cnt[i] += (v != 0.0);
    };
    for (int j = 0; j < n; ++j) {
      const double* col = A.col(j).data();
      int i = 0;
      for (; i + 4 <= m; i += 4) {
        if (col[i] == 0.0 && col[i + 1] == 0.0 && col[i + 2] == 0.0 && col[i + 3] == 0.0) continue;
        for (int ii = i; ii < i + 4; ++ii) put(ii, j, col[ii]);
      }
      for (; i < m; ++i) put(i, j, col[i]);
    }
    sp_nnz = 0;
    for (int i = 0; i < m; ++i) sp_nnz += sp_cnt[i];
    sp_all = true;
  }
  // The caller's non-zeros of every row (QpProblem::rows), read where they are (not copied);
  // listed zeros are kept.
  void take_sparse_rows(const SparseRows& r) {
    spc = r.col;
    spv = r.val;
    sps = static_cast<size_t>(r.stride);
    sp_nnz = 0;
    for (int i = 0; i < m; ++i) {
      sp_cnt[i] = r.count[i];
      sp_nnz += r.count[i];
    }
    sp_rows = m;
    sp_row_nnz = sp_nnz;
    sp_all = true;
    sp_given = true;
  }
  // aᵢᵀ v from the compressed row.
  double sparse_row_dot(int i, const double* v) const {
    const int* cols = row_cols(i);
    const double* vals = row_vals(i);
    double acc = 0.0;
    // Unrolled, not reassociated: the same sum in the same order, less loop overhead.
#pragma GCC unroll 4
    for (int k = 0; k < sp_cnt[i]; ++k) acc += vals[k] * v[cols[k]];
    return acc;
  }
  // out ← sg · aᵢ (n values), from the caller's compressed rows when given (A is then not read).
  void dense_row(int i, double sg, Eigen::Ref<VecX> out) const {
    if (!sp_given) {
      out = sg * prob->A.row(i).transpose();
      return;
    }
    out.setZero();
    sparse_row_axpy(i, sg, out);
  }
  // out += alpha · aᵢ
  void sparse_row_axpy(int i, double alpha, Eigen::Ref<VecX> out) const {
    const int* cols = row_cols(i);
    const double* vals = row_vals(i);
    for (int k = 0; k < sp_cnt[i]; ++k) out[cols[k]] += alpha * vals[k];
  }
  // Entries of column k of Linv that may be non-zero: rows k.. of its block, then the blocks
  // below it that the pattern marks (without a pattern: rows k..n−1).
  long linv_column_length(int k) const {
    const int J = block_of(k);
    long len = bs[J + 1] - k;
    for (int I = J + 1; I < nb; ++I)
      if (nz(I, J)) len += lfac(I, J) ? lfac(I, J)->rank : blen(I);
    return len;
  }
  // out ← alpha · Linv(:, k) (kAssign) or out += alpha · Linv(:, k), over those entries only.
  // A block in product form U Vᵀ: out += alpha U V(k, :)ᵀ (kAssign: out ← …), or with `acc`
  // the accumulator of that block (pacc) += alpha V(k, :)ᵀ, for one U product later.
  template <bool kAssign>
  void linv_column(int k, double alpha, Eigen::Ref<VecX> out, bool acc = false) {
    const int J = block_of(k);
    const auto put = [&](int r0, int len) {
      if constexpr (kAssign)
        out.segment(r0, len) = alpha * linv->col(k).segment(r0, len);
      else
        out.segment(r0, len) += alpha * linv->col(k).segment(r0, len);
    };
    put(k, bs[J + 1] - k);
    for (int I = J + 1; I < nb; ++I) {
      if (!nz(I, J)) continue;
      const FactoredBlock* f = lfac(I, J);
      if (!f) {
        put(bs[I], blen(I));
        continue;
      }
      const auto vk = fV(*f).row(k - bs[J]).transpose();
      if (acc) {
        pacc.col(lf_at[static_cast<size_t>(I) * kMaxB + J]).head(f->rank) += alpha * vk;
        continue;
      }
      auto t = pacc.col(FactoredBlocks::kMax).head(f->rank);
      t = alpha * vk;
      if constexpr (kAssign)
        out.segment(bs[I], blen(I)).noalias() = fU(*f) * t;
      else
        out.segment(bs[I], blen(I)).noalias() += fU(*f) * t;
    }
  }
  // Multiply-adds of L⁻¹aᵢ formed column by column from Linv.
  long sparse_image_cost(int i) const {
    const int* cols = row_cols(i);
    long cost = 0;
    for (int k = 0; k < sp_cnt[i]; ++k)
      cost += structured ? linv_column_length(cols[k]) : n - cols[k];
    if (lf)  // the U products of the blocks in product form
      for (int e = 0; e < lf->count; ++e)
        cost += static_cast<long>(blen(lf->block[e].I)) * lf->block[e].rank;
    return cost;
  }
  // out ← sg · Linv aᵢ = sg · Σ_k a_ik Linv(:, k) (Linv lower triangular: rows k..n−1).
  // With blocks in product form, their part is U (Σ_k a_ik V(k, :)ᵀ): one U product a block.
  void sparse_linv_image(int i, double sg, Eigen::Ref<VecX> out) {
    const int* cols = row_cols(i);
    const double* vals = row_vals(i);
    out.setZero();
    if (lf)
      for (int e = 0; e < lf->count; ++e) pacc.col(e).head(lf->block[e].rank).setZero();
    for (int k = 0; k < sp_cnt[i]; ++k) linv_column<false>(cols[k], sg * vals[k], out, lf);
    if (!lf) return;
    for (int e = 0; e < lf->count; ++e) {
      const FactoredBlock& f = lf->block[e];
      out.segment(bs[f.I], blen(f.I)).noalias() += fU(f) * pacc.col(e).head(f.rank);
    }
  }
  // f(K, I0, I1) for the diagonal blocks: block K's storage serves blocks I0 and I1 (two
  // columns, I1 ≥ 0) or I0 alone (I1 = −1); every block once. Without copies f(I, I, −1).
  template <class F>
  void for_diagonal_blocks(F&& f) const {
    for (int K = 0; K < nb; ++K) {
      if (copy_of[K] >= 0) continue;
      int pending = K;
      for (int I = K + 1; I < nb; ++I) {
        if (copy_of[I] != K) continue;
        if (pending < 0) {
          pending = I;
          continue;
        }
        f(K, pending, I);
        pending = -1;
      }
      if (pending >= 0) f(K, pending, -1);
    }
  }
  // hx ← H xv, over the blocks of H that may be non-zero (H symmetric: an off-diagonal block of
  // the lower triangle is read once, for both halves).
  void h_times(const VecX& xv) {
    const auto& H = prob->H;
    if (!structured) {
      hx.head(n).noalias() = H * xv.head(n);
      return;
    }
    for_diagonal_blocks([&](int K, int I0, int I1) {
      const auto HKK = H.block(bs[K], bs[K], blen(K), blen(K));
      if (I1 >= 0)
        square_times_two(HKK.data(), H.outerStride(), blen(K), xv.data() + bs[I0],
                         xv.data() + bs[I1], hx.data() + bs[I0], hx.data() + bs[I1]);
      else
        hx.segment(bs[I0], blen(I0)).noalias() = HKK * xv.segment(bs[I0], blen(I0));
    });
    for (int I = 1; I < nb; ++I)
      for (int J = 0; J < I; ++J) {
        if (!nz(I, J)) continue;
        if (const FactoredBlock* f = hfac(I, J)) {
          factored_times(*f, xv.data() + bs[J], hx.data() + bs[I]);
          factored_t_times(*f, xv.data() + bs[I], hx.data() + bs[J]);
          continue;
        }
        const auto HIJ = H.block(bs[I], bs[J], blen(I), blen(J));
        hx.segment(bs[I], blen(I)).noalias() += HIJ * xv.segment(bs[J], blen(J));
        hx.segment(bs[J], blen(J)).noalias() += HIJ.transpose() * xv.segment(bs[I], blen(I));
      }
  }

  // Bb(:, 0..k-1) = Linv · Nb(:, 0..k-1) for lower-triangular Linv, by panels of 32 columns of
  // Linv: a small triangular block times a panel plus one general product below it. Every
  // piece is small enough for Eigen's stack-allocated blocking buffers (no heap).
  void linv_times_batch(int k) {
    if (lf) {  // blocks in product form: column by column, by blocks (apply_linv)
      for (int c = 0; c < k; ++c) {
        Bb.col(c).head(n) = Nb.col(c).head(n);
        apply_linv(Bb.col(c).head(n));
      }
      return;
    }
    constexpr int kPanel = 32;
    auto B = Bb.topLeftCorner(n, k);
    B.setZero();
    for (int j0 = 0; j0 < n; j0 += kPanel) {
      const int w = std::min(kPanel, n - j0);
      const auto Np = Nb.block(j0, 0, w, k);
      B.middleRows(j0, w).noalias() +=
          linv->block(j0, j0, w, w).triangularView<Eigen::Lower>() * Np;
      const int below = n - j0 - w;
      if (below > 0) B.bottomRows(below).noalias() += linv->block(j0 + w, j0, below, w) * Np;
    }
  }

  // v ← L⁻¹ v (by blocks of the pattern: a triangular block and the marked blocks left of it)
  void apply_linv(Eigen::Ref<VecX> v) {
    if (linv) {
      for_diagonal_blocks([&](int K, int I0, int I1) {
        const auto LKK = linv->block(bs[K], bs[K], blen(K), blen(K));
        if (I1 >= 0)
          lower_times_two(LKK.data(), linv->outerStride(), blen(K), v.data() + bs[I0],
                          v.data() + bs[I1], tmp2.data() + bs[I0], tmp2.data() + bs[I1]);
        else
          tmp2.segment(bs[I0], blen(I0)).noalias() =
              LKK.triangularView<Eigen::Lower>() * v.segment(bs[I0], blen(I0));
      });
      for (int I = 1; I < nb; ++I) {
        auto oI = tmp2.segment(bs[I], blen(I));
        for (int J = 0; J < I; ++J) {
          if (!nz(I, J)) continue;
          if (const FactoredBlock* f = lfac(I, J))
            factored_times(*f, v.data() + bs[J], tmp2.data() + bs[I]);
          else
            oI.noalias() += linv->block(bs[I], bs[J], blen(I), blen(J)) * v.segment(bs[J], blen(J));
        }
      }
      v = tmp2.head(n);
    } else {
      L.topLeftCorner(n, n).triangularView<Eigen::Lower>().solveInPlace(v);
    }
  }
  // v ← L⁻ᵀ v (by blocks, as apply_linv)
  void apply_linvt(Eigen::Ref<VecX> v) {
    if (linv) {
      for_diagonal_blocks([&](int K, int I0, int I1) {
        const auto LKK = linv->block(bs[K], bs[K], blen(K), blen(K));
        if (I1 >= 0)
          lower_t_times_two(LKK.data(), linv->outerStride(), blen(K), v.data() + bs[I0],
                            v.data() + bs[I1], tmp2.data() + bs[I0], tmp2.data() + bs[I1]);
        else
          tmp2.segment(bs[I0], blen(I0)).noalias() =
              LKK.triangularView<Eigen::Lower>().transpose() * v.segment(bs[I0], blen(I0));
      });
      for (int J = 0; J < nb; ++J) {
        const int sJ = bs[J], nJ = blen(J);
        auto oJ = tmp2.segment(sJ, nJ);
        for (int I = J + 1; I < nb; ++I) {
          if (!nz(I, J)) continue;
          if (const FactoredBlock* f = lfac(I, J))
            factored_t_times(*f, v.data() + bs[I], tmp2.data() + sJ);
          else
            oJ.noalias() +=
                linv->block(bs[I], sJ, blen(I), nJ).transpose() * v.segment(bs[I], blen(I));
        }
      }
      v = tmp2.head(n);
    } else {
      L.topLeftCorner(n, n).triangularView<Eigen::Lower>().transpose().solveInPlace(v);
    }
  }

  double sign(bool upper) const { return upper ? -1.0 : 1.0; }

  // Right-hand side b of constraint (index, side) written as nᵀx ≥ b.
  double rhs(int idx, bool upper) const {
    if (idx < n) return upper ? -prob->ub[idx] : prob->lb[idx];
    const int i = idx - n;
    return upper ? -prob->ubA[i] : prob->lbA[i];
  }

  // nᵀ v for the normal of constraint (index, side).
  double normal_dot(int idx, bool upper, const VecX& v) {
    if (idx < n) return sign(upper) * v[idx];
    sparse_row(idx - n);
    return sign(upper) * sparse_row_dot(idx - n, v.data());
  }

  // bp ← L⁻¹ n_p. For a bound, n_p = ±e_i and L⁻¹e_i is column i of L⁻¹ (zero above i).
  void normal_image(int idx, bool upper) {
    const double sg = sign(upper);
    if (idx < n) {
      bp.head(n).setZero();
      if (linv) {
        linv_column<true>(idx, sg, bp.head(n));
      } else {
        bp[idx] = sg;
        L.block(idx, idx, n - idx, n - idx)
            .triangularView<Eigen::Lower>()
            .solveInPlace(bp.segment(idx, n - idx));
      }
    } else {
      const int i = idx - n;
      sparse_row(i);
      if (linv) {
        if (2 * sparse_image_cost(i) <= static_cast<long>(n) * n) {
          sparse_linv_image(i, sg, bp.head(n));
          return;
        }
        dense_row(i, sg, bp.head(n));
        apply_linv(bp.head(n));
        return;
      }
      // L⁻¹aᵢ by forward substitution from aᵢ's first non-zero (the leading part is 0).
      bp.head(n).setZero();
      sparse_row_axpy(i, sg, bp.head(n));
      const int c0 = sp_cnt[i] > 0 ? row_cols(i)[0] : n;
      if (c0 < n)
        L.block(c0, c0, n - c0, n - c0)
            .triangularView<Eigen::Lower>()
            .solveInPlace(bp.segment(c0, n - c0));
    }
  }

  // GI step 2(a) in the Q1 representation: d1 = Q1ᵀ bp, w = (I − Q1 Q1ᵀ) bp (CGS with DGKS
  // re-orthogonalisation). Returns ‖w‖.
  double decompose() {
    if (q == 0) {
      w.head(n) = bp.head(n);
      return w.head(n).norm();
    }
    const auto Q1 = Q.topLeftCorner(n, q);
    d1.head(q).noalias() = Q1.transpose() * bp.head(n);
    w.head(n) = bp.head(n);
    w.head(n).noalias() -= Q1 * d1.head(q);
    double rho = w.head(n).norm();
    const double bnorm = bp.head(n).norm();
    if (rho < 0.7071 * bnorm) {
      c.head(q).noalias() = Q1.transpose() * w.head(n);
      w.head(n).noalias() -= Q1 * c.head(q);
      d1.head(q) += c.head(q);
      rho = w.head(n).norm();
    }
    return rho;
  }

  // Append the constraint whose decomposition (d1, w, rho) was just computed.
  void add_to_factorisation(int idx, bool upper, bool eq, double rho, double mult) {
    Q.col(q).head(n) = w.head(n) / rho;
    if (q > 0) R.col(q).head(q) = d1.head(q);
    R(q, q) = rho;
    act_index[q] = idx;
    act_upper[q] = upper ? 1 : 0;
    act_eq[q] = eq ? 1 : 0;
    act_b[q] = rhs(idx, upper);
    u[q] = mult;
    state[idx] = upper ? kActiveUpper : kActiveLower;
    ++q;
  }

  // Remove active constraint k: shift columns of R left (upper Hessenberg from column k on) and
  // restore the triangle with Givens rotations G_j on rows (j, j+1) of R; Q1 ← Q1 G_j keeps
  // Q1 R = L⁻¹ N.
  void drop(int k) {
    state[act_index[k]] = kInactive;
    for (int j = k; j + 1 < q; ++j) {
      act_index[j] = act_index[j + 1];
      act_upper[j] = act_upper[j + 1];
      act_eq[j] = act_eq[j + 1];
      act_b[j] = act_b[j + 1];
      u[j] = u[j + 1];
      R.col(j).head(j + 2) = R.col(j + 1).head(j + 2);
    }
    for (int j = k; j + 1 < q; ++j) {
      Eigen::JacobiRotation<double> G;
      double rr = 0.0;
      G.makeGivens(R(j, j), R(j + 1, j), &rr);
      R(j, j) = rr;
      R(j + 1, j) = 0.0;
      if (j + 1 < q - 1) {
        auto Rb = R.block(0, j + 1, q, q - 2 - j);
        Rb.applyOnTheLeft(j, j + 1, G.adjoint());
      }
      auto Q1 = Q.block(0, 0, n, q);
      Q1.applyOnTheRight(j, j + 1, G);
      if (rotate_d1) d1.applyOnTheLeft(j, j + 1, G.adjoint());
    }
    --q;
  }

  // Drop k while a decomposition (d1, w) of bp is in use (GI step 2 after a partial step): d1 =
  // Q1ᵀbp turns with the rows of R; the column of Q1 that leaves the working set returns its
  // part of bp to w. O(n + q) instead of a new decompose(). Returns the new ‖w‖.
  double drop_keeping_decomposition(int k) {
    rotate_d1 = true;
    drop(k);
    rotate_d1 = false;
    w.head(n).noalias() += d1[q] * Q.col(q).head(n);
    return w.head(n).norm();
  }

  // Solution of the equality-constrained QP on the working set (all active as equalities):
  //   R u = R⁻ᵀ b + Q1ᵀ ĝ,  x = L⁻ᵀ (Q1 R⁻ᵀ b − (I − Q1 Q1ᵀ) ĝ),  ĝ = L⁻¹ g.
  void solve_working_set_eqp() {
    if (q == 0) {
      fval = -fscale;
      if (given_x) {  // the caller's −L⁻ᵀĝ (QpProblem::unconstrained_x)
        x.head(n) = Eigen::Map<const VecX>(given_x, n);
        return;
      }
      x.head(n) = -ghat.head(n);
      apply_linvt(x.head(n));
      return;
    }
    const auto Q1 = Q.topLeftCorner(n, q);
    const auto Rt = R.topLeftCorner(q, q).triangularView<Eigen::Upper>();
    c.head(q) = act_b.head(q);
    Rt.transpose().solveInPlace(c.head(q));  // c = R⁻ᵀ b
    d1.head(q).noalias() = Q1.transpose() * ghat.head(n);
    u.head(q) = c.head(q) + d1.head(q);
    Rt.solveInPlace(u.head(q));
    d1.head(q) = c.head(q) + d1.head(q);  // Q1ᵀ(·) of (Q1 c − ĝ + Q1 Q1ᵀ ĝ) equals c + Q1ᵀĝ
    x.head(n) = -ghat.head(n);
    x.head(n).noalias() += Q1 * d1.head(q);
    // x = L⁻ᵀy: ½xᵀHx + gᵀx = ½‖y‖² + ĝᵀy (y is x here, before the product).
    fval = 0.5 * x.head(n).squaredNorm() + ghat.head(n).dot(x.head(n));
    apply_linvt(x.head(n));
  }
};

DenseQpSolver::DenseQpSolver(int max_variables, int max_rows, const QpSettings& settings) {
  require_int_range("DenseQpSolver.max_variables", max_variables, 1, 100000);
  require_int_range("DenseQpSolver.max_rows", max_rows, 0, 1000000);
  validate_settings(settings);
  settings_ = settings;
  max_n_ = max_variables;
  max_m_ = max_rows;
  ws_ = std::make_unique<Workspace>(max_n_, max_m_);
  result_.x = VecX::Zero(max_n_);
  result_.y_bounds = VecX::Zero(max_n_);
  result_.y_rows = VecX::Zero(max_m_);
  result_.active_set.reserve(static_cast<size_t>(max_n_));
}

DenseQpSolver::~DenseQpSolver() = default;
DenseQpSolver::DenseQpSolver(DenseQpSolver&&) noexcept = default;
DenseQpSolver& DenseQpSolver::operator=(DenseQpSolver&&) noexcept = default;

void DenseQpSolver::set_settings(const QpSettings& s) {
  validate_settings(s);
  settings_ = s;
}

void DenseQpSolver::set_working_set_guess(const ActiveConstraint* guess, int count) {
  Workspace& ws = *ws_;
  const int cap = static_cast<int>(ws.guess.size());
  const int k = (guess == nullptr || count < 0) ? 0 : std::min(count, cap);
  for (int i = 0; i < k; ++i) ws.guess[i] = guess[i];
  ws.guess_count = k;
}

const QpResult& DenseQpSolver::solve(const QpProblem& problem) { return run(problem, nullptr); }

const QpResult& DenseQpSolver::solve_with_inverse_factor(const QpProblem& problem, CRefMatX Linv) {
  return run(problem, &Linv);
}

const QpResult& DenseQpSolver::run(const QpProblem& p, const CRefMatX* linv) {
  Workspace& ws = *ws_;
  ws.t_start = Clock::now();
  reset_result();
  if (!input_is_valid(p, linv)) return invalid();
  begin_solve(p, linv);
  if (!linv && !factorize()) return invalid();
  if (!start_unconstrained()) return invalid();
  warm_start();
  if (!main_loop()) return invalid();
  refine();
  fill_result();
  if (ws.status == QpStatus::kNumericalFailure) {
    result_.x.setConstant(kNaN);
    return finish(ws.status);
  }
  if (!compute_residuals()) return invalid();
  if (ws.status == QpStatus::kOptimal && !result_.x.head(ws.n).allFinite())
    ws.status = QpStatus::kNumericalFailure;
  return finish(ws.status);
}

void DenseQpSolver::reset_result() {
  QpResult& res = result_;
  res.iterations = 0;
  res.objective = kNaN;
  res.active_count = 0;
  res.active_set.clear();
  res.stationarity_residual = kNaN;
  res.primal_residual = kNaN;
  res.dual_residual = kNaN;
  res.complementarity_residual = kNaN;
}

const QpResult& DenseQpSolver::finish(QpStatus st) {
  result_.status = st;
  result_.solve_time = std::chrono::duration<double>(Clock::now() - ws_->t_start).count();
  return result_;
}

const QpResult& DenseQpSolver::invalid() {
  result_.x.setConstant(kNaN);
  result_.y_bounds.setZero();
  result_.y_rows.setZero();
  return finish(QpStatus::kInvalidInput);
}

// ---- input validation ----
bool DenseQpSolver::input_is_valid(const QpProblem& p, const CRefMatX* linv) const {
  const Eigen::Index n_e = p.g.size();
  const Eigen::Index m_e = p.A.rows();
  if (n_e < 1 || n_e > max_n_ || m_e > max_m_) return false;
  const int n = static_cast<int>(n_e);
  const int m = static_cast<int>(m_e);
  if (m > 0 && p.A.cols() != n) return false;
  if (p.lbA.size() != m || p.ubA.size() != m || p.lb.size() != n || p.ub.size() != n) return false;
  const bool have_h = p.H.rows() == n && p.H.cols() == n;
  if (linv) {
    if (linv->rows() != n || linv->cols() != n) return false;
    if (!(have_h || (p.H.rows() == 0 && p.H.cols() == 0))) return false;
    for (int i = 0; i < n; ++i)
      if ((*linv)(i, i) == 0.0) return false;
  } else if (!have_h) {
    return false;
  }
  // Finiteness of the big matrices is checked without extra passes over them (memory traffic
  // dominates the cost of a warm-started solve): a NaN/inf in the lower triangle of Linv shows
  // up in L⁻¹g, in that of H in the Cholesky diagonal, anywhere in H in Hx (computed at the
  // end), in A in its row norms (computed with the first product A x).
  if (!all_finite(p.g)) return false;
  if (p.rows && !sparse_rows_valid(*p.rows, n, m)) return false;
  if (p.blocks && !block_pattern_valid(*p.blocks, n)) return false;
  if ((p.linv_g && !linv) || (p.unconstrained_x && !p.linv_g)) return false;
  for (const FactoredBlocks* f : {p.linv_factored, p.h_factored})
    if (f && (!linv || !p.blocks || !factored_blocks_valid(*f, *p.blocks))) return false;
  return bounds_valid(p.lb.data(), p.ub.data(), n) && bounds_valid(p.lbA.data(), p.ubA.data(), m);
}

// Neither side NaN, lo ≤ hi, lo < +inf, hi > −inf (!(lo ≤ hi) covers NaN and lo > hi), a pair
// at a time.
bool DenseQpSolver::bounds_valid(const double* lo, const double* hi, int n) {
  bool ok = true;
  for_pairs(n, [&](int i, bool two) {
    ok &= two ? bounds_ok2(lo + i, hi + i) : (lo[i] <= hi[i] && lo[i] < kInf && hi[i] > -kInf);
  });
  return ok;
}

// Counts within [0, min(n, stride)], columns strictly increasing within [0, n) (the values are
// checked like A's, through A x).
bool DenseQpSolver::sparse_rows_valid(const SparseRows& r, int n, int m) {
  if (m > 0 && (!r.count || !r.col || !r.val || r.stride < 0)) return false;
  // Strictly increasing from a first column ≥ 0 to a last < n: one pass a row, four steps at a
  // time from five entries on (not_increasing).
  bool bad = false;
  const int kmax = std::min(n, r.stride);
  for (int i = 0; i < m; ++i) {
    const int k = r.count[i];
    if (k < 0 || k > kmax) return false;
    if (k == 0) continue;
    const int* c = r.col + static_cast<size_t>(i) * r.stride;
    bad |= c[0] < 0 || c[k - 1] >= n;
    if (k >= 5) {
      bad |= not_increasing(c, k);
      continue;
    }
    for (int t = 1; t < k; ++t) bad |= c[t] <= c[t - 1];
  }
  return !bad;
}

// 1..kMaxBlocks blocks from 0 to n, each non-empty; a diagonal copy of an earlier block of its
// size that is not a copy itself.
bool DenseQpSolver::block_pattern_valid(const BlockPattern& b, int n) {
  if (b.count < 1 || b.count > BlockPattern::kMaxBlocks) return false;
  if (b.start[0] != 0 || b.start[b.count] != n) return false;
  for (int k = 0; k < b.count; ++k)
    if (b.start[k + 1] <= b.start[k]) return false;
  for (int I = 0; I < BlockPattern::kMaxBlocks; ++I) {  // a copy: of an earlier original block
    const int K = b.same_diagonal_as(I);                // of the same size
    if (K == -1) continue;
    if (I >= b.count || K < 0 || K >= I || b.same_diagonal_as(K) != -1) return false;
    if (b.start[I + 1] - b.start[I] != b.start[K + 1] - b.start[K]) return false;
  }
  return true;
}

// 0..kMax blocks, each (I, J) with J < I < count marked in the pattern and named once, rank
// 1..n, U and V given with leading dimensions at least their rows.
bool DenseQpSolver::factored_blocks_valid(const FactoredBlocks& f, const BlockPattern& b) {
  if (f.count < 0 || f.count > FactoredBlocks::kMax) return false;
  for (int e = 0; e < f.count; ++e) {
    const FactoredBlock& x = f.block[e];
    if (x.J < 0 || x.I <= x.J || x.I >= b.count || !b.lower(x.I, x.J)) return false;
    const int li = b.start[x.I + 1] - b.start[x.I], lj = b.start[x.J + 1] - b.start[x.J];
    if (x.rank < 1 || x.rank > b.start[b.count] || !x.U || !x.V || x.ldu < li || x.ldv < lj)
      return false;
    for (int d = 0; d < e; ++d)
      if (f.block[d].I == x.I && f.block[d].J == x.J) return false;
  }
  return true;
}

// The workspace set up for a solve of the (valid) problem p.
void DenseQpSolver::begin_solve(const QpProblem& p, const CRefMatX* linv) {
  Workspace& ws = *ws_;
  const int n = static_cast<int>(p.g.size());
  const int m = static_cast<int>(p.A.rows());
  ws.prob = &p;
  ws.linv = linv;
  ws.n = n;
  ws.m = m;
  ws.q = 0;
  ws.have_h = p.H.rows() == n && p.H.cols() == n;
  ws.set_blocks(p.blocks);
  ws.lf = p.linv_factored && p.linv_factored->count > 0 ? p.linv_factored : nullptr;
  ws.hf = p.h_factored && p.h_factored->count > 0 ? p.h_factored : nullptr;
  Workspace::index_factored(ws.lf, ws.lf_at);
  Workspace::index_factored(ws.hf, ws.hf_at);
  std::fill(ws.state.begin(), ws.state.begin() + n + m, kInactive);
  std::fill(ws.sp_cnt.begin(), ws.sp_cnt.begin() + m, -1);
  ws.sp_all = ws.sp_given = false;
  ws.sp_rows = ws.sp_row_nnz = 0;
  ws.spc = ws.sp_col.data();
  ws.spv = ws.sp_val.data();
  ws.sps = static_cast<size_t>(n);
  if (p.rows) ws.take_sparse_rows(*p.rows);

  ws.ftol = settings_.feasibility_tolerance;
  ws.dep_tol = settings_.dependency_tolerance;
  ws.max_it = iteration_cap(settings_, n, m);
  ws.tlim = settings_.time_limit;
  ws.iterations = 0;
  ws.status = QpStatus::kOptimal;
  ws.budget_hit = false;
  ws.ncand = 0;
  ws.st_final = kNaN;
  ws.scans = 0;
  ws.s_current = false;
}

// ---- factorisation H = L Lᵀ (only when H is given) ----
bool DenseQpSolver::factorize() {
  Workspace& ws = *ws_;
  const int n = ws.n;
  auto Lb = ws.L.topLeftCorner(n, n);
  Lb = ws.prob->H;
  Eigen::Ref<MatX> Lr(Lb);
  Eigen::LLT<Eigen::Ref<MatX>, Eigen::Lower> llt(Lr);
  if (llt.info() != Eigen::Success) return false;
  for (int i = 0; i < n; ++i)
    if (!(ws.L(i, i) > 0.0) || !std::isfinite(ws.L(i, i))) return false;
  return true;
}

// ĝ = L⁻¹ g (GI step 0's unconstrained minimum is x = −L⁻ᵀ ĝ, computed below together with
// the warm start).
bool DenseQpSolver::start_unconstrained() {
  Workspace& ws = *ws_;
  const int n = ws.n;
  const QpProblem& p = *ws.prob;
  if (p.linv_g) {  // the caller's L⁻¹g (QpProblem::linv_g)
    ws.ghat.head(n) = Eigen::Map<const VecX>(p.linv_g, n);
  } else {
    ws.ghat.head(n) = p.g;
    ws.apply_linv(ws.ghat.head(n));
  }
  ws.given_x = p.unconstrained_x;
  if (!all_finite(ws.ghat.head(n))) return false;
  if (ws.given_x && !all_finite(Eigen::Map<const VecX>(ws.given_x, n))) return false;
  ws.fscale = 0.5 * ws.ghat.head(n).squaredNorm();
  if (ws.m > 0) ws.row_norm.head(ws.m).setConstant(kNaN);
  return true;
}

// Forced adds (equalities, then the warm-start guess): factorisation update only, no step; then
// the S-pair the main loop starts from.
void DenseQpSolver::warm_start() {
  Workspace& ws = *ws_;
  collect_forced_candidates();
  add_forced_candidates();
  make_s_pair();
  if (!ws.x.head(ws.n).allFinite()) ws.status = QpStatus::kNumericalFailure;
}

// Candidates are collected first (invalid, duplicate and infinite-side entries skipped) so
// that in inverse-factor mode L⁻¹ n_j can be formed for a whole batch with one blocked
// triangular product (one pass over Linv instead of one per constraint).
void DenseQpSolver::collect_forced_candidates() {
  Workspace& ws = *ws_;
  const QpProblem& p = *ws.prob;
  const int n = ws.n;
  const int m = ws.m;
  ws.ncand = 0;
  // Equalities first (GI handle them before any inequality; never dropped), in index order, a
  // pair tested at a time (equal2).
  const auto equalities = [&](const double* lo, const double* hi, int count, int offset) {
    for_pairs(count, [&](int i, bool two) {
      if (two && !equal2(lo + i, hi + i)) return;
      for (int t = i; t < i + (two ? 2 : 1); ++t)
        if (lo[t] == hi[t]) ws.push_candidate(offset + t, false, true);
    });
  };
  equalities(p.lb.data(), p.ub.data(), n, 0);
  if (m > 0) equalities(p.lbA.data(), p.ubA.data(), m, n);
  if (settings_.warm_start) {
    for (int k = 0; k < ws.guess_count; ++k) {
      const int idx = ws.guess[k].index;
      const bool upper = ws.guess[k].upper;
      if (idx < 0 || idx >= n + m || ws.state[idx] != kInactive) continue;
      const double lo = idx < n ? p.lb[idx] : p.lbA[idx - n];
      const double hi = idx < n ? p.ub[idx] : p.ubA[idx - n];
      if (upper ? !std::isfinite(hi) : !std::isfinite(lo)) continue;
      ws.push_candidate(idx, upper, false);
    }
  }
}

// The candidates in chunks of n, each added unless dependent on the working set.
void DenseQpSolver::add_forced_candidates() {
  Workspace& ws = *ws_;
  const int n = ws.n;
  const int ncand = ws.ncand;
  for (int c0 = 0; c0 < ncand && !ws.budget_hit && ws.q < n; c0 += n) {
    const int cn = std::min(n, ncand - c0);
    if (ws.linv) ws.candidate_images(c0, cn);
    for (int c = c0; c < c0 + cn && !ws.budget_hit; ++c) {
      const int idx = ws.cand_index[c];
      const bool upper = ws.cand_upper[c];
      ws.state[idx] = kInactive;
      if (ws.q >= n) continue;
      if (ws.linv && idx >= n)
        ws.bp.head(n) = ws.Bb.col(ws.cand_col[c]).head(n);
      else
        ws.normal_image(idx, upper);
      const double bnorm = ws.bp.head(n).norm();
      if (!(bnorm > 0.0)) continue;
      const double rho = ws.decompose();
      if (!(rho > ws.dep_tol * bnorm)) continue;  // dependent on the working set: skip
      ws.add_to_factorisation(idx, upper, ws.cand_eq[c], rho, 0.0);
      ++ws.iterations;
      ws.budget_hit = ws.out_of_budget();
    }
  }
  for (int c = 0; c < ncand; ++c)  // entries not reached (budget / full rank)
    if (ws.state[ws.cand_index[c]] == kPending) ws.state[ws.cand_index[c]] = kInactive;
}

// x, u = solution with the working set as equalities; then drop inequalities whose multiplier
// has the wrong sign until the pair (x, W) is an S-pair (the starting condition of GI).
void DenseQpSolver::make_s_pair() {
  Workspace& ws = *ws_;
  if (ws.q == 0) ws.solve_working_set_eqp();  // x = −L⁻ᵀ ĝ
  if (ws.q > 0) {
    for (;;) {
      ws.solve_working_set_eqp();
      if (ws.budget_hit) break;
      bool dropped = false;
      for (int j = ws.q - 1; j >= 0; --j) {
        if (!ws.act_eq[j] && ws.u[j] < 0.0) {
          ws.drop(j);
          ++ws.iterations;
          dropped = true;
        }
      }
      if (!dropped) break;
      ws.budget_hit = ws.out_of_budget();
    }
    for (int j = 0; j < ws.q; ++j)
      if (!ws.act_eq[j]) ws.u[j] = std::max(ws.u[j], 0.0);
  }
}

// ---- main GI loop ----
bool DenseQpSolver::main_loop() {
  Workspace& ws = *ws_;
  const QpProblem& p = *ws.prob;
  const int n = ws.n;
  // Every iterate's objective is a lower bound of the optimum (GI keeps Hx + g = N u with u ≥ 0
  // on the working set and the violated constraint: f(x) ≤ the dual function ≤ f*). Above the
  // caller's limit by more than its rounding the optimum is too: stop (docs/qp.md).
  const double limit = p.objective_limit;
  const auto above_limit = [&] {
    return limit < kInf &&
           ws.fval > limit + 1e-9 * (1.0 + std::abs(limit) + std::abs(ws.fval) + ws.fscale);
  };
  while (!ws.budget_hit && ws.status == QpStatus::kOptimal) {
    if (above_limit()) {
      ws.status = QpStatus::kObjectiveLimit;
      break;
    }
    if (!ws.compute_s()) return false;
    if (!choose_violated()) break;  // all constraints satisfied: (x, u) is optimal
    const int pidx = ws.add.index;
    ws.add.eq = pidx < n ? p.lb[pidx] == p.ub[pidx] : p.lbA[pidx - n] == p.ubA[pidx - n];
    if (pidx >= n && ws.row_norm[pidx - n] == 0.0) {
      ws.status = QpStatus::kInfeasible;  // 0 ≥ b with b > 0
      break;
    }
    add_violated();
    if (!ws.x.head(n).allFinite() || !ws.u.head(ws.q).allFinite()) {
      ws.status = QpStatus::kNumericalFailure;
      break;
    }
  }
  return true;
}

// GI step 1: choose a violated constraint p (largest violation scaled by the normal's norm).
// False when there is none.
bool DenseQpSolver::choose_violated() {
  Workspace& ws = *ws_;
  const QpProblem& p = *ws.prob;
  const int n = ws.n;
  const int m = ws.m;
  const double ftol = ws.ftol;
  int pidx = -1;
  bool pupper = false;
  double best = 0.0, s_p = 0.0;
  // The loops below in index order (ties keep the first), each constraint's tests entered only
  // for a pair with a violated side (violated2; most constraints are satisfied): the same
  // choice as the tests of every constraint.
  for (int i = 0; i < n; ++i) {
    if (i % 2 == 0 && i + 2 <= n && !violated2(ws.x.data() + i, p.lb.data() + i, p.ub.data() + i)) {
      ++i;
      continue;
    }
    if (ws.state[i] != kInactive) continue;
    const double xi = ws.x[i];
    const double vl = p.lb[i] - xi, vu = xi - p.ub[i];
    // The tolerance ftol max(1, |bound|) is ≥ 0 (or NaN for an infinite bound): nothing to
    // test unless a side is violated at all (most are not).
    if (!(vl > 0.0) && !(vu > 0.0)) continue;
    if (vl > ftol * std::max(1.0, std::abs(p.lb[i])) && vl > best) {
      best = vl, pidx = i, pupper = false, s_p = -vl;
    } else if (vu > ftol * std::max(1.0, std::abs(p.ub[i])) && vu > best) {
      best = vu, pidx = i, pupper = true, s_p = -vu;
    }
  }
  for (int i = 0; i < m; ++i) {
    if (i % 2 == 0 && i + 2 <= m &&
        !violated2(ws.s.data() + i, p.lbA.data() + i, p.ubA.data() + i)) {
      ++i;
      continue;
    }
    if (ws.state[n + i] != kInactive) continue;
    const double ax = ws.s[i];
    const double vl = p.lbA[i] - ax, vu = ax - p.ubA[i];
    if (!(vl > 0.0) && !(vu > 0.0)) continue;  // as for the bounds
    const bool low = vl > ftol * std::max(1.0, std::abs(p.lbA[i]));
    const bool up = !low && vu > ftol * std::max(1.0, std::abs(p.ubA[i]));
    if (!low && !up) continue;
    const double rn = std::max(ws.lazy_row_norm(i), std::numeric_limits<double>::min());
    if (low && vl / rn > best) {
      best = vl / rn, pidx = n + i, pupper = false, s_p = -vl;
    } else if (up && vu / rn > best) {
      best = vu / rn, pidx = n + i, pupper = true, s_p = -vu;
    }
  }
  ws.add.index = pidx;
  ws.add.upper = pupper;
  ws.add.s = s_p;
  return pidx >= 0;
}

// GI step 2: partial / full steps until p is added.
void DenseQpSolver::add_violated() {
  Workspace& ws = *ws_;
  Workspace::Adding& a = ws.add;
  const int n = ws.n;
  ws.normal_image(a.index, a.upper);
  a.bnorm = ws.bp.head(n).norm();
  a.u = 0.0;
  a.have_dec = false;
  a.rho = 0.0;
  for (;;) {
    if (ws.out_of_budget()) {
      ws.budget_hit = true;
      break;
    }
    const int q = ws.q;
    step_directions();
    // 2(b): partial step length t1 (first active inequality whose multiplier reaches 0) and
    // full step length t2 (makes p active).
    int k = -1;
    const double t1 = ws.partial_step_length(&k);
    const double t2 = a.dependent ? kInf : -a.s / a.nz;
    // 2(c): take the step.
    if (t1 == kInf && t2 == kInf) {
      ws.status = QpStatus::kInfeasible;
      break;
    }
    if (a.dependent) {  // dual step only
      if (q > 0) ws.u.head(q) -= t1 * ws.r.head(q);
      a.u += t1;
      ws.u[k] = 0.0;
      a.rho = ws.drop_keeping_decomposition(k);
      a.have_dec = true;
      ++ws.iterations;
      continue;
    }
    const double t = std::min(t1, t2);
    if (!std::isfinite(t)) {
      ws.status = QpStatus::kNumericalFailure;
      break;
    }
    ws.x.head(n) += t * ws.z.head(n);
    ws.s_current = false;
    if (q > 0) ws.u.head(q) -= t * ws.r.head(q);
    ws.fval += t * a.nz * (a.u + 0.5 * t);  // GI: Δf = t zᵀn_p (t/2 + u_p), zᵀH z = zᵀn_p
    a.u += t;
    a.s += t * a.nz;
    if (t2 <= t1) {  // full step: add p to the working set
      for (int j = 0; j < q; ++j)
        if (!ws.act_eq[j] && ws.u[j] < 0.0) ws.u[j] = 0.0;
      ws.add_to_factorisation(a.index, a.upper, a.eq, a.rho, a.u);
      ++ws.iterations;
      break;
    }
    ws.u[k] = 0.0;  // partial step: drop k and update the directions
    a.rho = ws.drop_keeping_decomposition(k);
    a.have_dec = true;
    ++ws.iterations;
  }
}

// 2(a): step directions z (primal) and r (dual).
void DenseQpSolver::step_directions() {
  Workspace& ws = *ws_;
  Workspace::Adding& a = ws.add;
  const int n = ws.n;
  const int q = ws.q;
  if (!a.have_dec) {
    a.rho = q < n ? ws.decompose() : 0.0;
    if (q >= n) {  // Q1 is square: w = 0
      ws.d1.head(q).noalias() = ws.Q.topLeftCorner(n, q).transpose() * ws.bp.head(n);
      ws.w.head(n).setZero();
    }
  }
  a.dependent = !(a.rho > ws.dep_tol * a.bnorm);
  a.nz = 0.0;
  if (!a.dependent) {
    ws.z.head(n) = ws.w.head(n);
    ws.apply_linvt(ws.z.head(n));
    a.nz = ws.normal_dot(a.index, a.upper, ws.z);
    if (!(a.nz > 0.0)) a.dependent = true;
  }
  if (q > 0) {
    ws.r.head(q) = ws.d1.head(q);
    ws.R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(ws.r.head(q));
  }
}

// ---- iterative refinement of (x, u) on the final working set (needs H) ----
// One step of fixed-precision refinement on the KKT system of the working set:
//   H δx − N δu = −(Hx + g − N u),  Nᵀ δx = b − Nᵀ x.
// Accepted only if it reduces the stationarity residual and keeps the inactive constraints
// satisfied; it matters for ill-conditioned H and costs O(n² + mn).
void DenseQpSolver::refine() {
  Workspace& ws = *ws_;
  if (!(ws.status == QpStatus::kOptimal && ws.have_h)) return;
  double scale = 1.0;
  const double st0 = ws.stationarity(ws.x, ws.u, &scale);
  ws.st_final = st0;
  if (st0 > 1e-13) refinement_step(st0);
}

void DenseQpSolver::refinement_step(double st0) {
  Workspace& ws = *ws_;
  const int n = ws.n;
  const int q = ws.q;
  ws.x_save.head(n) = ws.x.head(n);
  ws.u_save.head(q) = ws.u.head(q);
  // ĝ ← L⁻¹ (stationarity residual); act_b temporarily ← b − Nᵀx.
  ws.given_x = nullptr;  // ĝ is no longer L⁻¹g
  ws.ghat.head(n) = ws.res.head(n);
  ws.apply_linv(ws.ghat.head(n));
  for (int j = 0; j < q; ++j) {
    ws.r[j] = ws.act_b[j];
    ws.act_b[j] = ws.act_b[j] - ws.normal_dot(ws.act_index[j], ws.act_upper[j], ws.x);
  }
  ws.solve_working_set_eqp();  // x ← δx, u ← δu
  for (int j = 0; j < q; ++j) ws.act_b[j] = ws.r[j];
  ws.x.head(n) += ws.x_save.head(n);
  ws.u.head(q) += ws.u_save.head(q);
  double scale1 = 1.0;
  bool ok = all_finite(ws.x.head(n)) && all_finite(ws.u.head(q));
  double st1 = kNaN;
  if (ok) ok = (st1 = ws.stationarity(ws.x, ws.u, &scale1)) < st0;
  if (ok) {
    for (int j = 0; j < q && ok; ++j)
      if (!ws.act_eq[j] && ws.u[j] < -1e-12 * (1.0 + ws.u.head(q).lpNorm<Eigen::Infinity>()))
        ok = false;
  }
  if (ok) {
    ws.compute_s();
    ok = ws.inactive_constraints_satisfied();
  }
  if (!ok) {
    ws.x.head(n) = ws.x_save.head(n);
    ws.u.head(q) = ws.u_save.head(q);
    ws.s_current = false;
    ws.st_final = ws.stationarity(ws.x, ws.u, &scale1);  // restores hx
  } else {
    ws.st_final = st1;
    for (int j = 0; j < q; ++j)
      if (!ws.act_eq[j]) ws.u[j] = std::max(ws.u[j], 0.0);
  }
}

// ---- results ----
void DenseQpSolver::fill_result() {
  Workspace& ws = *ws_;
  QpResult& res = result_;
  const int n = ws.n;
  const int m = ws.m;
  res.iterations = ws.iterations;
  res.x.head(n) = ws.x.head(n);
  res.y_bounds.head(n).setZero();
  if (m > 0) res.y_rows.head(m).setZero();
  res.active_count = ws.q;
  for (int j = 0; j < ws.q; ++j) {
    const int idx = ws.act_index[j];
    // Hx + g = Σ u_j n_j, n_j = ±(e_i or a_i)  ⇒  y = u for an upper side, −u for a lower side.
    const double y = ws.act_upper[j] ? ws.u[j] : -ws.u[j];
    if (idx < n)
      res.y_bounds[idx] = y;
    else
      res.y_rows[idx - n] = y;
    res.active_set.push_back({idx, ws.act_eq[j] ? false : static_cast<bool>(ws.act_upper[j])});
  }
}

// Objective and KKT residuals (docs/qp.md "Tolerances"). False: NaN/inf found in H or A.
bool DenseQpSolver::compute_residuals() {
  Workspace& ws = *ws_;
  QpResult& res = result_;
  const QpProblem& p = *ws.prob;
  const int n = ws.n;
  const int m = ws.m;
  double scale = 1.0;
  if (ws.have_h) {
    const double st = std::isnan(ws.st_final) ? ws.stationarity(ws.x, ws.u, &scale) : ws.st_final;
    if (!all_finite(ws.hx.head(n))) return false;  // NaN/inf in H
    res.stationarity_residual = st;
    res.objective = 0.5 * ws.x.head(n).dot(ws.hx.head(n)) + p.g.dot(ws.x.head(n));
  } else {
    // Hx = N u − g at a stationary point.
    ws.normals_times(ws.u);
    res.objective = 0.5 * ws.x.head(n).dot(ws.tmp.head(n) - p.g) + p.g.dot(ws.x.head(n));
  }
  if (!ws.s_current && !ws.compute_s()) return false;
  double pr = 0.0, cp = 0.0;
  const double ymax = std::max(res.y_bounds.head(n).lpNorm<Eigen::Infinity>(),
                               m > 0 ? res.y_rows.head(m).lpNorm<Eigen::Infinity>() : 0.0);
  // An infinite side (lo = −inf, hi = +inf; the others are invalid input) gives lo − v or
  // v − hi = −inf (or NaN for an infinite v), which std::max(viol, ·) ignores like the finite
  // test did; a zero violation leaves pr ≥ 0 as it is. So the bound magnitude and the division
  // are needed only for a violated or an active constraint (the same values as before).
  auto check = [&](double v, double lo, double hi, double y) {
    const double viol = std::max(std::max(0.0, lo - v), v - hi);
    if (!(viol > 0.0) && y == 0.0) return;
    const double bmag =
        std::max(std::isfinite(lo) ? std::abs(lo) : 0.0, std::isfinite(hi) ? std::abs(hi) : 0.0);
    pr = std::max(pr, viol / (1.0 + std::abs(v) + bmag));
    if (y != 0.0) {
      const double slack = y > 0.0 ? hi - v : v - lo;
      cp = std::max(cp, std::abs(y) * std::abs(slack) / ((1.0 + ymax) * (1.0 + bmag)));
    }
  };
  // check() changes pr or cp only for a violated constraint or one with y ≠ 0, and y ≠ 0 only
  // on the working set (fill_result). So: the violated ones from a scan of all, a pair at a
  // time (viol > 0 is lo − v > 0 or v − hi > 0: violated2, violated1), then the rest of the
  // working set. The same calls of check() in another order; pr and cp are maxima of non-NaN
  // values (std::max(pr, NaN) is pr), the same in any order.
  const auto scan = [&](const double* v, const double* lo, const double* hi, const double* y,
                        int count) {
    for_pairs(count, [&](int i, bool two) {
      if (two && !violated2(v + i, lo + i, hi + i)) return;
      for (int t = i; t < i + (two ? 2 : 1); ++t)
        if (violated1(v[t], lo[t], hi[t])) check(v[t], lo[t], hi[t], y[t]);
    });
  };
  scan(ws.x.data(), p.lb.data(), p.ub.data(), res.y_bounds.data(), n);
  if (m > 0) scan(ws.s.data(), p.lbA.data(), p.ubA.data(), res.y_rows.data(), m);
  for (int j = 0; j < ws.q; ++j) {
    const int idx = ws.act_index[j];
    if (idx < n) {
      if (!violated1(ws.x[idx], p.lb[idx], p.ub[idx]))
        check(ws.x[idx], p.lb[idx], p.ub[idx], res.y_bounds[idx]);
    } else {
      const int i = idx - n;
      if (!violated1(ws.s[i], p.lbA[i], p.ubA[i]))
        check(ws.s[i], p.lbA[i], p.ubA[i], res.y_rows[i]);
    }
  }
  double du = 0.0;
  for (int j = 0; j < ws.q; ++j)
    if (!ws.act_eq[j]) du = std::max(du, -ws.u[j]);
  res.primal_residual = pr;
  res.dual_residual = du / (1.0 + ymax);
  res.complementarity_residual = cp;
  return true;
}

}  // namespace cpwalk::qp
