// The one-way dependencies of docs/architecture.md, checked on the sources. The ranks are read from
// that page's table of stages (one definition): every folder of include/cpwalk/, src/,
// sim/mujoco/ and serve/ has one rank, every #include "cpwalk/..." goes to a folder of lower rank
// (or its own folder), so no include runs upward and no two folders include each other; and the QP
// solver includes nothing but core (it knows nothing about robots).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

// folder -> rank, from the rows "| rank | `folder` | ..." of docs/architecture.md's stage table.
std::map<std::string, int> documented_ranks() {
  std::ifstream in(fs::path(CPWALK_SOURCE_DIR) / "docs" / "architecture.md");
  const std::regex row(R"(^\| (\d+) \| `([a-z_]+)` \|)");
  std::map<std::string, int> ranks;
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, row)) ranks[m[2]] = std::stoi(m[1]);
  }
  return ranks;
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
      {root / "serve" / "include" / "cpwalk", ""},
      {root / "serve" / "src", "serve/"},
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

// Every include "cpwalk/..." of every file: (from folder, to folder, file, target).
struct Include {
  std::string from, to, file, target;
};

std::vector<Include> includes() {
  const std::regex inc("^#include \"cpwalk/([a-z_/]+\\.hpp)\"");
  std::vector<Include> out;
  for (const File& f : sources()) {
    std::ifstream in(f.path);
    std::string line;
    while (std::getline(in, line)) {
      std::smatch m;
      if (std::regex_search(line, m, inc))
        out.push_back({folder_of(f.rel), folder_of(m[1]), f.rel, m[1]});
    }
  }
  return out;
}

TEST(Architecture, EveryFolderHasOneDocumentedRank) {
  const auto ranks = documented_ranks();
  ASSERT_GE(ranks.size(), 10u) << "the stage table of docs/architecture.md was not found";
  std::set<std::string> folders;
  for (const File& f : sources()) folders.insert(folder_of(f.rel));
  for (const std::string& folder : folders)
    EXPECT_TRUE(ranks.count(folder)) << folder << "/: no rank in docs/architecture.md";
  for (const auto& [folder, rank] : ranks)
    EXPECT_TRUE(folders.count(folder)) << folder << ": in docs/architecture.md, not in the tree";
}

TEST(Architecture, NoIncludeRunsUpwardBetweenFolders) {
  const auto ranks = documented_ranks();
  const std::vector<Include> all = includes();
  ASSERT_GT(all.size(), 100u);
  for (const Include& i : all) {
    if (i.from == i.to) continue;
    ASSERT_TRUE(ranks.count(i.from) && ranks.count(i.to)) << i.file << " includes " << i.target;
    EXPECT_LT(ranks.at(i.to), ranks.at(i.from))
        << i.file << " (" << i.from << ", rank " << ranks.at(i.from) << ") includes " << i.target
        << " (" << i.to << ", rank " << ranks.at(i.to) << ")";
  }
}

TEST(Architecture, NoCycleBetweenFolders) {
  // Independent of the ranks: the folder graph itself is acyclic (depth-first search).
  std::map<std::string, std::set<std::string>> edges;
  for (const Include& i : includes())
    if (i.from != i.to) edges[i.from].insert(i.to);
  std::map<std::string, int> state;  // 0 new, 1 on the stack, 2 done
  std::vector<std::string> stack;
  std::function<void(const std::string&)> visit = [&](const std::string& n) {
    state[n] = 1;
    stack.push_back(n);
    for (const std::string& m : edges[n]) {
      if (state[m] == 1) {
        std::string cycle;
        for (const std::string& s : stack) cycle += s + " -> ";
        ADD_FAILURE() << "folder cycle: " << cycle << m;
      } else if (state[m] == 0) {
        visit(m);
      }
    }
    stack.pop_back();
    state[n] = 2;
  };
  for (const auto& [n, _] : edges)
    if (state[n] == 0) visit(n);
}

TEST(Architecture, TheQpSolverKnowsNothingAboutRobots) {
  for (const Include& i : includes())
    if (i.from == "qp")
      EXPECT_TRUE(i.to == "qp" || i.to == "core") << i.file << " includes " << i.target;
}

}  // namespace
