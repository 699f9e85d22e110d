#pragma once
/// @file
/// @brief The simulation thread of `cpwalk serve`: steps a LiveSimulation in real time (times a
/// speed factor), takes the clients' messages between cycles and publishes a snapshot after each.
///
/// Threading (docs/serve.md): the network thread only ever calls submit(), snapshot() and
/// take_events(); each takes a mutex held for a copy of a few kilobytes at most, never across a
/// control cycle or any I/O, so the control loop never waits for the network.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cpwalk/serve/live_simulation.hpp"
#include "cpwalk/serve/messages.hpp"
#include "cpwalk/serve/protocol.hpp"

namespace cpwalk::serve {

/// @brief Writes a finished run (the `save` message) and returns its directory; runs on a worker
/// thread. Throws on failure (reported to the clients).
using SaveFunction = std::function<std::string(RunLog log, int index)>;

/// @brief The simulation thread (see the file comment).
class SimLoop {
 public:
  /// @brief Makes the first run with `factory` (throws what it throws); `save` may be empty
  /// (then `save` messages are refused).
  SimLoop(LiveFactory factory, SaveFunction save);
  ~SimLoop();
  SimLoop(const SimLoop&) = delete;
  SimLoop& operator=(const SimLoop&) = delete;

  /// @brief Starts the thread (paused or not) at real-time factor `speed`.
  void start(bool paused = false, double speed = 1.0);
  /// @brief Stops and joins the thread (and a save in progress).
  void stop();

  /// @brief Queues a validated message for the next cycle boundary; false when the queue is full.
  bool submit(const ClientMessage& m);
  /// @brief The latest frame and status; `version` is incremented by each publication.
  void snapshot(LiveFrame& frame, LoopStatus& status, long& version) const;
  /// @brief Messages for every client produced by the loop (e.g. "saved"), oldest first.
  std::vector<std::string> take_events();
  /// @brief The scene (fixed for the server's life).
  const Scene& scene() const { return scene_; }
  /// @brief Sets the client fields of the published status (network thread).
  void set_clients(int clients, int driver) {
    clients_ = clients;
    driver_ = driver;
  }
  /// @brief Control cycles run since the start (all runs).
  long cycles() const { return cycles_.load(); }

 private:
  struct Op {
    ClientMessage msg;
    long arrival = 0;  // cycles() when it arrived
    std::chrono::steady_clock::time_point arrived;
  };
  static constexpr std::size_t kInbox = 64;
  static constexpr std::size_t kTimingWindow = 250;

  LiveFactory factory_;
  SaveFunction save_;
  std::unique_ptr<LiveSimulation> sim_;
  Scene scene_;
  std::thread thread_, saver_;
  std::atomic<bool> stop_{false};
  std::atomic<long> cycles_{0};
  std::atomic<int> clients_{0}, driver_{-1};

  mutable std::mutex inbox_mutex_;
  std::condition_variable wake_;
  std::vector<Op> inbox_, draining_;

  mutable std::mutex frame_mutex_;
  LiveFrame published_;
  LoopStatus published_status_;
  long version_ = 0;
  std::vector<std::string> events_;

  // owned by the simulation thread
  LiveFrame frame_;
  LoopStatus status_;
  bool single_step_ = false;
  Op pending_command_;  // the last command applied, until a cycle has used it
  bool have_pending_command_ = false;
  int save_index_ = 0;
  std::vector<std::pair<double, Vec2>> com_history_;  // (t, com) ring over a stride
  std::size_t history_head_ = 0, history_count_ = 0;
  std::array<double, kTimingWindow> step_us_{};
  std::size_t timing_count_ = 0;

  void run();
  void drain();
  void apply(const Op& op);
  void reset(bool save);
  void one_cycle();
  void publish();
  void update_velocity();
  void update_timing(double us);
  void post_event(std::string json);
};

}  // namespace cpwalk::serve
