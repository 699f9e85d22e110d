#pragma once
/// @file
/// @brief Plain-text dump of QP problems and solutions (format described in docs/qp.md, "Dump
/// format").
///
/// Written by the controller (--dump-qp) and by tests/oracle/qp_dump_tool; read back by tests
/// and by tests/oracle/check_cvxopt.py.

#include <istream>
#include <ostream>
#include <vector>

#include "cpwalk/core/types.hpp"
#include "cpwalk/qp/dense_qp.hpp"

namespace cpwalk::qp {

/// @brief Appends one record (problem + the solver's answer for it) to `os`. problem.H must be n×n.
/// Numbers are written with 17 significant digits; infinities as inf / -inf.
void write_problem(std::ostream& os, const QpProblem& problem, const QpResult& result);

/// @brief One record read back: owned copies of the problem data and of the recorded answer.
struct QpRecord {
  MatX H;  ///< n×n Hessian
  VecX g;  ///< n, gradient
  MatX A;  ///< m×n constraint rows
  /**@{*/
  /// @brief Row bounds (m) and variable bounds (n), as in QpProblem.
  VecX lbA, ubA, lb, ub;
  /**@}*/
  QpStatus status = QpStatus::kInvalidInput;  ///< recorded status
  int iterations = 0;                         ///< recorded iteration count
  double objective = kNaN;                    ///< recorded objective value
  /**@{*/
  /// @brief Recorded primal solution (n) and multipliers (n, m), as in QpResult.
  VecX x, y_bounds, y_rows;
  /**@}*/
  std::vector<ActiveConstraint> active_set;  ///< recorded working set at the solution

  /// @brief Views of the owned data as a problem to solve again.
  QpProblem problem() const { return {H, g, A, lbA, ubA, lb, ub}; }
};

/// @brief Reads the next record into `record`. Returns false at end of input (only blank/comment
/// lines left); throws std::runtime_error naming the line on malformed input.
bool read_problem(std::istream& is, QpRecord& record);

}  // namespace cpwalk::qp
