#pragma once
// Plain-text dump of QP problems and solutions (format described in docs/qp.md, "Dump format").
// Written by the controller (--dump-qp) and by tests/oracle/qp_dump_tool; read back by tests and
// by tests/oracle/check_cvxopt.py.

#include <istream>
#include <ostream>
#include <vector>

#include "cpwalk/core/types.hpp"
#include "cpwalk/qp/dense_qp.hpp"

namespace cpwalk::qp {

/// Appends one record (problem + the solver's answer for it) to `os`. problem.H must be n×n.
/// Numbers are written with 17 significant digits; infinities as inf / -inf.
void write_problem(std::ostream& os, const QpProblem& problem, const QpResult& result);

/// One record read back: owned copies of the problem data and of the recorded answer.
struct QpRecord {
  MatX H;
  VecX g;
  MatX A;
  VecX lbA, ubA, lb, ub;
  QpStatus status = QpStatus::kInvalidInput;
  int iterations = 0;
  double objective = kNaN;
  VecX x, y_bounds, y_rows;
  std::vector<ActiveConstraint> active_set;

  QpProblem problem() const { return {H, g, A, lbA, ubA, lb, ub}; }
};

/// Reads the next record. Returns false at end of input (only blank/comment lines left); throws
/// std::runtime_error naming the line on malformed input.
bool read_problem(std::istream& is, QpRecord& record);

}  // namespace cpwalk::qp
