// libFuzzer target: the message parser of `cpwalk serve` (serve/src/protocol.cpp) on arbitrary
// bytes. A finding: a crash or sanitizer report, an exception escaping, or a result that breaks
// the protocol's promises: an accepted message with a non-finite or out-of-bounds number, a
// rejected one without an error text, or an error reply that is not valid JSON.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string_view>

#include "cpwalk/serve/protocol.hpp"

namespace {

void finding(const char* what) {
  std::fprintf(stderr, "FINDING: %s\n", what);
  std::abort();
}

void check_accepted(const cpwalk::serve::ParsedMessage& p,
                    const cpwalk::serve::ProtocolLimits& lim) {
  const auto& m = p.message;
  const double v[] = {m.command.vx, m.command.vy, m.command.wz, m.impulse.x(), m.impulse.y(),
                      m.force.x(),  m.force.y(),  m.duration,   m.factor};
  for (double x : v)
    if (!std::isfinite(x)) finding("accepted a non-finite number");
  if (std::abs(m.command.vx) > lim.velocity.vx || std::abs(m.command.vy) > lim.velocity.vy ||
      std::abs(m.command.wz) > lim.velocity.wz)
    finding("a command beyond the velocity limits");
  if (m.impulse.norm() > lim.max_impulse || m.force.norm() > lim.max_force)
    finding("a push or pull beyond its bound");
  if (m.factor < lim.min_speed || m.factor > lim.max_speed) finding("a speed beyond its bounds");
  if (m.duration < 0 || m.duration > lim.max_pull_duration) finding("a duration out of bounds");
  if (!p.error.empty()) finding("accepted with an error text");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const cpwalk::serve::ProtocolLimits lim;
  try {
    const cpwalk::serve::ParsedMessage p = cpwalk::serve::parse_client_message(text, lim);
    if (p.ok) {
      check_accepted(p, lim);
    } else {
      if (p.error.empty()) finding("rejected without an error text");
      const auto j = nlohmann::json::parse(cpwalk::serve::error_json(p.error, p.message.seq));
      if (!j.is_object()) finding("the error reply is not an object");
    }
  } catch (...) {
    finding("an exception escaped");
  }
  return 0;
}
