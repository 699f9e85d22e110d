#pragma once
// Conversions between Python objects (numpy arrays, sequences) and Eigen, with the checks the
// binding layer owns: shapes and finiteness, each error naming the argument (ValueError).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <string_view>

#include "cpwalk/core/types.hpp"

namespace cpwalk::python {

namespace py = pybind11;

/// What a numeric argument may contain.
enum class Finite {
  kRequired,  ///< finite numbers only
  kNoNaN,     ///< ±inf allowed (bounds), NaN not
  kAny,       ///< anything (checked later by the C++ validate())
};

/// A 1-D array of `size` numbers (size < 0: any size). Throws py::value_error naming `name`.
VecX to_vector(py::handle obj, std::string_view name, Eigen::Index size, Finite finite);
/// A 2-D array of rows × cols numbers (a negative count: any). Throws py::value_error.
MatX to_matrix(py::handle obj, std::string_view name, Eigen::Index rows, Eigen::Index cols,
               Finite finite);
/// A finite scalar; throws py::value_error naming `name` (its value must already be a number).
void require_finite_value(std::string_view name, double v);

/// Copies into a new numpy array; read-only when `writeable` is false (so that writing into a
/// copy fails loudly instead of being lost).
py::array_t<double> to_numpy(const Eigen::Ref<const VecX>& v, bool writeable = true);
py::array_t<double> matrix_to_numpy(const Eigen::Ref<const MatX>& m, bool writeable = true);

/// Shortest text that reads back to v (as Python's repr of a float).
std::string format_number(double v);

}  // namespace cpwalk::python
