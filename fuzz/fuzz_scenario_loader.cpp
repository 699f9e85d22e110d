// libFuzzer target: the scenario loader (io/yaml_io.hpp) fed arbitrary bytes.
//
// Contract checked (docs/robustness.md, "Hostile input"):
//   * parse_scenario() either returns a scenario or throws cpwalk::ConfigError; any other
//     exception, a crash, a sanitizer report or a hang (libFuzzer's -timeout) is a finding;
//   * a ConfigError's message starts with the source name (the file);
//   * a loaded scenario is validated, and to_yaml() reads back to the same scenario.
// The scenario includes the controller, robot, lipm and mujoco sections, so this also covers
// the loaders of the nested settings.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>

#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"

namespace {

constexpr std::string_view kSource = "fuzz_input.yaml";

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_scenario_loader: FINDING: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  cpwalk::Scenario s;
  try {
    s = cpwalk::parse_scenario(text, kSource);
  } catch (const cpwalk::ConfigError& e) {
    const std::string msg = e.what();
    if (msg.rfind(kSource, 0) != 0) finding("ConfigError message does not name the file", msg);
    return 0;
  } catch (const std::exception& e) {
    finding("exception other than cpwalk::ConfigError",
            std::string(typeid(e).name()) + ": " + e.what());
  }
  // Loaded: it must validate, and the writer must read back bit-exactly (yaml_io.hpp).
  try {
    s.validate();
  } catch (const std::exception& e) {
    finding("a loaded scenario does not validate", e.what());
  }
  std::string yaml;
  try {
    yaml = cpwalk::to_yaml(s);
  } catch (const std::exception& e) {
    finding("to_yaml() threw on a loaded scenario", e.what());
  }
  try {
    if (!(cpwalk::parse_scenario(yaml, "to_yaml") == s))
      finding("parse_scenario(to_yaml(s)) != s", yaml);
  } catch (const std::exception& e) {
    finding("parse_scenario(to_yaml(s)) threw", std::string(e.what()) + "\n" + yaml);
  }
  return 0;
}
