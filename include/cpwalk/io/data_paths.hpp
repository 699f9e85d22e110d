/// @file
/// @brief Locating cpwalk's data files (robot models, scenarios, plot scripts) at run time, in
/// an installed prefix or in the source tree.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace cpwalk {

/// @brief The directories searched for data files, in order.
///
/// 1. `$CPWALK_DATA_DIR` if that environment variable is set and not empty;
/// 2. `A/share/cpwalk` for each ancestor `A` (up to 5 levels) of the directory holding the
///    running program and of the shared object holding this library (so an install to any
///    prefix finds its own data: `PREFIX/bin/cpwalk` → `PREFIX/share/cpwalk`);
/// 3. the source tree this library was built from (build-tree use);
/// 4. the data directory of the configured install prefix.
///
/// Only existing directories are listed; duplicates are removed.
std::vector<std::string> data_search_path();

/// @brief The first existing file `D/relative` over the directories `D` of data_search_path(),
/// or an empty string when none exists.
/// @param relative a path relative to the data root, e.g. `models/icub_like/icub_like.xml`.
std::string find_data_file(std::string_view relative);

}  // namespace cpwalk
