// libFuzzer target: controller cycles (WalkingController::step) fed arbitrary bytes as the
// estimated state and the command.
//
// Each input builds a fresh controller with the default settings and robot (so that every
// finding replays from its file alone), runs a nominal closed loop on the ideal robot for a
// number of warm-up cycles chosen by the input (standing, gait initiation, stepping), then runs
// up to kMaxHostileCycles cycles whose inputs the bytes perturb or replace, then
// kRecoveryCycles nominal cycles. Contract checked after every cycle (walking_controller.hpp:
// "step() never throws and never returns NaN"): every number of the output is finite, whatever
// the status, the status and support are valid enum values, the phase is in [0, 1], and the swing
// trajectory evaluates to finite values over the cycle.
//
// Input layout, read front to back (missing bytes read as 0, i.e. "nominal"):
//   byte 0          warm-up cycles W = byte % 48 (a step is 16 cycles: the double-support step,
//                   then single support; stepping is requested from cycle 0)
//   bytes 1-3       nominal command vx, vy, wz: int8 / 127 * (0.3 m/s, 0.06 m/s, 0.4 rad/s)
//                   (beyond the velocity limits, so saturation is exercised)
//   then per hostile cycle: one byte `walk` (bit 0), then for each of the 17 input numbers
//   (time, com x y z, com velocity x y, yaw, yaw rate, left foot x y yaw, right foot x y yaw,
//   command vx vy wz) one mode byte:
//     mode % 4 == 0  nominal value
//     mode % 4 == 1  nominal + int16 / 32767 * small scale (cm, cm/s, a few degrees, ms)
//     mode % 4 == 2  nominal + int16 * large scale (metres to km, rad to 10^4 rad, s to hours)
//     mode % 4 == 3  the next 8 bytes as a raw double (any bit pattern: NaN, inf, denormals)

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"

namespace {

using cpwalk::ControllerInput;
using cpwalk::ControllerOutput;

constexpr int kMaxHostileCycles = 8;
constexpr int kRecoveryCycles = 4;

/// Reads the fuzzer's bytes front to back; past the end every read is 0.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::int16_t i16() {
    const std::uint16_t lo = u8(), hi = u8();
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
  }
  double raw_double() {
    std::uint8_t b[8];
    for (auto& x : b) x = u8();
    double v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

struct FieldScale {
  double small, large;  ///< per unit of int16 / 32767 and per unit of int16
};

constexpr int kFields = 17;
// time, com xyz, com velocity xy, yaw, yaw rate, left foot xy yaw, right foot xy yaw, command.
constexpr std::array<FieldScale, kFields> kScales{{
    {1e-2, 1.0},  // time (s)
    {0.02, 0.1},
    {0.02, 0.1},
    {0.02, 0.1},  // com (m)
    {0.1, 0.1},
    {0.1, 0.1},  // com velocity (m/s)
    {0.1, 0.3},
    {0.3, 0.3},  // yaw (rad), yaw rate (rad/s)
    {0.02, 0.1},
    {0.02, 0.1},
    {0.1, 0.3},  // left foot (m, m, rad)
    {0.02, 0.1},
    {0.02, 0.1},
    {0.1, 0.3},  // right foot
    {0.1, 0.1},
    {0.05, 0.1},
    {0.1, 0.1},  // command (m/s, m/s, rad/s)
}};

double perturb(ByteReader& r, double nominal, const FieldScale& s) {
  switch (r.u8() % 4) {
    case 1:
      return nominal + r.i16() / 32767.0 * s.small;
    case 2:
      return nominal + r.i16() * s.large;
    case 3:
      return r.raw_double();
    default:
      return nominal;
  }
}

ControllerInput hostile_input(ByteReader& r, const ControllerInput& nominal) {
  ControllerInput in = nominal;
  in.walk = (r.u8() & 1) != 0;
  const std::array<double*, kFields> f{&in.time,         &in.com.x(),          &in.com.y(),
                                       &in.com.z(),      &in.com_velocity.x(), &in.com_velocity.y(),
                                       &in.yaw,          &in.yaw_rate,         &in.left_foot.x,
                                       &in.left_foot.y,  &in.left_foot.yaw,    &in.right_foot.x,
                                       &in.right_foot.y, &in.right_foot.yaw,   &in.command.vx,
                                       &in.command.vy,   &in.command.wz};
  for (int i = 0; i < kFields; ++i) *f[i] = perturb(r, *f[i], kScales[i]);
  return in;
}

[[noreturn]] void finding(const char* what, long cycle, const char* phase) {
  std::fprintf(stderr, "fuzz_controller_cycle: FINDING: %s (cycle %ld, %s cycle)\n", what, cycle,
               phase);
  std::abort();
}

bool finite(double v) { return std::isfinite(v); }
template <class M>
bool finite(const M& m) {
  return m.allFinite();
}
bool finite(const cpwalk::Pose2& p) { return finite(p.x) && finite(p.y) && finite(p.yaw); }
bool finite(const cpwalk::SwingFootState& s) {
  return finite(s.position) && finite(s.velocity) && finite(s.acceleration) && finite(s.yaw) &&
         finite(s.yaw_rate) && finite(s.yaw_acc);
}

void check_output(const ControllerOutput& o, const ControllerInput& in, double period, long cycle,
                  const char* phase) {
#define CPWALK_FUZZ_REQUIRE(cond) \
  if (!(cond)) finding("output violates: " #cond, cycle, phase)
  const int status = static_cast<int>(o.status);
  CPWALK_FUZZ_REQUIRE(status >= 0 && status <= 3);
  const int support = static_cast<int>(o.support);
  CPWALK_FUZZ_REQUIRE(support >= 0 && support <= 2);
  CPWALK_FUZZ_REQUIRE(finite(o.command.vx) && finite(o.command.vy) && finite(o.command.wz));
  CPWALK_FUZZ_REQUIRE(finite(o.phase) && o.phase >= 0.0 && o.phase <= 1.0);
  CPWALK_FUZZ_REQUIRE(finite(o.zmp_ref));
  CPWALK_FUZZ_REQUIRE(finite(o.com_ref));
  CPWALK_FUZZ_REQUIRE(finite(o.com_velocity_ref));
  CPWALK_FUZZ_REQUIRE(finite(o.cp_ref));
  CPWALK_FUZZ_REQUIRE(finite(o.yaw_ref) && finite(o.yaw_rate_ref));
  CPWALK_FUZZ_REQUIRE(finite(o.stance_foot));
  CPWALK_FUZZ_REQUIRE(finite(o.landing));
  CPWALK_FUZZ_REQUIRE(finite(o.swing));
  // The swing trajectory is evaluated by the IK anywhere in [t, t + T].
  const double t = std::isfinite(in.time) ? in.time : 0.0;
  CPWALK_FUZZ_REQUIRE(finite(o.swing_trajectory.evaluate(t)));
  CPWALK_FUZZ_REQUIRE(finite(o.swing_trajectory.evaluate(t + 0.5 * period)));
  CPWALK_FUZZ_REQUIRE(finite(o.swing_trajectory.evaluate(t + period)));
#undef CPWALK_FUZZ_REQUIRE
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cpwalk::WalkingControllerSettings settings;
  static const cpwalk::RobotDescription robot;
  static const cpwalk::LipmSimSettings sim_settings;
  const double T = settings.sampling_time;

  ByteReader r(data, size);
  const int warmup = r.u8() % 48;
  const double vx = static_cast<std::int8_t>(r.u8()) / 127.0 * 0.3;
  const double vy = static_cast<std::int8_t>(r.u8()) / 127.0 * 0.06;
  const double wz = static_cast<std::int8_t>(r.u8()) / 127.0 * 0.4;

  cpwalk::WalkingController controller(settings, robot);
  cpwalk::LipmSimulator sim(robot, sim_settings);
  long k = 0;
  auto nominal = [&] {
    ControllerInput in = sim.measure();
    in.time = k * T;
    in.command = {vx, vy, wz};
    in.walk = true;
    return in;
  };
  auto cycle = [&](const ControllerInput& in, const char* phase) {
    const ControllerOutput& out = controller.step(in);
    check_output(out, in, T, k, phase);
    sim.advance(out, T);
    ++k;
  };
  for (int i = 0; i < warmup && !sim.state().fallen; ++i) cycle(nominal(), "warm-up");
  for (int i = 0; i < kMaxHostileCycles && !r.empty() && !sim.state().fallen; ++i) {
    const ControllerInput in = hostile_input(r, nominal());
    cycle(in, "hostile");
  }
  // The robot may have fallen (a physical consequence of hostile references): the outputs must
  // stay finite all the same.
  for (int i = 0; i < kRecoveryCycles; ++i) {
    ControllerInput in = nominal();
    const ControllerOutput& out = controller.step(in);
    check_output(out, in, T, k, "recovery");
    if (!sim.state().fallen) sim.advance(out, T);
    ++k;
  }
  return 0;
}
