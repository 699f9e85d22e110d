// cpwalk.qp.solve: the dense Goldfarb–Idnani solver of cpwalk/qp/dense_qp.hpp on numpy data.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "cpwalk/qp/dense_qp.hpp"

namespace cpwalk::python {

namespace {

constexpr const char* kSolveDoc =
    R"(Solves a strictly convex QP with cpwalk's dense dual active-set solver.

    minimise    1/2 x'Hx + g'x
    subject to  lb  <= x  <= ub      (bounds; -inf/+inf for none, lb[i] == ub[i] fixes x[i])
                lbA <= A x <= ubA    (rows; -inf/+inf for one-sided, lbA[j] == ubA[j]: equality)

Arguments (numpy arrays or anything numpy converts):
    H (n, n): symmetric positive definite (checked for symmetry and finiteness here; positive
        definiteness by the solver: status "invalid_input" when it is not).
    g (n,): finite.
    A (m, n), lbA (m,), ubA (m,): optional general rows (A finite; a missing side is -inf/+inf).
    lb (n,), ub (n,): optional bounds (missing: -inf/+inf).
    x0 (n,): optional. The solver is a dual method and has no primal starting point: the
        constraints active at x0 (within 1e-9 relative) become its initial working-set guess.
        A poor x0 costs time, never correctness.
    working_set: optional list of (index, upper) pairs, e.g. info["active_set"] of an earlier
        solve, added to the guess (index as in info["active_set"]).
    settings: a cpwalk.QpSettings (iteration cap, time limit, tolerances, warm_start). The
        default max_iterations = 0 is automatic: 20 (n + m) active-set changes for this problem
        (random QPs need at most about 6 (n + m); docs/qp.md, "Iteration cap"). A positive
        max_iterations is an explicit cap (the walking controller uses 500 for its MPC QPs).

Returns (x, info): x (n,) is meaningful when info["status"] == "optimal" (NaN for
"invalid_input" and "numerical_failure", the last iterate otherwise). info is a dict:
    status: "optimal", "infeasible", "max_iterations", "time_limit", "numerical_failure" or
        "invalid_input" (e.g. H not positive definite, lb > ub, lbA > ubA); a status that is
        not "optimal" is reported here, never raised;
    iterations: active-set changes; objective: 1/2 x'Hx + g'x; solve_time: s;
    active_set: the final working set as a list of (index, upper) pairs; index 0..n-1 is the
        bound of x[index], n..n+m-1 the row index-n of A; upper tells which side is active
        (False for equalities);
    y_bounds (n,), y_rows (m,): multipliers, one signed value per constraint: y > 0 means the
        upper side is active, y < 0 the lower side, so that H x + g + y_bounds + A' y_rows = 0;
    stationarity_residual, primal_residual, dual_residual, complementarity_residual: the
        solver's relative KKT residuals at x (docs/qp.md, "Tolerances").

Raises ValueError naming the argument for wrong shapes, NaN (anywhere), inf in H, g, A or x0,
an asymmetric H, an empty problem (n = 0), lbA/ubA without A, or a working-set index out of
range; cpwalk.ConfigError (a ValueError) for unusable settings.)";

bool near(double v, double b) {
  return std::isfinite(b) && std::abs(v - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

// H from numpy: square, at least 1 × 1, finite and symmetric (to 1e-10 relative).
MatX hessian_from(py::handle H_obj) {
  MatX H = to_matrix(H_obj, "H", -1, -1, Finite::kRequired);
  if (H.cols() != H.rows())
    throw py::value_error("H: expected a square matrix, got shape (" + std::to_string(H.rows()) +
                          ", " + std::to_string(H.cols()) + ")");
  if (H.rows() < 1) throw py::value_error("H: expected at least one variable, got shape (0, 0)");
  const double scale = std::max(1.0, H.cwiseAbs().maxCoeff());
  const double asym = (H - H.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-10 * scale)
    throw py::value_error("H: expected a symmetric matrix, max |H - H'| = " + format_number(asym));
  return H;
}

// A missing bound vector is -inf or +inf everywhere.
VecX bound_from(py::handle obj, const char* name, Eigen::Index size, double missing) {
  return obj.is_none() ? VecX::Constant(size, missing) : to_vector(obj, name, size, Finite::kNoNaN);
}

// The constraints active at x0 (within 1e-9 relative), equalities left out (always active).
void add_active_at(const VecX& x0, const qp::QpProblem& p, std::vector<qp::ActiveConstraint>& out) {
  const Eigen::Index n = x0.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (p.lb(i) == p.ub(i)) continue;
    if (near(x0(i), p.lb(i)))
      out.push_back({static_cast<int>(i), false});
    else if (near(x0(i), p.ub(i)))
      out.push_back({static_cast<int>(i), true});
  }
  const VecX ax = p.A * x0;
  for (Eigen::Index j = 0; j < ax.size(); ++j) {
    if (p.lbA(j) == p.ubA(j)) continue;
    const int index = static_cast<int>(n + j);
    if (near(ax(j), p.lbA(j)))
      out.push_back({index, false});
    else if (near(ax(j), p.ubA(j)))
      out.push_back({index, true});
  }
}

// The caller's (index, upper) pairs, each checked for its shape and range [0, total).
void add_working_set(py::handle working_set, Eigen::Index total,
                     std::vector<qp::ActiveConstraint>& out) {
  std::size_t k = 0;
  for (py::handle e : py::reinterpret_borrow<py::iterable>(working_set)) {
    const std::string name = "working_set[" + std::to_string(k++) + "]";
    std::pair<long, bool> entry;
    try {
      entry = e.cast<std::pair<long, bool>>();
    } catch (const py::cast_error&) {
      throw py::value_error(name + " = " + py::repr(e).cast<std::string>() +
                            ": expected an (index, upper) pair");
    }
    if (entry.first < 0 || entry.first >= total)
      throw py::value_error(name + ": index " + std::to_string(entry.first) + " out of range [0, " +
                            std::to_string(total) + ")");
    out.push_back({static_cast<int>(entry.first), entry.second});
  }
}

// The solver's result as the dict kSolveDoc describes.
py::dict info_from(const qp::QpResult& res, Eigen::Index n, Eigen::Index m) {
  py::dict info;
  info["status"] = std::string(qp::to_string(res.status));
  info["iterations"] = res.iterations;
  info["objective"] = res.objective;
  info["solve_time"] = res.solve_time;
  py::list active;
  for (int k = 0; k < res.active_count; ++k)
    active.append(py::make_tuple(res.active_set[k].index, res.active_set[k].upper));
  info["active_set"] = active;
  info["y_bounds"] = to_numpy(res.y_bounds.head(n));
  info["y_rows"] = to_numpy(res.y_rows.head(m));
  info["stationarity_residual"] = res.stationarity_residual;
  info["primal_residual"] = res.primal_residual;
  info["dual_residual"] = res.dual_residual;
  info["complementarity_residual"] = res.complementarity_residual;
  return info;
}

py::tuple solve(py::handle H_obj, py::handle g_obj, py::handle A_obj, py::handle lbA_obj,
                py::handle ubA_obj, py::handle lb_obj, py::handle ub_obj, py::handle x0_obj,
                py::handle working_set, const qp::QpSettings& settings) {
  const MatX H = hessian_from(H_obj);
  const Eigen::Index n = H.rows();
  const VecX g = to_vector(g_obj, "g", n, Finite::kRequired);
  MatX A(0, n);
  if (!A_obj.is_none())
    A = to_matrix(A_obj, "A", -1, n, Finite::kRequired);
  else if (!lbA_obj.is_none() || !ubA_obj.is_none())
    throw py::value_error("lbA/ubA: given without A");
  const Eigen::Index m = A.rows();
  const VecX lbA = bound_from(lbA_obj, "lbA", m, -kInf);
  const VecX ubA = bound_from(ubA_obj, "ubA", m, kInf);
  const VecX lb = bound_from(lb_obj, "lb", n, -kInf);
  const VecX ub = bound_from(ub_obj, "ub", n, kInf);
  const qp::QpProblem problem{H, g, A, lbA, ubA, lb, ub};

  std::vector<qp::ActiveConstraint> guess;
  if (!x0_obj.is_none())
    add_active_at(to_vector(x0_obj, "x0", n, Finite::kRequired), problem, guess);
  if (!working_set.is_none()) add_working_set(working_set, n + m, guess);

  qp::DenseQpSolver solver(static_cast<int>(n), static_cast<int>(std::max<Eigen::Index>(m, 1)),
                           settings);
  solver.set_working_set_guess(guess.data(), static_cast<int>(guess.size()));
  const qp::QpResult* res = nullptr;
  {
    py::gil_scoped_release release;
    res = &solver.solve(problem);
  }
  return py::make_tuple(to_numpy(res->x.head(n)), info_from(*res, n, m));
}

}  // namespace

void bind_qp(py::module_& m) {
  py::module_ q = m.def_submodule(
      "qp",
      "cpwalk's dense strictly convex QP solver (Goldfarb-Idnani dual active set, docs/qp.md).");
  q.def("solve", &solve, py::arg("H"), py::arg("g"), py::arg("A") = py::none(),
        py::arg("lbA") = py::none(), py::arg("ubA") = py::none(), py::arg("lb") = py::none(),
        py::arg("ub") = py::none(), py::arg("x0") = py::none(), py::kw_only(),
        py::arg("working_set") = py::none(), py::arg("settings") = qp::QpSettings{}, kSolveDoc);
  q.attr("QpSettings") = m.attr("QpSettings");
}

}  // namespace cpwalk::python
