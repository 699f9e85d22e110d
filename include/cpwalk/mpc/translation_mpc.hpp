#pragma once
/// @file
/// @brief The translation QP (paper §II-B, D, E.2, F; eqs. (2)–(4), (7)–(14), (16)–(27), (29)),
/// solved after the orientation QP with its footstep yaws substituted.
///
/// @code{.unparsed}
///   min  Σ_h β/2 ‖E c_h − ċ_h^ref‖² + κ/2 ‖Δp_h‖² + γ/2 ‖ξ_h − ξ*_h‖²                  (24)
///   over z = [ξ_x (N); ξ_y (N); Δf_1 … Δf_{m−1} (2(m−1)); ξ_N^rel (2)]
///   s.t. step bounds on Δf (26)(27) — simple bounds, the lateral sign fixed by the swinging foot
///        CoP in the rotated support polygon of the stance footstep at every sample (29)
/// @endcode
///
/// The predicted CP ξ replaces the ZMP p as decision variable (cp_prediction.hpp): p = P_ξ ξ + …
/// is an invertible change of variables, so the optimum is that of the paper's QP in p, but the
/// Hessian is well conditioned. Its ξ–ξ block (γI + κ(DP_ξ)ᵀDP_ξ + β(EG_c)ᵀEG_c) depends only on
/// the phase j and is the same for x and y; it is factored for every j at construction. A cycle
/// only builds the coupling to the 2m footstep/ξ_N variables (phase and yaw dependent), forms the
/// inverse Cholesky factor by a Schur complement, and hands it to the QP solver.
///
/// What depends only on the phase j is kept per phase (docs/performance.md): the Hessian and its
/// inverse factor, whose ξ blocks a cycle never rewrites (only the rows and columns of the 2m
/// footstep/ξ_N variables), and the CP reference matrices of eqs. (12)–(14). The CoP rows are
/// written only in compressed form (qp::SparseRows), the solver never reading A densely;
/// last_problem() scatters them into a dense A for its callers.
///
/// Positions are relative to the current footstep f_0 inside the QP (translation invariance).

#include <array>
#include <vector>

#include "cpwalk/core/cycle_profile.hpp"
#include "cpwalk/model/robot_description.hpp"
#include "cpwalk/model/support_polygon.hpp"
#include "cpwalk/mpc/orientation_mpc.hpp"
#include "cpwalk/prediction/cp_prediction.hpp"
#include "cpwalk/qp/dense_qp.hpp"
#include "cpwalk/reference/horizon.hpp"
#include "cpwalk/settings/mpc_settings.hpp"

namespace cpwalk {

/// @brief Input of one translation solve (world frame unless stated).
struct TranslationMpcInput {
  HorizonLayout layout;     ///< the horizon of this cycle
  long cycle = 0;           ///< absolute control-cycle counter (for warm-start bookkeeping)
  long step_id = 0;         ///< absolute index of footstep 0
  Vec2 com{0, 0};           ///< m, c_k (world)
  Vec2 cp{0, 0};            ///< m, ξ_k (world)
  Vec2 previous_zmp{0, 0};  ///< m, p_{k−1} (world)
  Vec2 f0{0, 0};  ///< m, current footstep (stance sole centre, or the double-support point)
  std::array<double, kMaxSteps> yaws{};   ///< rad, θ_0 … θ_{m−1} (from the orientation QP)
  std::array<Support, kMaxSteps> feet{};  ///< foot of each step; kDouble only for step 0
  SupportRegion region0;              ///< support region of step 0, world-oriented, relative to f0
  const double* trunk_yaw = nullptr;  ///< rad, predicted trunk yaw at samples 0..N
  Vec2 velocity_ref{0, 0};            ///< m/s, command in the robot frame (vx, vy)
  bool step1_fixed = false;     ///< Δf_1 known (the foot is placed, or the landing is frozen)
  Vec2 step1_value{0, 0};       ///< m, Δf_1 in the frame of step 0 when fixed
  Vec2 step1_lo{-kInf, -kInf};  ///< m, extra box on Δf_1 (swing-foot reach), frame of step 0
  Vec2 step1_hi{kInf, kInf};    ///< m, upper corner of that box
  /** @brief The future footsteps' ZMP region is the whole sole, without cop_margin (push
   *  recovery, WalkingControllerSettings::push_recovery_trigger). */
  bool full_sole = false;
  /** @brief m, the step-width bound of this solve is |Δf_y| ≤ max(StepBounds::max_width, this)
   *  (push recovery, WalkingControllerSettings::push_recovery_max_width). */
  double max_width = 0.0;
  /** @brief Stop with status qp::QpStatus::kObjectiveLimit as soon as the optimum's cost
   *  (TranslationMpcResult::cost) is known to exceed this; +inf: never. The step timing search
   *  passes the best candidate's cost so far (docs/formulation.md, "Step timing"). */
  double cost_limit = kInf;
};

/// @brief What bounds a component of Δf_1 at the optimum (TranslationMpcResult::step1_bound).
enum class Step1Bound : int {
  kFree = 0,        ///< neither box is within 1e-6 m of the optimum
  kStepBounds = 1,  ///< at a step bound of eqs. (26)(27)
  kReach = 2,       ///< at a side of the reach box (step1_lo/hi) inside the step bounds
  kFixed = 3,       ///< Δf_1 is fixed (TranslationMpcInput::step1_fixed)
};

/// @brief Output of one translation solve: the plan of ZMP, CP, CoM and footsteps.
struct TranslationMpcResult {
  qp::QpStatus status = qp::QpStatus::kInvalidInput;  ///< status of the QP
  int iterations = 0;                                 ///< QP iterations
  double solve_time = 0.0;                            ///< s, QP only
  double build_time = 0.0;  ///< s, assembling the QP (measured only when profiling, else 0)
  int samples = 0;          ///< N
  int active = 0;           ///< active constraints at the optimum
  /** @brief The optimum's cost, eq. (24) with every constant term (½zᵀHz + gᵀz + the velocity
   *  and ZMP-variation residuals of the measured state): comparable between horizon layouts
   *  (the step timing search, docs/formulation.md "Step timing"). */
  double cost = 0.0;
  /**@{*/
  /// @brief Plan (m, world frame), first `samples` entries valid: ZMP p_k..p_{k+N−1}; CP ξ, CoM c
  /// and CP reference ξ* at k+1..k+N.
  VecX zmp_x, zmp_y, cp_x, cp_y, com_x, com_y, cp_ref_x, cp_ref_y;
  /**@}*/
  std::array<Vec2, kMaxSteps> footsteps{};  ///< m, world, f_0 … f_{m−1}
  Vec2 cp_end{0, 0};                        ///< ξ_N (world)
  /** @brief Per component of Δf_1 (frame of step 0): which box bounds it at the optimum. A side
   *  of the reach box counts when it is tighter than the step bound by more than 1e-6 m and the
   *  optimum is within 1e-6 m of it. */
  std::array<Step1Bound, 2> step1_bound{};
  /// @brief The reach box (rather than the step bounds) bounds Δf_1 at the optimum.
  bool step1_reach_bound() const {
    return step1_bound[0] == Step1Bound::kReach || step1_bound[1] == Step1Bound::kReach;
  }
};

/// @brief The translation QP: footstep positions and the CP/ZMP/CoM plan (see the file comment).
class TranslationMpc {
 public:
  /// @brief Builds the prediction and the per-phase factors; allocates everything. Throws
  /// ConfigError when the sole region cannot be built (e.g. the CoP margin empties the sole).
  TranslationMpc(const MpcSettings& settings, const RobotDescription& robot);
  /// @brief One solve. Allocates nothing.
  const TranslationMpcResult& solve(const TranslationMpcInput& in);
  /// @brief The result of the last solve.
  const TranslationMpcResult& result() const { return result_; }
  /// @brief New solver settings (iteration cap, time budget); throws ConfigError on bad values.
  void set_qp_settings(const qp::QpSettings& s) {
    solver_.set_settings(s);
    s_.qp = s;
  }
  /// @brief The last QP as the solver saw it (for --dump-qp and tests), with the whole symmetric
  /// H (the solver reads only its lower triangle: this writes the upper footstep columns).
  qp::QpProblem last_problem() const;
  /// @brief The QP solver's result of the last solve.
  const qp::QpResult& last_qp_result() const { return solver_.result(); }
  /// @brief The region of a single-support footstep in the sole frame (with the CoP margin).
  const SupportRegion& sole_region() const { return sole_region_; }
  /// @brief The region of a single-support footstep in the sole frame: the whole sole.
  const SupportRegion& full_sole_region() const { return full_sole_region_; }
  /// @brief Largest number of constraint rows of the QP (CoP constraints of eq. 29).
  int max_rows() const { return rows_max_; }
  /// @brief Laps of the per-stage breakdown go to `p` (nullptr: none, the default).
  void set_profile(CycleProfile* p) { prof_ = p; }

  /// @brief A copy of the warm-start memory (the last optimal solve's working set, by absolute
  /// interval and step), for a caller that solves several candidate QPs in one cycle and wants
  /// each to start from a chosen neighbour's solution (the step timing search).
  class WarmStart {
    friend class TranslationMpc;
    struct Entry {
      bool row;
      long key;
      int sub;
      bool upper;
    };
    std::vector<Entry> entries_;
    int count_ = 0;
  };
  /// @brief An empty copy sized for this MPC (allocates: at configuration).
  WarmStart make_warm_start() const;
  /// @brief Copies the current warm-start memory into `w` (made by make_warm_start()). Allocates
  /// nothing.
  void save_warm_start(WarmStart& w) const;
  /// @brief The next solve starts from `w` (saved before). Allocates nothing.
  void restore_warm_start(const WarmStart& w);

 private:
  void build_phase(int j);
  void build_factor_basis(int j, const MatX& L0inv);
  void build_reference_sums(int j);
  void allocate_workspace();
  // build(): the phases of assembling the QP of one cycle, in this order.
  void build(const TranslationMpcInput& in);
  void build_cp_reference(const TranslationMpcInput& in);
  void build_hessian(const TranslationMpcInput& in);
  void build_factor(const TranslationMpcInput& in);
  void fill_factor_coefficients(const MatX& F, MatX& T) const;
  qp::QpProblem problem_view() const;  // the views of the QP, H's lower triangle only current
  void build_gradient(const TranslationMpcInput& in);
  void add_velocity_gradient(int R, int N, double beta, Eigen::Ref<VecX> gh);
  void build_bounds(const TranslationMpcInput& in);
  void build_cop_rows(const TranslationMpcInput& in);
  int add_cop_rows(const TranslationMpcInput& in, int i, const SupportRegion& reg, int s0, int s1,
                   double lambda, int r, int rows, int slab0 = 0);
  void write_cop_row(int r, int i, const Vec2& nd, int s0, int s1, double lambda,
                     const double* ndF0, const double* ndF1);
  int repeat_cop_rows(int src, int count, int r, int rows, int i);
  void classify_step1(const TranslationMpcInput& in, const VecX& x);
  void write_plan(const TranslationMpcInput& in, const VecX& x);
  void warm_start_guess(const TranslationMpcInput& in);
  static double build_us(const CycleProfile& p);
  void remember_active_set(const TranslationMpcInput& in);

  MpcSettings s_;
  RobotDescription robot_;
  int ns_, m_, nmax_, nw_, rows_max_;
  CpPrediction pred_;
  SupportRegion sole_region_, full_sole_region_;
  MatX DP_max_, EG_max_;  // D P_ξ and E G_c for N_max
  // Per phase j: the whole Hessian and inverse factor (n_j × n_j; a cycle rewrites their
  // footstep/ξ_N rows and columns), Ξ_f, Ξ_ξN (eq. 12) and the factor's basis (build_factor):
  // Z = L0⁻¹ Z0, L0⁻ᵀ Z and ZᵀZ.
  // H's upper triangle of footstep columns is written by last_problem only (mutable for that: the
  // same symmetric matrix), the solver reading the lower triangle.
  mutable std::vector<MatX> Hj_;
  std::vector<MatX> Linvj_, Xi_fj_, Zj_, Zpj_, ZtZj_;
  // Per phase: Z0 (N × 2m, build_factor_basis), V of H's footstep rows in product form.
  std::vector<MatX> Z0j_;
  // Per phase j (build_reference_sums): S (N × m), column q − 1 the suffix sum
  // Σ_{r=q}^{m−1} Ξ_f(:, r) + Ξ_ξN, so that column 2(q−1)+c of G_h is F_h(m, 2(q−1)+c) times it;
  // and the Gram W = [Ξ_f Ξ_ξN]ᵀ[Ξ_f Ξ_ξN] ((m+1)², build_hessian).
  std::vector<MatX> Sj_, Wj_;
  std::vector<VecX> Xi_Nj_;
  qp::DenseQpSolver solver_;
  // workspace
  MatX Fx_, Fy_, Tx_, Ty_, ZT_, S_, L22_, L22inv_;
  // L⁻¹'s footstep rows in product form for the solver: block (2, h) = U_h (L0⁻ᵀZ)ᵀ (build_factor).
  MatX Ux_, Uy_;
  qp::FactoredBlocks linv_factored_;
  // H's footstep rows in product form: block (2, h) = T_hᵀ Z0ᵀ (build_hessian).
  MatX HUx_, HUy_;
  qp::FactoredBlocks h_factored_;
  // n_dᵀF(s0), n_dᵀF(s1) of each slab d of a region (add_cop_rows), for the region and steps of
  // the key; slot 1 a transfer's second region. Row d from d · nw.
  struct CopCache {
    const SupportRegion* reg = nullptr;
    int s0 = -1, s1 = -1;
    std::vector<double> f0, f1;
  };
  std::array<CopCache, 2> cop_cache_;
  // The dense CoP rows: written by last_problem() only, from the compressed rows (row_col_,
  // row_val_) a cycle writes. The solver gets a view of the right shape, which it does not read.
  mutable MatX A_;
  VecX g_, lb_, ub_, lbA_, ubA_, cc_x_, cc_y_, tmp_, brow_, cos_th_, sin_th_, vel_y_, gct_;
  std::vector<int> row_interval_, row_slab_;
  // The non-zeros of the CoP rows for the solver (qp::SparseRows): at most 4 + nw a row.
  std::vector<int> row_count_, row_col_;
  std::vector<double> row_val_;
  qp::SparseRows sparse_rows_;
  // The zero blocks of H and L⁻¹ for the solver: [ξ_x; ξ_y; w], no ξ_x–ξ_y coupling.
  qp::BlockPattern blocks_;
  int j_ = 0;  // the phase of the last build
  // The ZMP variation's reference increments (docs/formulation.md): interval i carries the
  // share `weight` of step st's displacement f_st − f_{st−1} (1 at the switch without a transfer;
  // 0.5/d, 1/d, …, 1/d, 0.5/d over a transfer of d samples).
  struct SwitchEntry {
    int interval;
    int step;
    double weight;
  };
  int switch_entries(const HorizonLayout& L, int st, SwitchEntry* out) const;
  std::vector<SwitchEntry> boundary_;  // of the SS→SS switches inside the horizon
  int nboundary_ = 0;
  int transfer_ = 0;  // d: samples of a step in double support (MpcSettings::transfer_samples)
  Vec2 step1_box_lo_{0, 0}, step1_box_hi_{0, 0};  // step bounds of Δf_1 before the reach box
  int N_ = 0, n_ = 0, rows_ = 0;
  double constant_ = 0.0;  // the cost's constant part of the last build (result_.cost)
  // warm start memory: rows by (absolute interval, slab), bounds by (absolute step, component);
  // key: absolute interval (row) or absolute step (bound), sub: slab (row) or component 0/1
  using Remembered = WarmStart::Entry;
  std::vector<Remembered> remembered_;
  int remembered_count_ = 0;
  std::vector<qp::ActiveConstraint> guess_;
  TranslationMpcResult result_;
  CycleProfile* prof_ = nullptr;
};

}  // namespace cpwalk
