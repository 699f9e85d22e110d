// Scenario: the command in force and validation (io/scenario.hpp).

#include "cpwalk/io/scenario.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "cpwalk/core/check.hpp"

namespace cpwalk {
namespace {

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void finite(const std::string& field, double v) {
  if (!std::isfinite(v)) fail_field(field, num(v), "a finite number");
}

void positive(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) fail_field(field, num(v), "a finite number > 0");
}

void nonnegative(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v >= 0.0)) fail_field(field, num(v), "a finite number >= 0");
}

void finite3(const std::string& field, const std::array<double, 3>& a) {
  for (std::size_t k = 0; k < 3; ++k) finite(field + "[" + std::to_string(k) + "]", a[k]);
}

template <class T>
void validate_nested(const T& s, const char* prefix) {
  try {
    s.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(std::string(prefix) + e.what());
  }
}

std::string item(const char* list, std::size_t i, const char* field) {
  return std::string(list) + "[" + std::to_string(i) + "]." + field;
}

}  // namespace

CommandSegment Scenario::command_at(double t) const {
  // Last segment with seg.t <= t (commands are sorted); zero before the first.
  CommandSegment current;
  for (const CommandSegment& c : commands) {
    if (c.t > t) break;
    current = c;
  }
  return current;
}

void Scenario::validate() const {
  positive("duration", duration);
  nonnegative("start_stepping", start_stepping);

  for (std::size_t i = 0; i < commands.size(); ++i) {
    const CommandSegment& c = commands[i];
    finite(item("commands", i, "t"), c.t);
    finite(item("commands", i, "vx"), c.vx);
    finite(item("commands", i, "vy"), c.vy);
    finite(item("commands", i, "wz"), c.wz);
    if (i > 0 && c.t < commands[i - 1].t)
      fail_field(item("commands", i, "t"), num(c.t),
                 "a time >= commands[" + std::to_string(i - 1) + "].t (" + num(commands[i - 1].t) +
                     "): commands are sorted by t");
  }
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const Push& p = pushes[i];
    nonnegative(item("pushes", i, "t"), p.t);
    finite3(item("pushes", i, "impulse"), p.impulse);
    nonnegative(item("pushes", i, "duration"), p.duration);
  }
  for (std::size_t i = 0; i < forces.size(); ++i) {
    const ExternalForce& f = forces[i];
    nonnegative(item("forces", i, "t"), f.t);
    nonnegative(item("forces", i, "duration"), f.duration);
    if (f.target.empty())
      fail_field(item("forces", i, "target"), "\"\"", "com, hands or a body name");
    finite3(item("forces", i, "force"), f.force);
    finite3(item("forces", i, "torque"), f.torque);
  }

  // The controller's settings and robot, with every check of the controller's constructor.
  validate_controller_setup(controller, robot);
  validate_nested(lipm, "lipm.");
  validate_nested(mujoco, "mujoco.");
  validate_nested(compensator, "compensator.");
  validate_nested(admittance, "admittance.");

  // The simulator integrates a whole number of its steps per control period (at most
  // kMaxSamplingTime / kMinLipmTimeStep = 10^5 of them: both are bounded, the ratio is finite).
  const double ratio = controller.sampling_time / lipm.time_step;
  if (!std::isfinite(ratio) || std::round(ratio) < 1.0 ||
      std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    fail_field("lipm.time_step", num(lipm.time_step),
               "a divisor of controller.sampling_time (" + num(controller.sampling_time) + ")");
}

}  // namespace cpwalk
