#pragma once
/// @file
/// @brief Validation helpers used at construction / configuration time only.
///
/// Each throws std::invalid_argument (as a ConfigError) with a message that names the field, the
/// bad value and what was expected.

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief Error raised for a bad setting or input at configuration time.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// @brief The shortest text that reads back to `v` ("0.04", not "0.040000000000000001"; "inf",
/// "-inf", "nan"): the one number formatter of error messages and of the YAML and JSON writers.
inline std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// @brief Throws ConfigError with the message "FIELD = VALUE: expected EXPECTED".
[[noreturn]] inline void fail_field(std::string_view field, std::string_view value,
                                    std::string_view expected) {
  std::string msg;
  msg.append(field).append(" = ").append(value).append(": expected ").append(expected);
  throw ConfigError(msg);
}

/// @brief Throws ConfigError naming `field` unless `v` is finite.
inline void require_finite(std::string_view field, double v) {
  if (!std::isfinite(v)) fail_field(field, format_number(v), "a finite number");
}

/// @brief Throws ConfigError naming `field` unless `v` is finite and > 0.
inline void require_positive(std::string_view field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) fail_field(field, format_number(v), "a finite number > 0");
}

/// @brief Throws ConfigError naming `field` unless `v` is finite and >= 0.
inline void require_nonnegative(std::string_view field, double v) {
  if (!std::isfinite(v) || !(v >= 0.0)) fail_field(field, format_number(v), "a finite number >= 0");
}

/// @brief Throws ConfigError naming `field` unless `v` is finite and in [lo, hi].
inline void require_range(std::string_view field, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi)
    fail_field(field, format_number(v),
               "a number in [" + format_number(lo) + ", " + format_number(hi) + "]");
}

/// @brief Throws ConfigError naming `field` unless the integer `v` is in [lo, hi].
inline void require_int_range(std::string_view field, int v, int lo, int hi) {
  if (v < lo || v > hi)
    fail_field(field, std::to_string(v),
               "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

/// @brief Runs `check()`, re-throwing its ConfigError with `prefix` before the message (a
/// section's key path: "controller." + "step_duration = ...").
template <class F>
void with_prefix(std::string_view prefix, F&& check) {
  try {
    check();
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(prefix) + e.what());
  }
}

}  // namespace cpwalk
