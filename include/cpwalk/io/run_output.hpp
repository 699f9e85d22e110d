#pragma once
// Writing a run's outputs: log.csv (one row per control cycle) and summary.json.

#include <string>

#include "cpwalk/sim/scenario_runner.hpp"

namespace cpwalk {

/// Writes DIR/log.csv and DIR/summary.json (creating DIR). Throws std::runtime_error naming the
/// path when a file cannot be written. Numbers are written with 9 significant digits; a
/// non-finite value (never expected) is written as "nan" so that it cannot pass unnoticed.
void write_run(const RunLog& log, const std::string& dir);
std::string summary_json(const RunLog& log);
void write_log_csv(const RunLog& log, const std::string& path);

}  // namespace cpwalk
