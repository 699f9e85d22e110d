#include "cpwalk/serve/messages.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace cpwalk::serve {

namespace {

using Json = nlohmann::json;

// 0.01 mm / 1e-5 rad is below what the page can show; shorter JSON. Never NaN on the wire.
double r5(double v) { return std::isfinite(v) ? std::round(v * 1e5) / 1e5 : 0.0; }
Json vec(const Vec2& v) { return Json::array({r5(v.x()), r5(v.y())}); }
Json vec(const Vec3& v) { return Json::array({r5(v.x()), r5(v.y()), r5(v.z())}); }
Json pose(const Pose2& p) { return Json::array({r5(p.x), r5(p.y), r5(p.yaw)}); }
Json cmd(const VelocityCommand& c) {
  return {{"vx", r5(c.vx)}, {"vy", r5(c.vy)}, {"wz", r5(c.wz)}};
}
std::string dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

Json scene_json(const Scene& s) {
  Json geoms = Json::array();
  for (const GeomInfo& g : s.geoms)
    geoms.push_back({{"type", g.type}, {"size", g.size}, {"rgba", g.rgba}});
  Json sole = Json::array();
  for (const Vec2& v : s.sole) sole.push_back(vec(v));
  return {{"sim", s.sim},
          {"period", s.period},
          {"step_duration", s.step_duration},
          {"com_height", s.com_height},
          {"geoms", geoms},
          {"sole", sole}};
}

}  // namespace

std::string hello_json(const Scene& scene, const ProtocolLimits& l, int client_id,
                       const std::string& mode) {
  const Json limits = {{"vx", l.velocity.vx},
                       {"vy", l.velocity.vy},
                       {"wz", l.velocity.wz},
                       {"max_impulse", l.max_impulse},
                       {"max_push_duration", l.max_push_duration},
                       {"max_force", l.max_force},
                       {"max_pull_duration", l.max_pull_duration},
                       {"min_speed", l.min_speed},
                       {"max_speed", l.max_speed},
                       {"max_message_bytes", kMaxMessageBytes}};
  return dump({{"type", "hello"},
               {"client", client_id},
               {"mode", mode},
               {"scene", scene_json(scene)},
               {"limits", limits}});
}

std::string state_json(const LiveFrame& f, const LoopStatus& s) {
  Json plan = Json::array();
  for (int i = 0; i < f.plan_count; ++i) plan.push_back(pose(f.plan[i]));
  Json geoms = Json::array();
  for (double v : f.geom_poses) geoms.push_back(r5(v));
  Json j = {{"type", "state"},
            {"cycle", f.cycle},
            {"t", r5(f.time)},
            {"fallen", f.fallen},
            {"status", f.status},
            {"qp_status", f.qp_status},
            {"mode", f.mode},
            {"support", f.support},
            {"cycle_us", r5(f.cycle_us)},
            {"push_recovery", f.push_recovery},
            {"com", vec(f.com)},
            {"cp", vec(f.cp)},
            {"zmp", vec(f.zmp)},
            {"zmp_ref", vec(f.zmp_ref)},
            {"yaw", r5(f.yaw)},
            {"lfoot", pose(f.left_foot)},
            {"rfoot", pose(f.right_foot)},
            {"landing", pose(f.landing)},
            {"swing", vec(f.swing)},
            {"plan", plan},
            {"cmd", cmd(f.requested)},
            {"applied", cmd(f.applied)},
            {"ext_force", vec(f.external_force)},
            {"geoms", geoms}};
  j["loop"] = {{"paused", s.paused},
               {"speed", s.speed},
               {"cmd_seq", s.cmd_seq},
               {"cmd_latency_cycles", s.cmd_latency_cycles},
               {"cmd_latency_ms", r5(s.cmd_latency_ms)},
               {"driver", s.driver},
               {"clients", s.clients},
               {"pushes", s.pushes},
               {"last_push", vec(s.last_push)},
               {"last_push_t", r5(s.last_push_time)},
               {"velocity", vec(s.velocity)},
               {"step_us_median", r5(s.step_us_median)},
               {"step_us_p99", r5(s.step_us_p99)},
               {"late_cycles", s.late_cycles},
               {"recording", s.recording}};
  return dump(j);
}

std::string saved_json(const std::string& dir, const std::string& error) {
  if (!error.empty()) return error_json(error);
  return dump({{"type", "saved"}, {"dir", dir}});
}

}  // namespace cpwalk::serve
