#pragma once
/// @file
/// @brief A setting whose value is one of a fixed list of names (MuJoCo's integrator, ...).
///
/// The list is the one definition of the allowed values: the YAML reader rejects any other name
/// with a message listing them, the settings reference (docs/scenarios.md) shows them, the
/// Python binding checks them, `validate()` checks a value set in code, and the settings tests
/// try each. A field is declared with a names struct,
///
///     struct IntegratorNames {
///       static constexpr std::array<std::string_view, 2> kNames{"implicit", "Euler"};
///     };
///     Choice<IntegratorNames> integrator{"implicit"};
///
/// and compares with a name (`integrator == "Euler"`).

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cpwalk/core/check.hpp"

namespace cpwalk {

/// @brief A name from `Names::kNames` (a `static constexpr` array of `std::string_view`).
/// Assigning another name is allowed (a settings struct is plain data); `validate()` and the
/// readers reject it.
template <class Names>
class Choice {
 public:
  /** @brief The first allowed name. */
  Choice() : value_(Names::kNames[0]) {}
  /** @brief `name`, checked by check(), not here. */
  explicit Choice(std::string_view name) : value_(name) {}
  /** @brief Sets `name` (checked by check()). */
  Choice& operator=(std::string_view name) {
    value_ = name;
    return *this;
  }

  /** @brief The allowed names, in the order of `Names::kNames`. */
  static constexpr std::span<const std::string_view> names() { return Names::kNames; }
  /** @brief The allowed names as prose: "a, b or c". */
  static std::string names_text() {
    std::string s;
    const auto n = names().size();
    for (std::size_t i = 0; i < n; ++i)
      s.append(i == 0 ? "" : (i + 1 == n ? " or " : ", ")).append(names()[i]);
    return s;
  }
  /** @brief The allowed names as strings (a command-line option's check). */
  static std::vector<std::string> name_list() { return {names().begin(), names().end()}; }
  /** @brief Whether `name` is one of the allowed names. */
  static bool allowed(std::string_view name) {
    for (std::string_view n : names())
      if (n == name) return true;
    return false;
  }

  /** @brief The name. */
  const std::string& str() const { return value_; }
  /** @brief Whether the name is one of the allowed ones. */
  bool valid() const { return allowed(value_); }
  /** @brief Throws ConfigError naming `field`, the value and the allowed names unless valid(). */
  void check(std::string_view field) const {
    if (!valid()) fail_field(field, "\"" + value_ + "\"", "one of " + names_text());
  }
  /** @brief Whether the name is `name`. */
  bool operator==(std::string_view name) const { return value_ == name; }
  /** @brief Whether the two names are the same. */
  bool operator==(const Choice& o) const { return value_ == o.value_; }

 private:
  std::string value_;
};

/// @brief Whether `T` is a Choice.
template <class T>
struct IsChoiceType : std::false_type {};
/// @brief A Choice of `Names`.
template <class Names>
struct IsChoiceType<Choice<Names>> : std::true_type {};
/// @brief A Choice field (a name from a fixed list).
template <class T>
concept ChoiceField = IsChoiceType<T>::value;

}  // namespace cpwalk
