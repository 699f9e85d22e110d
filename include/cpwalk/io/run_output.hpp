#pragma once
/// @file
/// @brief Writing a run's outputs: log.csv (one row per control cycle) and summary.json.

#include <string>

#include "cpwalk/sim/scenario_runner.hpp"

namespace cpwalk {

/// @brief Writes DIR/log.csv and DIR/summary.json (creating DIR). Throws std::runtime_error naming
/// the path when a file cannot be written. Numbers are written with 9 significant digits; a
/// non-finite value (never expected) is written as "nan" so that it cannot pass unnoticed.
void write_run(const RunLog& log, const std::string& dir);
/// @brief The summary of `log` as the JSON text of summary.json.
std::string summary_json(const RunLog& log);
/// @brief Writes the log's columns and rows to the CSV file `path` (as in write_run()).
void write_log_csv(const RunLog& log, const std::string& path);

}  // namespace cpwalk
