#pragma once
/// @file
/// @brief cpwalk::qp — a dense, strictly convex QP solver. It knows nothing about robots.
///
/// @code{.unparsed}
///   minimise   ½ xᵀ H x + gᵀ x
///   subject to lb  ≤ x  ≤ ub          (bounds; ±inf for none; lb = ub fixes a variable)
///              lbA ≤ A x ≤ ubA        (general rows; ±inf for one-sided; lbA = ubA is an equality)
/// @endcode
///
/// The Hessian can be given as H itself, or as the inverse of its Cholesky factor (H = L Lᵀ,
/// Linv = L⁻¹, lower triangular) when the caller can compute it more cheaply from structure.
///
/// THIS HEADER IS THE CONTRACT used by the rest of cpwalk. See docs/qp.md for the algorithm.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include "cpwalk/core/types.hpp"

namespace cpwalk::qp {

/// @brief Automatic iteration cap per constraint: QpSettings::max_iterations = 0 resolves, for a
/// problem of n variables and m rows, to kAutoIterationsPerConstraint · (n + m) (docs/qp.md,
/// "Iteration cap": random QPs took at most about 6 (n + m) active-set changes).
inline constexpr int kAutoIterationsPerConstraint = 20;
/// @brief Largest explicit QpSettings::max_iterations.
inline constexpr int kMaxIterationCap = 100000000;

/// @brief Solver settings (plain struct, defaults).
struct QpSettings {
  /** @brief Active-set changes (adds + drops) per solve; 0 = automatic,
   *  kAutoIterationsPerConstraint · (n + m) for the problem solved (iteration_cap()). The walking
   *  controller sets its own cap (WalkingControllerSettings::qp, 500). */
  int max_iterations = 0;
  double time_limit = 0.0;              ///< s of wall time per solve; 0 = no limit
  double feasibility_tolerance = 1e-9;  ///< constraint violation accepted as satisfied
  bool warm_start = true;               ///< use the caller's initial working set when given
  /** @brief A new constraint whose normal, mapped by L⁻¹, keeps less than this fraction of its norm
   *  outside the span of the working set is treated as linearly dependent on it. */
  double dependency_tolerance = 1e-12;
  /** @brief Field-wise equality. */
  bool operator==(const QpSettings&) const = default;
};

/// @brief Calls `v(key, field, description)` for every field of `s` (YAML I/O, bindings, docs).
template <class V>
void visit_fields(V& v, QpSettings& s) {
  v("max_iterations", s.max_iterations,
    "active-set changes per solve, 0 = automatic (20 (n + m), docs/qp.md)");
  v("time_limit", s.time_limit, "s of wall time per solve, 0 = none");
  v("feasibility_tolerance", s.feasibility_tolerance, "accepted constraint violation");
  v("warm_start", s.warm_start, "start from the caller's working-set guess");
  v("dependency_tolerance", s.dependency_tolerance,
    "relative norm below which a new constraint counts as dependent");
}

/// @brief Throws ConfigError naming the field when the settings are unusable: max_iterations in
/// [0, kMaxIterationCap] (0: automatic), time_limit finite and >= 0, feasibility_tolerance in
/// (0, 1], dependency_tolerance in (0, 0.01]. Messages have no prefix ("max_iterations = -1:
/// expected ..."). The solver's constructor and set_settings() call it.
void validate_settings(const QpSettings& s);

/// @brief The iteration cap in force for a problem of n variables and m rows:
/// s.max_iterations, or kAutoIterationsPerConstraint · (n + m) when it is 0 (automatic).
int iteration_cap(const QpSettings& s, int n, int m);

/// @brief Outcome of a solve.
enum class QpStatus : int {
  kOptimal = 0,           ///< KKT point within tolerances; x is the solution (never NaN)
  kInfeasible = 1,        ///< the constraints cannot all be satisfied; x is the last iterate
  kMaxIterations = 2,     ///< adds + drops reached the iteration cap (iteration_cap())
  kTimeLimit = 3,         ///< QpSettings::time_limit exceeded
  kNumericalFailure = 4,  ///< non-finite step or iterate; x is NaN
  kInvalidInput = 5,      ///< NaN/inf in data, lb > ub, wrong sizes, Hessian not positive definite
  kObjectiveLimit = 6,  ///< the optimum is above QpProblem::objective_limit; x is the last iterate
};

/// @brief Name of a status, e.g. "optimal" (for logs and messages).
std::string_view to_string(QpStatus s);

/// @brief One constraint of the working set. Index convention: 0..n-1 are the bounds of x,
/// n..n+m-1 the rows of A. `upper` tells which side is active (for equalities: false).
struct ActiveConstraint {
  int index = 0;       ///< constraint index (bounds first, then rows of A)
  bool upper = false;  ///< the upper side is active (false: the lower side, or an equality)
};

/// @brief Outcome of a solve. Vectors are sized for the maximal problem at construction; only the
/// first n (x, bound multipliers) / m (row multipliers) entries are meaningful.
struct QpResult {
  QpStatus status = QpStatus::kInvalidInput;  ///< outcome
  int iterations = 0;                         ///< active-set changes (adds + drops) taken
  double solve_time = 0.0;                    ///< s
  double objective = 0.0;                     ///< ½xᵀHx + gᵀx at x
  VecX x;  ///< primal solution (never NaN when status is kOptimal)
  /** @brief Multipliers with the sign convention of the Lagrangian
   *  ½xᵀHx + gᵀx − Σ z_i (x_i − lb_i) + Σ z'_i (x_i − ub_i)…, reported as one signed value per
   *  constraint: y > 0 means the upper side is active, y < 0 the lower side, so that
   *  H x + g + y_bounds + Aᵀ y_rows = 0 at the optimum. Multipliers of the bounds of x (n). */
  VecX y_bounds;
  VecX y_rows;  ///< multipliers of the rows of A (m), same sign convention as y_bounds
  std::vector<ActiveConstraint> active_set;  ///< capacity reserved at construction
  int active_count = 0;                      ///< entries of active_set in use
  /** @brief KKT residuals at the returned point (computed after every solve that got past input
   *  validation; see docs/qp.md "Tolerances" for the scaling). NaN when not computable
   *  (e.g. solve_with_inverse_factor without H). */
  double stationarity_residual = kNaN;  ///< ‖Hx+g+y_b+Aᵀy_r‖∞ / (1+‖Hx‖∞+‖g‖∞+‖Aᵀy_r‖∞+‖y_b‖∞)
  double primal_residual = kNaN;  ///< max bound/row violation / (1+‖x‖∞ + max|finite bound|)
  double dual_residual = kNaN;    ///< largest wrong-signed multiplier / (1+‖y‖∞)
  double complementarity_residual = kNaN;  ///< max |y_i|·slack_i / (1+‖y‖∞)(1+‖slack‖)
};

/// @brief The non-zeros of the rows of A, when the caller knows them (optional, QpProblem::rows):
/// row i has `count[i]` entries, columns `col[i·stride + k]` (strictly increasing) and values
/// `val[i·stride + k]`, k < count[i]. Every entry of A not listed must be zero; the solver then
/// never reads A densely (docs/qp.md, "Compressed rows").
struct SparseRows {
  const int* count = nullptr;   ///< m entries
  const int* col = nullptr;     ///< columns, row i from i·stride
  const double* val = nullptr;  ///< values, row i from i·stride
  int stride = 0;               ///< ≥ every count
};

/// @brief The zero blocks of H and L⁻¹, when the caller knows them (optional, QpProblem::blocks;
/// docs/qp.md, "Block pattern"). The variables form `count` contiguous blocks, block b =
/// [start[b], start[b+1]) (start[0] = 0, start[count] = n, strictly increasing). Block (I, J),
/// I > J, of the lower triangle of H — and, in inverse-factor mode, of L⁻¹ — is zero unless
/// `lower(I, J)`; H is symmetric (its block (J, I) is the transpose). The diagonal blocks are never
/// zero. Entries of a block that is not marked must be zero (not checked): the solver skips
/// them in its products with H and L⁻¹ (when it factors H itself, only in those with H).
struct BlockPattern {
  static constexpr int kMaxBlocks = 8;      ///< most blocks a pattern can have
  int count = 0;                            ///< blocks, 1..kMaxBlocks
  std::array<int, kMaxBlocks + 1> start{};  ///< first variable of each block, then n
  /** @brief nonzero[I · kMaxBlocks + J] (I > J): block (I, J) may be non-zero. */
  std::array<bool, kMaxBlocks * kMaxBlocks> nonzero{};
  /// @brief Block (I, J), I > J, of the lower triangle may be non-zero.
  bool lower(int I, int J) const { return nonzero[static_cast<size_t>(I) * kMaxBlocks + J]; }
  /// @brief Marks block (I, J), I > J, as possibly non-zero.
  void set_lower(int I, int J) { nonzero[static_cast<size_t>(I) * kMaxBlocks + J] = true; }
  /** @brief same_diagonal[I] = K + 1: the diagonal block (I, I) of H — and, in inverse-factor
   *  mode, of L⁻¹ — equals block (K, K), K < I, entry for entry (not checked; the blocks have the
   *  same size, K is not itself a copy); 0: no such claim. The solver then reads block K once for
   *  the products of both (two-column passes; docs/qp.md). */
  std::array<int, kMaxBlocks> same_diagonal{};
  /// @brief Claims that diagonal block I equals diagonal block K < I (same_diagonal).
  void set_same_diagonal(int I, int K) { same_diagonal[static_cast<size_t>(I)] = K + 1; }
  /// @brief The block whose diagonal block equals that of I, or −1.
  int same_diagonal_as(int I) const { return same_diagonal[static_cast<size_t>(I)] - 1; }
};

/// @brief One off-diagonal block (I, J), I > J, of the pattern given in product form U Vᵀ
/// (QpProblem::linv_factored, QpProblem::h_factored; docs/qp.md "Blocks in product form"):
/// U is len(I) × rank, V len(J) × rank, both column-major with leading dimensions ldu ≥ len(I),
/// ldv ≥ len(J). The solver then never reads that block of the dense matrix.
struct FactoredBlock {
  int I = 0;                  ///< block row (of the BlockPattern), I > J
  int J = 0;                  ///< block column
  int rank = 0;               ///< columns of U and V, ≥ 1
  const double* U = nullptr;  ///< len(I) × rank
  int ldu = 0;                ///< leading dimension of U
  const double* V = nullptr;  ///< len(J) × rank
  int ldv = 0;                ///< leading dimension of V
};

/// @brief Off-diagonal blocks in product form (FactoredBlock), at most kMax, each marked in the
/// BlockPattern and named once.
struct FactoredBlocks {
  static constexpr int kMax = 4;          ///< most blocks in product form
  int count = 0;                          ///< blocks in use, 0..kMax
  std::array<FactoredBlock, kMax> block;  ///< the blocks, [0, count)
};

/// @brief Problem data for one solve, as views (no copies). n = g.size(), m = A.rows() (m may be
/// 0).
struct QpProblem {
  CRefMatX H;    ///< n×n symmetric positive definite (ignored when Linv is given)
  CRefVecX g;    ///< n
  CRefMatX A;    ///< m×n
  CRefVecX lbA;  ///< m
  CRefVecX ubA;  ///< m
  CRefVecX lb;   ///< n
  CRefVecX ub;   ///< n
  /** @brief Optional: the non-zeros of A's rows (SparseRows); nullptr: the solver finds them. */
  const SparseRows* rows = nullptr;
  /** @brief Optional: the zero blocks of H and L⁻¹ (BlockPattern); nullptr: dense. */
  const BlockPattern* blocks = nullptr;
  /** @brief Optional, inverse-factor mode with `blocks`: off-diagonal blocks of L⁻¹ given as
   *  U Vᵀ (FactoredBlocks); the solver never reads them in Linv (they may hold anything). For a
   *  caller whose factor has low-rank blocks that cost more to form than to apply. */
  const FactoredBlocks* linv_factored = nullptr;
  /** @brief Optional, inverse-factor mode with `blocks`: off-diagonal blocks of H's lower
   *  triangle given as U Vᵀ (their mirror is V Uᵀ); the solver never reads them in H. */
  const FactoredBlocks* h_factored = nullptr;
  /** @brief Optional: stop with QpStatus::kObjectiveLimit as soon as the optimal objective
   *  ½xᵀHx + gᵀx is known to exceed this (by more than 1e-9 relative); +inf: never. For a caller
   *  that compares candidate problems and needs only those below a bound (docs/qp.md). */
  double objective_limit = std::numeric_limits<double>::infinity();
  /** @brief Optional, inverse-factor mode only: ĝ = L⁻¹g (n values), for a caller that has it
   *  for less than the solver's triangular product (e.g. g in a small space whose basis images it
   *  precomputed; docs/qp.md "The caller's unconstrained start"); nullptr: the solver forms it.
   *  Not checked against g (only for finiteness); the solver then does not read Linv to start. */
  const double* linv_g = nullptr;
  /** @brief Optional, with linv_g: the unconstrained minimiser −L⁻ᵀĝ = −H⁻¹g (n values), the
   *  solver's starting point instead of its own product; nullptr: the solver forms it. */
  const double* unconstrained_x = nullptr;
};

/// @brief Dense Goldfarb–Idnani dual active-set solver for strictly convex QPs (docs/qp.md),
/// preallocated for a maximal problem size so that solving allocates nothing.
class DenseQpSolver {
 public:
  /// @brief Allocates everything for problems up to max_variables × max_rows. Throws ConfigError on
  /// non-positive sizes or bad settings.
  DenseQpSolver(int max_variables, int max_rows, const QpSettings& settings = {});

  ~DenseQpSolver();                                         ///< Frees the workspace.
  DenseQpSolver(DenseQpSolver&&) noexcept;                  ///< Movable.
  DenseQpSolver& operator=(DenseQpSolver&&) noexcept;       ///< Movable.
  DenseQpSolver(const DenseQpSolver&) = delete;             ///< Not copyable.
  DenseQpSolver& operator=(const DenseQpSolver&) = delete;  ///< Not copyable.

  /// @brief Solve with H given (the solver factors it; only the lower triangle is read for the
  /// factorisation). Allocates nothing.
  const QpResult& solve(const QpProblem& problem);

  /// @brief Solve with the Hessian given by Linv = L⁻¹ (lower triangular, H = L Lᵀ; only the lower
  /// triangle is read); problem.H is then used only to report the objective and the stationarity
  /// residual (pass H anyway; it is not factored). problem.H may be 0×0 here: the objective is
  /// then computed from the multipliers and stationarity_residual is NaN. Allocates nothing.
  const QpResult& solve_with_inverse_factor(const QpProblem& problem, CRefMatX Linv);

  /// @brief Initial working-set guess for the next solve (used when settings.warm_start).
  /// Constraints in the guess that are inconsistent, dependent or have wrong-signed multipliers are
  /// dropped by the solver; a bad guess costs time, never correctness. Indices as in
  /// ActiveConstraint. At most max_variables + max_rows entries are kept (the rest is ignored); the
  /// guess is copied, it stays in effect for every following solve until replaced (count = 0 clears
  /// it).
  void set_working_set_guess(const ActiveConstraint* guess, int count);

  /// @brief The current settings.
  const QpSettings& settings() const { return settings_; }
  /// @brief Replaces the settings (takes effect at the next solve); throws ConfigError on bad
  /// values.
  void set_settings(const QpSettings& s);
  /// @brief The result of the last solve (the one returned by it).
  const QpResult& result() const { return result_; }
  /// @brief Largest number of variables n (constructor argument).
  int max_variables() const { return max_n_; }
  /// @brief Largest number of rows m of A (constructor argument).
  int max_rows() const { return max_m_; }

 private:
  struct Workspace;  // all solver state, preallocated in the constructor (src/qp/dense_qp.cpp)
  const QpResult& run(const QpProblem& problem, const CRefMatX* linv);

  // The phases of run() (src/qp/dense_qp.cpp), in the order it calls them. They work on *ws_
  // and result_; those returning bool return false on invalid input (run() reports it).
  void reset_result();
  bool input_is_valid(const QpProblem& problem, const CRefMatX* linv) const;
  static bool sparse_rows_valid(const SparseRows& rows, int n, int m);
  static bool bounds_valid(const double* lo, const double* hi, int n);
  static bool block_pattern_valid(const BlockPattern& b, int n);
  static bool factored_blocks_valid(const FactoredBlocks& f, const BlockPattern& b);
  void begin_solve(const QpProblem& problem, const CRefMatX* linv);
  bool factorize();
  bool start_unconstrained();
  void warm_start();
  void collect_forced_candidates();
  void add_forced_candidates();
  void make_s_pair();
  bool main_loop();
  bool choose_violated();
  void add_violated();
  void step_directions();
  void refine();
  void refinement_step(double st0);
  void fill_result();
  bool compute_residuals();
  const QpResult& finish(QpStatus status);
  const QpResult& invalid();

  QpSettings settings_;
  int max_n_ = 0;
  int max_m_ = 0;
  QpResult result_;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace cpwalk::qp
