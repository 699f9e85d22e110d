#pragma once
/// @file
/// @brief The reflection core: what every generic reader, writer and binder of the settings
/// structs (YAML, JSON, Python, the docs' tables, the tests) knows of a struct's `visit_fields`.
///
/// A settings struct `S` declares, next to itself,
/// `template <class V> void visit_fields(V& v, S& s)` calling `v(key, field, description)` for
/// each field. Generic code then tells the kinds of field apart with these concepts.

#include <string>
#include <type_traits>
#include <vector>

namespace cpwalk {

/// @brief A visitor that collects the keys of a struct's fields, in order.
struct FieldNameCollector {
  std::vector<std::string> names;  ///< the keys, in visit order
  /** @brief Records `name`. */
  template <class T>
  void operator()(const char* name, T&, const char*) {
    names.emplace_back(name);
  }
};

/// @brief A settings struct: something `visit_fields()` knows.
template <class T>
concept Visitable = requires(FieldNameCollector& c, T& t) {
  visit_fields(c, t);
};

/// @brief Whether `T` is a std::vector, and of what.
template <class T>
struct VectorOf : std::false_type {};
/// @brief A std::vector of `E`.
template <class E>
struct VectorOf<std::vector<E>> : std::true_type {
  using Element = E;  ///< the element type
};

/// @brief std::vector<S> of a settings struct S (a YAML list of maps, a Python list of objects).
template <class T>
concept StructList = VectorOf<T>::value && Visitable<typename VectorOf<T>::Element>;

/// @brief False for every type, for `static_assert` in the last branch of an `if constexpr` chain.
template <class>
inline constexpr bool kAlwaysFalse = false;

/// @brief The keys of `S`'s fields, in visit order.
template <Visitable S>
std::vector<std::string> field_names() {
  S s{};
  FieldNameCollector c;
  visit_fields(c, s);
  return c.names;
}

}  // namespace cpwalk
