// The one-way dependencies of docs/architecture.md, checked on the sources: every #include
// "cpwalk/..." of a header or source goes to a stage of lower rank (or the same folder), and the
// QP solver includes nothing but core (it knows nothing about robots).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Stage of a path below include/cpwalk/ (or the matching src/ path), lowest first; the first
// matching prefix wins. Settings headers are plain structs that several stages read.
const std::vector<std::pair<std::string, int>> kRanks = {
    {"core/", 0},
    {"qp/", 1},
    {"model/", 1},
    {"gait/", 1},
    {"reference/", 1},
    {"prediction/", 2},
    {"controller/settings", 3},
    {"sim/lipm_simulator_settings", 3},
    {"sim/mujoco_sim_settings", 3},
    {"mpc/", 4},
    {"controller/", 5},
    {"control/", 6},
    {"io/scenario", 7},
    {"sim/", 8},
    {"io/", 9},
    {"mujoco/", 10},
    {"analysis/", 10},  // push-recovery sweep: uses controller/sim/io, never mujoco
};

int rank_of(const std::string& rel) {
  for (const auto& [prefix, r] : kRanks)
    if (rel.rfind(prefix, 0) == 0) return r;
  return -1;
}

std::string folder_of(const std::string& rel) { return rel.substr(0, rel.find('/')); }

struct File {
  std::string path, rel;  // rel: e.g. "mpc/translation_mpc.hpp"
};

std::vector<File> sources() {
  const fs::path root(CPWALK_SOURCE_DIR);
  std::vector<File> out;
  const std::pair<fs::path, std::string> dirs[] = {
      {root / "include" / "cpwalk", ""},
      {root / "src", ""},
      {root / "sim" / "mujoco" / "include" / "cpwalk", ""},
      {root / "sim" / "mujoco" / "src", "mujoco/"},
  };
  for (const auto& [dir, prefix] : dirs) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const auto ext = e.path().extension();
      if (!e.is_regular_file() || (ext != ".hpp" && ext != ".cpp")) continue;
      out.push_back({e.path().string(), prefix + fs::relative(e.path(), dir).generic_string()});
    }
  }
  return out;
}

TEST(Architecture, DependenciesRunOneWay) {
  const std::vector<File> files = sources();
  ASSERT_GT(files.size(), 30u);
  const std::regex inc("^#include \"cpwalk/([a-z_/]+\\.hpp)\"");
  int checked = 0;
  for (const File& f : files) {
    const int own = rank_of(f.rel);
    ASSERT_GE(own, 0) << f.rel << ": no stage (add it to kRanks and docs/architecture.md)";
    std::ifstream in(f.path);
    std::string line;
    while (std::getline(in, line)) {
      std::smatch m;
      if (!std::regex_search(line, m, inc)) continue;
      const std::string target = m[1];
      const int r = rank_of(target);
      ASSERT_GE(r, 0) << f.rel << " includes " << target << ", which has no stage";
      const bool same_folder = folder_of(target) == folder_of(f.rel);
      EXPECT_TRUE(r < own || (r == own && same_folder) || same_folder)
          << f.rel << " (stage " << own << ") includes " << target << " (stage " << r << ")";
      if (folder_of(f.rel) == "qp")
        EXPECT_TRUE(folder_of(target) == "qp" || folder_of(target) == "core")
            << "the QP solver knows nothing about robots: " << f.rel << " includes " << target;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

}  // namespace
