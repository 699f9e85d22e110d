#include "cpwalk/serve/protocol.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>

#include "cpwalk/core/check.hpp"

namespace cpwalk::serve {

namespace {

using Json = nlohmann::json;

struct TypeSpec {
  MessageType type;
  std::string_view name;
  std::initializer_list<std::string_view> fields;  // besides "type" and "seq"
};

const std::array<TypeSpec, 8>& type_specs() {
  static const std::array<TypeSpec, 8> specs{{
      {MessageType::kCommand, "command", {"vx", "vy", "wz"}},
      {MessageType::kPush, "push", {"ix", "iy", "duration"}},
      {MessageType::kPull, "pull", {"fx", "fy", "duration"}},
      {MessageType::kSpeed, "speed", {"factor"}},
      {MessageType::kPause, "pause", {"paused"}},
      {MessageType::kStep, "step", {}},
      {MessageType::kReset, "reset", {}},
      {MessageType::kSave, "save", {}},
  }};
  return specs;
}

// A message being validated: the object and the first error found.
struct Reader {
  const Json& obj;
  std::string error;

  bool fail(std::string text) {
    if (error.empty()) error = std::move(text);
    return false;
  }
  // The number `key` in [lo, hi]; `required` false: absent gives `fallback`.
  double number(std::string_view key, double lo, double hi, bool required, double fallback = 0) {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) fail("missing field \"" + std::string(key) + "\"");
      return fallback;
    }
    if (!it->is_number()) {
      fail("field \"" + std::string(key) + "\": expected a number, got " + it->type_name());
      return fallback;
    }
    const double v = it->get<double>();
    if (!std::isfinite(v) || v < lo || v > hi) {
      fail("field \"" + std::string(key) + "\" = " + format_number(v) + ": expected a number in [" +
           format_number(lo) + ", " + format_number(hi) + "]");
      return fallback;
    }
    return v;
  }
  bool boolean(std::string_view key) {
    const auto it = obj.find(key);
    if (it == obj.end()) return fail("missing field \"" + std::string(key) + "\"");
    if (!it->is_boolean())
      return fail("field \"" + std::string(key) + "\": expected true or false, got " +
                  it->type_name());
    return it->get<bool>();
  }
};

const TypeSpec* find_type(const Json& obj, std::string& error) {
  const auto it = obj.find("type");
  if (it == obj.end() || !it->is_string()) {
    error = "missing field \"type\" (a string)";
    return nullptr;
  }
  const std::string& name = it->get_ref<const std::string&>();
  for (const TypeSpec& s : type_specs())
    if (s.name == name) return &s;
  error = "unknown message type \"" + name.substr(0, 32) + "\"";
  return nullptr;
}

bool known_fields(const Json& obj, const TypeSpec& spec, std::string& error) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string& k = it.key();
    if (k == "type" || k == "seq") continue;
    if (std::find(spec.fields.begin(), spec.fields.end(), k) == spec.fields.end()) {
      error = "unknown field \"" + k.substr(0, 32) + "\" in a \"" + std::string(spec.name) +
              "\" message";
      return false;
    }
  }
  return true;
}

double clamp_to(double v, double limit, bool& clamped) {
  const double c = std::clamp(v, -limit, limit);
  clamped = clamped || c != v;
  return c;
}

void read_fields(Reader& r, const ProtocolLimits& lim, ParsedMessage& p) {
  ClientMessage& m = p.message;
  switch (m.type) {
    case MessageType::kCommand: {
      const double c = lim.max_command;
      m.command.vx = clamp_to(r.number("vx", -c, c, true), lim.velocity.vx, p.clamped);
      m.command.vy = clamp_to(r.number("vy", -c, c, false), lim.velocity.vy, p.clamped);
      m.command.wz = clamp_to(r.number("wz", -c, c, false), lim.velocity.wz, p.clamped);
      break;
    }
    case MessageType::kPush:
      m.impulse = {r.number("ix", -lim.max_impulse, lim.max_impulse, true),
                   r.number("iy", -lim.max_impulse, lim.max_impulse, true)};
      m.duration = r.number("duration", 0.0, lim.max_push_duration, false);
      if (r.error.empty() && m.impulse.norm() > lim.max_impulse)
        r.fail("impulse |(ix, iy)| = " + format_number(m.impulse.norm()) +
               " N*s: expected <= " + format_number(lim.max_impulse));
      break;
    case MessageType::kPull:
      m.force = {r.number("fx", -lim.max_force, lim.max_force, true),
                 r.number("fy", -lim.max_force, lim.max_force, true)};
      m.duration = r.number("duration", 0.0, lim.max_pull_duration, true);
      if (r.error.empty() && m.force.norm() > lim.max_force)
        r.fail("force |(fx, fy)| = " + format_number(m.force.norm()) +
               " N: expected <= " + format_number(lim.max_force));
      break;
    case MessageType::kSpeed:
      m.factor = r.number("factor", lim.min_speed, lim.max_speed, true);
      break;
    case MessageType::kPause:
      m.paused = r.boolean("paused");
      break;
    case MessageType::kStep:
    case MessageType::kReset:
    case MessageType::kSave:
      break;
  }
}

}  // namespace

std::string_view to_string(MessageType type) {
  for (const TypeSpec& s : type_specs())
    if (s.type == type) return s.name;
  return "unknown";
}

ParsedMessage parse_client_message(std::string_view text, const ProtocolLimits& limits) {
  ParsedMessage p;
  if (text.size() > kMaxMessageBytes) {
    p.error = "message of " + std::to_string(text.size()) + " bytes: the limit is " +
              std::to_string(kMaxMessageBytes);
    return p;
  }
  Json obj;
  try {
    obj = Json::parse(text.begin(), text.end());  // rejects NaN, Infinity and overflowing numbers
  } catch (const Json::exception& e) {
    p.error = std::string("malformed JSON: ") + e.what();
    return p;
  }
  if (!obj.is_object()) {
    p.error = std::string("expected a JSON object, got ") + obj.type_name();
    return p;
  }
  const TypeSpec* spec = find_type(obj, p.error);
  if (!spec || !known_fields(obj, *spec, p.error)) return p;
  p.message.type = spec->type;
  Reader r{obj, {}};
  p.message.seq = static_cast<long>(r.number("seq", 0.0, 9007199254740992.0, false, -1.0));
  read_fields(r, limits, p);
  if (!r.error.empty()) {
    p.error = r.error;
    p.clamped = false;
    return p;
  }
  p.ok = true;
  return p;
}

std::string error_json(std::string_view error, long seq) {
  Json j = {{"type", "error"}, {"error", std::string(error)}};
  if (seq >= 0) j["seq"] = seq;
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace cpwalk::serve
