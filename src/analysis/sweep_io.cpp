// Files of the push-recovery sweep: cells.csv and summary.json (docs/sweep.md; the settings file
// is read by io/yaml_io like every settings file).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "cpwalk/analysis/push_sweep.hpp"
#include "cpwalk/core/check.hpp"

namespace cpwalk {

namespace {

std::string fmt(double v, int digits = 9) {
  if (std::isnan(v)) return "nan";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace

namespace {

double parse_number(const std::string& f) { return f == "nan" ? std::nan("") : std::stod(f); }

/// One column of cells.csv: its name, how a result writes it and how a field reads back.
struct SweepColumn {
  const char* name;
  std::string (*write)(const CellResult&, int digits);
  void (*read)(CellResult&, const std::string&);
};

#define CPWALK_SWEEP_NUM(key, member)                                           \
  SweepColumn {                                                                 \
    key, [](const CellResult& r, int d) { return fmt(r.member, d); },           \
        [](CellResult& r, const std::string& f) { r.member = parse_number(f); } \
  }
#define CPWALK_SWEEP_INT(key, member)                                        \
  SweepColumn {                                                              \
    key, [](const CellResult& r, int) { return std::to_string(r.member); },  \
        [](CellResult& r, const std::string& f) { r.member = std::stoi(f); } \
  }
#define CPWALK_SWEEP_STR(key, member)                             \
  SweepColumn {                                                   \
    key, [](const CellResult& r, int) { return r.member; },       \
        [](CellResult& r, const std::string& f) { r.member = f; } \
  }

/// The columns of cells.csv, in order: the one definition (docs/sweep.md lists them).
const std::vector<SweepColumn>& sweep_column_table() {
  static const std::vector<SweepColumn> t = {
      CPWALK_SWEEP_STR("sim", sim),
      CPWALK_SWEEP_STR("mode", mode),
      CPWALK_SWEEP_INT("direction_index", cell.direction_index),
      CPWALK_SWEEP_INT("phase_index", cell.phase_index),
      CPWALK_SWEEP_NUM("direction_deg", cell.direction_deg),
      CPWALK_SWEEP_NUM("phase", cell.phase),
      CPWALK_SWEEP_NUM("vx", cell.vx),
      CPWALK_SWEEP_NUM("vy", cell.vy),
      CPWALK_SWEEP_NUM("wz", cell.wz),
      CPWALK_SWEEP_NUM("duration_s", cell.duration_s),
      CPWALK_SWEEP_NUM("push_time", cell.push_time),
      CPWALK_SWEEP_NUM("push_duration", cell.push_duration),
      CPWALK_SWEEP_NUM("survived_impulse", survived_impulse),
      CPWALK_SWEEP_NUM("fell_impulse", fell_impulse),
      CPWALK_SWEEP_NUM("bound_impulse", bound.impulse),
      CPWALK_SWEEP_NUM("ratio", ratio),
      SweepColumn{"status",
                  [](const CellResult& r, int) { return std::string(to_string(r.status)); },
                  [](CellResult& r, const std::string& f) {
                    for (CellStatus st : kCellStatuses)
                      if (f == to_string(st)) r.status = st;
                  }},
      CPWALK_SWEEP_NUM("cop_reach", bound.cop_reach),
      CPWALK_SWEEP_NUM("step_reach_1", bound.first_step_reach),
      CPWALK_SWEEP_NUM("step_reach_2", bound.next_step_reach),
      CPWALK_SWEEP_NUM("time_left", bound.time_left),
      CPWALK_SWEEP_NUM("cp_offset", bound.cp_offset),
      CPWALK_SWEEP_NUM("capturable_offset", bound.capturable_offset),
      SweepColumn{"limiting_axis",
                  [](const CellResult& r, int) { return std::string(1, r.bound.limiting_axis); },
                  [](CellResult& r, const std::string& f) {
                    r.bound.limiting_axis = f.empty() ? 'x' : f[0];
                  }},
      CPWALK_SWEEP_NUM("bound_projected_impulse", bound.projected_impulse),
      CPWALK_SWEEP_INT("runs", runs),
      CPWALK_SWEEP_NUM("wall_s", wall_s),
      CPWALK_SWEEP_NUM("usable_bound_impulse", bound.usable_impulse),
      CPWALK_SWEEP_NUM("usable_ratio", usable_ratio),
      CPWALK_SWEEP_NUM("usable_time_left", bound.usable_time_left),
      CPWALK_SWEEP_NUM("free_bound_impulse", bound.free_impulse),
      CPWALK_SWEEP_NUM("free_ratio", free_ratio),
      CPWALK_SWEEP_NUM("free_time_left", bound.free_time_left),
      SweepColumn{"free_stance",
                  [](const CellResult& r, int) {
                    return std::string(r.bound.free_planned_stance ? "planned" : "previous");
                  },
                  [](CellResult& r, const std::string& f) {
                    r.bound.free_planned_stance = f != "previous";
                  }},
  };
  return t;
}

#undef CPWALK_SWEEP_NUM
#undef CPWALK_SWEEP_INT
#undef CPWALK_SWEEP_STR

}  // namespace

const std::vector<std::string>& sweep_csv_columns() {
  static const std::vector<std::string> c = [] {
    std::vector<std::string> names;
    for (const SweepColumn& col : sweep_column_table()) names.emplace_back(col.name);
    return names;
  }();
  return c;
}

std::string sweep_csv_header() {
  std::string header;
  for (const std::string& c : sweep_csv_columns()) header += (header.empty() ? "" : ",") + c;
  return header;
}

std::string sweep_csv_row(const CellResult& r, int digits) {
  std::string s;
  for (const SweepColumn& col : sweep_column_table()) {
    if (!s.empty()) s.push_back(',');
    s += col.write(r, digits);
  }
  return s;
}

std::optional<CellResult> parse_sweep_csv_row(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  const std::vector<SweepColumn>& table = sweep_column_table();
  if (f.size() != table.size()) return std::nullopt;
  CellResult r;
  for (std::size_t i = 0; i < table.size(); ++i) table[i].read(r, f[i]);
  return r;
}

std::vector<CellResult> read_sweep_csv(const std::string& path) {
  std::vector<CellResult> out;
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  if (!std::getline(in, line)) return out;
  if (line != sweep_csv_header())
    throw std::runtime_error(path + ": not a cells.csv of this cpwalk (header differs)");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    // A torn last line (wrong field count) is skipped: that cell is measured again.
    if (std::optional<CellResult> r = parse_sweep_csv_row(line)) out.push_back(*r);
  }
  return out;
}

std::string sweep_cell_key(const std::string& sim, const std::string& mode, const SweepCell& c) {
  char b[128];
  std::snprintf(b, sizeof b, "%s|%s|%.4f|%.4f|%.4f|%.4f", sim.c_str(), mode.c_str(),
                c.direction_deg, c.phase, c.push_time, c.vx);
  return b;
}

std::string sweep_replay_name(const CellResult& r) {
  char b[128];
  std::snprintf(b, sizeof b, "%s_%s_d%03.0f_p%d.yaml", r.sim.c_str(), r.mode.c_str(),
                r.cell.direction_deg, r.cell.phase_index);
  return b;
}

namespace {

/// Statistics of one ratio over a group of cells.
struct RatioStats {
  int with_ratio = 0, below_06 = 0, above_1 = 0;
  double sum = 0, min = INFINITY, max = -INFINITY;
  std::map<int, std::pair<double, int>> by_phase;  // phase index → sum of ratios, count
  void add(double ratio, int phase_index) {
    if (!std::isfinite(ratio)) return;
    ++with_ratio;
    sum += ratio;
    min = std::min(min, ratio);
    max = std::max(max, ratio);
    if (ratio < 0.6) ++below_06;
    if (ratio > 1.0) ++above_1;
    auto& p = by_phase[phase_index];
    p.first += ratio;
    ++p.second;
  }
  /// `"<prefix>mean_ratio": …, …, "<prefix>mean_ratio_by_phase": […]` (no braces).
  std::string json(const std::string& prefix) const {
    auto opt = [this](double v) { return with_ratio ? fmt(v) : std::string("null"); };
    std::string s = "\"" + prefix + "cells_with_ratio\": " + std::to_string(with_ratio) + ", \"" +
                    prefix + "mean_ratio\": " + opt(with_ratio ? sum / with_ratio : 0.0) + ", \"" +
                    prefix + "min_ratio\": " + opt(min) + ", \"" + prefix +
                    "max_ratio\": " + opt(max) + ", \"" + prefix +
                    "cells_below_0.6\": " + std::to_string(below_06) + ", \"" + prefix +
                    "cells_above_1\": " + std::to_string(above_1) + ", \"" + prefix +
                    "mean_ratio_by_phase\": [";
    bool first = true;
    for (const auto& [k, p] : by_phase) {
      s += (first ? "" : ", ") + fmt(p.first / p.second);
      first = false;
    }
    return s + "]";
  }
};

/// The three references of a cell's ratio, in summary.json's order (prefix, ratio, bound).
struct SummaryRef {
  const char* prefix;
  double CellResult::*ratio;
  double PushBound::*bound;
};
constexpr SummaryRef kSummaryRefs[] = {
    {"", &CellResult::ratio, &PushBound::impulse},
    {"usable_", &CellResult::usable_ratio, &PushBound::usable_impulse},
    {"free_", &CellResult::free_ratio, &PushBound::free_impulse}};

struct SummaryAcc {
  int cells = 0;
  std::array<RatioStats, 3> stats;
  std::array<double, 3> sum_bound{};
  double sum_survived = 0, wall = 0;
  void add(const CellResult& r) {
    ++cells;
    sum_survived += r.survived_impulse;
    wall += r.wall_s;
    for (std::size_t i = 0; i < 3; ++i) {
      sum_bound[i] += r.bound.*kSummaryRefs[i].bound;
      stats[i].add(r.*kSummaryRefs[i].ratio, r.cell.phase_index);
    }
  }
  std::string json() const {
    std::string s = "{\"cells\": " + std::to_string(cells);
    for (std::size_t i = 0; i < 3; ++i) s += ", " + stats[i].json(kSummaryRefs[i].prefix);
    s += ", \"mean_survived_impulse\": " + fmt(cells ? sum_survived / cells : 0.0);
    for (std::size_t i = 0; i < 3; ++i)
      s += ", \"mean_" + std::string(kSummaryRefs[i].prefix) +
           "bound_impulse\": " + fmt(cells ? sum_bound[i] / cells : 0.0);
    return s + ", \"cell_wall_s_total\": " + fmt(wall) + "}";
  }
};

}  // namespace

std::string sweep_summary_json(const std::vector<CellResult>& unordered) {
  // In grid order, so that the sums (and their last digits) do not depend on the order in which
  // the cells finished (threads, Dask workers).
  std::vector<CellResult> cells = unordered;
  std::stable_sort(cells.begin(), cells.end(), [](const CellResult& a, const CellResult& b) {
    return std::tie(a.sim, a.mode, a.cell.vx, a.cell.direction_index, a.cell.phase_index) <
           std::tie(b.sim, b.mode, b.cell.vx, b.cell.direction_index, b.cell.phase_index);
  });
  std::map<std::string, SummaryAcc> by_sim, by_group;
  for (const CellResult& r : cells) {
    by_sim[r.sim].add(r);
    by_group[r.sim + "/" + r.mode].add(r);
  }
  std::string s = "{\n";
  bool first = true;
  for (const auto* m : {&by_sim, &by_group})
    for (const auto& [name, a] : *m) {
      s += std::string(first ? "" : ",\n") + "  \"" + name + "\": " + a.json();
      first = false;
    }
  return s + "\n}\n";
}

}  // namespace cpwalk
