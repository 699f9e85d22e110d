#pragma once
/// @file
/// @brief The JSON of the server's messages (docs/serve.md): `hello` on connection, `state` at
/// the stream rate. Pure, like protocol.hpp.

#include <string>

#include "cpwalk/serve/live_simulation.hpp"
#include "cpwalk/serve/protocol.hpp"

namespace cpwalk::serve {

/// @brief The server's side of the state: the loop's pacing, the command channel, the clients.
struct LoopStatus {
  bool paused = false;           ///< stepping paused
  double speed = 1.0;            ///< real-time factor
  long cmd_seq = -1;             ///< `seq` of the last command applied to a cycle
  long cmd_latency_cycles = -1;  ///< cycles from its arrival to the cycle that used it
  double cmd_latency_ms = -1.0;  ///< ms from its arrival to the start of the cycle that used it
  int driver = -1;               ///< id of the client whose commands are applied, −1: none
  int clients = 0;               ///< clients connected
  int pushes = 0;                ///< pushes applied since the reset
  Vec2 last_push{0, 0};          ///< N·s, the last push
  double last_push_time = -1.0;  ///< s, when (−1: none)
  Vec2 velocity{0, 0};  ///< m/s, robot frame: the CoM's mean velocity over the last stride (2 T_sp)
  double step_us_median = 0.0;  ///< µs, the whole cycle (controller and plant), recent cycles
  double step_us_p99 = 0.0;     ///< µs
  long late_cycles = 0;         ///< cycles that started more than a period late
  bool recording = false;       ///< cycles are being logged for `save`
};

/// @brief {"type":"hello", …}: the client's id, the scene, the limits, "live" or "replay".
std::string hello_json(const Scene& scene, const ProtocolLimits& limits, int client_id,
                       const std::string& mode);
/// @brief {"type":"state", …}: the frame and the loop's status.
std::string state_json(const LiveFrame& f, const LoopStatus& s);
/// @brief {"type":"saved","dir":…} (or {"type":"error",…} when `error` is not empty).
std::string saved_json(const std::string& dir, const std::string& error);

}  // namespace cpwalk::serve
