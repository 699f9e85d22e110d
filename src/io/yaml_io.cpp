// YAML reading / writing of the settings structs through their visit_fields() (io/yaml_io.hpp).
// yaml-cpp stays inside this file.

#include "cpwalk/io/yaml_io.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cpwalk/core/check.hpp"
#include "cpwalk/core/choice.hpp"
#include "cpwalk/core/reflect.hpp"

namespace cpwalk {
namespace {

// ---------------------------------------------------------------- numbers as text

/// Shortest text that reads back bit-exactly; YAML spellings for the non-finite values.
std::string format_double(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return format_number(v);
}

std::optional<double> parse_double(std::string_view s) {
  static constexpr std::string_view kPosInf[] = {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"};
  static constexpr std::string_view kNegInf[] = {"-.inf", "-.Inf", "-.INF"};
  static constexpr std::string_view kNaN[] = {".nan", ".NaN", ".NAN"};
  for (auto w : kPosInf)
    if (s == w) return std::numeric_limits<double>::infinity();
  for (auto w : kNegInf)
    if (s == w) return -std::numeric_limits<double>::infinity();
  for (auto w : kNaN)
    if (s == w) return std::numeric_limits<double>::quiet_NaN();
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return std::nullopt;
  }
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

template <class I>
std::optional<I> parse_integer(std::string_view s) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return std::nullopt;
  }
  I v{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<bool> parse_bool(std::string_view s) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  return std::nullopt;
}

// ---------------------------------------------------------------- messages

struct Context {
  std::string source;  ///< file name (or the caller's source name) for messages
};

std::string location(const Context& cx, const YAML::Mark& m) {
  if (m.is_null() || m.line < 0) return cx.source;
  return cx.source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

/// A null value (`key:` with nothing) has a meaningless mark: point at its key instead.
YAML::Mark mark_of(const YAML::Node& value, const YAML::Node& key) {
  return value.IsNull() ? key.Mark() : value.Mark();
}

std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined node";
  }
}

/// A scalar written without quotes or an explicit !!str tag.
bool is_plain(const YAML::Node& n) {
  return n.IsScalar() && n.Tag() != "!" && n.Tag() != "tag:yaml.org,2002:str";
}

/// Length of the valid UTF-8 sequence (RFC 3629: no overlong forms, no surrogates, at most
/// U+10FFFF) that starts at s[i], or 0 when the byte there does not start one.
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = at(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // range of the second byte
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    if (c == 0xe0) lo = 0xa0;
    if (c == 0xed) hi = 0x9f;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    if (c == 0xf0) lo = 0x90;
    if (c == 0xf4) hi = 0x8f;
  } else {
    return 0;
  }
  if (i + n > s.size() || at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (at(i + k) < 0x80 || at(i + k) > 0xbf) return 0;
  return n;
}

bool valid_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_sequence(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

/// `s` for a message: control bytes (below 0x20, and 0x7f) and bytes that are not part of valid
/// UTF-8 become \xNN (a newline \n), so that a message is printable text whatever the file holds
/// (a NUL would end ConfigError::what(), docs/robustness.md F2). With `quoted`, '"' and '\\' are
/// escaped too.
std::string escaped(std::string_view s, bool quoted) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string q;
  q.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = utf8_sequence(s, i);
    if (c == '\n') {
      q += "\\n";
    } else if (n == 0 || c < 0x20 || c == 0x7f) {
      q += "\\x";
      q += kHex[c >> 4];
      q += kHex[c & 0xf];
    } else {
      if (quoted && (c == '"' || c == '\\')) q += '\\';
      q.append(s.substr(i, n));
      i += n;
      continue;
    }
    ++i;
  }
  return q;
}

std::string quote_text(std::string_view s) { return "\"" + escaped(s, true) + "\""; }

/// The value as shown in a message: numbers as written, other scalars quoted, collections in
/// flow style (shortened).
std::string show(const YAML::Node& n) {
  if (n.IsNull()) return "null";
  if (n.IsScalar()) {
    if (is_plain(n) && parse_double(n.Scalar())) return n.Scalar();
    return quote_text(n.Scalar());
  }
  YAML::Emitter e;
  e << YAML::Flow << n;
  std::string s = e.good() ? escaped(e.c_str(), false) : kind_of(n);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

[[noreturn]] void fail_type(const Context& cx, const YAML::Node& value, const YAML::Node& key,
                            const std::string& path, std::string_view expected) {
  throw ConfigError(location(cx, mark_of(value, key)) + ": " + path + " = " + show(value) +
                    ": expected " + std::string(expected));
}

std::string join_path(const std::string& prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : prefix + "." + std::string(name);
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

// ---------------------------------------------------------------- reading

template <class T>
void read_value(const Context& cx, const YAML::Node& n, const YAML::Node& key,
                const std::string& path, T& out);

double read_double(const Context& cx, const YAML::Node& n, const YAML::Node& key,
                   const std::string& path) {
  if (is_plain(n))
    if (auto v = parse_double(n.Scalar())) return *v;
  fail_type(cx, n, key, path, "a number");
}

template <Visitable S>
void read_struct(const Context& cx, const YAML::Node& n, const YAML::Node& key,
                 const std::string& path, S& s);

template <class T>
void read_value(const Context& cx, const YAML::Node& n, const YAML::Node& key,
                const std::string& path, T& out) {
  if constexpr (std::is_same_v<T, double>) {
    out = read_double(cx, n, key, path);
  } else if constexpr (std::is_same_v<T, bool>) {
    std::optional<bool> v;
    if (is_plain(n)) v = parse_bool(n.Scalar());
    if (!v) fail_type(cx, n, key, path, "true or false");
    out = *v;
  } else if constexpr (std::is_same_v<T, int>) {
    std::optional<int> v;
    if (is_plain(n)) v = parse_integer<int>(n.Scalar());
    if (!v) fail_type(cx, n, key, path, "an integer");
    out = *v;
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    std::optional<std::uint64_t> v;
    if (is_plain(n) && !n.Scalar().starts_with('-')) v = parse_integer<std::uint64_t>(n.Scalar());
    if (!v) fail_type(cx, n, key, path, "an integer in [0, 2^64)");
    out = *v;
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!n.IsScalar()) fail_type(cx, n, key, path, "a string");
    // to_yaml() could not write it back (yaml-cpp's emitter replaces invalid bytes by U+FFFD):
    // parse(to_yaml(s)) == s holds only for valid UTF-8 (docs/robustness.md F3).
    if (!valid_utf8(n.Scalar()))
      fail_type(cx, n, key, path, "a string of valid UTF-8 (the bytes shown as \\xNN are not)");
    out = n.Scalar();
  } else if constexpr (ChoiceField<T>) {
    if (!n.IsScalar() || !T::allowed(n.Scalar()))
      fail_type(cx, n, key, path, "one of " + T::names_text());
    out = n.Scalar();
  } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
    if (!n.IsSequence() || n.size() != 3)
      fail_type(cx, n, key, path, "a list of 3 numbers [x, y, z]");
    for (std::size_t i = 0; i < 3; ++i)
      out[i] = read_double(cx, n[i], n, path + "[" + std::to_string(i) + "]");
  } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
    if (!n.IsSequence()) fail_type(cx, n, key, path, "a list of points [x, y]");
    std::vector<Vec2> points;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      const YAML::Node& e = n[i];
      if (!e.IsSequence() || e.size() != 2) fail_type(cx, e, n, p, "a point [x, y]");
      points.emplace_back(read_double(cx, e[0], e, p + "[0]"), read_double(cx, e[1], e, p + "[1]"));
    }
    out = std::move(points);
  } else if constexpr (StructList<T>) {
    if (!n.IsSequence()) fail_type(cx, n, key, path, "a list of maps ([] for none)");
    T items;
    for (std::size_t i = 0; i < n.size(); ++i) {
      typename T::value_type item{};
      read_struct(cx, n[i], n, path + "[" + std::to_string(i) + "]", item);
      items.push_back(std::move(item));
    }
    out = std::move(items);
  } else if constexpr (Visitable<T>) {
    read_struct(cx, n, key, path, out);
  } else {
    static_assert(kAlwaysFalse<T>, "yaml_io: no YAML reader for this field type");
  }
}

/// Reads the keys present in a map into the struct's fields.
struct FieldReader {
  const Context& cx;
  const YAML::Node& map;
  const std::string& path;
  template <class T>
  void operator()(const char* name, T& member, const char*) {
    for (auto it = map.begin(); it != map.end(); ++it)
      if (it->first.Scalar() == name) {
        read_value(cx, it->second, it->first, join_path(path, name), member);
        return;
      }
  }
};

template <Visitable S>
void read_struct(const Context& cx, const YAML::Node& n, const YAML::Node& key,
                 const std::string& path, S& s) {
  FieldNameCollector known;
  visit_fields(known, s);
  if (!n.IsMap())
    fail_type(cx, n, key, path.empty() ? "(top level)" : path,
              "a map with keys among: " + join_names(known.names));
  std::set<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node k = it->first;  // a copy: it->first is a temporary
    if (!k.IsScalar())
      throw ConfigError(location(cx, k.Mark()) + ": " + (path.empty() ? "(top level)" : path) +
                        ": a key must be a name, not " + kind_of(k));
    const std::string kp = join_path(path, escaped(k.Scalar(), false));
    if (std::find(known.names.begin(), known.names.end(), k.Scalar()) == known.names.end())
      throw ConfigError(location(cx, k.Mark()) + ": " + kp +
                        ": unknown key (expected one of: " + join_names(known.names) + ")");
    if (!seen.insert(k.Scalar()).second)
      throw ConfigError(location(cx, k.Mark()) + ": " + kp + ": duplicate key");
  }
  FieldReader reader{cx, n, path};
  visit_fields(reader, s);
}

/// Counts documents without building nodes; records where each starts.
class DocumentCounter : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& m) override { starts.push_back(m); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

bool same_place(const YAML::Mark& a, const YAML::Mark& b) {
  return a.pos == b.pos && a.line == b.line && a.column == b.column;
}

YAML::Node load_document(std::string_view text, const Context& cx) {
  // Not YAML::LoadAll: yaml-cpp 0.7 loops forever, allocating, when a ',' stands where a
  // document's root node is expected (",", "--- ,", "[a]\n,"; upstream jbeder/yaml-cpp#1040,
  // docs/robustness.md F1): the parser then reports document after document at the same place
  // without consuming the ','. The documents are counted first with a parser that builds
  // nothing, for at most 3 documents, and a document that starts where the previous one did is
  // that error; a single document is then loaded.
  constexpr int kMaxCounted = 3;
  YAML::Node root;
  try {
    std::istringstream in{std::string(text)};
    YAML::Parser parser(in);
    DocumentCounter counter;
    int docs = 0;
    while (docs < kMaxCounted && parser.HandleNextDocument(counter)) {
      ++docs;
      const auto& st = counter.starts;
      if (st.size() >= 2 && same_place(st[st.size() - 1], st[st.size() - 2]))
        throw ConfigError(location(cx, st.back()) +
                          ": malformed YAML: unexpected ',' (a node or a document was expected)");
    }
    if (docs == 0)
      throw ConfigError(cx.source +
                        ": empty document (expected a map of settings at the top level)");
    if (docs > 1)
      throw ConfigError(cx.source + ": " + (docs >= kMaxCounted ? "3 or more" : "2") +
                        " YAML documents (expected a single one)");
    root = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    throw ConfigError(location(cx, e.mark) + ": malformed YAML: " + escaped(e.msg, false));
  } catch (const YAML::Exception& e) {
    throw ConfigError(cx.source + ": malformed YAML: " + escaped(e.what(), false));
  }
  if (root.IsNull())
    throw ConfigError(cx.source + ": empty document (expected a map of settings at the top level)");
  if (!root.IsMap())
    throw ConfigError(location(cx, root.Mark()) +
                      ": expected a map of settings at the top level, got " + kind_of(root) + " (" +
                      show(root) + ")");
  return root;
}

/// Reads a whole file into T (keys named `root_path.key` in messages when root_path is given),
/// then validates it.
template <class T, class Validate>
T parse_settings(std::string_view yaml, std::string_view source_name, Validate validate,
                 const std::string& root_path = "", T s = T{}) {
  const Context cx{std::string(source_name)};
  const YAML::Node root = load_document(yaml, cx);
  try {
    read_struct(cx, root, root, root_path, s);
  } catch (const YAML::Exception& e) {  // not expected: the reader checks node kinds first
    throw ConfigError(cx.source + ": " + e.what());
  }
  try {
    validate(s);
  } catch (const ConfigError& e) {
    throw ConfigError(cx.source + ": " + e.what());
  }
  return s;
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path + ": cannot read the file (it is a directory)");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ConfigError(path + ": cannot open the file (" + std::strerror(errno) + ")");
  std::ostringstream os;
  os << f.rdbuf();
  if (f.bad()) throw ConfigError(path + ": cannot read the file (" + std::strerror(errno) + ")");
  return os.str();
}

// ---------------------------------------------------------------- writing

template <class T>
constexpr bool is_leaf() {
  return !Visitable<T> && !StructList<T>;
}

template <class T>
void write_value(YAML::Emitter& out, const T& v, bool flow);

/// Writes one field per key. Block maps carry the field's doc as a trailing comment.
struct FieldWriter {
  YAML::Emitter& out;
  bool flow;
  bool comments;
  template <class T>
  void operator()(const char* name, T& member, const char* doc) {
    out << YAML::Key << name << YAML::Value;
    write_value(out, member, flow);
    if constexpr (is_leaf<T>())
      if (comments && !flow && doc != nullptr && *doc != '\0') out << YAML::Comment(doc);
  }
};

template <class T>
void write_value(YAML::Emitter& out, const T& v, bool flow) {
  if constexpr (std::is_same_v<T, double>) {
    out << format_double(v);
  } else if constexpr (std::is_same_v<T, bool>) {
    out << (v ? "true" : "false");
  } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>) {
    out << std::to_string(v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    out << YAML::DoubleQuoted << v;
  } else if constexpr (ChoiceField<T>) {
    out << YAML::DoubleQuoted << v.str();
  } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
    out << YAML::Flow << YAML::BeginSeq;
    for (double x : v) out << format_double(x);
    out << YAML::EndSeq;
  } else if constexpr (std::is_same_v<T, std::vector<Vec2>>) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const Vec2& p : v)
      out << YAML::Flow << YAML::BeginSeq << format_double(p.x()) << format_double(p.y())
          << YAML::EndSeq;
    out << YAML::EndSeq;
  } else if constexpr (StructList<T>) {
    if (v.empty() || flow) out << YAML::Flow;
    out << YAML::BeginSeq;
    for (const auto& item : v) write_value(out, item, true);
    out << YAML::EndSeq;
  } else if constexpr (Visitable<T>) {
    T copy = v;  // visit_fields takes a mutable struct
    if (flow) out << YAML::Flow;
    out << YAML::BeginMap;
    FieldWriter w{out, flow, true};
    visit_fields(w, copy);
    out << YAML::EndMap;
  } else {
    static_assert(kAlwaysFalse<T>, "yaml_io: no YAML writer for this field type");
  }
}

template <class T>
std::string emit(const T& s) {
  YAML::Emitter out;
  out.SetIndent(2);
  write_value(out, s, false);
  if (!out.good()) throw ConfigError(std::string("to_yaml: ") + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f)
    throw ConfigError(path + ": cannot open the file for writing (" + std::strerror(errno) + ")");
  f << text;
  f.flush();
  if (!f) throw ConfigError(path + ": cannot write the file (" + std::strerror(errno) + ")");
}

// ---------------------------------------------------------------- reference table

struct ReferenceRow {
  std::string path, type, unit, default_value, meaning;
};

template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, double>)
    return "number";
  else if constexpr (std::is_same_v<T, bool>)
    return "bool";
  else if constexpr (std::is_same_v<T, int>)
    return "integer";
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return "integer >= 0";
  else if constexpr (std::is_same_v<T, std::string>)
    return "string";
  else if constexpr (ChoiceField<T>)
    return T::names_text();
  else if constexpr (std::is_same_v<T, std::array<double, 3>>)
    return "[x, y, z]";
  else if constexpr (std::is_same_v<T, std::vector<Vec2>>)
    return "list of [x, y]";
  else if constexpr (StructList<T>)
    return "list of maps";
  else
    return "map";
}

/// "m/s, robot frame" → {"m/s", "robot frame"}; "m (eq. 26)" → {"m", "m (eq. 26)"}; docs that
/// do not start with a unit → {"", doc}.
std::pair<std::string, std::string> split_unit(std::string_view doc) {
  static constexpr std::string_view kUnits[] = {"s",  "m", "m/s", "m/s^2", "rad", "rad/s",
                                                "kg", "N", "N*s", "N*m",   "1/s"};
  const auto end = doc.find_first_of(", ");
  const std::string_view head = doc.substr(0, end);
  for (auto u : kUnits)
    if (head == u) {
      if (end == std::string_view::npos) return {std::string(u), ""};
      if (doc[end] == ' ') return {std::string(u), std::string(doc)};
      std::string_view rest = doc.substr(end + 1);
      while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
      return {std::string(u), std::string(rest)};
    }
  return {"", std::string(doc)};
}

struct ReferenceCollector {
  std::vector<ReferenceRow>& rows;
  std::string prefix;
  template <class T>
  void operator()(const char* name, T& member, const char* doc) {
    const std::string path = prefix + name;
    if constexpr (StructList<T>) {
      rows.push_back({path, type_name<T>(), "", "[]", doc});
      typename T::value_type element{};
      ReferenceCollector sub{rows, path + "[]."};
      visit_fields(sub, element);
    } else if constexpr (Visitable<T>) {
      rows.push_back({path, type_name<T>(), "", "", doc});
      ReferenceCollector sub{rows, path + "."};
      visit_fields(sub, member);
    } else {
      YAML::Emitter e;
      write_value(e, member, true);
      auto [unit, meaning] = split_unit(doc);
      rows.push_back({path, type_name<T>(), unit, e.c_str(), meaning});
    }
  }
};

std::string md_cell(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------- public API

Scenario parse_scenario(std::string_view yaml, std::string_view source_name) {
  return parse_scenario(yaml, source_name, Scenario{});
}
Scenario parse_scenario(std::string_view yaml, std::string_view source_name, const Scenario& base) {
  return parse_settings<Scenario>(
      yaml, source_name, [](const Scenario& s) { s.validate(); }, "", base);
}
Scenario load_scenario_file(const std::string& path) {
  return parse_scenario(read_file(path), path);
}
Scenario load_scenario_file(const std::string& path, const Scenario& base) {
  return parse_scenario(read_file(path), path, base);
}
std::string to_yaml(const Scenario& s) { return emit(s); }

WalkingControllerSettings parse_controller_settings(std::string_view yaml,
                                                    std::string_view source_name) {
  return parse_settings<WalkingControllerSettings>(
      yaml, source_name, [](const WalkingControllerSettings& s) { s.validate(); });
}
WalkingControllerSettings load_controller_settings_file(const std::string& path) {
  return parse_controller_settings(read_file(path), path);
}
std::string to_yaml(const WalkingControllerSettings& s) { return emit(s); }

RobotDescription parse_robot_description(std::string_view yaml, std::string_view source_name) {
  return parse_settings<RobotDescription>(yaml, source_name,
                                          [](const RobotDescription& s) { s.validate(); });
}
RobotDescription load_robot_description_file(const std::string& path) {
  return parse_robot_description(read_file(path), path);
}
std::string to_yaml(const RobotDescription& s) { return emit(s); }

RobotImportSettings parse_robot_import(std::string_view yaml, std::string_view source_name) {
  return parse_settings<RobotImportSettings>(yaml, source_name,
                                             [](const RobotImportSettings& s) { s.validate(); });
}
RobotImportSettings load_robot_import_file(const std::string& path) {
  return parse_robot_import(read_file(path), path);
}

LipmSimSettings parse_lipm_settings(std::string_view yaml, std::string_view source_name) {
  return parse_settings<LipmSimSettings>(yaml, source_name,
                                         [](const LipmSimSettings& s) { s.validate(); });
}
LipmSimSettings load_lipm_settings_file(const std::string& path) {
  return parse_lipm_settings(read_file(path), path);
}
std::string to_yaml(const LipmSimSettings& s) { return emit(s); }

qp::QpSettings parse_qp_settings(std::string_view yaml, std::string_view source_name) {
  return parse_settings<qp::QpSettings>(yaml, source_name,
                                        [](const qp::QpSettings& s) { qp::validate_settings(s); });
}
qp::QpSettings load_qp_settings_file(const std::string& path) {
  return parse_qp_settings(read_file(path), path);
}
std::string to_yaml(const qp::QpSettings& s) { return emit(s); }

PushSweepSettings parse_sweep_settings(std::string_view yaml, std::string_view source_name) {
  return parse_settings<PushSweepSettings>(
      yaml, source_name, [](const PushSweepSettings& s) { s.validate(); }, "sweep");
}
PushSweepSettings load_sweep_settings_file(const std::string& path) {
  return parse_sweep_settings(read_file(path), path);
}
std::string to_yaml(const PushSweepSettings& s) { return emit(s); }

void save_yaml_file(const std::string& path, const Scenario& s) { write_file(path, to_yaml(s)); }
void save_yaml_file(const std::string& path, const WalkingControllerSettings& s) {
  write_file(path, to_yaml(s));
}
void save_yaml_file(const std::string& path, const RobotDescription& s) {
  write_file(path, to_yaml(s));
}
void save_yaml_file(const std::string& path, const LipmSimSettings& s) {
  write_file(path, to_yaml(s));
}
void save_yaml_file(const std::string& path, const qp::QpSettings& s) {
  write_file(path, to_yaml(s));
}

std::string settings_reference_markdown() {
  std::vector<ReferenceRow> rows;
  Scenario defaults;
  ReferenceCollector collector{rows, ""};
  visit_fields(collector, defaults);
  std::string md =
      "| key | type | unit | default | meaning |\n"
      "|-----|------|------|---------|---------|\n";
  for (const auto& r : rows) {
    md += "| `" + r.path + "` | " + md_cell(r.type) + " | " + (r.unit.empty() ? "-" : r.unit) +
          " | " + (r.default_value.empty() ? "" : "`" + md_cell(r.default_value) + "`") + " | " +
          md_cell(r.meaning) + " |\n";
  }
  return md;
}

}  // namespace cpwalk
