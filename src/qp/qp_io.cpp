#include "cpwalk/qp/qp_io.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cpwalk::qp {

namespace {

void put(std::ostream& os, double v) {
  if (std::isnan(v)) {
    os << "nan";
  } else if (std::isinf(v)) {
    os << (v > 0 ? "inf" : "-inf");
  } else {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    os << buf;
  }
}

template <class V>
void put_line(std::ostream& os, const char* key, const V& v, Eigen::Index count) {
  os << key;
  for (Eigen::Index i = 0; i < count; ++i) {
    os << ' ';
    put(os, v[i]);
  }
  os << '\n';
}

void put_matrix(std::ostream& os, const char* key, const CRefMatX& M, Eigen::Index rows,
                Eigen::Index cols) {
  os << key << '\n';
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      if (j) os << ' ';
      put(os, M(i, j));
    }
    os << '\n';
  }
}

struct LineReader {
  std::istream& is;
  int line_no = 0;
  std::string line;

  // Next non-empty, non-comment line; false at EOF.
  bool next() {
    while (std::getline(is, line)) {
      ++line_no;
      const auto pos = line.find_first_not_of(" \t\r");
      if (pos == std::string::npos || line[pos] == '#') continue;
      return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("qp dump line " + std::to_string(line_no) + ": " + what + " (got '" +
                             line + "')");
  }
  void need() {
    if (!next()) fail("unexpected end of input");
  }
  // Splits the current line into tokens.
  std::vector<std::string> tokens() const {
    std::istringstream ss(line);
    std::vector<std::string> t;
    std::string s;
    while (ss >> s) t.push_back(s);
    return t;
  }
};

double parse_number(const std::string& s, const LineReader& r) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);  // accepts inf, -inf, nan
  if (end == s.c_str() || *end != '\0') r.fail("bad number '" + s + "'");
  return v;
}

VecX read_vector(LineReader& r, const char* key, Eigen::Index count) {
  r.need();
  const auto t = r.tokens();
  if (t.empty() || t[0] != key) r.fail(std::string("expected '") + key + "'");
  if (static_cast<Eigen::Index>(t.size()) != count + 1)
    r.fail(std::string("expected ") + std::to_string(count) + " values after '" + key + "'");
  VecX v(count);
  for (Eigen::Index i = 0; i < count; ++i) v[i] = parse_number(t[i + 1], r);
  return v;
}

MatX read_matrix(LineReader& r, const char* key, Eigen::Index rows, Eigen::Index cols) {
  r.need();
  const auto head = r.tokens();
  if (head.size() != 1 || head[0] != key) r.fail(std::string("expected '") + key + "'");
  MatX M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    r.need();
    const auto t = r.tokens();
    if (static_cast<Eigen::Index>(t.size()) != cols)
      r.fail("expected " + std::to_string(cols) + " values in a row of " + key);
    for (Eigen::Index j = 0; j < cols; ++j) M(i, j) = parse_number(t[j], r);
  }
  return M;
}

}  // namespace

void write_problem(std::ostream& os, const QpProblem& p, const QpResult& r) {
  const Eigen::Index n = p.g.size(), m = p.A.rows();
  os << "qp " << n << ' ' << m << '\n';
  put_matrix(os, "H", p.H, n, n);
  put_line(os, "g", p.g, n);
  put_line(os, "lb", p.lb, n);
  put_line(os, "ub", p.ub, n);
  put_matrix(os, "A", p.A, m, n);
  put_line(os, "lbA", p.lbA, m);
  put_line(os, "ubA", p.ubA, m);
  os << "status " << static_cast<int>(r.status) << ' ' << to_string(r.status) << '\n';
  os << "iterations " << r.iterations << '\n';
  os << "objective ";
  put(os, r.objective);
  os << '\n';
  put_line(os, "x", r.x, std::min<Eigen::Index>(n, r.x.size()));
  put_line(os, "y_bounds", r.y_bounds, std::min<Eigen::Index>(n, r.y_bounds.size()));
  put_line(os, "y_rows", r.y_rows, std::min<Eigen::Index>(m, r.y_rows.size()));
  os << "active " << r.active_count;
  for (int k = 0; k < r.active_count && k < static_cast<int>(r.active_set.size()); ++k)
    os << ' ' << r.active_set[k].index << ' ' << (r.active_set[k].upper ? 1 : 0);
  os << "\nend\n";
}

bool read_problem(std::istream& is, QpRecord& rec) {
  LineReader r{is, 0, {}};
  if (!r.next()) return false;
  auto t = r.tokens();
  if (t.size() != 3 || t[0] != "qp") r.fail("expected 'qp <n> <m>'");
  const long n = std::strtol(t[1].c_str(), nullptr, 10);
  const long m = std::strtol(t[2].c_str(), nullptr, 10);
  if (n < 0 || m < 0) r.fail("bad sizes");
  rec.H = read_matrix(r, "H", n, n);
  rec.g = read_vector(r, "g", n);
  rec.lb = read_vector(r, "lb", n);
  rec.ub = read_vector(r, "ub", n);
  rec.A = read_matrix(r, "A", m, n);
  rec.lbA = read_vector(r, "lbA", m);
  rec.ubA = read_vector(r, "ubA", m);
  r.need();
  t = r.tokens();
  if (t.size() < 2 || t[0] != "status") r.fail("expected 'status <code> <name>'");
  rec.status = static_cast<QpStatus>(std::strtol(t[1].c_str(), nullptr, 10));
  r.need();
  t = r.tokens();
  if (t.size() != 2 || t[0] != "iterations") r.fail("expected 'iterations <k>'");
  rec.iterations = static_cast<int>(std::strtol(t[1].c_str(), nullptr, 10));
  r.need();
  t = r.tokens();
  if (t.size() != 2 || t[0] != "objective") r.fail("expected 'objective <f>'");
  rec.objective = parse_number(t[1], r);
  rec.x = read_vector(r, "x", n);
  rec.y_bounds = read_vector(r, "y_bounds", n);
  rec.y_rows = read_vector(r, "y_rows", m);
  r.need();
  t = r.tokens();
  if (t.size() < 2 || t[0] != "active") r.fail("expected 'active <count> ...'");
  const long count = std::strtol(t[1].c_str(), nullptr, 10);
  if (count < 0 || static_cast<long>(t.size()) != 2 + 2 * count) r.fail("bad active list");
  rec.active_set.clear();
  for (long k = 0; k < count; ++k)
    rec.active_set.push_back(
        {static_cast<int>(std::strtol(t[2 + 2 * k].c_str(), nullptr, 10)), t[3 + 2 * k] == "1"});
  r.need();
  if (r.tokens() != std::vector<std::string>{"end"}) r.fail("expected 'end'");
  return true;
}

}  // namespace cpwalk::qp
