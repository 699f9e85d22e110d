// Hostile input (issue 6 §4): 10^4 mutated scenario files, generated with a fixed seed from the
// shipped scenarios/*.yaml and from their complete form (to_yaml: every key, nested settings
// included). Mutations: delete, duplicate or swap lines, replace a value (NaN, inf, huge, tiny,
// negative, zero, strings, empty, null, lists, maps, overflowing integers), change a key (typo,
// another known key, garbage), re-indent, truncate, inject bytes, add tags or aliases.
//
// Each file must either
//   * be rejected with a cpwalk::ConfigError whose message starts with the file's path and names
//     a key path of the format (with the value: "key = value: expected ...", "key: unknown key",
//     "key: duplicate key") or is one of the document-level errors (malformed YAML with its
//     line:column, empty document, several documents, top level not a map); or
//   * load, read back identically through to_yaml(), and run in closed loop on the ideal robot
//     (cpwalk::run_scenario, duration clamped to kRunSeconds) without any other exception, with
//     every number of the log and of the summary finite, no two footprints overlapping in any
//     cycle unless the robot fell (issue 17 §3), and within kHangSeconds (a watchdog aborts the
//     process naming the file otherwise).
// Any other outcome fails the test; the offending file is kept in
// CPWALK_BINARY_DIR/mutated_scenarios/ to replay it (`cpwalk check FILE`, `cpwalk run FILE`).
//
// The library bugs this test found (F1-F6, docs/robustness.md "Findings") are fixed: a file that
// shows one of them now fails the test like any other.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <typeinfo>
#include <vector>

#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/scenario_runner.hpp"

#include "../scenario/run_checks.hpp"

namespace fs = std::filesystem;
using namespace cpwalk;

namespace {

constexpr int kMutants = 10000;
constexpr int kShards = 4;
constexpr std::uint64_t kSeed = 20240606;
constexpr double kRunSeconds = 1.5;  // simulated seconds per loaded scenario
constexpr double kHangSeconds = 60;  // wall seconds for one file before the watchdog aborts
// Under AddressSanitizer (the second pass of scripts/test.sh) a controller cycle is tens of times
// slower: every file is still generated, loaded and checked, but only every kRunEvery-th loaded
// file is run, to keep that pass within its time budget. The normal build runs them all.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kRunEvery = 4;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr int kRunEvery = 4;
#else
constexpr int kRunEvery = 1;
#endif
#else
constexpr int kRunEvery = 1;
#endif

// ---------------------------------------------------------------- the base documents

struct Base {
  std::string name;
  std::string text;
};

const std::vector<Base>& bases() {
  static const std::vector<Base> b = [] {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(fs::path(CPWALK_SOURCE_DIR) / "scenarios"))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<Base> out;
    for (const fs::path& p : files) {
      std::ifstream f(p, std::ios::binary);
      std::stringstream ss;
      ss << f.rdbuf();
      out.push_back({p.stem().string(), ss.str()});
      out.push_back({p.stem().string() + "_full", to_yaml(load_scenario_file(p.string()))});
    }
    return out;
  }();
  return b;
}

/// Every key path of the format, lists as `commands[]` (from the generated reference table).
const std::set<std::string>& known_paths() {
  static const std::set<std::string> paths = [] {
    std::set<std::string> s;
    std::istringstream md(settings_reference_markdown());
    std::string line;
    while (std::getline(md, line)) {
      const auto a = line.find("| `");
      if (a != 0) continue;
      const auto b = line.find('`', a + 3);
      s.insert(line.substr(a + 3, b - a - 3));
    }
    return s;
  }();
  return paths;
}

std::vector<std::string> key_names() {
  std::set<std::string> names;
  for (const std::string& p : known_paths()) {
    const auto dot = p.find_last_of('.');
    std::string n = dot == std::string::npos ? p : p.substr(dot + 1);
    if (n.size() > 2 && n.compare(n.size() - 2, 2, "[]") == 0) n.resize(n.size() - 2);
    names.insert(n);
  }
  return {names.begin(), names.end()};
}

// ---------------------------------------------------------------- mutations

const char* const kValues[] = {
    ".nan",
    ".NaN",
    ".inf",
    "-.inf",
    "+.inf",
    "nan",
    "inf",
    "NaN",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "1e300",
    "-1e300",
    "1e-300",
    "5e-324",
    "4.9e-324",
    "2.2250738585072014e-308",
    "1e-9",
    "1e-6",
    "0.001",
    "0",
    "-0",
    "0.0",
    "-0.0",
    "-1",
    "-5",
    "-1e9",
    "1",
    "3",
    "10",
    "1000",
    "100000",
    "1e9",
    "2147483647",
    "2147483648",
    "-2147483649",
    "18446744073709551615",
    "18446744073709551616",
    "-18446744073709551616",
    "0x10",
    "0o17",
    "1_000",
    "1e",
    ".",
    "-",
    "+",
    "+-1",
    "+.5",
    ".5",
    "5.",
    "1,5",
    "1 2",
    "abc",
    "\"0.04\"",
    "'1'",
    "!!str 1",
    "!!int 1",
    "!!float 1",
    "!custom 1",
    "\"\"",
    "''",
    "",
    "~",
    "null",
    "Null",
    "true",
    "false",
    "yes",
    "on",
    "[]",
    "{}",
    "[1, 2]",
    "[1, 2, 3]",
    "[.nan, 0, 0]",
    "[1e308, 1e308, 1e308]",
    "[[1, 2], [3, 4]]",
    "{a: 1}",
    "{t: 1}",
    "[a, b, c]",
    "*alias",
    "&anchor 1",
    "|\n  multi",
    ">\n  folded",
    "\"\\u0000\"",
    "\"\\xff\"",
    "?",
    ": :",
    "- -",
    "999999999999999999999999999999999999999999999999999999999999999999999999999999999999999999"
    "99999999999999999999999999999999999999999999999999999999999999999999999999999999999999999",
};

const char* const kInjected[] = {
    "\0", "\t", "\r",          "\r\n",     "\x7f", "\xff",     "\xfe\xff", "\xef\xbb\xbf",
    ":",  ": ", "{",           "}",        "[",    "]",        ",",        "&",
    "*",  "!",  "%",           "|",        ">",    "'",        "\"",       "#",
    "- ", "? ", "---\n",       "...\n",    "\n",   "\n  ",     "  ",       "@",
    "`",  "\\", "%YAML 1.2\n", "<<: *a\n", "&a ",  "\xc3\x28", "\xe2\x82",
};

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

struct Token {
  std::size_t begin, end;
  bool key;
};

/// Scalar tokens of a line (outside comments): keys (followed by ':') and values.
std::vector<Token> tokens(const std::string& line) {
  std::vector<Token> out;
  const std::string delim = " ,[]{}:";
  std::size_t i = 0;
  bool in_quote = false;
  const std::size_t end = [&] {
    bool q = false;
    for (std::size_t k = 0; k < line.size(); ++k) {
      if (line[k] == '"') q = !q;
      if (line[k] == '#' && !q && (k == 0 || line[k - 1] == ' ')) return k;
    }
    return line.size();
  }();
  while (i < end) {
    if (delim.find(line[i]) != std::string::npos && !in_quote) {
      ++i;
      continue;
    }
    const std::size_t b = i;
    while (i < end && (in_quote || delim.find(line[i]) == std::string::npos)) {
      if (line[i] == '"') in_quote = !in_quote;
      ++i;
    }
    std::size_t j = i;
    while (j < end && line[j] == ' ') ++j;
    const bool key = j < end && line[j] == ':';
    if (!(i - b == 1 && line[b] == '-')) out.push_back({b, i, key});
  }
  return out;
}

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::string mutate(const std::string& text, std::string& what) {
    std::string s = text;
    const int n = pick(10) < 7 ? 1 : 2 + pick(2);  // 70 % one mutation, else 2 or 3
    for (int i = 0; i < n; ++i) {
      if (i) what += "; ";
      s = once(s, what);
    }
    return s;
  }

 private:
  std::mt19937_64 rng_;
  std::vector<std::string> keys_ = key_names();

  std::size_t pick(std::size_t n) { return n == 0 ? 0 : rng_() % n; }

  /// Index of a random line that is not empty or a comment (any line if there is none).
  std::size_t content_line(const std::vector<std::string>& lines) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto p = lines[i].find_first_not_of(' ');
      if (p != std::string::npos && lines[i][p] != '#') idx.push_back(i);
    }
    if (idx.empty()) return pick(lines.size());
    return idx[pick(idx.size())];
  }

  std::string once(const std::string& text, std::string& what) {
    std::vector<std::string> lines = split_lines(text);
    if (lines.empty()) {
      what += "inject into empty";
      return std::string(kInjected[pick(std::size(kInjected))]);
    }
    const std::size_t li = content_line(lines);
    const std::string at = " line " + std::to_string(li + 1);
    const std::size_t kind = pick(20);
    if (kind >= 14 && kind <= 18) return edit_bytes(kind, text, what);
    if (!edit_line(kind, lines, li, at, what)) return once(text, what);
    return join_lines(lines);
  }

  /// Kinds 14-18: truncate, inject known bytes or random bytes into the whole text.
  std::string edit_bytes(std::size_t kind, const std::string& text, std::string& what) {
    if (kind <= 15) {
      const std::size_t cut = pick(text.size() + 1);
      what += "truncate at byte " + std::to_string(cut);
      return text.substr(0, cut);
    }
    const std::size_t pos = pick(text.size() + 1);
    std::string bytes;
    if (kind <= 17) {
      const char* const inj = kInjected[pick(std::size(kInjected))];
      bytes = inj[0] == '\0' ? std::string(1, '\0') : std::string(inj);
      what += "inject " + std::to_string(bytes.size()) + " bytes at " + std::to_string(pos);
    } else {
      bytes.assign(1 + pick(8), '\0');
      for (char& c : bytes) c = static_cast<char>(rng_() & 0xff);
      what += "random bytes at " + std::to_string(pos);
    }
    std::string s = text;
    s.insert(pos, bytes);
    return s;
  }

  /// Kinds 0-13 and 19: edit line `li` (or the lines around it); false if the line has no
  /// token of the kind wanted (the caller draws again).
  bool edit_line(std::size_t kind, std::vector<std::string>& lines, std::size_t li,
                 const std::string& at, std::string& what) {
    std::string& line = lines[li];
    if (kind <= 1) {
      what += "delete" + at;
      lines.erase(lines.begin() + static_cast<long>(li));
    } else if (kind <= 3) {
      what += "duplicate" + at;
      lines.insert(lines.begin() + static_cast<long>(li), line);
    } else if (kind == 4) {
      const std::size_t other = content_line(lines);
      what += "swap" + at + " and " + std::to_string(other + 1);
      std::swap(lines[li], lines[other]);
    } else if (kind <= 9) {
      return replace_value(line, at, what);
    } else if (kind <= 11) {
      return change_key(line, at, what);
    } else if (kind == 12) {
      return change_type(line, at, what);
    } else if (kind == 13) {
      reindent(line, at, what);
    } else {  // a new key/value line at some indentation
      const std::string key = keys_[pick(keys_.size())];
      const std::string nl =
          std::string(2 * pick(3), ' ') + key + ": " + kValues[pick(std::size(kValues))];
      what += "add" + at + " '" + nl + "'";
      lines.insert(lines.begin() + static_cast<long>(li), nl);
    }
    return true;
  }

  bool replace_value(std::string& line, const std::string& at, std::string& what) {
    std::vector<Token> v;
    for (const Token& t : tokens(line))
      if (!t.key) v.push_back(t);
    if (v.empty()) return false;
    const Token t = v[pick(v.size())];
    const std::string nv = kValues[pick(std::size(kValues))];
    what += "value" + at + " '" + line.substr(t.begin, t.end - t.begin) + "' -> '" + nv + "'";
    line.replace(t.begin, t.end - t.begin, nv);
    return true;
  }

  bool change_key(std::string& line, const std::string& at, std::string& what) {
    std::vector<Token> k;
    for (const Token& t : tokens(line))
      if (t.key) k.push_back(t);
    if (k.empty()) return false;
    const Token t = k[pick(k.size())];
    std::string key = line.substr(t.begin, t.end - t.begin);
    const std::string old = key;
    switch (pick(4)) {
      case 0:
        key = keys_[pick(keys_.size())];
        break;
      case 1:
        key.erase(pick(key.size()), 1);
        break;
      case 2:
        key[pick(key.size())] = static_cast<char>('A' + pick(26));
        break;
      default:
        key = pick(2) ? "[" + key + "]" : "{" + key + ": 1}";
    }
    what += "key" + at + " '" + old + "' -> '" + key + "'";
    line.replace(t.begin, t.end - t.begin, key);
    return true;
  }

  /// A whole value turned into another YAML type (a section or list emptied).
  bool change_type(std::string& line, const std::string& at, std::string& what) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) return false;
    static const char* const kTypes[] = {" 5", " abc",  " []",     " {}",       " [1]",
                                         " ~", " \"\"", " {x: 1}", " [[1, 2]]", " true"};
    const std::string nv = kTypes[pick(std::size(kTypes))];
    what += "type" + at + " -> '" + nv + "'";
    line = line.substr(0, colon + 1) + nv;
    return true;
  }

  void reindent(std::string& line, const std::string& at, std::string& what) {
    const int d = static_cast<int>(pick(5)) - 2;
    what += "indent" + at + " by " + std::to_string(d);
    if (d > 0) line.insert(0, static_cast<std::size_t>(d), ' ');
    if (d < 0) {
      const auto lead = line.find_first_not_of(' ');
      line.erase(0, std::min<std::size_t>(static_cast<std::size_t>(-d), lead));
    }
  }
};

// ---------------------------------------------------------------- checks

/// Whether `path` (from a message: "controller.qp.time_limit", "commands[2].vx",
/// "pushes[0].impulse[1]") is a key path of the format: list indices become [], trailing indices
/// of leaf values are dropped.
bool names_known_key(const std::string& path) {
  std::string norm;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '[') {
      const auto close = path.find(']', i);
      if (close == std::string::npos) return false;
      norm += "[]";
      i = close;
    } else {
      norm += path[i];
    }
  }
  if (norm == "(top level)") return true;
  const auto& known = known_paths();
  while (true) {
    if (known.count(norm) != 0) return true;
    if (norm.size() < 2 || norm.compare(norm.size() - 2, 2, "[]") != 0) return false;
    norm.resize(norm.size() - 2);
  }
}

/// Empty when `msg` is a good rejection of `file`, else why not.
std::string check_message(const std::string& msg, const std::string& file) {
  if (msg.rfind(file, 0) != 0) return "does not start with the file path";
  std::string rest = msg.substr(file.size());
  // optional :line:column
  if (rest.size() > 1 && rest[0] == ':' && std::isdigit(static_cast<unsigned char>(rest[1]))) {
    std::size_t i = 1;
    while (i < rest.size() && (std::isdigit(static_cast<unsigned char>(rest[i])) || rest[i] == ':'))
      ++i;
    rest = rest.substr(i - 1);
  }
  if (rest.rfind(": ", 0) != 0) return "no ': ' after the file (and line:column)";
  rest = rest.substr(2);
  for (const char* doc : {"malformed YAML: ", "empty document", "expected a map of settings"})
    if (rest.rfind(doc, 0) == 0) return {};
  if (rest.find(" YAML documents (expected a single one)") != std::string::npos) return {};
  // An unknown key is named as written (it may contain '.', ': ', ' = ' or any byte): the message
  // must close with the list of the keys expected there.
  if (rest.find(": unknown key (expected one of: ") != std::string::npos) return {};
  const auto eq = rest.find(" = ");
  const auto colon = rest.find(": ");
  if (eq != std::string::npos && (colon == std::string::npos || eq < colon)) {
    if (!names_known_key(rest.substr(0, eq))) return "names no known key";
    if (rest.find(": expected ", eq + 3) == std::string::npos) return "no ': expected' after value";
    if (eq + 3 >= rest.size() || rest.compare(eq + 3, 11, ": expected ") == 0)
      return "names no value";
    return {};
  }
  if (colon != std::string::npos) {
    const std::string what = rest.substr(colon + 2);
    if (what == "duplicate key" || what.rfind("a key must be a name", 0) == 0)
      return names_known_key(rest.substr(0, colon)) ? std::string()
                                                    : std::string("names no known key");
  }
  return "not a recognised message form";
}

bool finite_summary(const RunLog& log) {
  for (double v : {log.duration_s, log.cycle_us.median, log.cycle_us.p99, log.cycle_us.max,
                   log.real_time_factor, log.zmp_ref_max_outside})
    if (!std::isfinite(v)) return false;
  return !log.fallen || std::isfinite(log.fall_time);  // NaN (null) when no fall
}

// ---------------------------------------------------------------- watchdog

/// Aborts the process when one file takes longer than kHangSeconds, naming it.
class Watchdog {
 public:
  Watchdog()
      : thread_([this] {
          while (!stop_.load()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
            const long start = start_ms_.load();
            if (start >= 0 && now_ms() - start > static_cast<long>(kHangSeconds * 1000)) {
              std::fprintf(stderr, "mutated scenarios: HANG: %s took more than %.0f s: %s\n", file_,
                           kHangSeconds, what_);
              std::fflush(stderr);
              std::abort();
            }
          }
        }) {}
  ~Watchdog() {
    stop_ = true;
    thread_.join();
  }
  void begin(const std::string& file, const std::string& what) {
    std::snprintf(file_, sizeof file_, "%s", file.c_str());
    std::snprintf(what_, sizeof what_, "%s", what.c_str());
    start_ms_ = now_ms();
  }
  void end() { start_ms_ = -1; }

 private:
  static long now_ms() {
    return std::chrono::duration_cast<std::chrono::milliseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  std::atomic<bool> stop_{false};
  std::atomic<long> start_ms_{-1};
  char file_[512] = {};
  char what_[1024] = {};
  std::thread thread_;
};

class MutatedScenarios : public ::testing::TestWithParam<int> {};

TEST_P(MutatedScenarios, RejectedWithFileAndKeyOrRunWithoutNaN) {
  const int shard = GetParam();
  const fs::path dir =
      fs::path(CPWALK_BINARY_DIR) / "mutated_scenarios" / ("shard" + std::to_string(shard));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto& b = bases();
  ASSERT_GE(b.size(), 16u) << "the shipped scenarios are missing";

  double slowest = 0.0;
  std::string slowest_file;
  int rejected = 0, ran = 0, fell = 0, failures = 0, loaded_count = 0, not_run = 0;
  Watchdog watchdog;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = shard; i < kMutants; i += kShards) {
    const Base& base = b[static_cast<std::size_t>(i) % b.size()];
    Mutator mut(kSeed * 1000003u + static_cast<std::uint64_t>(i));
    std::string what;
    const std::string text = mut.mutate(base.text, what);
    char name[64];
    std::snprintf(name, sizeof name, "m%05d_", i);
    const std::string file = (dir / (name + base.name + ".yaml")).string();
    {
      std::ofstream f(file, std::ios::binary);
      f << text;
    }
    bool keep = false;
    auto fail = [&](const std::string& why) {
      ++failures;
      keep = true;
      ADD_FAILURE() << file << " (" << what << "): " << why;
    };
    watchdog.begin(file, what);
    const auto file_t0 = std::chrono::steady_clock::now();
    try {
      Scenario sc;
      bool loaded = false;
      try {
        sc = load_scenario_file(file);
        loaded = true;
      } catch (const ConfigError& e) {
        ++rejected;
        const std::string why = check_message(e.what(), file);
        if (!why.empty()) fail("rejection message " + why + ": " + e.what());
      }
      if (loaded) {
        if (!(parse_scenario(to_yaml(sc), "to_yaml") == sc)) fail("to_yaml() does not read back");
        if (loaded_count++ % kRunEvery != 0) {
          ++not_run;
        } else {
          sc.duration = std::min(sc.duration, kRunSeconds);
          const RunLog log = run_scenario(sc);
          ++ran;
          if (log.fallen) ++fell;
          const auto bad = std::find_if(log.data.begin(), log.data.end(),
                                        [](double v) { return !std::isfinite(v); });
          if (bad != log.data.end()) {
            const std::size_t k = static_cast<std::size_t>(bad - log.data.begin());
            const std::size_t nc = log.columns.size();
            fail("non-finite value in the log: column " + log.columns[k % nc] + ", row " +
                 std::to_string(k / nc));
          } else if (!finite_summary(log)) {
            fail("non-finite value in the summary");
          } else if (const int n = cpwalk::testing::overlapping_cycles(log); !log.fallen && n > 0) {
            fail("the footprints overlap in " + std::to_string(n) + " cycles");
          }
        }
      }
    } catch (const ConfigError& e) {
      // Loaded and validated, then rejected by the controller or the runner (F4, fixed).
      fail(std::string("loaded, then rejected when run: ") + e.what());
    } catch (const std::exception& e) {
      fail(std::string("exception other than ConfigError: ") + typeid(e).name() + ": " + e.what());
    }
    watchdog.end();
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - file_t0).count();
    if (took > slowest) {
      slowest = took;
      slowest_file = base.name + " (" + what + ")";
    }
    if (!keep) fs::remove(file);
    if (failures > 50) {
      ADD_FAILURE() << "more than 50 failures: stopping this shard";
      break;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "mutated scenarios, shard %d/%d: %d files, %d rejected, %d ran (%d fell), %d loaded but not "
      "run (sanitizer build)\n  %d failures, %.1f s, slowest file %.2f s: %s\n",
      shard, kShards, (kMutants - shard + kShards - 1) / kShards, rejected, ran, fell, not_run,
      failures, wall, slowest, slowest_file.c_str());
  if (failures == 0) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Shards, MutatedScenarios, ::testing::Range(0, kShards));

}  // namespace
