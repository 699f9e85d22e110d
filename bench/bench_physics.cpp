// The full robot's physics, timed in its closed loop (issue 15, "the physics decision";
// docs/performance.md): a shipped scenario on each robot, as `cpwalk run --sim mujoco --robot`
// runs it, with MuJoCo's own timers (mjData.timer through mjcb_time) on.
//
//   bench_physics [--scenario FILE] [--robot NAME_OR_DIR]... [--repeat N] [--integrator I]
//
// (--integrator sets `mujoco.integrator`: model, implicit or Euler.)
// Per robot (default: every shipped one, models/robots.yaml; CPWALK_DATA_DIR selects another
// data root, e.g. one whose models differ in their <option>) and run it prints the loop's CPU
// time per physics step and its real-time factor from CPU time (what one core would give: the
// machine is shared, so the wall-clock `real_time_factor` of summary.json is also printed), and
// the CPU µs of one mj_step with its stages: position (kinematics, inertia, collision, making
// the constraints), velocity, actuation, the constraint solver, and the integrator (mj_step
// minus mj_forward: the implicit integrator's velocity derivatives, or Euler's damping solve).
// The stage times are wall-clock shares of the loop's wall time, scaled to its CPU time.

#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "cpwalk/analysis/robot_scaling.hpp"
#include "cpwalk/io/robots.hpp"
#include "cpwalk/io/yaml_io.hpp"
#include "cpwalk/mujoco/mujoco_plant.hpp"
#include "cpwalk/sim/closed_loop.hpp"

using namespace cpwalk;

namespace {

mjtNum wall_us() {
  using namespace std::chrono;
  return static_cast<mjtNum>(
             duration_cast<nanoseconds>(steady_clock::now().time_since_epoch()).count()) *
         1e-3;
}

double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
  double loop_cpu_s = 0, loop_wall_s = 0, sim_s = 0;
  long steps = 0;
  double step_us = 0, position_us = 0, velocity_us = 0, actuation_us = 0, constraint_us = 0,
         integrate_us = 0;
  int ncon_max = 0;
  bool fallen = false;
};

// One run of `sc` on the model `model`; the stage times in CPU µs per mj_step.
Timing time_run(const Scenario& sc) {
  sc.validate();
  auto plant = std::make_unique<mujoco::MujocoPlant>(sc, mujoco::MujocoRunOptions{});
  const mujoco::MujocoPlant* p = plant.get();
  ClosedLoop loop(sc, std::move(plant));
  mjcb_time = wall_us;
  const double c0 = cpu_s(), w0 = wall_us();
  const RunLog log = loop.run();
  Timing t;
  t.loop_cpu_s = cpu_s() - c0;
  t.loop_wall_s = (wall_us() - w0) * 1e-6;
  mjcb_time = nullptr;
  const mjData* d = p->data();
  t.sim_s = log.duration_s;
  t.fallen = log.fallen;
  t.steps = d->timer[mjTIMER_STEP].number;
  const double scale = t.loop_cpu_s / t.loop_wall_s / static_cast<double>(t.steps);
  auto us = [&](int k) { return d->timer[k].duration * scale; };
  t.step_us = us(mjTIMER_STEP);
  t.position_us = us(mjTIMER_POSITION);
  t.velocity_us = us(mjTIMER_VELOCITY);
  t.actuation_us = us(mjTIMER_ACTUATION);
  t.constraint_us = us(mjTIMER_CONSTRAINT);
  t.integrate_us = us(mjTIMER_STEP) - us(mjTIMER_FORWARD);
  t.ncon_max = d->maxuse_con;
  return t;
}

const char* integrator_name(int i) {
  return i == mjINT_EULER ? "Euler" : i == mjINT_RK4 ? "RK4" : "implicit";
}

void print(const std::string& robot, const Scenario& sc, const Timing& t) {
  const double per_step_us = 1e6 * t.loop_cpu_s / static_cast<double>(t.steps);
  std::printf(
      "%-10s %-9s loop %6.1f us/step (cpu RTF %5.1fx, wall %5.1fx)  mj_step %6.1f us: position "
      "%5.1f velocity %4.1f actuation %4.1f constraint %5.1f integrator %5.1f  ncon<=%d%s\n",
      robot.c_str(), sc.name.c_str(), per_step_us, t.sim_s / t.loop_cpu_s, t.sim_s / t.loop_wall_s,
      t.step_us, t.position_us, t.velocity_us, t.actuation_us, t.constraint_us, t.integrate_us,
      t.ncon_max, t.fallen ? "  FELL" : "");
}

void print_options(const std::string& model) {
  char err[1000] = "";
  mjModel* m = mj_loadXML(model.c_str(), nullptr, err, sizeof err);
  if (!m) return;
  std::printf("%s: integrator %s, solver %d, iterations %d, tolerance %g, cone %d, nv %d\n",
              model.c_str(), integrator_name(m->opt.integrator), m->opt.solver, m->opt.iterations,
              m->opt.tolerance, m->opt.cone, m->nv);
  mj_deleteModel(m);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario = "scenarios/table1.yaml";
  std::vector<std::string> robots;
  int repeat = 1;
  std::string integrator = "model";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--scenario")
      scenario = argv[i + 1];
    else if (a == "--robot")
      robots.emplace_back(argv[i + 1]);
    else if (a == "--repeat")
      repeat = std::max(1, std::atoi(argv[i + 1]));
    else if (a == "--integrator")
      integrator = argv[i + 1];
    else {
      std::fprintf(stderr,
                   "usage: bench_physics [--scenario F] [--robot R]... [--repeat N] "
                   "[--integrator I]\n");
      return 2;
    }
  }
  if (robots.empty())
    for (const ShippedRobot& r : shipped_robots()) robots.push_back(r.name);
  try {
    const Scenario base = load_scenario_file(scenario);
    for (const std::string& name : robots) {
      const ShippedRobot r = find_robot(name);
      print_options(r.model);
      std::printf("mujoco.integrator: %s\n", integrator.c_str());
      Scenario sc = scenario_for_robot(base, r.model);
      sc.mujoco.integrator = integrator;
      for (int k = 0; k < repeat; ++k) print(r.name, sc, time_run(sc));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_physics: %s\n", e.what());
    return 2;
  }
  return 0;
}
