// The simulation thread of `cpwalk serve`: real-time pacing, command latency, pause and single
// step, pushes in the state, reset.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "cpwalk/serve/live_adapters.hpp"
#include "cpwalk/serve/sim_loop.hpp"

using namespace cpwalk;
using namespace cpwalk::serve;

namespace {

LiveFactory lipm_factory() {
  Scenario sc;
  sc.duration = 600;
  return [sc] { return make_lipm_live(sc); };
}

struct Snap {
  LiveFrame f;
  LoopStatus s;
  long version = 0;
};
Snap snap(const SimLoop& loop) {
  Snap x;
  loop.snapshot(x.f, x.s, x.version);
  return x;
}

template <class P>
bool wait_for(P pred, double seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(seconds)) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

ClientMessage message(MessageType t) {
  ClientMessage m;
  m.type = t;
  return m;
}

}  // namespace

TEST(serve_sim_loop, RunsInRealTimeTimesTheSpeedFactor) {
  SimLoop loop(lipm_factory(), nullptr);
  loop.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const long c0 = loop.cycles();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  // 25 cycles of 40 ms: never faster than real time; slower only on a loaded machine (a cycle
  // more than a period late is not caught up).
  const long at1 = loop.cycles() - c0;
  EXPECT_LE(at1, 27);
  EXPECT_GE(at1, 18);
  ClientMessage fast = message(MessageType::kSpeed);
  fast.factor = 4.0;
  ASSERT_TRUE(loop.submit(fast));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const long c1 = loop.cycles();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_LE(loop.cycles() - c1, 103);
  EXPECT_GE(loop.cycles() - c1, 2 * at1);
  loop.stop();
}

TEST(serve_sim_loop, CommandsApplyWithinTwoCycles) {
  SimLoop loop(lipm_factory(), nullptr);
  loop.start();
  for (long seq = 1; seq <= 20; ++seq) {
    ClientMessage m = message(MessageType::kCommand);
    m.seq = seq;
    m.command.vx = 0.01 * seq;
    const long sent = loop.cycles();
    ASSERT_TRUE(loop.submit(m));
    ASSERT_TRUE(wait_for([&] { return snap(loop).s.cmd_seq == seq; }, 1.0));
    const Snap x = snap(loop);
    EXPECT_LE(x.s.cmd_latency_cycles, 2);
    EXPECT_LE(loop.cycles() - sent, 2);  // the cycle that used it has already run
    EXPECT_DOUBLE_EQ(x.f.requested.vx, 0.01 * seq);
    std::this_thread::sleep_for(std::chrono::milliseconds(13 * (seq % 3)));
  }
  loop.stop();
}

TEST(serve_sim_loop, PauseSingleStepPushAndReset) {
  SimLoop loop(lipm_factory(), nullptr);
  loop.start();
  ASSERT_TRUE(wait_for([&] { return loop.cycles() > 5; }, 2.0));
  ClientMessage pause = message(MessageType::kPause);
  pause.paused = true;
  loop.submit(pause);
  ASSERT_TRUE(wait_for([&] { return snap(loop).s.paused; }, 1.0));
  const long c = loop.cycles();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(loop.cycles(), c);  // paused
  loop.submit(message(MessageType::kStep));
  ASSERT_TRUE(wait_for([&] { return loop.cycles() == c + 1; }, 1.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(loop.cycles(), c + 1);  // exactly one
  ClientMessage push = message(MessageType::kPush);
  push.impulse = Vec2(4.0, 0.0);
  loop.submit(push);
  loop.submit(message(MessageType::kStep));
  ASSERT_TRUE(wait_for([&] { return snap(loop).s.pushes == 1; }, 1.0));
  EXPECT_DOUBLE_EQ(snap(loop).s.last_push.x(), 4.0);
  pause.paused = false;
  loop.submit(pause);
  // Pushed forward: stepping in place the CoM stays within 1 mm of x = 0; the 4 N·s push moves it
  // about 7 mm (the re-plan inside the cycle, push_check_interval, catches it within 10 ms).
  ASSERT_TRUE(wait_for([&] { return snap(loop).f.com.x() > 0.005; }, 2.0));
  loop.submit(message(MessageType::kReset));
  ASSERT_TRUE(wait_for([&] { return snap(loop).s.pushes == 0; }, 1.0));
  EXPECT_LT(snap(loop).f.time, 0.5);
  ClientMessage save = message(MessageType::kSave);
  loop.submit(save);  // no output directory: refused with an error event
  ASSERT_TRUE(wait_for([&] { return !loop.take_events().empty(); }, 1.0));
  loop.stop();
}
