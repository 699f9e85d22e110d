#include "cli_common.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cpwalk/core/check.hpp"
#include "cpwalk/io/data_paths.hpp"
#include "cpwalk/sim/closed_loop.hpp"
#ifdef CPWALK_HAVE_MUJOCO
#include "cpwalk/mujoco/mujoco_plant.hpp"
#endif

namespace fs = std::filesystem;

namespace cpwalk::cli {

int run_plot(const std::string& dir, const std::string& format, bool quiet) {
  const std::string script = find_data_file("python/cpwalk/plot.py");
  if (script.empty()) {
    std::cerr << "cpwalk: python/cpwalk/plot.py not found in the data directories:";
    for (const std::string& d : data_search_path()) std::cerr << " " << d;
    std::cerr << " (set CPWALK_DATA_DIR)\n";
    return 1;
  }
  std::string cmd = "/usr/bin/python3 '" + script + "' '" + dir + "' --format " + format;
  if (quiet) cmd += " > /dev/null";
  std::fflush(stdout);  // our lines first, then the plot script's
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "cpwalk: plotting failed (" << cmd << ")\n";
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
  }
  return 0;
}

Stats stats(const std::vector<double>& v) {
  return {percentile(v, 0.5), percentile(v, 0.99),
          v.empty() ? 0 : *std::max_element(v.begin(), v.end())};
}

std::string json_stats(const Stats& s) {
  char b[160];
  std::snprintf(b, sizeof b, "{\"median\": %.3f, \"p99\": %.3f, \"max\": %.3f}", s.median, s.p99,
                s.max);
  return b;
}

std::unique_ptr<Plant> make_plant(const std::string& sim, const Scenario& sc,
                                  const PlantOptions& o) {
  if (sim == "lipm") {
    if (!o.video_path.empty()) fail_field("--video", o.video_path, "used with --sim mujoco only");
    return make_lipm_plant(sc);
  }
  if (sim != "mujoco") fail_field("--sim", sim, SimulatorName::names_text());
#ifdef CPWALK_HAVE_MUJOCO
  mujoco::MujocoRunOptions mo;
  mo.video_path = o.video_path;
  if (o.video_path.empty() && (o.camera_distance || o.camera_azimuth || o.camera_elevation))
    fail_field("--camera-*", "", "used with --video only");
  if (o.camera_distance) mo.video.distance = *o.camera_distance;
  if (o.camera_azimuth) mo.video.azimuth = *o.camera_azimuth;
  if (o.camera_elevation) mo.video.elevation = *o.camera_elevation;
  if (!o.video_path.empty() && fs::path(o.video_path).has_parent_path())
    fs::create_directories(fs::path(o.video_path).parent_path());
  return mujoco::make_mujoco_plant(sc, mo);
#else
  fail_field("--sim", "mujoco", "a simulator built into this cpwalk (lipm)");
#endif
}

}  // namespace cpwalk::cli
