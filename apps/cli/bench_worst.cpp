#include "bench_worst.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "cpwalk/analysis/stress_loop.hpp"
#include "cpwalk/sim/scenario_runner.hpp"

namespace cpwalk::cli {

namespace {

struct Tail {
  double median = 0, p99 = 0, p999 = 0, max = 0;
  long n = 0;
};

Tail tail_of(const std::vector<double>& v) {
  Tail t;
  t.n = static_cast<long>(v.size());
  if (v.empty()) return t;
  t.median = percentile(v, 0.5);
  t.p99 = percentile(v, 0.99);
  t.p999 = percentile(v, 0.999);
  t.max = *std::max_element(v.begin(), v.end());
  return t;
}

std::string tail_json(const Tail& t) {
  char b[200];
  std::snprintf(b, sizeof b,
                "{\"cycles\": %ld, \"median\": %.3f, \"p99\": %.3f, \"p99_9\": %.3f, "
                "\"max\": %.3f}",
                t.n, t.median, t.p99, t.p999, t.max);
  return b;
}

// What the stress loop's runs recorded: each cycle's shortest time over the repeats and the
// first run's counters.
struct WorstRuns {
  std::vector<double> time_us;
  std::vector<std::vector<double>> repeat_us;  // each repeat's time of each cycle
  std::vector<char> measured, pushed;
  std::vector<int> iters;
  int max_t_iter = 0, max_o_iter = 0;
  long capped = 0, fallback = 0, invalid = 0, restarts = 0, done = 0;

  void record_first(const ControllerOutput& out, bool first, bool after_push) {
    time_us.push_back(out.total_us);
    repeat_us[0].push_back(out.total_us);
    measured.push_back(first ? 0 : 1);  // a controller's first cycle sets itself up
    pushed.push_back(after_push ? 1 : 0);
    iters.push_back(out.translation_iterations + out.orientation_iterations);
    max_t_iter = std::max(max_t_iter, out.translation_iterations);
    max_o_iter = std::max(max_o_iter, out.orientation_iterations);
    if (out.translation_status == qp::QpStatus::kMaxIterations ||
        out.orientation_status == qp::QpStatus::kMaxIterations)
      ++capped;
    if (out.status == CycleStatus::kFallbackPreviousPlan ||
        out.status == CycleStatus::kFallbackCapture)
      ++fallback;
    if (out.status == CycleStatus::kInvalidInput) ++invalid;
  }
  // False when the repeat ran another cycle than the first run (its iteration count differs).
  bool record_repeat(const ControllerOutput& out, std::size_t k, int rep) {
    if (k >= iters.size() || iters[k] != out.translation_iterations + out.orientation_iterations)
      return false;
    time_us[k] = std::min(time_us[k], out.total_us);
    repeat_us[static_cast<std::size_t>(rep)][k] = out.total_us;
    return true;
  }
  // The measured cycles' tails: all, and the 3 cycles after each push.
  std::pair<Tail, Tail> tails() const {
    std::vector<double> all, after_push;
    all.reserve(time_us.size());
    for (std::size_t k = 0; k < time_us.size(); ++k) {
      if (!measured[k]) continue;
      all.push_back(time_us[k]);
      if (pushed[k]) after_push.push_back(time_us[k]);
    }
    return {tail_of(all), tail_of(after_push)};
  }
  // The slowest measured cycle (of the shortest times): its index, its time in each repeat and
  // whether it is within 3 cycles of a push, as JSON (a slow cycle in every repeat is the
  // cycle's own, not another process's).
  std::string slowest_json() const {
    std::size_t worst = 0;
    for (std::size_t k = 0; k < time_us.size(); ++k)
      if (measured[k] && (!measured[worst] || time_us[k] > time_us[worst])) worst = k;
    std::string j = "{\"cycle\": " + std::to_string(worst) +
                    ", \"after_push\": " + (pushed.empty() || !pushed[worst] ? "false" : "true") +
                    ", \"repeats_us\": [";
    for (std::size_t r = 0; r < repeat_us.size(); ++r) {
      char b[32];
      std::snprintf(b, sizeof b, "%s%.3f", r ? ", " : "",
                    worst < repeat_us[r].size() ? repeat_us[r][worst] : 0.0);
      j += b;
    }
    return j + "]}";
  }
};

// The loop is deterministic: every repeat runs the same cycles (checked through the QP
// iteration counts), and each cycle keeps its shortest time over the repeats, which removes
// most of the preemption by other processes on a shared machine. False if a repeat differs.
bool run_stress_loops(const WalkingControllerSettings& cs, const StressLoopSettings& ls,
                      long cycles, int repeats, WorstRuns& r) {
  r.repeat_us.assign(static_cast<std::size_t>(repeats), {});
  for (int rep = 0; rep < repeats; ++rep) {
    if (rep > 0) r.repeat_us[static_cast<std::size_t>(rep)].assign(r.time_us.size(), 0.0);
    StressLoop loop(cs, RobotDescription{}, ls);
    std::size_t k = 0;
    while (loop.cycles() < cycles) {
      const ControllerInput& in = loop.prepare();
      const bool first = loop.first_cycle();
      const bool after_push = loop.cycles_since_push() < 3;
      const ControllerOutput& out = loop.controller().step(in);
      if (rep == 0) {
        r.record_first(out, first, after_push);
      } else if (!r.record_repeat(out, k, rep)) {
        std::fprintf(stderr, "bench --worst: repeat %d differs from the first run at cycle %zu\n",
                     rep + 1, k);
        return false;
      }
      loop.finish(out);
      ++k;
    }
    r.restarts = loop.restarts();
    r.done = loop.cycles();
  }
  return true;
}

void print_worst_table(const WorstRuns& r, const Tail& a, const Tail& p, std::uint64_t seed,
                       int qp_cap, int repeats, double budget_us) {
  std::printf(
      "cpwalk bench --worst: %ld cycles of the stress loop (seed %llu): commands changed\n"
      "every 4 s, a 1-4 N*s push every 5 s, an invalid input every 1009 cycles; QP\n"
      "iteration cap %d\n",
      r.done, static_cast<unsigned long long>(seed), qp_cap);
  if (repeats > 1) std::printf("each cycle's time: the shortest of %d identical runs\n", repeats);
  std::printf("\n");
  std::printf("%-34s %9s %9s %9s %9s %9s\n", "controller cycle (us)", "cycles", "median", "p99",
              "p99.9", "max");
  std::printf("%-34s %9ld %9.1f %9.1f %9.1f %9.1f\n", "all cycles", a.n, a.median, a.p99, a.p999,
              a.max);
  std::printf("%-34s %9ld %9.1f %9.1f %9.1f %9.1f\n", "the 3 cycles after each push", p.n, p.median,
              p.p99, p.p999, p.max);
  std::printf(
      "\nlargest QP iterations: translation %d, orientation %d; cycles at the cap: %ld; "
      "fallback cycles: %ld; invalid inputs: %ld; falls (restarted): %ld\n",
      r.max_t_iter, r.max_o_iter, r.capped, r.fallback, r.invalid, r.restarts);
  std::printf("budget %.0f us: max %s (%.1f us)\n", budget_us,
              a.max < budget_us ? "within budget" : "OVER BUDGET", a.max);
}

}  // namespace

int run_bench_worst(long cycles, std::uint64_t seed, double budget_us, int max_iterations,
                    bool json, int repeats) {
  WalkingControllerSettings cs;
  if (max_iterations > 0) cs.qp.max_iterations = max_iterations;
  StressLoopSettings ls;
  ls.seed = seed;
  WorstRuns r;
  if (!run_stress_loops(cs, ls, cycles, repeats, r)) return 1;
  const auto [a, p] = r.tails();
  if (!json) {
    print_worst_table(r, a, p, seed, cs.qp.max_iterations, repeats, budget_us);
    return 0;
  }
  std::printf(
      "{\"cycles\": %ld, \"seed\": %llu, \"repeats\": %d, \"qp_max_iterations\": %d, "
      "\"all\": %s, "
      "\"after_push\": %s, \"translation_iterations_max\": %d, "
      "\"orientation_iterations_max\": %d, \"iteration_cap_cycles\": %ld, "
      "\"fallback_cycles\": %ld, \"invalid_input_cycles\": %ld, \"restarts\": %ld, "
      "\"budget_us\": %.1f, \"max_within_budget\": %s, \"slowest\": %s}\n",
      r.done, static_cast<unsigned long long>(seed), repeats, cs.qp.max_iterations,
      tail_json(a).c_str(), tail_json(p).c_str(), r.max_t_iter, r.max_o_iter, r.capped, r.fallback,
      r.invalid, r.restarts, budget_us, a.max < budget_us ? "true" : "false",
      r.slowest_json().c_str());
  return 0;
}

}  // namespace cpwalk::cli
