#pragma once
// Python classes for the settings structs, generated from their visit_fields() (the same
// reflection that drives YAML reading and writing): one property per field with the C++ name,
// keyword construction, to_dict / from_dict, readable repr, ==, copy and pickling. A field
// added to a struct's visit_fields() appears in Python without touching this layer.
//
// Field values in Python:
//   double, int, bool, std::uint64_t, std::string  → float, int, bool, int, str
//   Choice (core/choice.hpp)                       → str, one of its names
//   std::array<double, 3>, std::vector<Vec2>       → read-only numpy copies of shape (3,), (k, 2);
//                                                    assign any sequence / array of that shape
//   a nested settings struct                        → the object itself (a view: s.weights.x = 1
//                                                    changes s); assign an object or a dict
//   std::vector<settings struct>                    → a list of copies; assign a whole list (of
//                                                    objects or dicts)
// A dict overrides only the keys it names (like a YAML section); list elements given as dicts
// start from the element's defaults. Wrong types raise TypeError naming the field; from_dict()
// raises cpwalk.ConfigError (a ValueError) naming the key path, as the YAML reader does.

#include <pybind11/pybind11.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "arrays.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/core/choice.hpp"
#include "cpwalk/core/reflect.hpp"

namespace cpwalk::python {

namespace py = pybind11;

/// The Python class name of a bound settings struct (set by bind_settings_class).
template <class S>
std::string& class_name() {
  static std::string name;
  return name;
}

/// A value of the wrong type for a field; the caller adds the field's name.
struct FieldTypeError {
  std::string expected;
};

/// How conversion errors are reported.
enum class Errors {
  kType,    ///< TypeError "Class.field = value: expected ..." (attributes, keyword arguments)
  kConfig,  ///< cpwalk.ConfigError "path = value: expected ..." (from_dict, like the YAML reader)
};

inline std::string join_path(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

inline std::string py_repr(py::handle h) { return py::repr(h).cast<std::string>(); }

inline std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// The field `name` of type T of `s` (names come from visit_fields, so it exists).
template <class T, class S>
T& field_ref(S& s, const char* name) {
  T* p = nullptr;
  auto find = [&](const char* n, auto& member, const char*) {
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(member)>, T>)
      if (p == nullptr && std::strcmp(n, name) == 0) p = &member;
  };
  visit_fields(find, s);
  return *p;
}

template <class T>
std::string type_label() {
  if constexpr (std::is_same_v<T, double>)
    return "float";
  else if constexpr (std::is_same_v<T, bool>)
    return "bool";
  else if constexpr (std::is_same_v<T, int>)
    return "int";
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return "int >= 0";
  else if constexpr (std::is_same_v<T, std::string>)
    return "str";
  else if constexpr (ChoiceField<T>)
    return "str (" + T::names_text() + ")";
  else if constexpr (std::is_same_v<T, std::array<double, 3>>)
    return "array (3,)";
  else if constexpr (std::is_same_v<T, std::vector<Vec2>>)
    return "array (k, 2)";
  else if constexpr (StructList<T>)
    return "list[" + class_name<typename T::value_type>() + "]";
  else if constexpr (Visitable<T>)
    return class_name<T>();
  else
    static_assert(kAlwaysFalse<T>, "settings_binder: no Python type for this field type");
}

template <Visitable S>
void apply_dict(S& s, py::handle d, const std::string& path, Errors errors);

// ---------------------------------------------------------------- Python → C++

template <class T>
void from_python(py::handle h, T& out, const std::string& path, Errors errors) {
  if constexpr (std::is_same_v<T, double>) {
    py::detail::make_caster<double> c;
    if (PyBool_Check(h.ptr()) || !c.load(h, true)) throw FieldTypeError{"a number"};
    out = py::detail::cast_op<double>(c);
  } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>) {
    py::detail::make_caster<T> c;
    const bool integral = PyLong_Check(h.ptr()) || PyIndex_Check(h.ptr());
    if (PyBool_Check(h.ptr()) || !integral || !c.load(h, true)) {
      PyErr_Clear();
      throw FieldTypeError{std::is_same_v<T, int> ? "an integer (32-bit)"
                                                  : "an integer in [0, 2^64)"};
    }
    out = py::detail::cast_op<T>(c);
  } else if constexpr (std::is_same_v<T, bool>) {
    py::detail::make_caster<bool> c;
    if (!c.load(h, false)) throw FieldTypeError{"True or False"};
    out = py::detail::cast_op<bool>(c);
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!PyUnicode_Check(h.ptr())) throw FieldTypeError{"a string"};
    out = h.cast<std::string>();
  } else if constexpr (ChoiceField<T>) {
    if (!PyUnicode_Check(h.ptr()) || !T::allowed(h.cast<std::string>()))
      throw FieldTypeError{"one of " + T::names_text()};
    out = h.cast<std::string>();
  } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
    const VecX v = to_vector(h, path, 3, Finite::kAny);
    for (int i = 0; i < 3; ++i) out[i] = v(i);
  } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
    const MatX m = to_matrix(h, path, -1, 2, Finite::kAny);
    std::vector<Vec2> points;
    for (Eigen::Index i = 0; i < m.rows(); ++i) points.emplace_back(m(i, 0), m(i, 1));
    out = std::move(points);
  } else if constexpr (StructList<T>) {
    using E = typename T::value_type;
    if (!PyList_Check(h.ptr()) && !PyTuple_Check(h.ptr()))
      throw FieldTypeError{"a list of " + class_name<E>() + " objects or dicts"};
    T items;
    std::size_t i = 0;
    for (py::handle e : py::reinterpret_borrow<py::sequence>(h)) {
      const std::string p = path + "[" + std::to_string(i++) + "]";
      E item{};
      if (py::isinstance<E>(e)) {
        item = e.cast<E>();
      } else if (PyDict_Check(e.ptr())) {
        apply_dict(item, e, p, errors);
      } else {
        const std::string msg =
            p + " = " + py_repr(e) + ": expected a " + class_name<E>() + " or a dict of its fields";
        if (errors == Errors::kConfig) throw ConfigError(msg);
        throw py::type_error(msg);
      }
      items.push_back(std::move(item));
    }
    out = std::move(items);
  } else if constexpr (Visitable<T>) {
    if (py::isinstance<T>(h)) {
      out = h.cast<T>();
    } else if (PyDict_Check(h.ptr())) {
      T copy = out;  // a dict overrides the keys it names
      apply_dict(copy, h, path, errors);
      out = std::move(copy);
    } else {
      throw FieldTypeError{"a " + class_name<T>() + " or a dict of its fields"};
    }
  } else {
    static_assert(kAlwaysFalse<T>, "settings_binder: no conversion for this field type");
  }
}

/// Sets one field, turning conversion failures into the requested Python exception.
template <class T>
void set_field(T& member, py::handle value, const std::string& path, Errors errors) {
  try {
    from_python(value, member, path, errors);
  } catch (const FieldTypeError& e) {
    const std::string msg = path + " = " + py_repr(value) + ": expected " + e.expected;
    if (errors == Errors::kConfig) throw ConfigError(msg);
    throw py::type_error(msg);
  } catch (const py::cast_error&) {
    const std::string msg = path + " = " + py_repr(value) + ": expected " + type_label<T>();
    if (errors == Errors::kConfig) throw ConfigError(msg);
    throw py::type_error(msg);
  } catch (const py::value_error& e) {  // an array of the wrong shape (message names `path`)
    if (errors == Errors::kConfig) throw ConfigError(e.what());
    throw;
  }
}

template <Visitable S>
void apply_dict(S& s, py::handle d, const std::string& path, Errors errors) {
  const std::vector<std::string> known = field_names<S>();
  for (auto item : py::reinterpret_borrow<py::dict>(d)) {
    if (!PyUnicode_Check(item.first.ptr())) {
      const std::string msg = (path.empty() ? std::string("(top level)") : path) +
                              ": a key must be a field name (str), not " + py_repr(item.first);
      if (errors == Errors::kConfig) throw ConfigError(msg);
      throw py::type_error(msg);
    }
    const std::string key = item.first.cast<std::string>();
    bool found = false;
    auto visitor = [&](const char* name, auto& member, const char*) {
      if (found || key != name) return;
      found = true;
      set_field(member, item.second, join_path(path, key), errors);
    };
    visit_fields(visitor, s);
    if (!found) {
      const std::string msg =
          join_path(path, key) + ": unknown key (expected one of: " + join_names(known) + ")";
      if (errors == Errors::kConfig) throw ConfigError(msg);
      throw py::type_error(msg);
    }
  }
}

// ---------------------------------------------------------------- C++ → Python

/// Attribute value (nested structs are handled by the getter, as views).
template <class T>
py::object to_python(const T& v) {
  if constexpr (std::is_same_v<T, std::array<double, 3>>) {
    return to_numpy(VecX(Eigen::Map<const Vec3>(v.data())), false);
  } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
    MatX m(static_cast<Eigen::Index>(v.size()), 2);
    for (std::size_t i = 0; i < v.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = v[i];
    return matrix_to_numpy(m, false);
  } else if constexpr (StructList<T>) {
    py::list l;
    for (const auto& e : v) l.append(py::cast(e));
    return l;
  } else if constexpr (ChoiceField<T>) {
    return py::cast(v.str());
  } else {
    return py::cast(v);
  }
}

/// Plain Python data (dicts, lists, numbers, strings): what to_dict() returns.
template <class T>
py::object to_plain(const T& v);

template <Visitable S>
py::dict struct_to_dict(const S& s) {
  py::dict d;
  S copy = s;  // visit_fields takes a mutable struct
  auto visitor = [&](const char* name, auto& member, const char*) {
    d[py::str(name)] = to_plain(member);
  };
  visit_fields(visitor, copy);
  return d;
}

template <class T>
py::object to_plain(const T& v) {
  if constexpr (std::is_same_v<T, std::array<double, 3>>) {
    return py::cast(std::vector<double>(v.begin(), v.end()));
  } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
    py::list out;
    for (const Vec2& p : v) {
      py::list pt;
      pt.append(p.x());
      pt.append(p.y());
      out.append(pt);
    }
    return out;
  } else if constexpr (StructList<T>) {
    py::list l;
    for (const auto& e : v) l.append(struct_to_dict(e));
    return l;
  } else if constexpr (Visitable<T>) {
    return struct_to_dict(v);
  } else if constexpr (ChoiceField<T>) {
    return py::cast(v.str());
  } else {
    return py::cast(v);
  }
}

template <Visitable S>
std::string struct_repr(const S& s);

template <class T>
std::string value_repr(const T& v) {
  if constexpr (StructList<T>) {
    std::string r = "[";
    for (std::size_t i = 0; i < v.size(); ++i) r += (i ? ", " : "") + struct_repr(v[i]);
    return r + "]";
  } else if constexpr (Visitable<T>) {
    return struct_repr(v);
  } else {
    return py_repr(to_plain(v));
  }
}

template <Visitable S>
std::string struct_repr(const S& s) {
  std::string r = class_name<S>() + "(";
  bool first = true;
  S copy = s;
  auto visitor = [&](const char* name, auto& member, const char*) {
    r += (first ? "" : ", ") + std::string(name) + "=" + value_repr(member);
    first = false;
  };
  visit_fields(visitor, copy);
  return r + ")";
}

// ---------------------------------------------------------------- the class

template <Visitable S>
py::class_<S> bind_settings_class(py::handle scope, const char* name, const std::string& summary);

/// A nested settings struct that has no Python class yet gets one, named after its C++ type
/// (cpwalk::CompensatorSettings → CompensatorSettings), so that a struct newly added to a
/// visit_fields() is usable from Python without touching the bindings.
template <Visitable T>
void ensure_bound(py::handle scope, const char* doc) {
  if (py::detail::get_type_info(typeid(T)) != nullptr) return;
  std::string name = py::type_id<T>();
  const auto colon = name.rfind("::");
  if (colon != std::string::npos) name = name.substr(colon + 2);
  class_name<T>() = name;
  bind_settings_class<T>(scope, class_name<T>().c_str(), doc);
}

/// ensure_bound() for every nested struct type of S (before S's docstring names them).
template <Visitable S>
void bind_nested(py::handle scope) {
  S proto{};
  auto visitor = [&](const char*, auto& member, const char* doc) {
    using T = std::remove_cvref_t<decltype(member)>;
    if constexpr (Visitable<T>)
      ensure_bound<T>(scope, doc);
    else if constexpr (StructList<T>)
      ensure_bound<typename T::value_type>(scope, doc);
  };
  visit_fields(visitor, proto);
}

template <Visitable S>
struct PropertyBinder {
  py::class_<S>& cls;
  template <class T>
  void operator()(const char* name, T&, const char* doc) {
    const std::string pdoc = type_label<T>() + ": " + doc;
    auto setter = [name](S& s, py::handle value) {
      set_field(field_ref<T>(s, name), value, class_name<S>() + "." + name, Errors::kType);
    };
    if constexpr (Visitable<T>) {
      auto getter = [name](py::object self) {
        T& member = field_ref<T>(self.cast<S&>(), name);
        return py::cast(&member, py::return_value_policy::reference_internal, self);
      };
      cls.def_property(name, getter, setter, pdoc.c_str());
    } else {
      auto getter = [name](S& s) { return to_python(field_ref<T>(s, name)); };
      cls.def_property(name, getter, setter, pdoc.c_str());
    }
  }
};

/// Class docstring: the summary and one line per field with its type, default and meaning.
template <Visitable S>
std::string class_doc(const std::string& summary) {
  std::string doc = summary + "\n\nFields (keyword arguments of the constructor):\n";
  S proto{};
  auto visitor = [&](const char* name, auto& member, const char* d) {
    using T = std::remove_cvref_t<decltype(member)>;
    doc += "    " + std::string(name) + " (" + type_label<T>();
    if constexpr (!Visitable<T>) doc += ", default " + value_repr(member);
    doc += "): " + std::string(d) + "\n";
  };
  visit_fields(visitor, proto);
  return doc;
}

/// {field: (allowed names)} of the Choice fields (core/choice.hpp) of `s`.
template <Visitable S>
py::dict choices_of(S& s) {
  py::dict choices;
  auto visitor = [&](const char* field, auto& member, const char*) {
    using T = std::remove_cvref_t<decltype(member)>;
    if constexpr (ChoiceField<T>) {
      py::list l;
      for (std::string_view n : T::names()) l.append(py::str(n.data(), n.size()));
      choices[py::str(field)] = py::tuple(l);
    }
  };
  visit_fields(visitor, s);
  return choices;
}

template <Visitable S>
py::class_<S> bind_settings_class(py::handle scope, const char* name, const std::string& summary) {
  class_name<S>() = name;
  bind_nested<S>(scope);
  const std::string doc = class_doc<S>(summary);
  py::class_<S> cls(scope, class_name<S>().c_str(), doc.c_str());
  cls.def(py::init([](py::kwargs kwargs) {
            S s{};
            apply_dict(s, kwargs, class_name<S>(), Errors::kType);
            return s;
          }),
          "Defaults, overridden by keyword arguments (one per field; a dict for a nested "
          "struct overrides the keys it names).");
  S proto{};
  PropertyBinder<S> binder{cls};
  visit_fields(binder, proto);
  std::vector<std::string> names = field_names<S>();
  cls.attr("fields") = py::tuple(py::cast(names));
  cls.attr("choices") = choices_of(proto);
  cls.def("__repr__", [](const S& s) { return struct_repr(s); });
  cls.def("__eq__", [](const S& a, py::handle b) -> py::object {
    if (!py::isinstance<S>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
    return py::bool_(a == b.cast<const S&>());
  });
  cls.attr("__hash__") = py::none();
  cls.def(
      "to_dict", [](const S& s) { return struct_to_dict(s); },
      "Every field as plain Python data (nested dicts and lists), defaults included.");
  cls.def_static(
      "from_dict",
      [](py::dict d) {
        S s{};
        apply_dict(s, d, "", Errors::kConfig);
        return s;
      },
      py::arg("d"),
      "Defaults overridden by the keys of `d` (nested dicts for nested structs). Unknown keys "
      "and wrong types raise cpwalk.ConfigError naming the key path. Does not validate().");
  cls.def(
      "copy", [](const S& s) { return s; }, "A deep copy.");
  cls.def("__copy__", [](const S& s) { return s; });
  cls.def(
      "__deepcopy__", [](const S& s, py::handle) { return s; }, py::arg("memo"));
  cls.def(py::pickle([](const S& s) { return struct_to_dict(s); },
                     [](py::dict d) {
                       S s{};
                       apply_dict(s, d, "", Errors::kConfig);
                       return s;
                     }));
  if constexpr (requires(const S& s) { s.validate(); })
    cls.def(
        "validate", [](const S& s) { s.validate(); },
        "Raises cpwalk.ConfigError (a ValueError) naming the first bad field; None when the "
        "settings are usable.");
  return cls;
}

}  // namespace cpwalk::python
