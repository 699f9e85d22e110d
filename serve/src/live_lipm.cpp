// The ideal robot behind LiveSimulation: WalkingController + LipmSimulator, one cycle per step().
#include <algorithm>

#include "cpwalk/controller/walking_controller.hpp"
#include "cpwalk/serve/live_adapters.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"

namespace cpwalk::serve {

namespace {

class LipmLive final : public LiveSimulation {
 public:
  explicit LipmLive(const Scenario& sc)
      : sc_(validated(sc)), ctrl_(sc_.controller, sc_.robot), sim_(sc_.robot, sc_.lipm) {
    scene_.sim = "lipm";
    scene_.period = sc_.controller.sampling_time;
    scene_.step_duration = sc_.controller.step_duration;
    scene_.com_height = sc_.robot.com_height;
    scene_.sole = sc_.robot.sole_polygon;
  }
  const Scene& scene() const override { return scene_; }
  void set_command(const VelocityCommand& c) override { command_ = c; }
  void push(const Vec2& impulse, double) override { sim_.add_impulse(time(), impulse); }
  void pull_hands(const Vec2&, double) override {}  // the ideal robot's hands: ClosedLoop only
  bool step() override {
    if (sim_.state().fallen) return false;
    ControllerInput in = sim_.measure();
    in.time = time();
    in.command = command_;
    requested_ = command_;
    ctrl_.step(in);
    sim_.advance(ctrl_.output(), scene_.period);
    ++k_;
    return true;
  }
  void frame(LiveFrame& f) const override {
    const LipmState& s = sim_.state();
    f.cycle = k_;
    f.time = time();
    f.fallen = s.fallen;
    controller_frame(ctrl_, f);
    f.com = Vec3(s.com.x(), s.com.y(), sc_.robot.com_height * sc_.lipm.com_height_scale);
    f.cp = s.cp;
    f.zmp = s.zmp;
    f.yaw = s.yaw;
    f.left_foot = s.left_foot;
    f.right_foot = s.right_foot;
    f.requested = requested_;
  }
  RunLog finish() override { return RunLog{}; }

 private:
  static const Scenario& validated(const Scenario& sc) {
    sc.validate();
    return sc;
  }
  double time() const { return k_ * scene_.period; }
  Scenario sc_;
  WalkingController ctrl_;
  LipmSimulator sim_;
  Scene scene_;
  VelocityCommand command_{0, 0, 0}, requested_{0, 0, 0};
  long k_ = 0;
};

}  // namespace

std::unique_ptr<LiveSimulation> make_lipm_live(const Scenario& scenario) {
  return std::make_unique<LipmLive>(scenario);
}

}  // namespace cpwalk::serve
