// The whole-body IK per call (issue 15, Google Benchmark; docs/ik.md, "Speed"), on every shipped
// robot (models/robots.yaml) with the IK's default settings, as the full-robot loop uses it.
//
//   bench_ik [--benchmark_filter=REGEX] [--benchmark_repetitions=N] ...
//
// BM_IkWalk/<robot>  one solve() of a 200 Hz walking stream (two 0.64 s steps: the swing sole
//                    0.15 m forward with a 3 cm lift and a 0.1 rad turn, the CoM at 0.2 m/s with
//                    a 2 cm sway, pelvis and trunk yaw following), each call seeded with the
//                    previous call's solution as MujocoPlant::ik_step does. The stream and its
//                    seeds are recorded once and replayed in order, so every call repeats the
//                    loop's work exactly (the IK is deterministic). Counter `iterations`: the
//                    IK iterations per call.
// BM_IkCold/<robot>  one solve() of the stream's first targets from the posture (several
//                    iterations: the cost of an iteration).

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cpwalk/io/robots.hpp"
#include "cpwalk/mujoco/whole_body_ik.hpp"

using namespace cpwalk;
using cpwalk::mujoco::IkTargets;
using cpwalk::mujoco::WholeBodyIk;
using cpwalk::mujoco::WholeBodyIkSettings;

namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

double quintic(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

// The walking targets at `time` (s) from the posture's feet and CoM `p`.
IkTargets walk_targets(const IkTargets& p, double time) {
  constexpr double kPeriod = 0.64, kReach = 0.064, kSwing = 0.15;
  const Vec3 left0 = p.left_sole.position;
  const Vec3 right0 = p.right_sole.position - Vec3(kSwing / 2, 0, 0);
  const double ph1 = std::clamp(time / kPeriod, 0.0, 1.0);
  const double ph2 = std::clamp(time / kPeriod - 1.0, 0.0, 1.0);
  const auto lift = [](double s) { return 0.03 * 16 * s * s * (1 - s) * (1 - s); };
  IkTargets t = p;
  t.left_sole.position = left0 + Vec3(kSwing * quintic(ph2), 0, lift(ph2));
  t.left_sole.yaw = p.left_sole.yaw + 0.1 * quintic(ph2);
  t.right_sole.position = right0 + Vec3(kSwing * quintic(ph1), 0, lift(ph1));
  t.right_sole.yaw = p.right_sole.yaw + 0.1 * quintic(ph1);
  const double x2_start = left0.x() + kReach, x2_end = right0.x() + kSwing + kReach;
  t.com.x() = time <= kPeriod ? left0.x() - kReach + 2 * kReach * ph1
                              : x2_start + (x2_end - x2_start) * ph2;
  const double sway = time <= kPeriod ? 0.02 : -0.02;
  t.com.y() = p.com.y() + sway * std::sin(M_PI * (time <= kPeriod ? ph1 : ph2));
  t.pelvis_yaw = 0.5 * (t.left_sole.yaw + t.right_sole.yaw);
  t.torso_yaw = t.pelvis_yaw;
  return t;
}

// One robot's model, IK and recorded stream (targets, and the seed each call gets).
struct Fixture {
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<WholeBodyIk> ik;
  std::vector<IkTargets> targets;
  std::vector<VecX> seeds;
};

Fixture make_fixture(const std::string& path) {
  Fixture f;
  char err[1000] = "";
  f.model.reset(mj_loadXML(path.c_str(), nullptr, err, sizeof err));
  if (!f.model) throw ConfigError("bench_ik: " + path + ": " + err);
  WholeBodyIkSettings s;  // as MujocoPlant: the torso-yaw joint only where the model has one
  if (mj_name2id(f.model.get(), mjOBJ_JOINT, s.torso_yaw_joint.c_str()) < 0)
    s.torso_yaw_joint.clear();
  f.ik = std::make_unique<WholeBodyIk>(f.model.get(), s);
  const IkTargets posture = f.ik->forward(f.ik->posture().data());
  VecX seed = f.ik->posture();
  for (int k = 0; k < 10; ++k) seed = f.ik->solve(walk_targets(posture, 0.0), seed.data()).qpos;
  constexpr double kDt = 0.005;
  for (int k = 1; k <= 256; ++k) {
    f.targets.push_back(walk_targets(posture, k * kDt));
    f.seeds.push_back(seed);
    seed = f.ik->solve(f.targets.back(), seed.data()).qpos;
  }
  return f;
}

void bm_walk(benchmark::State& state, Fixture* f) {
  const std::size_t n = f->targets.size();
  std::size_t k = 0;
  long iterations = 0, calls = 0;
  for (auto _ : state) {
    const auto& r = f->ik->solve(f->targets[k], f->seeds[k].data());
    benchmark::DoNotOptimize(r.qpos.data());
    iterations += r.iterations;
    ++calls;
    k = k + 1 == n ? 0 : k + 1;
  }
  state.counters["iterations"] = static_cast<double>(iterations) / std::max(1L, calls);
}

void bm_cold(benchmark::State& state, Fixture* f) {
  const IkTargets first = f->targets.front();
  const VecX posture = f->ik->posture();
  long iterations = 0, calls = 0;
  for (auto _ : state) {
    const auto& r = f->ik->solve(first, posture.data());
    benchmark::DoNotOptimize(r.qpos.data());
    iterations += r.iterations;
    ++calls;
  }
  state.counters["iterations"] = static_cast<double>(iterations) / std::max(1L, calls);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::vector<std::unique_ptr<Fixture>> fixtures;
  for (const ShippedRobot& r : shipped_robots()) {
    fixtures.push_back(std::make_unique<Fixture>(make_fixture(r.model)));
    benchmark::RegisterBenchmark(("BM_IkWalk/" + r.name).c_str(), bm_walk, fixtures.back().get());
    benchmark::RegisterBenchmark(("BM_IkCold/" + r.name).c_str(), bm_cold, fixtures.back().get());
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
