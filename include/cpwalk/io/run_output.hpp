#pragma once
/// @file
/// @brief Writing a run's outputs: log.csv (one row per control cycle) and summary.json, and the
/// generated documentation of both (docs/log_columns.md, python/cpwalk/columns.py).

#include <string>

#include "cpwalk/sim/scenario_runner.hpp"

namespace cpwalk {

/// @brief Writes DIR/log.csv and DIR/summary.json (creating DIR). Throws std::runtime_error naming
/// the path when a file cannot be written. log.csv numbers are written with 9 significant digits;
/// a non-finite value (never expected) is written as "nan" so that it cannot pass unnoticed.
void write_run(const RunLog& log, const std::string& dir);
/// @brief The summary as the JSON text of summary.json (json_writer.hpp over RunSummary's
/// visit_fields, then the plant's `extra` numbers).
std::string summary_json(const RunSummary& summary);
/// @brief Writes the log's columns and rows to the CSV file `path` (as in write_run()).
void write_log_csv(const RunLog& log, const std::string& path);

/// @brief The Markdown table of the log columns (log_columns.hpp), as in docs/log_columns.md.
std::string log_columns_markdown();
/// @brief The Markdown table of summary.json's keys (RunSummary's visit_fields).
std::string summary_keys_markdown();
/// @brief python/cpwalk/columns.py: the column table as Python data.
std::string log_columns_python();

}  // namespace cpwalk
