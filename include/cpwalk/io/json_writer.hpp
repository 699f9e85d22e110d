#pragma once
/// @file
/// @brief A generic JSON writer over `visit_fields` structs (core/reflect.hpp): one key per field,
/// numbers with cpwalk::format_number (shortest round trip), null for a non-finite number.

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cpwalk/core/check.hpp"
#include "cpwalk/core/choice.hpp"
#include "cpwalk/core/reflect.hpp"
#include "cpwalk/core/types.hpp"

namespace cpwalk {

/// @brief `s` as a JSON string literal (quotes and backslashes escaped, control characters
/// dropped).
inline std::string json_quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}

/// @brief A number as JSON: null when not finite.
inline std::string json_number(double v) { return std::isfinite(v) ? format_number(v) : "null"; }

template <class T>
std::string json_value(const T& v);

/// @brief The fields of `s` as `"key": value` items, in visit order.
template <Visitable S>
std::vector<std::pair<std::string, std::string>> json_items(const S& s) {
  std::vector<std::pair<std::string, std::string>> items;
  S copy = s;  // visit_fields takes a mutable struct
  auto visitor = [&](const char* name, auto& member, const char*) {
    items.emplace_back(json_quoted(name), json_value(member));
  };
  visit_fields(visitor, copy);
  return items;
}

/// @brief A field value as JSON text (nested structs and lists on one line).
template <class T>
std::string json_value(const T& v) {
  if constexpr (std::is_same_v<T, double>) {
    return json_number(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    return json_quoted(v);
  } else if constexpr (ChoiceField<T>) {
    return json_quoted(v.str());
  } else if constexpr (std::is_same_v<T, Vec2>) {
    return "[" + json_number(v.x()) + ", " + json_number(v.y()) + "]";
  } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
    return "[" + json_number(v[0]) + ", " + json_number(v[1]) + ", " + json_number(v[2]) + "]";
  } else if constexpr (Visitable<T>) {
    std::string o = "{";
    for (const auto& [key, value] : json_items(v))
      o += (o.size() > 1 ? ", " : "") + key + ": " + value;
    return o + "}";
  } else if constexpr (VectorOf<T>::value) {
    std::string o = "[";
    for (std::size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + json_value(v[i]);
    return o + "]";
  } else {
    static_assert(kAlwaysFalse<T>, "json_value: no JSON form for this field type");
  }
}

/// @brief `s` as a JSON object, one field per line, followed by the `extra` number items.
template <Visitable S>
std::string json_object(const S& s, const std::vector<std::pair<std::string, double>>& extra = {}) {
  auto items = json_items(s);
  for (const auto& [key, value] : extra) items.emplace_back(json_quoted(key), json_number(value));
  std::string o = "{\n";
  for (std::size_t i = 0; i < items.size(); ++i)
    o += "  " + items[i].first + ": " + items[i].second + (i + 1 < items.size() ? ",\n" : "\n");
  return o + "}\n";
}

}  // namespace cpwalk
