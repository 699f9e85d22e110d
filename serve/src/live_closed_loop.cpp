// Either plant behind LiveSimulation, through the one closed loop (ClosedLoop,
// sim/closed_loop.hpp): commands and pushes between cycles, one cycle per step(), the log kept for
// `save`.
#include <algorithm>

#include "cpwalk/serve/closed_loop_live.hpp"
#include "cpwalk/serve/live_adapters.hpp"
#include "cpwalk/sim/closed_loop.hpp"
#include "cpwalk/sim/lipm_plant.hpp"

namespace cpwalk::serve {

namespace {

class ClosedLoopLive final : public LiveSimulation {
 public:
  ClosedLoopLive(const Scenario& sc, std::unique_ptr<Plant> plant, GeomHook hook)
      : loop_(sc, std::move(plant)), hook_(std::move(hook)) {
    scene_.sim = loop_.plant().name();
    scene_.period = sc.controller.sampling_time;
    scene_.step_duration = sc.controller.step_duration;
    scene_.com_height = loop_.plant().robot().com_height;
    scene_.sole = loop_.plant().robot().sole_polygon;
    if (hook_.describe) hook_.describe(scene_.geoms);
  }
  const Scene& scene() const override { return scene_; }
  void set_command(const VelocityCommand& c) override { loop_.set_command(c); }
  void push(const Vec2& impulse, double duration) override {
    loop_.push_now({impulse.x(), impulse.y(), 0.0}, duration);
  }
  void pull_hands(const Vec2& force, double duration) override {
    ExternalForce f;
    f.target = "hands";
    f.duration = duration;
    f.force = {force.x(), force.y(), 0.0};
    loop_.force_now(f);
  }
  bool step() override { return loop_.step(); }
  void frame(LiveFrame& f) const override;
  RunLog finish() override { return loop_.finish(); }

 private:
  ClosedLoop loop_;
  GeomHook hook_;
  Scene scene_;
};

void ClosedLoopLive::frame(LiveFrame& f) const {
  const LogRow& r = loop_.last_row();
  f.cycle = loop_.cycles_run();
  f.time = loop_.time();
  f.fallen = r[Col::fallen] != 0.0;
  controller_frame(loop_.controller(), f);
  f.com = Vec3(r[Col::com_x], r[Col::com_y], r[Col::com_z]);
  if (f.cycle == 0) f.com.z() = scene_.com_height;
  f.cp = Vec2(r[Col::cp_x], r[Col::cp_y]);
  f.zmp = Vec2(r[Col::zmp_x], r[Col::zmp_y]);
  f.yaw = r[Col::yaw];
  f.left_foot = Pose2{r[Col::lfoot_x], r[Col::lfoot_y], r[Col::lfoot_yaw]};
  f.right_foot = Pose2{r[Col::rfoot_x], r[Col::rfoot_y], r[Col::rfoot_yaw]};
  f.requested = VelocityCommand{r[Col::cmd_sum_vx], r[Col::cmd_sum_vy], r[Col::cmd_sum_wz]};
  f.external_force = Vec2(r[Col::ext_fx], r[Col::ext_fy]);
  if (hook_.poses) hook_.poses(f.geom_poses);
}

}  // namespace

std::unique_ptr<LiveSimulation> make_closed_loop_live(const Scenario& scenario,
                                                      std::unique_ptr<Plant> plant, GeomHook hook) {
  return std::make_unique<ClosedLoopLive>(scenario, std::move(plant), std::move(hook));
}

std::unique_ptr<LiveSimulation> make_lipm_live(const Scenario& scenario) {
  return make_closed_loop_live(scenario, make_lipm_plant(scenario), {});
}

}  // namespace cpwalk::serve
