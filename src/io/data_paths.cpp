// Locating data files at run time (include/cpwalk/io/data_paths.hpp).
#include "cpwalk/io/data_paths.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#ifndef CPWALK_SOURCE_DIR
#define CPWALK_SOURCE_DIR ""
#endif
#ifndef CPWALK_DATA_DIR
#define CPWALK_DATA_DIR ""
#endif

namespace cpwalk {

namespace fs = std::filesystem;

namespace {

// The directories holding the running program and the object file that contains this function
// (the program itself when libcpwalk is static, a Python extension module, a shared libcpwalk).
std::vector<fs::path> binary_directories() {
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path());
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&binary_directories), &info) != 0 &&
      info.dli_fname != nullptr && info.dli_fname[0] == '/') {
    const fs::path so = fs::canonical(info.dli_fname, ec);
    if (!ec) dirs.push_back(so.parent_path());
  }
  return dirs;
}

void add_if_directory(std::vector<std::string>& out, const fs::path& p) {
  std::error_code ec;
  if (p.empty() || !fs::is_directory(p, ec)) return;
  const std::string s = fs::weakly_canonical(p, ec).string();
  for (const std::string& d : out)
    if (d == s) return;
  out.push_back(s);
}

}  // namespace

std::vector<std::string> data_search_path() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("CPWALK_DATA_DIR"); env != nullptr && env[0] != '\0')
    add_if_directory(out, env);
  for (const fs::path& dir : binary_directories()) {
    fs::path a = dir;
    for (int level = 0; level < 5 && !a.empty(); ++level) {
      add_if_directory(out, a / "share" / "cpwalk");
      if (a == a.parent_path()) break;
      a = a.parent_path();
    }
  }
  add_if_directory(out, CPWALK_SOURCE_DIR);
  add_if_directory(out, CPWALK_DATA_DIR);
  return out;
}

std::string find_data_file(std::string_view relative) {
  std::error_code ec;
  for (const std::string& d : data_search_path()) {
    const fs::path p = fs::path(d) / fs::path(relative);
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return {};
}

}  // namespace cpwalk
