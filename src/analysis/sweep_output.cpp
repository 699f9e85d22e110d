#include "cpwalk/analysis/sweep_output.hpp"

#include <filesystem>
#include <iterator>
#include <stdexcept>

#include "cpwalk/io/yaml_io.hpp"

namespace fs = std::filesystem;

namespace cpwalk {

namespace {

// Cuts a last line without its newline (a row torn by an interrupt; read_sweep_csv skips it, so
// its cell is measured again) so that appended rows start on their own line.
void drop_torn_last_line(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  if (text.empty() || text.back() == '\n') return;
  const std::size_t keep = text.rfind('\n');
  fs::resize_file(p, keep == std::string::npos ? 0 : keep + 1);
}

}  // namespace

SweepOutput::SweepOutput(const std::string& dir, const PushSweepSettings& settings, bool restart)
    : dir_(dir), settings_(settings), mode_(sweep_mode(settings)) {
  const fs::path d(dir);
  fs::create_directories(d / "replay");
  const fs::path csv = d / "cells.csv";
  if (restart) fs::remove(csv);
  cells_ = read_sweep_csv(csv.string());
  for (const CellResult& r : cells_) keys_.insert(sweep_cell_key(r.sim, r.mode, r.cell));
  if (fs::exists(csv)) drop_torn_last_line(csv);
  if (!fs::exists(csv) || fs::file_size(csv) == 0) {
    std::ofstream h(csv);
    h << sweep_csv_header() << "\n";
    if (!h) throw std::runtime_error("cannot write " + csv.string());
  }
  save_yaml_file((d / ("base_scenario_" + settings.sim.str() + "_" + mode_ + ".yaml")).string(),
                 settings.base);
  csv_.open(csv, std::ios::app);
  if (!csv_) throw std::runtime_error("cannot write " + csv.string());
}

bool SweepOutput::done(const SweepCell& cell) const {
  return keys_.count(sweep_cell_key(settings_.sim.str(), mode_, cell)) > 0;
}

std::vector<SweepCell> SweepOutput::pending() const {
  std::vector<SweepCell> out;
  for (const SweepCell& c : sweep_grid(settings_))
    if (!done(c)) out.push_back(c);
  return out;
}

void SweepOutput::add(const CellResult& r) {
  csv_ << sweep_csv_row(r) << "\n" << std::flush;
  if (!csv_) throw std::runtime_error("cannot write " + (fs::path(dir_) / "cells.csv").string());
  cells_.push_back(r);
  keys_.insert(sweep_cell_key(r.sim, r.mode, r.cell));
  save_yaml_file((fs::path(dir_) / "replay" / sweep_replay_name(r)).string(),
                 cell_scenario(settings_, r.cell, r.survived_impulse));
}

void SweepOutput::write_summary() const {
  const fs::path p = fs::path(dir_) / "summary.json";
  std::ofstream js(p);
  js << sweep_summary_json(cells_);
  if (!js) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace cpwalk
