// Files of the push-recovery sweep: cells.csv and summary.json (docs/sweep.md; the settings file
// is read by io/yaml_io like every settings file).

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "cpwalk/analysis/push_sweep.hpp"
#include "cpwalk/core/check.hpp"

namespace cpwalk {

namespace {

std::string fmt(double v) {
  if (std::isnan(v)) return "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

}  // namespace

const std::vector<std::string>& sweep_csv_columns() {
  static const std::vector<std::string> c = {"sim",
                                             "mode",
                                             "direction_index",
                                             "phase_index",
                                             "direction_deg",
                                             "phase",
                                             "vx",
                                             "vy",
                                             "wz",
                                             "duration_s",
                                             "push_time",
                                             "push_duration",
                                             "survived_impulse",
                                             "fell_impulse",
                                             "bound_impulse",
                                             "ratio",
                                             "status",
                                             "cop_reach",
                                             "step_reach_1",
                                             "step_reach_2",
                                             "time_left",
                                             "cp_offset",
                                             "capturable_offset",
                                             "limiting_axis",
                                             "bound_projected_impulse",
                                             "runs",
                                             "wall_s"};
  return c;
}

std::string sweep_csv_row(const CellResult& r) {
  const SweepCell& c = r.cell;
  std::string s;
  auto field = [&s](std::string_view v) {
    if (!s.empty()) s.push_back(',');
    s.append(v);
  };
  field(r.sim);
  field(r.mode);
  field(std::to_string(c.direction_index));
  field(std::to_string(c.phase_index));
  for (double v : {c.direction_deg, c.phase, c.vx, c.vy, c.wz, c.duration_s, c.push_time,
                   c.push_duration, r.survived_impulse, r.fell_impulse, r.bound.impulse, r.ratio})
    field(fmt(v));
  field(to_string(r.status));
  for (double v : {r.bound.cop_reach, r.bound.first_step_reach, r.bound.next_step_reach,
                   r.bound.time_left, r.bound.cp_offset, r.bound.capturable_offset})
    field(fmt(v));
  field(std::string(1, r.bound.limiting_axis));
  field(fmt(r.bound.projected_impulse));
  field(std::to_string(r.runs));
  field(fmt(r.wall_s));
  return s;
}

std::vector<CellResult> read_sweep_csv(const std::string& path) {
  std::vector<CellResult> out;
  std::ifstream in(path);
  if (!in) return out;
  std::string line;
  if (!std::getline(in, line)) return out;
  std::string header;
  for (const std::string& c : sweep_csv_columns()) header += (header.empty() ? "" : ",") + c;
  if (line != header)
    throw std::runtime_error(path + ": not a cells.csv of this cpwalk (header differs)");
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (f.size() != sweep_csv_columns().size()) continue;  // a torn last line: redo that cell
    auto num = [&](int i) { return f[i] == "nan" ? std::nan("") : std::stod(f[i]); };
    CellResult r;
    r.sim = f[0];
    r.mode = f[1];
    r.cell.direction_index = std::stoi(f[2]);
    r.cell.phase_index = std::stoi(f[3]);
    r.cell.direction_deg = num(4);
    r.cell.phase = num(5);
    r.cell.vx = num(6);
    r.cell.vy = num(7);
    r.cell.wz = num(8);
    r.cell.duration_s = num(9);
    r.cell.push_time = num(10);
    r.cell.push_duration = num(11);
    r.survived_impulse = num(12);
    r.fell_impulse = num(13);
    r.bound.impulse = num(14);
    r.ratio = num(15);
    for (CellStatus st : {CellStatus::kOk, CellStatus::kBaselineFell, CellStatus::kAboveMax,
                          CellStatus::kNoSingleSupport})
      if (f[16] == to_string(st)) r.status = st;
    r.bound.cop_reach = num(17);
    r.bound.first_step_reach = num(18);
    r.bound.next_step_reach = num(19);
    r.bound.time_left = num(20);
    r.bound.cp_offset = num(21);
    r.bound.capturable_offset = num(22);
    r.bound.limiting_axis = f[23].empty() ? 'x' : f[23][0];
    r.bound.projected_impulse = num(24);
    r.runs = std::stoi(f[25]);
    r.wall_s = num(26);
    out.push_back(r);
  }
  return out;
}

std::string sweep_summary_json(const std::vector<CellResult>& cells) {
  struct Acc {
    int cells = 0, with_ratio = 0, below_06 = 0;
    double sum = 0, min = INFINITY, max = -INFINITY, sum_survived = 0, sum_bound = 0, wall = 0;
    std::map<int, std::pair<double, int>> by_phase;  // phase index → sum of ratios, count
  };
  std::map<std::string, Acc> by_sim, by_group;
  auto add = [](Acc& a, const CellResult& r) {
    ++a.cells;
    a.sum_survived += r.survived_impulse;
    a.sum_bound += r.bound.impulse;
    a.wall += r.wall_s;
    if (!std::isfinite(r.ratio)) return;
    ++a.with_ratio;
    a.sum += r.ratio;
    a.min = std::min(a.min, r.ratio);
    a.max = std::max(a.max, r.ratio);
    if (r.ratio < 0.6) ++a.below_06;
    auto& p = a.by_phase[r.cell.phase_index];
    p.first += r.ratio;
    ++p.second;
  };
  for (const CellResult& r : cells) {
    add(by_sim[r.sim], r);
    add(by_group[r.sim + "/" + r.mode], r);
  }
  auto obj = [](const Acc& a) {
    std::string s = "{\"cells\": " + std::to_string(a.cells) +
                    ", \"cells_with_ratio\": " + std::to_string(a.with_ratio);
    s += ", \"mean_ratio\": " + (a.with_ratio ? fmt(a.sum / a.with_ratio) : "null");
    s += ", \"min_ratio\": " + (a.with_ratio ? fmt(a.min) : "null");
    s += ", \"max_ratio\": " + (a.with_ratio ? fmt(a.max) : "null");
    s += ", \"cells_below_0.6\": " + std::to_string(a.below_06);
    s += ", \"mean_survived_impulse\": " + fmt(a.cells ? a.sum_survived / a.cells : 0.0);
    s += ", \"mean_bound_impulse\": " + fmt(a.cells ? a.sum_bound / a.cells : 0.0);
    s += ", \"cell_wall_s_total\": " + fmt(a.wall);
    s += ", \"mean_ratio_by_phase\": [";
    bool first = true;
    for (const auto& [k, p] : a.by_phase) {
      s += (first ? "" : ", ") + fmt(p.first / p.second);
      first = false;
    }
    return s + "]}";
  };
  std::string s = "{\n";
  bool first = true;
  for (const auto& [name, a] : by_sim) {
    s += std::string(first ? "" : ",\n") + "  \"" + name + "\": " + obj(a);
    first = false;
  }
  for (const auto& [name, a] : by_group) {
    s += std::string(first ? "" : ",\n") + "  \"" + name + "\": " + obj(a);
    first = false;
  }
  return s + "\n}\n";
}

}  // namespace cpwalk
