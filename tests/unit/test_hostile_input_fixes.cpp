// Fixes of the hostile-input findings F1-F6 (docs/robustness.md, "Findings"): every reproducer in
// fuzz/findings/ is rejected with a ConfigError that names the file, the key and the value, or
// loads and runs with finite numbers; the bounds of the validation are consistent with what the
// controller's constructor accepts.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/core/check.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/scenario_runner.hpp"

namespace fs = std::filesystem;
using namespace cpwalk;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

// Under AddressSanitizer (the second pass of scripts/test.sh) a cycle with a 255-sample horizon
// is tens of times slower: the corner test then runs one weight pattern per corner, briefly.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitizer = true;
#else
constexpr bool kSanitizer = false;
#endif
#else
constexpr bool kSanitizer = false;
#endif

const fs::path kFindings = fs::path(CPWALK_SOURCE_DIR) / "fuzz" / "findings";

/// The message of the ConfigError `f` throws, "" when it returns.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string load_error(const std::string& yaml) {
  return error_of([&] { (void)parse_scenario(yaml, "in.yaml"); });
}

/// Runs `f` in a child process: true when it returns within `seconds`.
template <class F>
bool returns_within(unsigned seconds, F&& f) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    alarm(seconds);
    try {
      f();
    } catch (...) {
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

bool all_finite(const RunLog& log) {
  return std::all_of(log.data.begin(), log.data.end(), [](double v) { return std::isfinite(v); });
}

bool printable(const std::string& msg) {
  return std::none_of(msg.begin(), msg.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u < 0x20 && c != '\n') || u == 0x7f;
  });
}

// ---------------------------------------------------------------- the reproducers

struct Reproducer {
  const char* file;
  const char* key;  ///< key path named by the rejection; nullptr: the file loads and runs
};

const Reproducer kReproducers[] = {
    {"f1_yaml_cpp_loadall_hang.yaml", "(malformed YAML)"},
    {"f1_yaml_cpp_loadall_hang_fuzzer.yaml", "(malformed YAML)"},
    {"f2_nul_truncates_message.yaml", "duration"},
    {"f3_invalid_utf8_round_trip.yaml", "name"},
    {"f4_cop_margin_empties_sole.yaml", "controller.cop_margin"},
    {"f4_feasibility_tolerance.yaml", "controller.qp.feasibility_tolerance"},
    {"f4_horizon_overflow.yaml", "controller.step_duration"},
    {"f4_huge_weight.yaml", "controller.weights.yaw_rate_stride"},
    {"f4_max_iterations.yaml", "controller.qp.max_iterations"},
    {"f4_omega_inf.yaml", "robot.com_height"},
    {"f5_nan_references.yaml", "robot.com_height"},
    {"f6_lipm_substeps.yaml", "lipm.time_step"},
    {"f6_long_horizon.yaml", "controller.sampling_time"},
    {"f7_stack_use_after_scope.yaml", nullptr},
    {"f9_huge_velocity_noise.yaml", nullptr},
};

TEST(HostileInputFixes, EveryReproducerIsRejectedNamingFileKeyAndValueOrRunsFinite) {
  for (const Reproducer& r : kReproducers) {
    const std::string path = (kFindings / r.file).string();
    ASSERT_TRUE(fs::exists(path)) << path;
    SCOPED_TRACE(path);
    // F1 hung: the load must return at all (in a child process, so that a regression fails
    // instead of hanging the test).
    ASSERT_TRUE(returns_within(10, [&] { (void)load_scenario_file(path); }));
    Scenario sc;
    const std::string msg = error_of([&] { sc = load_scenario_file(path); });
    if (r.key == nullptr) {
      ASSERT_EQ(msg, "");
      sc.duration = std::min(sc.duration, 1.5);
      const RunLog log = run_scenario(sc);
      EXPECT_TRUE(all_finite(log));
      continue;
    }
    ASSERT_NE(msg, "") << "loaded";
    EXPECT_THAT(msg, StartsWith(path));
    EXPECT_TRUE(printable(msg)) << msg;
    if (std::string(r.key) == "(malformed YAML)") {
      EXPECT_THAT(msg, HasSubstr(": malformed YAML: "));
      continue;
    }
    // "FILE: key = value: expected ..." or "FILE:line:col: key = value: expected ...".
    const auto at = msg.find(std::string(": ") + r.key + " = ");
    ASSERT_NE(at, std::string::npos) << msg;
    const auto expected = msg.find(": expected ", at + 2);
    ASSERT_NE(expected, std::string::npos) << msg;
    const std::size_t value_at = at + 2 + std::string(r.key).size() + 3;
    EXPECT_GT(expected, value_at) << "no value named: " << msg;
  }
}

// ---------------------------------------------------------------- F9: absurd capture point

TEST(HostileInputFixes, ACapturePointBeyondAnyStepIsInvalidInput) {
  // A measured CoM velocity of 1e179 m/s (F9): the cycle reports invalid input and the ZMP
  // reference stays in the support polygon, with a finite summary.
  Scenario sc = load_scenario_file((kFindings / "f9_huge_velocity_noise.yaml").string());
  const RunLog log = run_scenario(sc);
  EXPECT_TRUE(all_finite(log));
  EXPECT_GT(log.invalid_cycles, 0);
  EXPECT_TRUE(std::isfinite(log.zmp_ref_max_outside));
  EXPECT_LT(log.zmp_ref_max_outside, 1e-9);
  // A CP 1.5 m from the feet still plans (a 6 m/s CoM velocity is not invalid by itself).
  const RobotDescription robot;
  WalkingController ctrl(WalkingControllerSettings{}, robot);
  ControllerInput in;
  in.left_foot = Pose2{0, 0.075, 0};
  in.right_foot = Pose2{0, -0.075, 0};
  in.com = Vec3(0, 0, robot.com_height);
  in.com_velocity = Vec2(1.5 * robot.omega(), 0);
  EXPECT_NE(ctrl.step(in).status, CycleStatus::kInvalidInput);
  in.com_velocity = Vec2(1e179, 0);
  EXPECT_EQ(ctrl.step(in).status, CycleStatus::kInvalidInput);
}

// ---------------------------------------------------------------- F1: bounded document count

TEST(HostileInputFixes, CommaWhereANodeIsExpectedIsMalformedYamlNotAHang) {
  for (const char* text :
       {",", "--- ,", "# comment\n,", "[a]\n,", "- a\n,", "&a ,", "...\n,", ", key]\n: 1\n"}) {
    SCOPED_TRACE(text);
    ASSERT_TRUE(returns_within(10, [&] { (void)load_error(text); }));
    EXPECT_THAT(load_error(text), HasSubstr(": malformed YAML: "));
  }
}

TEST(HostileInputFixes, DocumentCountsStillReported) {
  EXPECT_THAT(load_error("name: a\n---\nname: b\n"), HasSubstr("in.yaml: 2 YAML documents"));
  EXPECT_THAT(load_error("name: a\n---\nname: b\n---\nname: c\n---\nname: d\n"),
              HasSubstr(" YAML documents (expected a single one)"));
  EXPECT_THAT(load_error(""), HasSubstr("in.yaml: empty document"));
  EXPECT_THAT(load_error("# only a comment\n"), HasSubstr("in.yaml: empty document"));
  EXPECT_EQ(load_error("name: a\n...\n"), "");
  EXPECT_EQ(load_error("--- {name: a}\n"), "");
}

// ---------------------------------------------------------------- F2: control bytes escaped

TEST(HostileInputFixes, ControlBytesInMessagesAreEscaped) {
  const std::string nul = load_error("duration: \"\\u0000\"\n");
  EXPECT_THAT(nul, HasSubstr("duration = \"\\x00\": expected a number"));
  for (const std::string& text :
       {std::string("duration: \"a\\u0001b\\u001b[31m\\rc\\u007f\"\n"),
        std::string("duration: [\"\\0\", \"\\e\"]\n"), std::string("na\x01me: x\n"),
        std::string("controller: {\"a\\0b\": 1}\n"), std::string("duration: \"\\t\"\n"),
        std::string("duration: a\0b\n", 15)}) {
    const std::string msg = load_error(text);
    SCOPED_TRACE(text);
    ASSERT_NE(msg, "");
    EXPECT_THAT(msg, StartsWith("in.yaml"));
    EXPECT_TRUE(printable(msg)) << msg;
  }
  EXPECT_THAT(load_error("controller: {\"a\\0b\": 1}\n"),
              HasSubstr("controller.a\\x00b: unknown key (expected one of: "));
}

// ---------------------------------------------------------------- F3: UTF-8

TEST(HostileInputFixes, StringsThatAreNotValidUtf8AreRejectedNamingKeyAndBytes) {
  for (const std::string& bad :
       {std::string("turn_in_p\xc3(lace"), std::string("\xc0\x80"), std::string("\xed\xa0\x80"),
        std::string("\xe2\x82"), std::string("\xf4\x90\x80\x80"), std::string("\xff")}) {
    const std::string msg = load_error("name: \"" + bad + "\"\n");
    SCOPED_TRACE(msg);
    EXPECT_THAT(msg, StartsWith("in.yaml:1:7: name = \""));
    EXPECT_THAT(msg, HasSubstr("\\x"));
    EXPECT_THAT(msg, HasSubstr(": expected a string of valid UTF-8"));
    EXPECT_TRUE(printable(msg));
  }
  const std::string forces = load_error("forces: [{target: \"\xc3\"}]\n");
  EXPECT_THAT(forces, HasSubstr("forces[0].target = \"\\xc3\": expected a string of valid UTF-8"));
}

TEST(HostileInputFixes, ValidUtf8StringsReadBack) {
  for (const std::string& good :
       {std::string("caf\xc3\xa9"), std::string("\xe6\x97\xa5\xe6\x9c\xac"),
        std::string("\xf0\x9f\xa4\x96 robot"),
        std::string("a\x01"
                    "b\x7f"),
        std::string("tab\there"), std::string("nul\0byte", 8),
        std::string("\xef\xbb\xbf"
                    "bom"),
        std::string("\xc2\x85\xe2\x80\xa8")}) {
    Scenario s;
    s.name = good;
    s.robot.name = good;
    const Scenario back = parse_scenario(to_yaml(s), "to_yaml");
    EXPECT_EQ(back.name, good);
    EXPECT_TRUE(back == s) << to_yaml(s);
  }
}

// ---------------------------------------------------------------- F4-F6: validation

/// Scenario::validate() and the WalkingController constructor agree (one source of truth).
void expect_rejected_by_both(const Scenario& sc, const std::string& key) {
  const std::string v = error_of([&] { sc.validate(); });
  EXPECT_THAT(v, StartsWith(key + " = ")) << v;
  EXPECT_THAT(v, HasSubstr(": expected "));
  const std::string c = error_of([&] { WalkingController ctrl(sc.controller, sc.robot); });
  EXPECT_EQ(c, v);
}

TEST(HostileInputFixes, WhatTheControllerRejectsValidationRejectsFirst) {
  {
    Scenario sc;
    sc.controller.cop_margin = 0.05;  // the sole is 0.072 m wide
    expect_rejected_by_both(sc, "controller.cop_margin");
  }
  for (double w : {1e308, 1e7, 1e-7, 5e-324}) {
    Scenario sc;
    sc.controller.weights.com_velocity = w;
    expect_rejected_by_both(sc, "controller.weights.com_velocity");
    sc = {};
    sc.controller.weights.yaw_jerk = w;
    expect_rejected_by_both(sc, "controller.weights.yaw_jerk");
  }
  {
    Scenario sc;
    sc.controller.qp.feasibility_tolerance = 2.0;
    expect_rejected_by_both(sc, "controller.qp.feasibility_tolerance");
    sc = {};
    sc.controller.qp.dependency_tolerance = 0.5;
    expect_rejected_by_both(sc, "controller.qp.dependency_tolerance");
    sc = {};
    sc.controller.qp.max_iterations = 2147483647;
    expect_rejected_by_both(sc, "controller.qp.max_iterations");
  }
  for (double z : {2.2250738585072014e-308, 1e-8, 1e-3, 1e9}) {
    Scenario sc;
    sc.robot.com_height = z;
    expect_rejected_by_both(sc, "robot.com_height");
  }
  {
    Scenario sc;
    sc.robot.gravity = 1e10;
    expect_rejected_by_both(sc, "robot.com_height");
  }
  for (double tsp : {1e300, 64.0, std::ldexp(1.0, 40)}) {
    Scenario sc;
    sc.controller.step_duration = tsp;
    sc.controller.velocity_limits = {0, 0, 0, 0, 0, 0};
    expect_rejected_by_both(sc, "controller.step_duration");
  }
  {
    Scenario sc;  // 80 samples, but a 16 s horizon
    sc.controller.sampling_time = 0.2;
    sc.controller.step_duration = 4.0;
    sc.controller.velocity_limits = {0, 0, 0, 0, 0, 0};
    expect_rejected_by_both(sc, "controller.step_duration");
  }
  for (double T : {0.002, 1e-300, 2.0}) {
    Scenario sc;
    sc.controller.sampling_time = T;
    sc.controller.step_duration = 16 * T;
    sc.lipm.time_step = T;
    expect_rejected_by_both(sc, "controller.sampling_time");
  }
  {
    Scenario sc;  // 9 vertices, no parallel edges: more slabs than a support region holds
    sc.robot.sole_polygon.clear();
    for (int i = 0; i < 9; ++i) {
      const double a = 2.0 * 3.14159265358979323846 * i / 9.0;
      sc.robot.sole_polygon.emplace_back(0.05 * std::cos(a), 0.05 * std::sin(a));
    }
    expect_rejected_by_both(sc, "robot.sole_polygon");
  }
}

TEST(HostileInputFixes, SimulatorCostAndScalesAreBounded) {
  for (double dt : {1e-9, 5e-324, 1e-6}) {
    Scenario sc;
    sc.lipm.time_step = dt;
    EXPECT_THAT(error_of([&] { sc.validate(); }), StartsWith("lipm.time_step = "));
  }
  for (double s : {5e-324, 1e-3, 1e300}) {
    Scenario sc;
    sc.lipm.com_height_scale = s;
    EXPECT_THAT(error_of([&] { sc.validate(); }), StartsWith("lipm.com_height_scale = "));
    sc = {};
    sc.lipm.mass_scale = s;
    EXPECT_THAT(error_of([&] { sc.validate(); }), StartsWith("lipm.mass_scale = "));
  }
  Scenario sc;
  sc.lipm.time_step = kMinLipmTimeStep;
  sc.controller.sampling_time = 0.04;
  EXPECT_EQ(error_of([&] { sc.validate(); }), "");
}

/// Settings at the corners of the validated region construct a controller and run finite.
TEST(HostileInputFixes, CornersOfTheValidatedRegionConstructAndRunFinite) {
  struct Corner {
    double T;
    int steps, samples_per_step;
    double omega_T, weight_lo, weight_hi;
  };
  const Corner corners[] = {
      {kMinSamplingTime, 3, kMaxHorizonSamples / 3, kMinOmegaSamplingTime, kMinWeight, kMaxWeight},
      {kMinSamplingTime, 10, 1, kMaxOmegaSamplingTime, kMaxWeight, kMinWeight},
      {0.04, 4, 16, kMaxOmegaHorizon / 64, kMinWeight, kMaxWeight},
      {0.04, 10, 25, kMaxOmegaHorizon / 250, kMaxWeight, kMinWeight},
      {kMaxSamplingTime, 3, 2, kMaxOmegaSamplingTime, kMinWeight, kMaxWeight},
      {kMaxSamplingTime, 10, 1, kMinOmegaSamplingTime, kMaxWeight, kMinWeight},
  };
  for (const Corner& c : corners) {
    for (int pattern = 0; pattern < (kSanitizer ? 1 : 3); ++pattern) {
      Scenario sc;
      WalkingControllerSettings& s = sc.controller;
      s.sampling_time = c.T;
      s.steps_in_horizon = c.steps;
      s.step_duration = c.samples_per_step * c.T;
      s.landing_freeze_time = 0.5 * s.step_duration;
      s.contact_switch_window = std::min(s.contact_switch_window, 0.5 * s.step_duration);
      VelocityLimits& l = s.velocity_limits;
      l.vx = std::min(l.vx, 0.9 * s.step_bounds.max_forward / s.step_duration);
      l.vy = std::min(l.vy, 0.9 * 0.045 / (2 * s.step_duration));
      l.wz = std::min(l.wz, 0.9 * s.step_bounds.max_turn / s.step_duration);
      const double omega = c.omega_T / c.T;
      sc.robot.com_height = sc.robot.gravity / (omega * omega);
      sc.lipm.time_step = c.T / std::max(1.0, std::round(c.T / 0.001));
      MpcWeights& w = s.weights;
      double* all[] = {&w.cp_tracking,     &w.com_velocity, &w.zmp_variation, &w.yaw_rate,
                       &w.yaw_rate_stride, &w.yaw_jerk,     &w.foot_yaw};
      for (std::size_t k = 0; k < 7; ++k)
        *all[k] = pattern == 0   ? c.weight_lo
                  : pattern == 1 ? c.weight_hi
                  : (k % 2 == 0) ? c.weight_lo
                                 : c.weight_hi;
      sc.commands = {CommandSegment{0.0, l.vx, l.vy, l.wz}};
      sc.duration = kSanitizer ? 3 * c.T : std::max(0.25, 10 * c.T);
      SCOPED_TRACE("T = " + std::to_string(c.T) + ", m = " + std::to_string(c.steps) + ", n = " +
                   std::to_string(c.samples_per_step) + ", omega*T = " + std::to_string(c.omega_T) +
                   ", pattern = " + std::to_string(pattern));
      ASSERT_EQ(error_of([&] { sc.validate(); }), "");
      RunLog log;
      ASSERT_EQ(error_of([&] { log = run_scenario(sc); }), "");
      EXPECT_TRUE(all_finite(log));
    }
  }
}

}  // namespace
