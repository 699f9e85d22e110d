// Times ALGLIB's minqp (dense interior point) on exactly the QPs the controller solves in the
// Table I closed loop, side by side with cpwalk's solver on the same problems: the controller's
// structured warm-started path (as run in the loop) and the cold plain dense path. Prints medians
// and ratios, and the largest difference of the solutions. A program, not a test.
//
//   bench_controller_qps [every=4]     (time every `every`-th cycle's QPs with ALGLIB)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "../tests/oracle/alglib_qp.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/sim/lipm_simulator.hpp"

using namespace cpwalk;

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  const int every = argc > 1 ? std::max(1, std::atoi(argv[1])) : 4;
  const Scenario sc = parse_scenario(
      "name: table1\nduration: 20\ncommands:\n  - {t: 0, vx: 0.06, vy: 0.03, wz: 0}\n"
      "  - {t: 6, vx: 0, vy: 0, wz: -0.1}\n  - {t: 14, vx: 0.05, vy: 0, wz: -0.05}\n");
  WalkingController ctrl(sc.controller, sc.robot);
  LipmSimulator sim(sc.robot, sc.lipm);
  qp::QpSettings cold = sc.controller.qp;
  cold.warm_start = false;
  qp::DenseQpSolver dense(2 * sc.controller.horizon_samples() + 2 * sc.controller.steps_in_horizon,
                          ctrl.translation_mpc().max_rows(), cold);
  using Clock = std::chrono::steady_clock;
  std::vector<double> t_ctrl, t_dense, t_alglib, dx;
  int alglib_failures = 0;
  const double T = sc.controller.sampling_time;
  for (int k = 0; k < static_cast<int>(sc.duration / T); ++k) {
    ControllerInput in = sim.measure();
    in.time = k * T;
    const CommandSegment c = sc.command_at(in.time);
    in.command = VelocityCommand{c.vx, c.vy, c.wz};
    const ControllerOutput& out = ctrl.step(in);
    if (ctrl.solved_qps_last_cycle() && k % every == 0) {
      const qp::QpProblem p = ctrl.translation_mpc().last_problem();
      const VecX x_ctrl = ctrl.translation_mpc().last_qp_result().x.head(p.g.size());
      t_ctrl.push_back(1e6 * ctrl.translation_mpc().last_qp_result().solve_time);
      auto t0 = Clock::now();
      dense.solve(p);
      t_dense.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      qp::testing::AlglibQp a;
      t0 = Clock::now();
      a.setup(p, qp::testing::AlglibAlgo::kDenseIpm, 1e-9);
      const int term = a.optimize();
      t_alglib.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      if (term <= 0) {
        ++alglib_failures;
      } else {
        dx.push_back((a.solution() - x_ctrl).lpNorm<Eigen::Infinity>());
      }
    }
    sim.advance(out, T);
  }
  const double mc = median(t_ctrl), md = median(t_dense), ma = median(t_alglib);
  std::printf("translation QPs of the Table I loop: %zu problems (n = %d)\n", t_ctrl.size(),
              2 * sc.controller.horizon_samples() + 2 * sc.controller.steps_in_horizon);
  std::printf("%-44s %12s %10s\n", "", "median us", "ratio");
  std::printf("%-44s %12.1f %10.2f\n", "cpwalk, structured + warm start (in the loop)", mc, 1.0);
  std::printf("%-44s %12.1f %10.2f\n", "cpwalk, cold, plain dense (factors H)", md, md / mc);
  std::printf("%-44s %12.1f %10.2f\n", "ALGLIB minqp dense IPM (setup + solve)", ma, ma / mc);
  std::printf("largest |x_alglib - x_cpwalk|: %.2e (ALGLIB failures: %d)\n",
              dx.empty() ? 0.0 : *std::max_element(dx.begin(), dx.end()), alglib_failures);
  return 0;
}
