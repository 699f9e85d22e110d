#include "arrays.hpp"

#include <charconv>
#include <cmath>
#include <string>

namespace cpwalk::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    if (d) s += ", ";
    s += std::to_string(a.shape(d));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

std::string type_name(py::handle obj) {
  return py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>();
}

Array as_array(py::handle obj, std::string_view name, std::string_view expected) {
  if (obj.is_none() || PyUnicode_Check(obj.ptr()) || PyBytes_Check(obj.ptr()))
    throw py::value_error(std::string(name) + ": expected " + std::string(expected) + ", got " +
                          type_name(obj));
  Array a = Array::ensure(obj);
  if (!a)
    throw py::value_error(std::string(name) + ": expected " + std::string(expected) + ", got " +
                          type_name(obj) + " that is not convertible to an array of numbers");
  return a;
}

void check_values(const double* v, Eigen::Index count, Eigen::Index cols, std::string_view name,
                  bool matrix, Finite finite) {
  if (finite == Finite::kAny) return;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double x = v[k];
    const bool bad = finite == Finite::kRequired ? !std::isfinite(x) : std::isnan(x);
    if (!bad) continue;
    std::string where = std::string(name) + "[";
    if (matrix)
      where += std::to_string(k / cols) + ", " + std::to_string(k % cols);
    else
      where += std::to_string(k);
    where += "] = " + format_number(x) + ": expected ";
    where += finite == Finite::kRequired ? "a finite number" : "a number or +-inf, not NaN";
    throw py::value_error(where);
  }
}

}  // namespace

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // as Python: 0.0, not 0
  return s;
}

void require_finite_value(std::string_view name, double v) {
  if (!std::isfinite(v))
    throw py::value_error(std::string(name) + " = " + format_number(v) +
                          ": expected a finite number");
}

VecX to_vector(py::handle obj, std::string_view name, Eigen::Index size, Finite finite) {
  const std::string expected =
      size >= 0 ? "a 1-D array of " + std::to_string(size) + " numbers" : "a 1-D array of numbers";
  Array a = as_array(obj, name, expected);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size))
    throw py::value_error(std::string(name) + ": expected " + expected + ", got shape " +
                          shape_of(a));
  const Eigen::Index n = a.shape(0);
  check_values(a.data(), n, 1, name, false, finite);
  return Eigen::Map<const VecX>(a.data(), n);
}

MatX to_matrix(py::handle obj, std::string_view name, Eigen::Index rows, Eigen::Index cols,
               Finite finite) {
  auto dim = [](Eigen::Index d) { return d >= 0 ? std::to_string(d) : std::string("k"); };
  const std::string expected = "a 2-D array of shape (" + dim(rows) + ", " + dim(cols) + ")";
  Array a = as_array(obj, name, expected);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols))
    throw py::value_error(std::string(name) + ": expected " + expected + ", got shape " +
                          shape_of(a));
  const Eigen::Index r = a.shape(0), c = a.shape(1);
  check_values(a.data(), r * c, c, name, true, finite);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(a.data(), r, c);
}

py::array_t<double> to_numpy(const Eigen::Ref<const VecX>& v, bool writeable) {
  py::array_t<double> a(v.size());
  auto w = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = v(i);
  if (!writeable) a.attr("flags").attr("writeable") = false;
  return a;
}

py::array_t<double> matrix_to_numpy(const Eigen::Ref<const MatX>& m, bool writeable) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  if (!writeable) a.attr("flags").attr("writeable") = false;
  return a;
}

}  // namespace cpwalk::python
