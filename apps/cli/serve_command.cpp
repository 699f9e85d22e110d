#include "serve_command.hpp"

#include <cstdio>
#include <filesystem>

#include "cli_common.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/data_paths.hpp"
#include "cpwalk/io/run_output.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/serve/live_adapters.hpp"
#include "cpwalk/serve/server.hpp"

namespace fs = std::filesystem;

namespace cpwalk::cli {

namespace {

void add_network_options(CLI::App* c, ServeCommandOptions& o) {
  c->add_option("--port", o.port, "TCP port (default 8080; 0: any free port)")
      ->check(CLI::Range(0, 65535));
  c->add_option("--host", o.host,
                "Address to bind (default 127.0.0.1; anything else is reachable from other "
                "machines)");
}

std::string web_root() {
  const std::string index = find_data_file("serve/web/index.html");
  if (index.empty())
    throw std::runtime_error("serve/web/index.html not found (set CPWALK_DATA_DIR)");
  return fs::path(index).parent_path().string();
}

// `save`: the run as `cpwalk run` writes it (log.csv, summary.json, the PNG figures).
std::string save_run(const std::string& out_dir, const RunLog& log, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "run-%03d", index);
  const std::string dir = (fs::path(out_dir) / name).string();
  write_run(log, dir);
  run_plot(dir, "png", true);  // a failure is reported on stderr; the log is written
  std::printf("cpwalk serve: saved %s\n", dir.c_str());
  std::fflush(stdout);
  return dir;
}

serve::LiveFactory make_factory(const ServeCommandOptions& o) {
  Scenario sc;
  sc.name = "serve";
  sc.admittance.enabled = true;  // the page's hand pulls (no force: no effect)
  if (!o.scenario.empty()) sc = load_scenario_file(o.scenario);
  sc.duration = o.duration;
  sc.validate();
  if (o.sim == "lipm") return [sc] { return serve::make_lipm_live(sc); };
#ifdef CPWALK_SERVE_HAVE_MUJOCO
  if (o.sim == "mujoco") return [sc] { return serve::make_mujoco_live(sc); };
#endif
  fail_field("--sim", o.sim, "a simulator built into this cpwalk serve");
}

}  // namespace

std::pair<CLI::App*, CLI::App*> add_serve_commands(CLI::App& app, ServeCommandOptions& o) {
  auto* s = app.add_subcommand("serve", "Drive and push the robot live in a browser");
  s->add_option("--sim", o.sim, "Simulator: lipm (ideal robot) or mujoco (full robot)")
      ->check(CLI::IsMember(SimulatorName::name_list()));
  s->add_option("--scenario", o.scenario,
                "Scenario YAML: settings, and its commands until a client sends one");
  s->add_option("--out", o.out_dir, "Where `save` writes run-NNN/ (default out/serve)");
  s->add_option("--duration", o.duration, "Longest run in simulated s (default 1800)")
      ->check(CLI::Range(1.0, 36000.0));
  s->add_flag("--paused", o.paused, "Start paused");
  s->add_option("--speed", o.speed, "Real-time factor at the start, 0.1-4 (default 1)")
      ->check(CLI::Range(0.1, 4.0));
  add_network_options(s, o);
  auto* v = app.add_subcommand("view", "Replay a run directory in the browser page");
  v->add_option("dir", o.view_dir, "Run directory (log.csv, summary.json)")->required();
  add_network_options(v, o);
  return {s, v};
}

int run_serve_command(const ServeCommandOptions& o, bool view) {
  serve::ServerOptions so;
  so.host = o.host;
  so.port = o.port;
  so.web_root = web_root();
  std::unique_ptr<serve::SimLoop> loop;
  if (view) {
    if (!fs::is_regular_file(fs::path(o.view_dir) / "log.csv"))
      fail_field("dir", o.view_dir, "a run directory with a log.csv");
    so.replay_dir = o.view_dir;
  } else {
    const serve::LiveFactory factory = make_factory(o);
    const std::string out = o.out_dir;
    loop = std::make_unique<serve::SimLoop>(
        factory, [out](RunLog log, int i) { return save_run(out, log, i); });
  }
  serve::Server server(so, loop.get());
  if (o.host != "127.0.0.1" && o.host != "::1" && o.host != "localhost")
    std::fprintf(stderr,
                 "cpwalk %s: WARNING: listening on %s: other machines can reach this server and "
                 "command the robot (there is no authentication)\n",
                 view ? "view" : "serve", o.host.c_str());
  const std::string url = "http://" +
                          (o.host.find(':') != std::string::npos ? "[" + o.host + "]" : o.host) +
                          ":" + std::to_string(server.port()) + "/";
  std::printf("cpwalk %s: %s%s\n", view ? "view" : "serve", url.c_str(),
              view ? "" : "  (keys: W/S forward/back, A/D sideways, Q/E turn, space stop)");
  std::fflush(stdout);
  if (loop) loop->start(o.paused, o.speed);
  server.run();
  if (loop) loop->stop();
  return 0;
}

}  // namespace cpwalk::cli
