#pragma once
/// @file
/// @brief The message protocol of `cpwalk serve` (docs/serve.md): parsing and validating what a
/// browser sends, and the JSON of what the server answers. Pure: no network, no simulator, so it
/// is unit-tested and fuzzed on its own (fuzz/fuzz_serve_protocol.cpp).
///
/// A client message is one JSON object of at most kMaxMessageBytes bytes with a known `type` and
/// only the fields of that type; every number is finite and within its hard bound
/// (ProtocolLimits). Velocity commands inside their hard bound are then clamped to the
/// controller's velocity limits (reported by ParsedMessage::clamped). Anything else is rejected
/// with an error text naming the field and the value; parsing never throws.

#include <cstddef>
#include <string>
#include <string_view>

#include "cpwalk/core/types.hpp"
#include "cpwalk/settings/controller_settings.hpp"

namespace cpwalk::serve {

/// @brief Longest client message accepted (bytes of JSON text).
inline constexpr std::size_t kMaxMessageBytes = 4096;

/// @brief What a client asks for.
enum class MessageType : int {
  kCommand,  ///< velocity command (robot frame), `vx`, `vy`, `wz`, optional `seq`
  kPush,     ///< impulse on the CoM (world frame), `ix`, `iy` N·s, optional `duration` s
  kPull,     ///< horizontal force on the hands (world frame), `fx`, `fy` N, `duration` s
  kSpeed,    ///< real-time factor `factor`
  kPause,    ///< `paused`: true or false
  kStep,     ///< one control cycle (while paused)
  kReset,    ///< a fresh run: the robot standing at the origin
  kSave,     ///< write the run so far to the output directory and start a fresh run
};

/// @brief Hard bounds of the fields (a value beyond is rejected, not clamped).
struct ProtocolLimits {
  VelocityLimits velocity;          ///< the controller's limits: commands are clamped to them
  double max_command = 10.0;        ///< m/s and rad/s: |vx|, |vy|, |wz| beyond are rejected
  double max_impulse = 40.0;        ///< N·s, |(ix, iy)|
  double max_push_duration = 0.5;   ///< s
  double max_force = 100.0;         ///< N, |(fx, fy)|
  double max_pull_duration = 10.0;  ///< s
  double min_speed = 0.1;           ///< slowest real-time factor
  double max_speed = 4.0;           ///< fastest real-time factor
};

/// @brief A validated client message: the fields of its type are set, the others are zero.
struct ClientMessage {
  MessageType type = MessageType::kCommand;  ///< the message's type
  long seq = -1;                             ///< the client's sequence number, −1 when absent
  VelocityCommand command;                   ///< kCommand: clamped to the velocity limits
  Vec2 impulse{0, 0};                        ///< kPush: N·s, world frame
  Vec2 force{0, 0};                          ///< kPull: N, world frame
  double duration = 0.0;                     ///< kPush, kPull: s
  double factor = 1.0;                       ///< kSpeed: real-time factor
  bool paused = false;                       ///< kPause
};

/// @brief Outcome of parse_client_message().
struct ParsedMessage {
  bool ok = false;        ///< the message is valid (`message` is set)
  bool clamped = false;   ///< kCommand: the command was clamped to the velocity limits
  ClientMessage message;  ///< the message, when ok
  std::string error;      ///< why it was rejected, when not ok
};

/// @brief Parses and validates one client message (see the file comment). Never throws.
ParsedMessage parse_client_message(std::string_view text, const ProtocolLimits& limits);

/// @brief The name of a message type as it appears in `type` ("command", "push", …).
std::string_view to_string(MessageType type);

/// @brief The server's answer to a rejected message: {"type":"error","error":…,"seq":…}.
std::string error_json(std::string_view error, long seq = -1);

}  // namespace cpwalk::serve
