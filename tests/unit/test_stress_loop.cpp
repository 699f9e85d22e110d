// The stress loop of `cpwalk bench --worst` and the 10^6-cycle allocation test
// (analysis/stress_loop.hpp): deterministic, pushes and invalid inputs where configured, a
// clear error for bad settings.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cpwalk/analysis/stress_loop.hpp"
#include "cpwalk/core/check.hpp"

using namespace cpwalk;

namespace {

struct Trace {
  std::vector<double> com_x, cmd_vx;
  int invalid = 0, pushes_seen = 0;
};

Trace run(const StressLoopSettings& s, long cycles) {
  StressLoop loop(WalkingControllerSettings{}, RobotDescription{}, s);
  Trace tr;
  while (loop.cycles() < cycles) {
    const ControllerInput& in = loop.prepare();
    if (!std::isfinite(in.com.y())) ++tr.invalid;
    if (loop.cycles_since_push() == 0) ++tr.pushes_seen;
    tr.com_x.push_back(in.com.x());
    tr.cmd_vx.push_back(in.command.vx);
    loop.finish(loop.controller().step(in));
  }
  return tr;
}

TEST(StressLoop, DeterministicWithPushesAndInvalidInputs) {
  StressLoopSettings s;
  s.invalid_every = 100;
  const long cycles = 1000;  // 40 s: 8 pushes, 10 invalid inputs, 10 command segments
  const Trace a = run(s, cycles), b = run(s, cycles);
  EXPECT_EQ(a.com_x, b.com_x);
  EXPECT_EQ(a.cmd_vx, b.cmd_vx);
  EXPECT_EQ(a.invalid, 10);
  EXPECT_EQ(a.pushes_seen, 8);
  s.seed = 7;
  EXPECT_NE(run(s, cycles).cmd_vx, a.cmd_vx);  // the seed changes the commands
}

TEST(StressLoop, BadSettingsNameTheField) {
  StressLoopSettings s;
  s.max_impulse = 0.5;  // below min_impulse
  try {
    StressLoop loop(WalkingControllerSettings{}, RobotDescription{}, s);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("max_impulse"), std::string::npos) << e.what();
  }
}

}  // namespace
